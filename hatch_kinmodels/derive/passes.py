"""Passes over a list of bindings: dead-code removal, specialisation, inlining, counting.

Each is a pure function from (bindings, outputs) to (bindings, outputs); the routine
layer applies them when it builds a module's routines, so printers only print.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from functools import lru_cache
from typing import TYPE_CHECKING

from .symbols import trivial

if TYPE_CHECKING:
    from .derivation import Derivation

__all__ = ["count_ops", "full_expressions", "inline_single_use", "prune", "specialize"]


def prune(
    assignments: Iterable[tuple[object, object]], outputs: Iterable[object]
) -> tuple[tuple[object, object], ...]:
    """The assignments the ``outputs`` need, in their original order (dead code removed)."""
    assignments = tuple(assignments)
    needed: set[object] = set()
    for expr in outputs:
        needed |= getattr(expr, "free_symbols", set())
    keep = []
    for sym, expr in reversed(assignments):
        if sym in needed:
            keep.append((sym, expr))
            needed |= expr.free_symbols
    return tuple(reversed(keep))


def count_ops(assignments: Iterable[tuple[object, object]], outputs: Iterable[object]) -> int:
    """Arithmetic operations (sympy ``count_ops``) of assignments plus outputs."""
    import sympy as sp

    total = 0
    for _, expr in assignments:
        total += int(sp.count_ops(expr))
    for expr in outputs:
        total += int(sp.count_ops(expr))
    return total


def full_expressions(derivation: Derivation):
    """(pose, jacobian, gravity) with every intermediate symbol substituted back.

    Only for small chains and tests: the expressions grow quickly.
    """
    import sympy as sp

    mapping: dict[object, object] = {}
    for sym, expr in derivation.assignments:
        mapping[sym] = expr.xreplace(mapping)

    def full(m):
        return None if m is None else sp.Matrix(m).xreplace(mapping)

    return full(derivation.pose), full(derivation.jacobian), full(derivation.gravity)


def specialize(
    assignments: Iterable[tuple[object, object]], outputs: Sequence[object], values: dict
) -> tuple[tuple[tuple[object, object], ...], list[object]]:
    """Assignments and outputs with some symbols fixed (e.g. no payload), folded forward.

    An assignment that becomes a number, a symbol or a negated symbol is substituted
    into later expressions instead of being kept.
    """
    mapping = dict(values)
    kept: list[tuple[object, object]] = []
    for sym, expr in assignments:
        new = expr.xreplace(mapping) if not expr.free_symbols.isdisjoint(mapping) else expr
        if trivial(new):
            mapping[sym] = new
        else:
            kept.append((sym, new))
    outs = [e.xreplace(mapping) for e in outputs]
    return prune(kept, outs), outs


def inline_single_use(
    assignments: Iterable[tuple[object, object]], outputs: Sequence[object], max_ops: int = 8
) -> tuple[tuple[tuple[object, object], ...], list[object]]:
    """Substitute assignments used exactly once into their single user.

    Saves a store and a load per value in plain Python; the operation count is
    unchanged. Values whose expression has more than ``max_ops`` operations stay.
    """

    assignments = tuple(assignments)
    uses: dict[object, int] = {}
    for _, expr in assignments:
        for s in expr.free_symbols:
            uses[s] = uses.get(s, 0) + 1
    for expr in outputs:
        for s in getattr(expr, "free_symbols", ()):
            uses[s] = uses.get(s, 0) + 1
    mapping: dict[object, object] = {}
    kept: list[tuple[object, object]] = []
    for sym, expr in assignments:
        new = expr.xreplace(mapping) if not expr.free_symbols.isdisjoint(mapping) else expr
        name = str(sym)
        if uses.get(sym, 0) == 1 and name.startswith("x") and _count_ops(new) <= max_ops:
            mapping[sym] = new
        else:
            kept.append((sym, new))
    return tuple(kept), [e.xreplace(mapping) for e in outputs]


@lru_cache(maxsize=1 << 16)
def _count_ops(expr) -> int:
    """sympy's ``count_ops`` (slow), remembered: the same bindings recur in many routines."""
    import sympy as sp

    return int(sp.count_ops(expr))
