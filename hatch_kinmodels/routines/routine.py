"""What a generated function computes, with nothing of any target language.

A :class:`Routine` is a named function: its arguments (each providing symbols), its
outputs (name, shape and entries in row-major order), the bindings that compute them
(``symbol = expression`` in dependency order, already pruned and specialised) and its
docstring. Printers (``emit``, ``seed``) turn routines into text; they never change
what a routine computes.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

__all__ = ["Argument", "Doc", "DocEntry", "Output", "Routine"]


@dataclass(frozen=True)
class DocEntry:
    """One numpy-style docstring entry: ``name : type`` then indented text lines."""

    name: str
    type: str
    text: tuple[str, ...] = ()


@dataclass(frozen=True)
class Doc:
    """A numpy-style docstring: summary lines, Parameters and Returns."""

    summary: tuple[str, ...]
    parameters: tuple[DocEntry, ...] = ()
    returns: tuple[DocEntry, ...] = ()


@dataclass(frozen=True)
class Argument:
    """An input of a routine.

    ``symbols`` are the scalars it provides to the expressions, in order (``q0 ..
    q5``; ``load``; ``com0 .. com2``). ``per_configuration`` arguments have one value per
    configuration (a batch stacks them along a leading axis N); the others are shared
    by every configuration of a batch. ``default`` is the value when the caller gives
    none (None: required).
    """

    name: str
    symbols: tuple[Any, ...]
    per_configuration: bool = True
    default: Any = None

    @property
    def size(self) -> int:
        return len(self.symbols)


@dataclass(frozen=True)
class Output:
    """A result: ``shape`` and its ``entries`` (sympy expressions, row-major)."""

    name: str
    shape: tuple[int, ...]
    entries: tuple[Any, ...]


@dataclass(frozen=True)
class Routine:
    """A named function of arguments to outputs through bindings.

    ``zero_load`` is the same routine specialised to a payload of 0 (printers may
    branch to it when ``load`` is 0 or None); ``doc`` is its docstring.
    """

    name: str
    arguments: tuple[Argument, ...]
    outputs: tuple[Output, ...]
    bindings: tuple[tuple[Any, Any], ...]
    doc: Doc | None = None
    zero_load: Routine | None = field(default=None, repr=False)

    def argument(self, name: str) -> Argument:
        for argument in self.arguments:
            if argument.name == name:
                return argument
        raise KeyError(name)

    @property
    def entries(self) -> tuple[Any, ...]:
        """Every output entry, in output order."""
        return tuple(e for output in self.outputs for e in output.entries)

    def with_outputs(self, entries: list[Any], bindings: tuple[tuple[Any, Any], ...]) -> Routine:
        """The routine with new bindings and flat output entries (same shapes)."""
        outputs, start = [], 0
        for output in self.outputs:
            size = len(output.entries)
            outputs.append(replace(output, entries=tuple(entries[start : start + size])))
            start += size
        return replace(self, outputs=tuple(outputs), bindings=bindings)

    def used_symbols(self) -> set[Any]:
        """Symbols the bindings and outputs read (the zero-load variant's too)."""
        used: set[Any] = set()
        for _, expr in self.bindings:
            used |= expr.free_symbols
        for e in self.entries:
            used |= getattr(e, "free_symbols", set())
        if self.zero_load is not None:
            used |= self.zero_load.used_symbols()
        return used
