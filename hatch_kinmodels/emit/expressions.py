"""Sympy printers for the generated modules: one class per target.

``ScalarPrinter`` writes plain Python over floats (``_math.cos``), ``BatchPrinter``
numpy over arrays (``_np.cos``). Both follow the rules every printer shares
(``rules.ExactRules``: strict, floats that round-trip, ``x**2`` as ``x*x``, ...) and
write only Python's syntax (integers as ints, ``b**e``). The imports a printed
expression needs are recorded in ``module_imports`` (module -> names), so the emitter
imports exactly those.
"""

from __future__ import annotations

import importlib
import math
from typing import ClassVar

from sympy.printing.precedence import PRECEDENCE
from sympy.printing.pycode import PythonCodePrinter

from .fastprint import FastText
from .rules import ExactRules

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


class _Printer(ExactRules, PythonCodePrinter):
    """Python syntax over the shared rules (``rules``); subclasses name the module their
    functions come from."""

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
        self.fast = FastText(self)
        """sympy's text of the derivations' expressions, without its per-node dispatch."""

    # -- the target's syntax (the rules are ExactRules') ------------------------
    def _func(self, name: str) -> str:
        self.module_imports[self._module].add(name)
        return f"{self._alias}.{name}"

    def integer(self, value: int) -> str:
        return str(value)

    def function(self, name: str) -> str:
        return self._func(self._functions[name])

    def power(self, base, exp) -> str:
        b = self.parenthesize(base, PRECEDENCE["Pow"], strict=True)
        e = self.parenthesize(exp, PRECEDENCE["Pow"], strict=True)
        return f"{b}**{e}"

    _print_cos = ExactRules._print_Function_like
    _print_sin = ExactRules._print_Function_like
    _print_atan2 = ExactRules._print_Function_like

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
                text = self.fast.text(expr)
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
_Printer._print_cos = _Printer._print_sin = _Printer._print_atan2 = _Printer._print_Function_like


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
