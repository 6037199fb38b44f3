"""The table of options: each option is a dataclass field with its documentation and rules.

As scikit-build-core's ``settings/skbuild_model.py`` does, a settings dataclass says
everything of an option in one place, on its field (:func:`option`): the TOML keys it
reads, how it is read and checked (``read``), how it enters the canonical spec
(``canonical``) and the README's table rows (``rows``: key, type, default, rules), as
``field(metadata=option(...))``. Parsing
reads the fields in order, the "unknown key, did you mean" list is every field's keys,
:meth:`RobotSpec.canonical` joins the fields' entries and the README's tables are
:func:`markdown_table` of the dataclasses (tests/spec/test_options_table.py compares them).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import Field, dataclass, fields
from typing import Any

__all__ = ["Option", "Row", "keys_of", "markdown_table", "one_of", "option", "options_of"]

Row = tuple[str, str, str, str]
"""A README table row: key, type, default, rules (markdown)."""


@dataclass(frozen=True)
class Option:
    """What one settings field is: its TOML ``keys``, its ``read`` (``(table, where,
    context, values) -> value``, ``values`` being the fields read before it), its
    ``canonical`` entries (``value -> dict``; None: the field is not in the canonical
    spec) and its README ``rows``."""

    keys: tuple[str, ...]
    read: Callable[..., Any]
    rows: tuple[Row, ...]
    canonical: Callable[[Any], dict[str, Any]] | None = None


def option(
    *,
    keys: tuple[str, ...],
    read: Callable[..., Any],
    rows: tuple[Row, ...],
    canonical: Callable[[Any], dict[str, Any]] | None = None,
) -> dict[str, Option]:
    """The metadata of a dataclass field that is an option (see :class:`Option`):
    ``field(default=..., metadata=option(keys=..., read=..., rows=...))``."""
    return {"option": Option(keys, read, rows, canonical)}


def options_of(cls: type) -> tuple[tuple[Field[Any], Option], ...]:
    """(field, Option) of every option field of dataclass ``cls``, in field order."""
    return tuple((f, f.metadata["option"]) for f in fields(cls) if "option" in f.metadata)


def keys_of(cls: type) -> tuple[str, ...]:
    """Every TOML key the options of ``cls`` read, in field order, each once."""
    return tuple(dict.fromkeys(k for _, o in options_of(cls) for k in o.keys))


def read_options(cls: type, table: Mapping[str, Any], where: Any, context: Any) -> dict[str, Any]:
    """Field name -> value of every option of ``cls``, read in field order (the first
    problem raised as its one-line SpecError)."""
    values: dict[str, Any] = {}
    for f, o in options_of(cls):
        values[f.name] = o.read(table, where, context, values)
    return values


def canonical_of(settings: Any) -> dict[str, Any]:
    """The canonical entries of every option of ``settings`` (a dataclass instance)."""
    out: dict[str, Any] = {}
    for f, o in options_of(type(settings)):
        if o.canonical is not None:
            out.update(o.canonical(getattr(settings, f.name)))
    return out


def one_of(names: tuple[str, ...]) -> str:
    """README text for a choice of names: ``"python"`` or ``"c"``."""
    return " or ".join(f'`"{n}"`' for n in names)


def markdown_table(cls: type, header: Row) -> str:
    """The README table of the options of ``cls``: ``header`` then every field's rows."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(row) + " |" for _, o in options_of(cls) for row in o.rows]
    return "\n".join(lines)
