"""The text of the expressions derivations make, character for character as sympy prints it.

sympy's code printers send every node through ``Printer._print`` (a walk up the node's
classes for its ``_print_<Class>``) and ask every product for its precedence, which
negates it (``could_extract_minus_sign``): that was 40% of the generation time of a
large model. The expressions of a derivation are few kinds of node (sums, products,
small integer powers, symbols, numbers, ``sin``/``cos``), so :class:`FastText` prints
those itself with the rules of sympy 1.14's ``StrPrinter._print_Add``,
``CodePrinter._print_Mul``, ``StrPrinter.parenthesize`` and ``sympy.printing.precedence``,
and hands every other node (and every node those rules treat specially: a product with a
negative power, a negative coefficient times a sum, a power other than 2, 3, 4 or -1) to
the printer it serves, whose ``_print`` prints it exactly as before. Atoms (symbols and
numbers) are the printer's own text, remembered. ``tests/emit/test_fastprint.py`` compares
the two on every routine of several robots.
"""

from __future__ import annotations

from typing import Any

from sympy import Basic, sympify
from sympy.printing.precedence import PRECEDENCE, precedence

__all__ = ["FastText"]

_ADD, _MUL, _POW = PRECEDENCE["Add"], PRECEDENCE["Mul"], PRECEDENCE["Pow"]
_NEGATED = 0.5 * (_POW + _MUL)
"""CodePrinter's level for the one factor after a unary minus."""


class FastText:
    """``text(expr)``: what ``printer._print(expr)`` returns, for a printer built on
    sympy's ``CodePrinter`` with ``order="none"`` and the shared rules (``rules``)."""

    def __init__(self, printer: Any) -> None:
        self.printer = printer
        self._atoms: dict[tuple[type, Any], str] = {}
        self._macros = getattr(printer, "math_macros", {})

    # -- precedence (sympy.printing.precedence) --------------------------------------------
    def precedence(self, e: Any) -> float:
        if e.is_Add:
            return _ADD
        if e.is_Mul:
            first = e.args[0]
            if any(hasattr(a, "precedence") for a in e.args):
                return precedence(e)
            return _ADD if first.is_Number and first.is_extended_negative else _MUL
        if e.is_Pow:
            return _POW
        if e.is_Symbol:
            return PRECEDENCE["Atom"]
        return precedence(e)

    def parenthesize(self, e: Any, level: float, strict: bool = False) -> str:
        p = self.precedence(e)
        if p < level or (not strict and p <= level):
            return f"({self.text(e)})"
        return self.text(e)

    # -- nodes ------------------------------------------------------------------------------
    def text(self, e: Any) -> str:
        """The printer's text of ``e`` (a Python number is sympified first, as sympy does)."""
        if not isinstance(e, Basic):
            e = sympify(e)
        if e.is_Atom:
            key = (type(e), e)
            out = self._atoms.get(key)
            if out is None:
                out = self._atoms[key] = self.printer._print(e)
            return out
        if e.is_Add:
            return self._add(e)
        if e.is_Mul:
            out = self._mul(e)
        elif e.is_Pow:
            out = self._pow(e)
        elif e.is_Function and type(e).__name__ in ("cos", "sin", "atan2"):
            args = ", ".join(self.text(a) for a in e.args)
            return f"{self.printer.function(type(e).__name__)}({args})"
        else:
            out = None
        return self.printer._print(e) if out is None else out

    def _add(self, e: Any) -> str:
        """StrPrinter._print_Add, terms in their canonical order (``order="none"``)."""
        parts: list[str] = []
        for term in e.args:
            t = self.text(term)
            if t.startswith("-") and not term.is_Add:
                sign, t = "-", t[1:]
            else:
                sign = "+"
            if term.is_Add or self.precedence(term) < _ADD:
                parts += [sign, f"({t})"]
            else:
                parts += [sign, t]
        sign = parts.pop(0)
        return ("" if sign == "+" else sign) + " ".join(parts)

    def _mul(self, e: Any) -> str | None:
        """CodePrinter._print_Mul for products without negative powers; None otherwise."""
        if e in self._macros:
            return None
        args = e.args
        first = args[0]
        if first.is_Number and first < 0:
            rest = args[1:]
            if len(rest) == 1 and not (rest[0].is_Symbol or rest[0].is_Pow or rest[0].is_Function):
                return None  # _keep_coeff would rebuild (or distribute over) it
            negated = -first
            factors = rest if negated == 1 else (negated, *rest)
            sign = "-"
        else:
            factors, sign = args, ""
        for item in factors:
            if item.is_Pow and item.exp.is_Rational and item.exp.is_negative:
                return None  # a denominator: sympy's own rules
        if len(factors) == 1 and sign == "-":
            return sign + self.parenthesize(factors[0], _NEGATED)
        level = self.precedence(e)
        return sign + "*".join(self.parenthesize(x, level) for x in factors)

    def _pow(self, e: Any) -> str | None:
        """ExactRules._print_Pow for x**2 .. x**4 and x**-1; None otherwise."""
        base, exp = e.args
        if exp.is_Integer:
            n = int(exp)
            if 2 <= n <= 4:
                return "*".join([self.parenthesize(base, _MUL, strict=True)] * n)
            if n == -1:
                return f"{self.printer.integer(1)}/{self.parenthesize(base, _POW, strict=True)}"
        return None
