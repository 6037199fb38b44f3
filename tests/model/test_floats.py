"""hatch_kinmodels.model.floats: the correctly rounded results, against exact arithmetic.

The references are independent of the code under test: ``fractions.Fraction`` sums of
exact products (rounded once by ``float()``), and mpmath at 200 bits for the
trigonometric functions.
"""

from __future__ import annotations

import math
from fractions import Fraction

import mpmath
import numpy as np
import pytest

from hatch_kinmodels.model import floats


def _exact(terms) -> float:
    return float(sum((math.prod(map(Fraction, t), start=Fraction(1)) for t in terms), Fraction(0)))


def _random_terms(rng: np.random.Generator, n: int, width: int, scale: float):
    values = rng.standard_normal((n, width)) * 10.0 ** rng.uniform(-scale, scale, (n, width))
    return [[float(v) for v in row] for row in values]


@pytest.mark.parametrize("width", [1, 2, 3])
@pytest.mark.parametrize("scale", [0.0, 8.0])
def test_product_sum_is_the_exact_sum_rounded_once(width: int, scale: float) -> None:
    rng = np.random.default_rng(width * 10 + int(scale))
    for _ in range(300):
        terms = _random_terms(rng, int(rng.integers(1, 10)), width, scale)
        assert floats.product_sum(terms) == _exact(terms)


def test_product_sum_with_cancellation() -> None:
    """Sums that cancel to (nearly) zero: where a naive sum loses every digit."""
    a, b = 1.0 + 2.0**-30, 1.0 - 2.0**-30
    terms = [(a, b), (-1.0, 1.0)]
    assert floats.product_sum(terms) == -(2.0**-60)
    assert (a * b - 1.0) == 0.0  # what plain float arithmetic gives
    assert floats.product_sum([(3.0, 1e300), (-3.0, 1e300), (1e-300, 1e-10)]) == _exact(
        [(3.0, 1e300), (-3.0, 1e300), (1e-300, 1e-10)]
    )


def test_product_sum_extremes_take_fractions() -> None:
    terms = [(1e200, 1e200, 1e-250), (2.0**-1000, 3.0)]
    assert floats.product_sum(terms) == _exact(terms)
    assert floats.product_sum([]) == 0.0
    assert math.isnan(floats.product_sum([(math.inf, 0.0)]))
    assert floats.product_sum([(math.inf, 2.0)]) == math.inf


def test_matmul_and_sandwich_entries_are_exact_dot_products() -> None:
    rng = np.random.default_rng(7)
    for _ in range(50):
        a, b = rng.standard_normal((4, 4)), rng.standard_normal((4, 4))
        v = rng.standard_normal(4)
        c = floats.matmul(a, b)
        for i in range(4):
            assert floats.matmul(a, v)[i] == _exact(zip(a[i], v, strict=True))
            for j in range(4):
                assert c[i, j] == _exact(zip(a[i], b[:, j], strict=True))
        r, m = rng.standard_normal((3, 3)), rng.standard_normal((3, 3))
        s = floats.sandwich(r, m)
        for i in range(3):
            for j in range(3):
                terms = [(r[i, p], m[p, q], r[j, q]) for p in range(3) for q in range(3)]
                assert s[i, j] == _exact(terms)
        np.testing.assert_allclose(c, a @ b, rtol=0, atol=1e-14)
        assert floats.det3(r) == _exact(
            [
                (r[0, 0], r[1, 1], r[2, 2]),
                (r[0, 1], r[1, 2], r[2, 0]),
                (r[0, 2], r[1, 0], r[2, 1]),
                (-r[0, 0], r[1, 2], r[2, 1]),
                (-r[0, 1], r[1, 0], r[2, 2]),
                (-r[0, 2], r[1, 1], r[2, 0]),
            ]
        )


def test_matmul_refuses_shapes_that_do_not_fit() -> None:
    with pytest.raises(ValueError, match=r"cannot multiply shapes \(3, 3\) and \(4,\)"):
        floats.matmul(np.eye(3), np.ones(4))


def test_trigonometry_is_correctly_rounded() -> None:
    rng = np.random.default_rng(3)
    angles = [*rng.uniform(-10, 10, 2000), *(k * math.pi / 4 for k in range(-8, 9)), 1e-300]
    with mpmath.workprec(200):
        for x in angles:
            assert floats.cos(x) == float(mpmath.cos(mpmath.mpf(x))), x
            assert floats.sin(x) == float(mpmath.sin(mpmath.mpf(x))), x
        for y, x in rng.uniform(-5, 5, (2000, 2)):
            assert floats.atan2(y, x) == float(mpmath.atan2(mpmath.mpf(y), mpmath.mpf(x)))
    assert math.copysign(1.0, floats.sin(-0.0)) == -1.0
    assert floats.atan2(0.0, -1.0) == math.pi and floats.atan2(-0.0, -1.0) == -math.pi
    assert floats.atan2(1.0, 0.0) == math.pi / 2


def test_no_global_precision_is_used() -> None:
    """A caller's mpmath precision does not change the results."""
    before = floats.cos(0.3), floats.atan2(0.2, 0.7)
    with mpmath.workprec(20):
        assert (floats.cos(0.3), floats.atan2(0.2, 0.7)) == before


@pytest.mark.parametrize("name", sorted(floats.MATH_FUNCTIONS))
def test_math_functions_for_xacro_are_correctly_rounded(name: str) -> None:
    """What xacro expressions evaluate with: math's errors, mpmath's correct rounding."""
    function = floats.MATH_FUNCTIONS[name]
    rng = np.random.default_rng(len(name))
    domain = {"acos": (-1, 1), "asin": (-1, 1), "atanh": (-0.99, 0.99), "acosh": (1, 5)}
    low, high = domain.get(name, (0.01, 3) if name == "log" else (-3, 3))
    reference = getattr(mpmath, name)
    with mpmath.workprec(200):
        for x in rng.uniform(low, high, 300):
            args = (x, 0.7) if name == "atan2" else (x,)
            assert function(*args) == float(reference(*map(mpmath.mpf, args))), (name, x)
    if name in ("acos", "asin", "log", "atanh", "acosh"):
        bad = {"log": -1.0, "acosh": 0.5}.get(name, 2.0)
        with pytest.raises(ValueError):
            function(bad)
    assert floats.MATH_FUNCTIONS["log"](8.0, 2.0) == math.log(8.0, 2.0)
