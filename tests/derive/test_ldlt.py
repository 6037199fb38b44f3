"""The unrolled L D L^T solve of forward dynamics: right, and without fill-in on a tree."""

from __future__ import annotations

import numpy as np
import sympy as sp

from hatch_kinmodels.derive.dynamics import solve_ldlt
from hatch_kinmodels.derive.passes import count_ops
from hatch_kinmodels.derive.symbols import Bindings

TORSO_AND_TWO_ARMS = (-1, 0, 1, 2, 3, 0, 5, 6, 7)
"""Parents of 9 variables (parents first): a torso joint carrying two 4-joint arms."""


def _ancestors(parents: tuple[int, ...], i: int) -> set[int]:
    out = set()
    while parents[i] >= 0:
        i = parents[i]
        out.add(i)
    return out


def _solve(parents: tuple[int, ...] | None, n: int):
    """(bindings, solution, M symbols, rhs symbols) of a symbolic M with the tree's
    pattern (dense without ``parents``)."""
    coupled = (
        (lambda i, j: True)
        if parents is None
        else (lambda i, j: i == j or i in _ancestors(parents, j) or j in _ancestors(parents, i))
    )
    m = {(i, j): sp.Symbol(f"m{i}_{j}") for i in range(n) for j in range(i, n)}
    M = sp.Matrix(n, n, lambda i, j: m[(min(i, j), max(i, j))] if coupled(i, j) else sp.Integer(0))
    rhs = [sp.Symbol(f"r{i}") for i in range(n)]
    b = Bindings()
    x = solve_ldlt(b, M, rhs, [f"v{i}" for i in range(n)], "t.urdf")
    return b, x, M, rhs


def test_the_solve_solves_on_random_matrices_of_a_tree():
    n = len(TORSO_AND_TWO_ARMS)
    b, x, M, rhs = _solve(TORSO_AND_TWO_ARMS, n)
    rng = np.random.default_rng(5)
    for _ in range(3):
        # an SPD matrix with the tree's pattern: J^T J over the ancestors' columns
        A = rng.uniform(-1, 1, (n, n))
        S = A @ A.T + n * np.eye(n)
        values = {}
        for i in range(n):
            for j in range(i, n):
                if M[i, j] == 0:
                    S[i, j] = S[j, i] = 0.0
                else:
                    values[M[i, j]] = S[i, j]
        r = rng.uniform(-1, 1, n)
        values.update(zip(rhs, r, strict=True))
        for sym, expr in b.assignments:
            values[sym] = float(expr.xreplace(values))
        got = np.array([float(sp.sympify(e).xreplace(values)) for e in x])
        np.testing.assert_allclose(S @ got, r, rtol=0, atol=1e-12)


def test_a_tree_costs_less_than_a_dense_matrix_no_fill_in():
    """Eliminating children first keeps the zeros between the two arms: the solve of the
    torso-and-two-arms pattern costs about half a dense one (root-first elimination fills
    the arms' block in and costs nearly as much as dense)."""
    n = len(TORSO_AND_TWO_ARMS)
    tree, x_tree, _, _ = _solve(TORSO_AND_TWO_ARMS, n)
    dense, x_dense, _, _ = _solve(None, n)
    ops_tree = count_ops(tree.assignments, x_tree)
    ops_dense = count_ops(dense.assignments, x_dense)
    assert ops_tree < 0.6 * ops_dense, (ops_tree, ops_dense)
    pairs = sum(len(_ancestors(TORSO_AND_TWO_ARMS, i)) for i in range(n))  # L's nonzeros
    factors = [e for s, e in tree.assignments if str(s).startswith("x")]
    assert len(factors) <= 2 * pairs + 4 * n
