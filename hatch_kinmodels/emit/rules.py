"""The expression rules every printer shares: numbers, powers and the functions allowed.

One set of rules, so that the Python, numpy and C texts of an expression compute the same
operations in the same order (and, with ``-ffp-contract=off``, round alike):

- a float prints as the shortest text that round-trips (``repr``); NaN and infinities
  are refused (the routines hold only finite numbers);
- integers and rationals print in the target's number syntax (:meth:`integer`);
- ``x**2`` .. ``x**4`` print as products, ``x**-1`` as a division, ``x**(1/2)`` and
  ``x**(-1/2)`` through ``sqrt``; any other power in the target's syntax (:meth:`power`);
- only ``cos``, ``sin``, ``sqrt`` and ``atan2`` print (strict), each through
  :meth:`function` (the target's name and module for it).

A printer mixes :class:`ExactRules` in before its sympy base class and writes only its
syntax: ``integer``, ``function`` and ``power``.
"""

from __future__ import annotations

import math
from typing import Any

from sympy.printing.precedence import PRECEDENCE

__all__ = ["FUNCTIONS", "ExactRules"]

FUNCTIONS: tuple[str, ...] = ("cos", "sin", "sqrt", "atan2")
"""The only functions a routine may call."""


class ExactRules:
    """Numbers, powers and functions, printed alike by every target (see the module)."""

    # -- what a target writes ---------------------------------------------------
    def integer(self, value: int) -> str:
        """An integer in the target's syntax (Python ``2``, C ``2.0``)."""
        raise NotImplementedError

    def function(self, name: str) -> str:
        """What calls function ``name`` (one of ``FUNCTIONS``): ``_math.cos``, ``cos``."""
        raise NotImplementedError

    def power(self, base: Any, exp: Any) -> str:
        """A power the shared rules do not rewrite (``b**e``, ``pow(b, e)``)."""
        raise NotImplementedError

    # -- numbers -------------------------------------------------------------
    def _print_Float(self, expr: Any) -> str:
        v = float(expr)
        if not math.isfinite(v):
            return self._print_not_supported(expr)  # type: ignore[attr-defined]
        return repr(v)

    def _print_Integer(self, expr: Any) -> str:
        return self.integer(int(expr))

    def _print_Rational(self, expr: Any) -> str:
        return f"{self.integer(int(expr.p))}/{self.integer(int(expr.q))}"

    _print_Half = _print_Rational

    def _print_Zero(self, expr: Any) -> str:
        return self.integer(0)

    def _print_One(self, expr: Any) -> str:
        return self.integer(1)

    def _print_NegativeOne(self, expr: Any) -> str:
        return self.integer(-1)

    # -- powers --------------------------------------------------------------
    def _print_Pow(self, expr: Any, rational: bool = False) -> str:
        base, exp = expr.args
        parenthesize, show = self.parenthesize, self._print  # type: ignore[attr-defined]
        if exp.is_Integer and 2 <= int(exp) <= 4:
            b = parenthesize(base, PRECEDENCE["Mul"], strict=True)
            return "*".join([b] * int(exp))
        one = self.integer(1)
        if exp == -1:
            return f"{one}/{parenthesize(base, PRECEDENCE['Pow'], strict=True)}"
        if exp.is_Rational and exp.q == 2 and exp.p == 1:
            return f"{self.function('sqrt')}({show(base)})"
        if exp.is_Rational and exp.q == 2 and exp.p == -1:
            return f"{one}/{self.function('sqrt')}({show(base)})"
        return self.power(base, exp)

    # -- functions -----------------------------------------------------------
    def _print_Function_like(self, expr: Any) -> str:
        name = type(expr).__name__
        if name not in FUNCTIONS:
            return self._print_not_supported(expr)  # type: ignore[attr-defined]
        args = ", ".join(self._print(a) for a in expr.args)  # type: ignore[attr-defined]
        return f"{self.function(name)}({args})"
