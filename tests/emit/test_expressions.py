"""Printers: exact strings and the imports they record.

Terms of a sum print in sympy's canonical argument order (``order="none"``), which is
deterministic; the strings below pin it.
"""

from __future__ import annotations

import math

import pytest
import sympy as sp
from sympy.printing.codeprinter import PrintMethodNotImplementedError

from hatch_kinmodels.emit.expressions import BatchPrinter, ScalarPrinter, float_literal

x, y, q0 = sp.symbols("x y q0", real=True)


@pytest.mark.parametrize(
    ("expr", "scalar", "batch"),
    [
        (sp.cos(q0 - sp.Float(0.5)), "_math.cos(-0.5 + q0)", "_np.cos(-0.5 + q0)"),
        (sp.sin(q0), "_math.sin(q0)", "_np.sin(q0)"),
        (-sp.Float(0.1) * x + y, "y - 0.1*x", "y - 0.1*x"),
        (x**2, "x*x", "x*x"),
        ((x + y) ** 2, "(x + y)*(x + y)", "(x + y)*(x + y)"),
        (x**3, "x*x*x", "x*x*x"),
        (sp.sqrt(x), "_math.sqrt(x)", "_np.sqrt(x)"),
        (1 / x, "1/x", "1/x"),
        (2 * x * y, "2*x*y", "2*x*y"),
        (sp.Float(-9.81) * x - 3, "-3 - 9.81*x", "-3 - 9.81*x"),
        (sp.Float(0.1) + sp.Float(0.2) * x, "0.1 + 0.2*x", "0.1 + 0.2*x"),
        (sp.Float(1e-300) * x, "1e-300*x", "1e-300*x"),
        (sp.Integer(0), "0", "0"),
        (sp.Integer(-1), "-1", "-1"),
        (sp.atan2(y, x), "_math.atan2(y, x)", "_np.arctan2(y, x)"),
    ],
)
def test_exact_strings(expr, scalar, batch):
    assert ScalarPrinter().doprint(expr) == scalar
    assert BatchPrinter().doprint(expr) == batch


def test_floats_round_trip():
    for value in (0.1, 1 / 3, math.pi, -2.5e-17, 123456789.123456789, 5e-324):
        text = ScalarPrinter().doprint(sp.Float(value, precision=53) * x)
        assert float(text.split("*")[0]) == value


def test_imports_are_recorded():
    p, b = ScalarPrinter(), BatchPrinter()
    for printer in (p, b):
        printer.doprint(sp.cos(x) + sp.sqrt(y))
    assert dict(p.module_imports) == {"math": {"cos", "sqrt"}}
    assert dict(b.module_imports) == {"numpy": {"cos", "sqrt"}}
    fresh = ScalarPrinter()
    fresh.doprint(x * y + 1)
    assert dict(fresh.module_imports) == {}


@pytest.mark.parametrize("expr", [sp.tan(x), sp.exp(x), sp.pi * x, sp.Abs(x), sp.Function("f")(x)])
def test_strict_refuses_what_it_cannot_print(expr):
    with pytest.raises(PrintMethodNotImplementedError):
        ScalarPrinter().doprint(expr)
    with pytest.raises(PrintMethodNotImplementedError):
        BatchPrinter().doprint(expr)


def test_non_finite_constants_are_refused():
    with pytest.raises(PrintMethodNotImplementedError):
        ScalarPrinter().doprint(sp.Float("inf") * x)


def test_assignment_and_float_literal():
    assert ScalarPrinter().assignment("x3", sp.cos(q0) * y) == "x3 = y*_math.cos(q0)"
    assert float_literal(0.1) == "0.1"
    assert float_literal(math.inf) == "_math.inf"
    assert float_literal(-math.inf) == "-_math.inf"
    with pytest.raises(ValueError, match="NaN"):
        float_literal(math.nan)
