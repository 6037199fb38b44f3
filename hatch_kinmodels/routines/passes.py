"""The passes a routine goes through before printing: specialisation and inlining.

Each is a pure function from (bindings, outputs) to (bindings, outputs); ``routines.model``
applies them when it builds a module's routines, so printers only print. Dead-code removal
(``prune``) is the derivation's own (``derive/passes.py``).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from functools import lru_cache

from ..derive.passes import prune
from ..derive.symbols import trivial

__all__ = ["inline_single_use", "specialize"]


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
