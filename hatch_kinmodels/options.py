"""Typed reading of option tables (TOML, or the seed's dicts), with messages that name the key.

Every reader takes a :class:`Where`, which says how a message names the table a value
came from: the file, the key prefix (``robots[2].dh.``) and whether it is the build
hook's table. A wrong value is one :class:`~hatch_kinmodels.errors.SpecError` line
such as ``option `tcp.xyz` in robot_specs/ur5.toml must hold exactly 3 numbers, not 2``
or ``unknown key `bsae` in robot_specs/ur5.toml; did you mean `base`?``.

The spec reader and the DH table reader (``describe.dh``) share these, so the same
mistake reads the same wherever it is made.
"""

from __future__ import annotations

import difflib
import math
import numbers
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .errors import SpecError
from .model.transforms import Frame, Matrix4, Vector3, is_rigid

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - python 3.10
    import tomli as tomllib

PLUGIN_NAME = "kinmodels"
"""The build hook's name: ``[tool.hatch.build.hooks.kinmodels]``."""


@dataclass(frozen=True)
class Where:
    """How messages name a table: the file, a key prefix and whether it is the hook table."""

    file: str
    prefix: str = ""
    hook: bool = False

    def key(self, name: str) -> str:
        return f"{self.prefix}{name}"

    def option(self, name: str) -> str:
        if self.hook:
            return f"{self.file}: option `{self.key(name)}` of build hook `{PLUGIN_NAME}`"
        return f"option `{self.key(name)}` in {self.file}"

    def sub(self, name: str) -> Where:
        return Where(self.file, f"{self.prefix}{name}.", self.hook)

    def unknown(self, name: str, valid: Sequence[str]) -> str:
        where = f"of build hook `{PLUGIN_NAME}` in {self.file}" if self.hook else f"in {self.file}"
        msg = f"unknown key `{self.key(name)}` {where}"
        close = difflib.get_close_matches(str(name), list(valid), n=1, cutoff=0.6)
        if close:
            return f"{msg}; did you mean `{self.key(close[0])}`?"
        return f"{msg}; valid keys are: {', '.join(f'`{self.key(k)}`' for k in valid)}"


_TYPE_NAMES = {
    bool: "a boolean",
    int: "an integer",
    float: "a number",
    str: "a string",
    list: "an array",
    dict: "a table",
}


def describe_type(value: object) -> str:
    """``a string``, ``an array``, ... for messages."""
    for kind, name in _TYPE_NAMES.items():
        if type(value) is kind:
            return name
    return type(value).__name__


def is_array(value: object) -> bool:
    """A TOML array, a tuple or a one-dimensional array (the seed passes numpy arrays)."""
    if isinstance(value, (list, tuple)):
        return True
    ndim = getattr(value, "ndim", None)
    return ndim == 1 and hasattr(value, "tolist")


def as_list(value: Any) -> list[Any]:
    return value.tolist() if hasattr(value, "tolist") else list(value)


def check_keys(table: Mapping[str, Any], valid: Sequence[str], where: Where) -> None:
    """SpecError naming the first key of ``table`` that is not in ``valid``, with a suggestion."""
    for name in table:
        if name not in valid:
            raise SpecError(where.unknown(name, valid))


def read_string(table: Mapping[str, Any], name: str, where: Where, *, empty: bool = False) -> str:
    value = table[name]
    if not isinstance(value, str):
        raise SpecError(f"{where.option(name)} must be a string, not {describe_type(value)}")
    if not empty and not value.strip():
        raise SpecError(f"{where.option(name)} must not be empty")
    return value


def number(value: object, what: str) -> float:
    """``value`` as a finite float; SpecError starting with ``what`` otherwise."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise SpecError(f"{what} must be a number, not {describe_type(value)}")
    out = float(value)
    if not math.isfinite(out):
        raise SpecError(f"{what} must be a finite number, not {value!r}")
    return out


def read_numbers(
    table: Mapping[str, Any], name: str, where: Where, length: int | None = None
) -> tuple[float, ...]:
    value = table[name]
    what = where.option(name)
    if not is_array(value):
        raise SpecError(f"{what} must be an array of numbers, not {describe_type(value)}")
    items = as_list(value)
    if length is not None and len(items) != length:
        raise SpecError(f"{what} must hold exactly {length} numbers, not {len(items)}")
    return tuple(number(v, f"{what} item {i}") for i, v in enumerate(items))


def read_vector3(table: Mapping[str, Any], name: str, where: Where) -> Vector3:
    x, y, z = read_numbers(table, name, where, 3)
    return (x, y, z)


def read_table(table: Mapping[str, Any], name: str, where: Where) -> Mapping[str, Any]:
    value = table[name]
    if not isinstance(value, Mapping):
        raise SpecError(f"{where.option(name)} must be a table, not {describe_type(value)}")
    return value


FRAME_KEYS: tuple[str, ...] = ("xyz", "rpy")


def read_frame(table: Mapping[str, Any], name: str, where: Where) -> Frame:
    """A ``{xyz, rpy}`` table (each defaulting to zeros) as a Frame."""
    sub = read_table(table, name, where)
    inner = where.sub(name)
    check_keys(sub, FRAME_KEYS, inner)
    xyz = read_vector3(sub, "xyz", inner) if "xyz" in sub else (0.0, 0.0, 0.0)
    rpy = read_vector3(sub, "rpy", inner) if "rpy" in sub else (0.0, 0.0, 0.0)
    return Frame(xyz=xyz, rpy=rpy)


def read_transform(table: Mapping[str, Any], name: str, where: Where) -> Frame | Matrix4:
    """A fixed frame: a ``{xyz, rpy}`` table (a Frame) or a 4x4 rigid transform (rows)."""
    value = table[name]
    if isinstance(value, Mapping):
        return read_frame(table, name, where)
    what = where.option(name)
    bad = SpecError(
        f"{what} must be a table with `xyz` and `rpy`, or a 4x4 rigid transform (rotation and "
        "translation, last row 0 0 0 1)"
    )
    rows = as_list(value) if is_array(value) or getattr(value, "ndim", 0) == 2 else None
    if rows is None or len(rows) != 4 or not all(is_array(r) and len(r) == 4 for r in rows):
        raise bad
    matrix = tuple(
        tuple(number(v, f"{what} item [{r}][{c}]") for c, v in enumerate(as_list(row)))
        for r, row in enumerate(rows)
    )
    if not is_rigid(matrix):
        raise bad
    return matrix  # type: ignore[return-value]


def read_toml(path: Path, shown: str) -> dict[str, Any]:
    """Parse a TOML file; SpecError naming ``shown`` (and the line) when it does not parse."""
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise SpecError(f"{shown}: cannot be read ({exc.strerror or exc})") from None
    try:
        return tomllib.loads(data.decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise SpecError(f"{shown}: is not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    except tomllib.TOMLDecodeError as exc:
        raise SpecError(f"{shown}: invalid TOML: {exc}") from None
