"""Exact partial derivatives of the dynamics and kinematics (the ``derivatives`` kind).

Forward-mode tangents (``autodiff.Differentiator``) carried through the same bound
recursions the values come from, one direction per joint variable (Carpentier and
Mansard's quantities, RSS 2018; no finite differences, no Lagrangian expansion): the
tangents bind into the same ``Bindings``, so they share the values' subexpressions
(value numbering), and each direction costs a small multiple of one RNEA.

Outputs (n joint variables), by name:

- ``dtau_dq``, ``dtau_dqd`` (n x n): of ``inverse_dynamics`` at (q, qd, qdd), entry
  (i, k) = d tau_i / d q_k (qd_k); d tau / d qdd is the mass matrix.
- ``dg_dq`` (n x n): of ``gravity``, entry (i, k) = d g_i / d q_k.
- ``dqdd_dq``, ``dqdd_dqd``, ``minv`` (n x n): of ``forward_dynamics`` at (q, qd, tau):
  the RNEA is run again with the accelerations set to forward dynamics' bound solution,
  its tangents taken with those accelerations held (their bindings are left out of the
  walk), so ``dqdd/dx = -M^-1 dtau/dx`` at ``qdd = FD(q, qd, tau)``, solved with the
  unrolled ``M = L D L^T`` forward dynamics already holds (the same bound factors);
  ``minv`` is ``M^-1 = L^-T D^-1 L^-1`` from the same factors (``inverse_ldlt``).
- ``kinematic_hessian`` (6 x n x n, kinematics only): entry (r, j, k) =
  d J_rj / d q_k of the tip's geometric Jacobian (base frame, Pinocchio's
  LOCAL_WORLD_ALIGNED), element (r, j, k) of the Eigen tensor Pinocchio's
  ``getFrameKinematicHessian`` fills (``getKinematicHessian`` of older versions).
"""

from __future__ import annotations

from typing import Any

__all__ = ["derivatives"]


def _tangents(c: Any, entries: list[Any], seeds: tuple[Any, ...], held=frozenset()):
    """Columns ``d entries / d seeds[k]``, one direction per seed, through the bindings
    ``entries`` need (``held`` symbols are leaves: their values are not differentiated)."""
    import sympy as sp

    from .autodiff import Differentiator, bound_trig
    from .passes import prune

    b = c.bindings
    walk = prune([a for a in b.assignments if a[0] not in held], entries)
    ad = Differentiator(b, walk, bound_trig(b), share=True)
    return [ad.along({s: sp.Integer(1)}, entries) for s in seeds]


def _matrix(columns: list[list[Any]]):
    """The n x n matrix whose column k is ``columns[k]``."""
    import sympy as sp

    n = len(columns)
    return sp.Matrix(n, n, lambda i, k: columns[k][i])


def derivatives(c: Any) -> dict[str, Any]:
    """The derivative outputs (module docstring) of a ``kinds.Context`` whose dynamics
    (and, for the kinematic Hessian, kinematics) parts have run."""

    from .dynamics import ChainDynamics, inverse_ldlt, solve_ldlt

    n, b, q, qd = len(c.q), c.bindings, c.q, c.qd
    out: dict[str, Any] = {}
    tau = list(c.out["inverse_dynamics"])
    out["dtau_dq"] = _matrix(_tangents(c, tau, q))
    out["dtau_dqd"] = _matrix(_tangents(c, tau, qd))
    out["dg_dq"] = _matrix(_tangents(c, list(c.out["gravity"]), q))

    M = c.out["mass_matrix"]
    acc = [b.let(e) for e in c.out["forward_dynamics"]]
    inputs = {*q, *qd}  # held: every bound value the accelerations read (a solution's
    # entry may be a negated symbol of the solve, ``-y3``, rather than its own binding)
    held = frozenset(s for a in acc for s in getattr(a, "free_symbols", ()) if s not in inputs)
    dyn = ChainDynamics(c.request, c.plan, b, c.trig)
    at_fd = list(dyn.rnea(qd, acc, c.load, c.com, c.request.armature))
    variables, source = c.plan.variables, c.request.model.source

    def solve(rhs: list[Any]) -> list[Any]:
        return solve_ldlt(b, M, rhs, variables, source)

    for name, seeds in (("dqdd_dq", q), ("dqdd_dqd", qd)):
        columns = _tangents(c, at_fd, seeds, held)
        out[name] = _matrix([solve([-e for e in col]) for col in columns])
    out["minv"] = inverse_ldlt(b, M, variables, source)

    if "jacobian" in c.out:
        J = c.out["jacobian"]
        columns = _tangents(c, list(J), q)  # columns[k][r * n + j] = d J[r, j] / d q_k
        out["kinematic_hessian"] = tuple(
            columns[k][r * n + j] for r in range(6) for j in range(n) for k in range(n)
        )
    return out
