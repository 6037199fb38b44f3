"""The building blocks of every derivation: exact constants and the list of bindings.

A derivation is an ordered list of bindings (``symbol = expression``, like the
replacements of ``sympy.cse``) plus outputs written in those symbols. Every
non-trivial value is bound to a fresh symbol as soon as it is made, so expressions
never swell and generation time grows linearly with the size of the robot.

Symbols (they become the identifiers of the generated code): ``q0 .. q<n-1>`` the
joint variables, ``c<j>``/``s<j>`` cosine and sine of movable joint ``j``, ``d<j>`` a
prismatic displacement, ``x<k>`` intermediate values, ``load`` and ``com0..com2`` the
payload.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["Bindings", "mmul", "nmul", "num", "rate_symbols", "smat", "symbols", "trivial"]


def num(value: float):
    """A model constant as sympy: exact Integer for 0/+-1, otherwise the exact Float."""
    import sympy as sp

    v = float(value)
    if v == 0.0:
        return sp.Integer(0)
    if v == 1.0:
        return sp.Integer(1)
    if v == -1.0:
        return sp.Integer(-1)
    if not math.isfinite(v):
        raise ValueError(f"non-finite constant {v!r}")
    return sp.Float(v, precision=53)


def smat(a: np.ndarray):
    import sympy as sp

    return sp.Matrix([[num(v) for v in row] for row in np.asarray(a, dtype=float)])


class Bindings:
    """Collects ``symbol = expression`` assignments; ``let`` binds non-trivial values."""

    def __init__(self) -> None:
        self.assignments: list[tuple[object, object]] = []
        self._count = 0
        self._known: dict[object, object] = {}  # expression -> symbol (value numbering)

    def bind(self, name: str, expr):
        import sympy as sp

        sym = sp.Symbol(name)
        self.assignments.append((sym, expr))
        return sym

    def let(self, expr):
        if trivial(expr):
            return expr
        known = self._known.get(expr)
        if known is not None:
            return known
        sym = self.bind(f"x{self._count}", expr)
        self._count += 1
        self._known[expr] = sym
        return sym

    def let_matrix(self, m):
        import sympy as sp

        return sp.Matrix(m.rows, m.cols, [self.let(e) for e in m])


def trivial(expr) -> bool:
    """A number, a symbol or a negated symbol: cheaper to repeat than to bind."""
    if expr.is_Atom:
        return True
    return bool(expr.is_Mul and len(expr.args) == 2 and expr.args[0] == -1 and expr.args[1].is_Atom)


def symbols(n: int):
    """The joint symbols ``q0 .. q<n-1>``, ``load`` and ``com0 .. com2`` (all real)."""
    import sympy as sp

    q = tuple(sp.Symbol(f"q{i}") for i in range(n))
    load = sp.Symbol("load")
    com = tuple(sp.Symbol(f"com{i}") for i in range(3))
    return q, load, com


def rate_symbols(n: int):
    """The rate, acceleration and torque symbols ``qd<i>``, ``qdd<i>``, ``tau<i>`` (real)."""
    import sympy as sp

    names = ("qd", "qdd", "tau")
    return tuple(tuple(sp.Symbol(f"{p}{i}") for i in range(n)) for p in names)


def nmul(a: np.ndarray, m):
    """``a @ m`` for a numeric matrix ``a`` and a sympy matrix ``m``, skipping exact zeros
    (much faster than sympy's general matrix product for these small, sparse cases)."""
    import sympy as sp

    a = np.asarray(a, dtype=float)
    rows, inner = a.shape
    out = []
    for i in range(rows):
        for j in range(m.cols):
            terms = [num(a[i, k]) * m[k, j] for k in range(inner) if a[i, k] != 0.0]
            out.append(sp.Add(*terms))
    return sp.Matrix(rows, m.cols, out)


def mmul(a, b):
    """``a @ b`` for small sympy matrices, skipping zero entries (faster than sympy's
    general product, which goes through its domain machinery)."""
    import sympy as sp

    out = []
    for i in range(a.rows):
        row = [(k, a[i, k]) for k in range(a.cols) if a[i, k] != 0]
        for j in range(b.cols):
            out.append(sp.Add(*(e * b[k, j] for k, e in row if b[k, j] != 0)))
    return sp.Matrix(a.rows, b.cols, out)
