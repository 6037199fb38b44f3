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
        new = _substituted(expr, mapping)
        name = str(sym)
        if uses.get(sym, 0) == 1 and name.startswith("x") and _count_ops(new) <= max_ops:
            mapping[sym] = new
        else:
            kept.append((sym, new))
    return tuple(kept), [_substituted(e, mapping) for e in outputs]


def _substituted(expr, mapping: dict):
    """``expr.xreplace(mapping)``, remembered by the substitutions that reach it: a module's
    routines share most bindings (``fk``/``jacobian``/``fk_jacobian``, ``bias``/``inverse_
    dynamics``/``forward_dynamics``), and often inline the same values into them."""
    free = getattr(expr, "free_symbols", None)
    if not free or free.isdisjoint(mapping):
        return expr
    return _xreplace(expr, frozenset((s, mapping[s]) for s in free if s in mapping))


@lru_cache(maxsize=1 << 16)
def _xreplace(expr, items: frozenset):
    return expr.xreplace(dict(items))


@lru_cache(maxsize=1 << 16)
def _count_ops(expr) -> int:
    """sympy's ``count_ops``, remembered: the same bindings recur in many routines.

    Counted here for the nodes derivations make (sympy's rules: a term after the first of
    a sum is one ADD or SUB, a sum of negative terms one NEG more, a product one MUL less
    than its factors (two less after a coefficient of exactly -1), a negative product one
    NEG, ``x**-1`` one DIV, another power and each function call one), without building the
    negated terms and fractions sympy builds to find them; anything else (a denominator, a
    fractional coefficient) is sympy's own count."""
    try:
        return _ops(expr)
    except _Unsupported:
        import sympy as sp

        return int(sp.count_ops(expr))


class _Unsupported(Exception):
    """A node whose count ``_ops`` leaves to sympy."""


def _negative(e) -> bool:
    """sympy's ``_coeff_isneg``: a negative number, or a product with one in front."""
    if e.is_Mul:
        e = e.args[0]
    return bool(e.is_Number and e.is_extended_negative)


def _plain(product) -> None:
    """Refuse a product sympy counts through ``fraction`` (a denominator, a fractional
    coefficient)."""
    first = product.args[0]
    if first.is_Rational and first.q != 1:
        raise _Unsupported
    for f in product.args:
        if f.is_Pow and f.exp.is_Rational and f.exp.is_negative:
            raise _Unsupported


def _ops(a) -> int:
    """sympy's count of ``a`` (``count_ops``' loop, node by node)."""
    if a.is_Rational:
        return 0 if a == 1 else int(a.p < 0) + int(a.q != 1)
    if a.is_Atom:
        return 0  # symbols, floats (a negative float alone counts nothing in sympy)
    if a.is_Mul:
        _plain(a)
        if _negative(a):
            return 1 + _negated(a)
        return len(a.args) - 1 + sum(_ops(f) for f in a.args)
    if a.is_Add:
        negative = [_negative(t) for t in a.args]
        count = len(a.args) - 1 + int(all(negative))
        return count + sum(
            _negated(t) if n else _ops(t) for t, n in zip(a.args, negative, strict=True)
        )
    if a.is_Pow:
        base, exp = a.args
        if exp == -1:
            return 1 + _ops(base)
        return 1 + _ops(base) + _ops(exp)
    if a.is_Function:
        return 1 + sum(_ops(x) for x in a.args)
    raise _Unsupported


def _negated(a) -> int:
    """The count of ``-a`` for a negative number or product ``a`` (sympy counts the
    negated term; ``-1 * x * y`` negated is ``x * y``, ``-2.5 * x`` is ``2.5 * x``)."""
    if a.is_Number:
        return _ops(-a)
    _plain(a)
    first, rest = a.args[0], a.args[1:]
    factors = rest if (first.is_Integer and first == -1) else (-first, *rest)
    if len(factors) == 1:
        return _ops(factors[0])
    return len(factors) - 1 + sum(_ops(f) for f in factors)
