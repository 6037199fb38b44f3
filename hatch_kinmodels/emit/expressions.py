"""Sympy printers for the generated modules: one class per target.

``ScalarPrinter`` writes plain Python over floats (``_math.cos``), ``BatchPrinter``
numpy over arrays (``_np.cos``). Both are strict (an expression they cannot
print raises instead of emitting something wrong), print floats with
``repr(float)`` so every constant round-trips exactly, integers as ints, and
``x**2`` as ``x*x``. The imports a printed expression needs are recorded in
``module_imports`` (module -> names), so the emitter imports exactly those.
"""

from __future__ import annotations

import importlib
import math
from typing import ClassVar

from sympy.printing.precedence import PRECEDENCE
from sympy.printing.pycode import PythonCodePrinter

__all__ = ["BatchPrinter", "ScalarPrinter", "float_literal"]

# the module itself (``sympy.printing.pycode`` is also the name of a function)
_pycode = importlib.import_module("sympy.printing.pycode")


def float_literal(value: float) -> str:
    """A Python literal for ``value`` that round-trips (``_math.inf`` for infinities)."""
    v = float(value)
    if math.isnan(v):
        raise ValueError("NaN cannot be printed as a model constant")
    if math.isinf(v):
        return "_math.inf" if v > 0 else "-_math.inf"
    return repr(v)


class _Printer(PythonCodePrinter):
    """Shared rules; subclasses name the module their functions come from."""

    _module = "math"
    _alias = "_math"
    _functions: ClassVar[dict[str, str]] = {
        "cos": "cos",
        "sin": "sin",
        "sqrt": "sqrt",
        "atan2": "atan2",
    }

    def __init__(self, settings: dict | None = None, shared: _Printer | None = None) -> None:
        # order "none": an Add prints its terms in sympy's canonical argument order (which
        # is deterministic) instead of sorting them again, which halves printing time
        base = {
            "strict": True,
            "fully_qualified_modules": True,
            "standard": "python3",
            "order": "none",
        }
        super().__init__({**base, **(settings or {})})
        self.shared = shared
        """Another printer whose function-free texts this one may reuse."""
        # only the functions listed in ``_functions`` may be printed (strict)
        self.known_functions = {}
        self.known_constants = {}
        self._printed: dict = {}

    # -- names ---------------------------------------------------------------
    def _func(self, name: str) -> str:
        self.module_imports[self._module].add(name)
        return f"{self._alias}.{name}"

    def _print_Function_like(self, expr) -> str:
        name = self._functions.get(type(expr).__name__)
        if name is None:
            return self._print_not_supported(expr)
        args = ", ".join(self._print(a) for a in expr.args)
        return f"{self._func(name)}({args})"

    _print_cos = _print_Function_like
    _print_sin = _print_Function_like
    _print_atan2 = _print_Function_like

    # -- numbers -------------------------------------------------------------
    def _print_Float(self, expr) -> str:
        v = float(expr)
        if not math.isfinite(v):
            return self._print_not_supported(expr)
        return repr(v)

    def _print_Integer(self, expr) -> str:
        return str(int(expr))

    def _print_Rational(self, expr) -> str:
        return f"{int(expr.p)}/{int(expr.q)}"

    _print_Half = _print_Rational

    def _print_Zero(self, expr) -> str:
        return "0"

    def _print_One(self, expr) -> str:
        return "1"

    def _print_NegativeOne(self, expr) -> str:
        return "-1"

    # -- powers --------------------------------------------------------------
    def _print_Pow(self, expr, rational: bool = False) -> str:
        base, exp = expr.args
        if exp.is_Integer and 2 <= int(exp) <= 4:
            b = self.parenthesize(base, PRECEDENCE["Mul"], strict=True)
            return "*".join([b] * int(exp))
        if exp == -1:
            return f"1/{self.parenthesize(base, PRECEDENCE['Pow'], strict=True)}"
        if exp.is_Rational and exp.q == 2 and exp.p == 1:
            return f"{self._func('sqrt')}({self._print(base)})"
        if exp.is_Rational and exp.q == 2 and exp.p == -1:
            return f"1/{self._func('sqrt')}({self._print(base)})"
        b = self.parenthesize(base, PRECEDENCE["Pow"], strict=True)
        e = self.parenthesize(exp, PRECEDENCE["Pow"], strict=True)
        return f"{b}**{e}"

    def alias_of(self, module: str) -> str:
        """The alias this printer's module is imported as (``_math``, ``_np``)."""
        return self._alias

    # -- statements ----------------------------------------------------------
    def doprint(self, expr, assign_to=None) -> str:
        """The text of ``expr``, remembered: one module prints the same bindings in many
        functions. (Imports are recorded on the first print, which is the one that
        matters.)"""
        if assign_to is not None:
            return super().doprint(expr, assign_to)
        text = self._printed.get(expr)
        if text is None:
            text = self._borrow(expr)
            if text is None:
                text = super().doprint(expr)
            self._printed[expr] = text
        return text

    def _borrow(self, expr) -> str | None:
        """Text another printer already made for ``expr``, when it calls no function (then
        every target prints it alike); None otherwise."""
        if self.shared is None:
            return None
        text = self.shared._printed.get(expr)
        return None if text is None or self.shared._alias + "." in text else text

    def assignment(self, target: str, expr) -> str:
        """``target = <expr>`` as one line."""
        return f"{target} = {self.doprint(expr)}"


def _refuse(self, expr) -> str:
    return self._print_not_supported(expr)


# PythonCodePrinter maps many functions to ``math.*``; here only ``_functions`` print.
for _attr in dir(PythonCodePrinter):
    if _attr.startswith("_print_") and getattr(PythonCodePrinter, _attr) in (
        _pycode._print_known_func,
        _pycode._print_known_const,
    ):
        setattr(_Printer, _attr, _refuse)
_Printer._print_cos = _Printer._print_Function_like
_Printer._print_sin = _Printer._print_Function_like
_Printer._print_atan2 = _Printer._print_Function_like


class ScalarPrinter(_Printer):
    """Plain Python over floats: ``_math.cos(q0)``, for one configuration."""

    printmethod = "_kinmodels_scalar"
    _module = "math"
    _alias = "_math"


class BatchPrinter(_Printer):
    """numpy over arrays of configurations: ``_np.cos(q0)``."""

    printmethod = "_kinmodels_batch"
    _module = "numpy"
    _alias = "_np"
    _functions: ClassVar[dict[str, str]] = {
        "cos": "cos",
        "sin": "sin",
        "sqrt": "sqrt",
        "atan2": "arctan2",
    }
