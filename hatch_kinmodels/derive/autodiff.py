"""Forward-mode derivatives through a list of bindings, bound as they are made.

For ``x = f(y1, y2, ...)`` the derivative along a direction is
``dx = sum_i df/dy_i * dy_i``; walking the bindings in order gives every derivative
from the derivatives of the inputs (the *seeds*), so the cost is a small multiple of
the bindings' own size and nothing swells. The time derivative of the Jacobian is the
derivative along ``q' = qd``; the Coriolis matrix takes partial derivatives along each
``qd_k``. Partial derivatives of each binding are computed once and reused for every
direction. Terms are summed in a fixed order (by symbol name) so the output does not
depend on hashing.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from .symbols import Bindings

__all__ = ["Differentiator", "bound_trig"]


class Differentiator:
    """Derivatives through ``bindings`` (bound into ``b``).

    ``rewrite`` maps expressions to the symbols that already hold them (``sin(q0)`` to
    ``s0``), so the derivative of a bound cosine reuses the bound sine. With
    ``share``, every partial derivative that is not a number or a symbol (``0.5*s2``,
    ``c1*x3``) is bound once, so the directions that need it share it instead of each
    multiplying it out again (many directions through one recursion: the derivatives).
    """

    def __init__(
        self,
        b: Bindings,
        bindings: Sequence[tuple[Any, Any]],
        rewrite: Mapping[Any, Any],
        share: bool = False,
    ) -> None:
        self.b = b
        self.bindings = tuple(bindings)
        self.rewrite = dict(rewrite)
        self.share = share
        self._partials: dict[tuple[Any, Any], Any] = {}

    def _partial(self, expr: Any, y: Any) -> Any:
        key = (expr, y)
        if key not in self._partials:
            d = _diff(expr, y)
            d = d.xreplace(self.rewrite) if self.rewrite else d
            self._partials[key] = self.b.let(d) if self.share else d
        return self._partials[key]

    def _combine(self, expr: Any, dot: Mapping[Any, Any]) -> Any:
        import sympy as sp

        terms = [
            self._partial(expr, y) * dot[y] for y in sorted(expr.free_symbols, key=str) if y in dot
        ]
        return sp.Add(*terms) if terms else sp.Integer(0)

    def along(self, seeds: Mapping[Any, Any], outputs: Sequence[Any]) -> list[Any]:
        """The derivatives of ``outputs`` along the direction ``seeds`` (input -> its
        derivative); every non-trivial intermediate derivative is bound."""
        dot = {s: d for s, d in seeds.items() if d != 0}
        for sym, expr in self.bindings:
            if expr.free_symbols.isdisjoint(dot):
                continue
            d = self._combine(expr, dot)
            if d != 0:
                dot[sym] = self.b.let(d)
        return [self._combine(e, dot) if hasattr(e, "free_symbols") else 0 for e in outputs]


def bound_trig(b: Bindings) -> dict[Any, Any]:
    """``sin(v) -> s<j>``, ``cos(v) -> c<j>`` for the joint trigonometry bound in ``b``
    (a Differentiator's ``rewrite``)."""
    import sympy as sp

    return {e: s for s, e in b.assignments if isinstance(e, (sp.sin, sp.cos))}


def _diff(expr: Any, y: Any) -> Any:
    """``d expr / d y`` for the expressions derivations make (sums, products, integer
    powers, cos and sin of symbols): the rules by hand, far cheaper than ``sympy.diff``."""
    import sympy as sp

    if expr == y:
        return sp.Integer(1)
    if y not in expr.free_symbols:
        return sp.Integer(0)
    if expr.is_Add:
        return sp.Add(*(_diff(a, y) for a in expr.args if y in a.free_symbols))
    if expr.is_Mul:
        args = expr.args
        terms = []
        for i, a in enumerate(args):
            if y in a.free_symbols:
                terms.append(sp.Mul(*args[:i], _diff(a, y), *args[i + 1 :]))
        return sp.Add(*terms)
    if expr.is_Pow and expr.exp.is_Integer:
        base, n = expr.args
        return n * base ** (n - 1) * _diff(base, y)
    if isinstance(expr, sp.cos):
        return -sp.sin(expr.args[0]) * _diff(expr.args[0], y)
    if isinstance(expr, sp.sin):
        return sp.cos(expr.args[0]) * _diff(expr.args[0], y)
    return expr.diff(y)  # anything else: sympy's rules
