"""FastText prints every expression of a module's routines exactly as sympy's printers do."""

from __future__ import annotations

import pytest
import sympy as sp
from sympy.printing.c import C99CodePrinter
from sympy.printing.pycode import PythonCodePrinter

from hatch_kinmodels.derive import ModelRequest, derive
from hatch_kinmodels.emit.c import CExpressionPrinter
from hatch_kinmodels.emit.expressions import BatchPrinter, ScalarPrinter
from hatch_kinmodels.routines.model import ModelFunction, model_module
from tests.helpers.robots import CORIOLIS, dh_robot, panda_model, random_model

DH = {
    "joints": "RPR",
    "a": [0.1, 0.0, 0.25],
    "alpha": [1.5707963267948966, 0.0, -1.5707963267948966],
    "d": [0.2, 0.05, 0.0],
    "masses": [1.0, 0.8, 0.4],
}


def _expressions(request: ModelRequest) -> list:
    """Every binding and output entry of every routine of the request's module."""
    module = model_module(request, derive(request))
    out: list = []
    for function in module.functions:
        routines = [function.single, function.batch] if isinstance(function, ModelFunction) else []
        routines += [r.zero_load for r in routines if r.zero_load is not None]
        for routine in routines:
            out += [e for _, e in routine.bindings]
            out += list(routine.entries)
    return out


def _requests() -> list[tuple[str, ModelRequest]]:
    panda, base, tip = panda_model()
    kinds = CORIOLIS | {"derivatives"}
    out = [("panda", ModelRequest("panda", panda, base, tip, kinds=kinds))]
    for seed in (3, 8):
        model, b, t = random_model(seed, n=6)
        out.append((f"random{seed}", ModelRequest(f"r{seed}", model, b, t, kinds=CORIOLIS)))
    out.append(("dh", ModelRequest("dh", dh_robot(DH), "base", "tool", kinds=CORIOLIS)))
    return out


REQUESTS = _requests()


INNER = ("random3", "dh")
"""The inner loop's robots; the Panda with derivatives and random8 (about 20 s each) are
``seeds``."""


@pytest.mark.parametrize(
    "request_",
    [pytest.param(r, id=n, marks=() if n in INNER else pytest.mark.seeds) for n, r in REQUESTS],
)
def test_fast_text_is_sympys_text_for_every_expression(request_):
    expressions = _expressions(request_)
    assert len(expressions) > 500
    printers = [
        (ScalarPrinter(), PythonCodePrinter.doprint),
        (BatchPrinter(), PythonCodePrinter.doprint),
        (CExpressionPrinter(), C99CodePrinter.doprint),
    ]
    for printer, sympys in printers:
        for e in expressions:
            assert printer.fast.text(e) == sympys(printer, e), e


def test_the_cases_sympy_treats_specially_are_printed_by_sympy():
    x, y, z = sp.symbols("x y z")
    cases = [
        sp.Mul(sp.Float(-2.5), x + y, evaluate=False),  # _keep_coeff distributes it
        x / y,
        -x / (y * z),
        x**-2,
        sp.sqrt(x + y),
        -(x**2),
        sp.Integer(-1) * x * y,
        sp.Rational(-1, 2) * x,
        -x + sp.Float(-0.5) * y * sp.cos(z),
        sp.sin(x) ** 3 - sp.Float(1.25) / (x + 1),
        2 * x**-1,
        (x + y) ** -1,
    ]
    printers = [
        (ScalarPrinter(), PythonCodePrinter.doprint),
        (CExpressionPrinter(), C99CodePrinter.doprint),
    ]
    for printer, sympys in printers:
        for e in cases:
            assert printer.fast.text(e) == sympys(printer, e), e


def test_the_routines_count_operations_as_sympy_does():
    """The inlining pass decides by operation count (``_count_ops``): it counts the
    derivations' nodes itself, exactly as ``sympy.count_ops`` (or hands them to it)."""
    from hatch_kinmodels.routines.passes import _ops, _Unsupported

    x, y, z = sp.symbols("x y z")
    special = [
        -x - y,
        -x + y,
        x - 2 * y,
        sp.Float(-2.5) * x * y - sp.Float(0.5),
        -x * y * z,
        sp.Integer(-1) * x,
        -(x**2) + sp.cos(-x),
        sp.Float(-1.0) * x * y,
        sp.Add(sp.Float(-1.5), -x, evaluate=False),
        x**-1 + (x + y) ** -1,
        sp.sin(sp.Float(-0.25) * x) ** 2,
    ]
    expressions = special + _expressions(REQUESTS[0][1])[:4000]
    counted = 0
    for e in expressions:
        try:
            mine = _ops(e)
        except _Unsupported:
            continue
        counted += 1
        assert mine == sp.count_ops(e), e
    assert counted > 0.9 * len(expressions)
