"""What a generated function computes, with nothing of any target language.

A :class:`Routine` is a named function: its arguments (each providing symbols), its
outputs (name, shape and entries in row-major order), the bindings that compute them
(``symbol = expression`` in dependency order, already pruned and specialised) and its
docstring. Printers (``emit``, ``seed``) turn routines into text; they never change
what a routine computes.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from enum import Enum
from typing import Any

__all__ = ["Argument", "ArgumentKind", "Doc", "DocEntry", "Output", "Routine"]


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


class ArgumentKind(str, Enum):
    """What an argument means; printers dispatch on it, never on its name.

    The first four hold one value per configuration (a batch stacks them along a leading
    axis N); the others are shared by every configuration of a batch.
    """

    CONFIGURATION = "configuration"
    """Joint variables ``q``: the argument a batch is recognised by (``q.ndim == 2``)."""
    VELOCITY = "velocity"
    ACCELERATION = "acceleration"
    TORQUE = "torque"
    MASS = "mass"
    """A payload mass; 0 (and None for the seed's API) means no payload."""
    POINT = "point"
    """A point of 3 coordinates (a payload's centre of mass)."""
    DH_TABLE = "dh_table"
    """A DH table given at call time (the seed's ``kinmodel_dh_<n>dof``)."""

    @property
    def per_configuration(self) -> bool:
        return self in _PER_CONFIGURATION


_PER_CONFIGURATION = frozenset(
    {
        ArgumentKind.CONFIGURATION,
        ArgumentKind.VELOCITY,
        ArgumentKind.ACCELERATION,
        ArgumentKind.TORQUE,
    }
)


@dataclass(frozen=True)
class Argument:
    """An input of a routine.

    ``symbols`` are the scalars it provides to the expressions, in order (``q0 ..
    q5``; ``load``; ``com0 .. com2``); ``kind`` what it means (:class:`ArgumentKind`).
    ``default`` is the value when the caller gives none (None: required).
    """

    name: str
    symbols: tuple[Any, ...]
    kind: ArgumentKind = ArgumentKind.CONFIGURATION
    default: Any = None

    @property
    def size(self) -> int:
        return len(self.symbols)

    @property
    def per_configuration(self) -> bool:
        """One value per configuration (stacked along a batch's leading axis), or shared."""
        return self.kind.per_configuration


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

    def of_kind(self, kind: ArgumentKind) -> Argument | None:
        """The (first) argument of ``kind``, or None."""
        return next((a for a in self.arguments if a.kind is kind), None)

    @property
    def configuration(self) -> Argument:
        """The joint variables' argument (every routine has one)."""
        argument = self.of_kind(ArgumentKind.CONFIGURATION)
        assert argument is not None, f"{self.name} has no configuration argument"
        return argument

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
