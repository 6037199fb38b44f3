"""Float arithmetic that gives the same bits on every machine, for generation-time constants.

Every number that reaches a generated module (a constant transform, an inertia, a unit
axis) is computed here, never by NumPy's ``@``, ``dot``, ``linalg`` or ``sin``/``cos``:
NumPy hands even 3x3 products to BLAS, whose kernel OpenBLAS picks by CPU (with or
without fused multiply-adds), and its SIMD transcendental functions depend on the CPU's
features, so the same description gave modules differing in the last bit from machine to
machine. Here:

- a sum of products (an entry of a matrix product, a dot product, a determinant) is
  computed exactly and rounded once (:func:`product_sum`), in plain Python floats, which
  never fuse: the correctly rounded result, whatever the order or the machine;
- ``cos``, ``sin`` and ``atan2`` are correctly rounded, from mpmath's integer arithmetic
  (no platform ``libm``: glibc's ``cos`` misses the correctly rounded double in about one
  case in a thousand, and other platforms' differ again; no global precision setting);
- ``math.sqrt`` is IEEE-754's correctly rounded square root everywhere.

NumPy arrays still carry the values (shape and indexing), and NumPy's elementwise
``+``, ``-``, ``*`` and ``/`` are used freely: each is one correctly rounded IEEE operation.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from fractions import Fraction

import numpy as np
from mpmath import libmp
from mpmath.libmp import (
    from_float,
    mpf_atan2,
    mpf_cos,
    mpf_sin,
    round_down,
    round_nearest,
    round_up,
    to_float,
)

__all__ = [
    "MATH_FUNCTIONS",
    "atan2",
    "cos",
    "det3",
    "dot",
    "matmul",
    "norm",
    "product_sum",
    "sandwich",
    "sin",
]

_GUARDED = (80, 160, 320, 1024, 4096)
"""The working precisions (bits) of :func:`_correctly_rounded`."""
_SAFE_MIN = 2.0**-900
_SAFE_MAX = 2.0**900
"""Where the two-product expansion is exact with room to spare; outside, fractions."""


def cos(angle: float) -> float:
    """The cosine of ``angle``, correctly rounded (the same bits on every machine)."""
    return _correctly_rounded(mpf_cos, float(angle))


def sin(angle: float) -> float:
    """The sine of ``angle``, correctly rounded (the same bits on every machine)."""
    if angle == 0.0:
        return float(angle)  # keeps the sign of a zero, as IEEE-754's sin does
    return _correctly_rounded(mpf_sin, float(angle))


def atan2(y: float, x: float) -> float:
    """``atan2(y, x)``, correctly rounded; signed zeros and infinities as ``math.atan2``."""
    y, x = float(y), float(x)
    if y == 0.0 or not (math.isfinite(y) and math.isfinite(x)):
        return math.atan2(y, x)  # exact cases: 0, +-pi, +-pi/2, +-pi/4 of infinities
    return _correctly_rounded(mpf_atan2, y, x)


def _correctly_rounded(function, *args: float) -> float:
    """The double nearest to ``function(*args)``: the function's results rounded down and
    up at more and more bits bracket the exact value, until both round to one double
    (Ziv's strategy: 80 bits nearly always suffice)."""
    mpf_args = [from_float(a) for a in args]
    for bits in _GUARDED:
        low = to_float(function(*mpf_args, bits, round_down), rnd=round_nearest)
        high = to_float(function(*mpf_args, bits, round_up), rnd=round_nearest)
        if low == high:
            return low
    return low  # pragma: no cover - no double needs 4096 bits to round


def product_sum(terms: Iterable[Iterable[float]]) -> float:
    """``sum(prod(term) for term in terms)``, computed exactly and rounded once.

    Each product is expanded without error into a few floats (Dekker's two-product, in
    plain float arithmetic), and ``math.fsum`` rounds their exact sum. Values so large
    or so small that the expansion could overflow or underflow take the same exact
    result through :class:`fractions.Fraction`.
    """
    factors = [[float(f) for f in term] for term in terms]
    if not all(math.isfinite(f) for term in factors for f in term):
        return math.fsum(math.prod(term) for term in factors)  # inf or nan, as IEEE says
    parts: list[float] = []
    for term in factors:
        expansion = term[:1] or [1.0]
        for f in term[1:]:
            expansion = [x for e in expansion for x in _two_product(e, f)]
        parts += expansion
    if all(p == 0.0 or _SAFE_MIN <= abs(p) <= _SAFE_MAX for p in parts):
        return math.fsum(parts)
    exact = sum(
        (math.prod((Fraction(f) for f in term), start=Fraction(1)) for term in factors),
        start=Fraction(0),
    )
    return float(exact)


def _two_product(a: float, b: float) -> tuple[float, float]:
    """``(p, e)`` with ``p = fl(a * b)`` and ``p + e == a * b`` exactly (Dekker, 1971)."""
    p = a * b
    a_hi, a_lo = _split(a)
    b_hi, b_lo = _split(b)
    return p, ((a_hi * b_hi - p) + a_hi * b_lo + a_lo * b_hi) + a_lo * b_lo


def _split(a: float) -> tuple[float, float]:
    """Veltkamp's split of ``a`` into two halves of 26 bits: ``hi + lo == a``."""
    c = 134217729.0 * a  # 2**27 + 1
    hi = c - (c - a)
    return hi, a - hi


def dot(u: Iterable[float], v: Iterable[float]) -> float:
    """``sum(u_i v_i)``, exact and rounded once (:func:`product_sum`)."""
    return product_sum(zip(u, v, strict=True))


def norm(v: Sequence[float]) -> float:
    """The Euclidean length of ``v`` (``sqrt`` of :func:`dot` ``(v, v)``)."""
    return math.sqrt(dot(v, v))


def matmul(a: np.ndarray | Sequence, b: np.ndarray | Sequence) -> np.ndarray:
    """``a @ b`` for a matrix ``a`` and a matrix or vector ``b``, every entry a :func:`dot`."""
    left = np.asarray(a, dtype=float)
    right = np.asarray(b, dtype=float)
    if left.ndim != 2 or right.ndim not in (1, 2) or left.shape[1] != right.shape[0]:
        raise ValueError(f"cannot multiply shapes {left.shape} and {right.shape}")
    rows = left.tolist()
    if right.ndim == 1:
        column = right.tolist()
        return np.array([dot(row, column) for row in rows], dtype=float)
    columns = right.T.tolist()
    return np.array([[dot(row, col) for col in columns] for row in rows], dtype=float)


def det3(m: np.ndarray | Sequence[Sequence[float]]) -> float:
    """The determinant of a 3x3 matrix, exact and rounded once."""
    r = np.asarray(m, dtype=float).tolist()
    return product_sum(
        (sign, r[0][i], r[1][j], r[2][k])
        for sign, (i, j, k) in (
            (1.0, (0, 1, 2)),
            (1.0, (1, 2, 0)),
            (1.0, (2, 0, 1)),
            (-1.0, (0, 2, 1)),
            (-1.0, (1, 0, 2)),
            (-1.0, (2, 1, 0)),
        )
    )


def sandwich(r: np.ndarray | Sequence, m: np.ndarray | Sequence) -> np.ndarray:
    """``r @ m @ r.T`` with every entry exact and rounded once (an inertia rotated)."""
    a = np.asarray(r, dtype=float).tolist()
    b = np.asarray(m, dtype=float).tolist()
    n, k = len(a), len(b)
    return np.array(
        [
            [
                product_sum((a[i][p], b[p][q], a[j][q]) for p in range(k) for q in range(k))
                for j in range(n)
            ]
            for i in range(n)
        ],
        dtype=float,
    )


def _correctly_rounded_math(name: str):
    """``math.<name>`` with every finite result correctly rounded (mpmath's ``mpf_<name>``);
    the same errors (domain, range) and special values as ``math``, which is called first."""
    math_function = getattr(math, name)
    mpf_function = getattr(libmp, f"mpf_{name}")
    arity = 2 if name == "atan2" else 1

    def function(*args: float) -> float:
        result = math_function(*args)
        values = [float(a) for a in args]
        if len(values) != arity or result == 0.0 or not math.isfinite(result):
            return result  # log(x, base); exact zeros with their sign; infinities
        if not all(map(math.isfinite, values)):
            return result
        return _correctly_rounded(mpf_function, *values)

    function.__name__ = function.__qualname__ = name
    function.__doc__ = f"``math.{name}``, correctly rounded (the same bits on every machine)."
    return function


MATH_FUNCTIONS = {
    name: _correctly_rounded_math(name)
    for name in (
        "acos",
        "acosh",
        "asin",
        "asinh",
        "atan",
        "atan2",
        "atanh",
        "cos",
        "cosh",
        "exp",
        "log",
        "sin",
        "sinh",
        "tan",
        "tanh",
    )
}
"""The functions of ``math`` whose platform results may differ in the last bit, correctly
rounded instead: what xacro expressions (``${cos(0.3)}``) evaluate with."""
