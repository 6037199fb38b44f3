"""Utilities over a derivation's bindings: dead-code removal, counting, full expressions.

The passes a module's routines go through (specialisation, inlining) live next to the
routines, in ``routines/passes.py``.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .derivation import Derivation

__all__ = ["count_ops", "full_expressions", "prune"]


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
