"""Exact partial derivatives of the dynamics and kinematics (the ``derivatives`` kind).

Forward-mode tangents (``autodiff.Differentiator``) carried through the same bound
recursions the values come from, one direction per joint variable (Carpentier and
Mansard's quantities, RSS 2018; no finite differences, no Lagrangian expansion): the
tangents bind into the same ``Bindings``, so they share the values' subexpressions
(value numbering), and each direction costs a small multiple of one RNEA.

Outputs (n velocity entries: the joint variables, and a floating base's six and a ball
joint's three), by name; "by q_k" is along the k-th tangent direction, the derivative along
``integrate(q, e_k t)`` at t = 0 (``_directions``: a joint variable's own symbol for a
fixed base without ball joints), as Pinocchio's derivatives are:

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


def _tangents(c: Any, entries: list[Any], seeds: list[dict[Any, Any]], held=frozenset()):
    """Columns ``d entries / d x_k``, one direction per seed map (input symbol -> its
    derivative along ``x_k``), through the bindings ``entries`` need (``held`` symbols
    are leaves: their values are not differentiated)."""
    from .autodiff import Differentiator, bound_trig
    from .passes import prune

    b = c.bindings
    walk = prune([a for a in b.assignments if a[0] not in held], entries)
    ad = Differentiator(b, walk, bound_trig(b), share=True)
    return [ad.along(s, entries) for s in seeds]


def _directions(c: Any) -> tuple[list[dict[Any, Any]], list[dict[Any, Any]]]:
    """The seeds of the NV configuration directions and of the NV velocity directions.

    A configuration direction is the tangent along ``integrate(q, e_k t)`` at ``t = 0``
    (``floating.motion_seeds`` at the unit velocity ``e_k``): a joint variable's own
    symbol; for a floating base ``dp = R e_k`` (linear) or ``dR = R [e_k]x`` (angular),
    for a ball joint ``dR = R [e_k]x``, the quaternion's symbols untouched (the rotation's
    nine bound symbols are the leaves). Pinocchio's tangent-space convention
    (``computeRNEADerivatives``: d/dq along ``q (+) dq``)."""
    import sympy as sp

    from .floating import motion_seeds

    nv, one, zero = len(c.qd), sp.Integer(1), sp.Integer(0)
    if c.base is None and c.plan.nq == c.plan.nv:  # a variable per direction: as before
        along_q = [{s: one} for s in c.q]
    else:
        unit = [tuple(one if i == k else zero for i in range(nv)) for k in range(nv)]
        along_q = [motion_seeds(c, e) for e in unit]
    return along_q, [{s: one} for s in c.qd]


def _matrix(columns: list[list[Any]]):
    """The n x n matrix whose column k is ``columns[k]``."""
    import sympy as sp

    n = len(columns)
    return sp.Matrix(n, n, lambda i, k: columns[k][i])


def derivatives(c: Any) -> dict[str, Any]:
    """The derivative outputs (module docstring) of a ``kinds.Context`` whose dynamics
    (and, for the kinematic Hessian, kinematics) parts have run."""

    from .dynamics import ChainDynamics, inverse_ldlt, solve_ldlt
    from .floating import dof_names

    n, b, qd = len(c.qd), c.bindings, c.qd
    q, v = _directions(c)
    out: dict[str, Any] = {}
    tau = list(c.out["inverse_dynamics"])
    out["dtau_dq"] = _matrix(_tangents(c, tau, q))
    out["dtau_dqd"] = _matrix(_tangents(c, tau, v))
    out["dg_dq"] = _matrix(_tangents(c, list(c.out["gravity"]), q))

    M = c.out["mass_matrix"]
    acc = [b.let(e) for e in c.out["forward_dynamics"]]
    inputs = {*c.q, *qd}  # held: every bound value the accelerations read (a solution's
    # entry may be a negated symbol of the solve, ``-y3``, rather than its own binding)
    held = frozenset(s for a in acc for s in getattr(a, "free_symbols", ()) if s not in inputs)
    dyn = ChainDynamics(c.request, c.plan, b, c.trig, c.base)
    at_fd = list(dyn.rnea(qd, acc, c.load, c.com, c.request.armature))
    variables = dof_names(c.request.model, c.plan.variables, c.base is not None)
    source = c.request.model.source

    def solve(rhs: list[Any]) -> list[Any]:
        return solve_ldlt(b, M, rhs, variables, source)

    for name, seeds in (("dqdd_dq", q), ("dqdd_dqd", v)):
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
