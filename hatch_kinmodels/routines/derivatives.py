"""The functions of the ``derivatives`` kind: what each computes and says (its outputs,
arguments and docstring), from a derivation holding ``derive.derivatives``' outputs.

``routines.model`` turns each into a public function (one configuration or a batch).
"""

from __future__ import annotations

from typing import Any

from .routine import Argument, ArgumentKind, Doc, DocEntry, Output

__all__ = ["derivative_specs"]

Spec = tuple[str, tuple[Argument, ...], tuple[Output, ...], Doc]
"""(name, arguments, outputs, docstring) of one function."""


_TANGENT = (
    "By q means in the tangent space, as Pinocchio's derivatives: column k is the",
    "derivative along ``integrate(q, e_k t)`` at t = 0, NV columns (a floating base's",
    "six: its linear then angular velocity in the base frame; a ball joint's three:",
    "its angular velocity in the child frame).",
)
_TANGENT_HESSIAN = (
    "k runs over the NV tangent directions (``integrate(q, e_k t)``); the Jacobian is",
    "``jacobian``'s (world frame for a floating base).",
)


def _square(d: Any, name: str, output: str, nj: int) -> Output:
    M = d.output(output)
    return Output(name, (nj, nj), tuple(M[i, j] for i in range(nj) for j in range(nj)))


def _vector(name: str, nj: int, text: str) -> DocEntry:
    return DocEntry(name, "array_like", (f"{text}, shape ({nj},), or (N, {nj}) for a batch.",))


def derivative_specs(
    d: Any, nj: int, payload: tuple[Argument, ...], payload_docs: tuple[DocEntry, ...]
) -> list[Spec]:
    """``inverse_dynamics_derivatives``, ``forward_dynamics_derivatives``,
    ``gravity_derivative`` and (with kinematics) ``kinematic_hessian``; ``payload`` the
    ``load``/``com`` arguments every dynamics function takes, with their docs."""
    q = Argument("q", tuple(d.q))
    qd = Argument("qd", tuple(d.qd), ArgumentKind.VELOCITY)
    qdd = Argument("qdd", tuple(d.qdd), ArgumentKind.ACCELERATION)
    tau = Argument("tau", tuple(d.tau), ArgumentKind.TORQUE)
    q_doc = _vector("q", nj, "Joint variables")
    qd_doc = _vector("qd", nj, "Joint velocities")
    square = (f"Shape ({nj}, {nj}), or (N, {nj}, {nj}) for a batch; entry (i, k) is the",)
    tangent = len(d.q) != len(d.qd)  # a floating base or ball joints: NQ > NV
    by_q = _TANGENT if tangent else ()

    def ret(name: str, of: str) -> DocEntry:
        return DocEntry(name, "ndarray", (*square, f"derivative of {of}_i by the k-th variable."))

    specs: list[Spec] = [
        (
            "inverse_dynamics_derivatives",
            (q, qd, qdd, *payload),
            (_square(d, "dtau_dq", "dtau_dq", nj), _square(d, "dtau_dqd", "dtau_dqd", nj)),
            Doc(
                (
                    "Partial derivatives of ``inverse_dynamics`` by q and by qd (exact: forward-",
                    "mode tangents of the same RNEA; d tau / d qdd is ``mass_matrix(q)``).",
                    "Pinocchio's computeRNEADerivatives (dtau_dq, dtau_dv).",
                    *by_q,
                ),
                (q_doc, qd_doc, _vector("qdd", nj, "Joint accelerations"), *payload_docs),
                (ret("dtau_dq", "tau"), ret("dtau_dqd", "tau")),
            ),
        ),
        (
            "forward_dynamics_derivatives",
            (q, qd, tau, *payload),
            (
                _square(d, "dqdd_dq", "dqdd_dq", nj),
                _square(d, "dqdd_dqd", "dqdd_dqd", nj),
                _square(d, "minv", "minv", nj),
            ),
            Doc(
                (
                    "Partial derivatives of ``forward_dynamics`` by q and by qd, and M(q)^-1:",
                    "dqdd/dx = -M^-1 dtau/dx at qdd = forward_dynamics(q, qd, tau) (d qdd /",
                    "d tau is ``minv``), from the LDL^T factors forward dynamics uses.",
                    "Pinocchio's computeABADerivatives (ddq_dq, ddq_dv, Minv).",
                    *by_q,
                ),
                (q_doc, qd_doc, _vector("tau", nj, "Joint torques"), *payload_docs),
                (
                    ret("dqdd_dq", "qdd"),
                    ret("dqdd_dqd", "qdd"),
                    DocEntry(
                        "minv",
                        "ndarray",
                        (f"M(q)^-1, symmetric: shape ({nj}, {nj}), or (N, {nj}, {nj}).",),
                    ),
                ),
            ),
        ),
        (
            "gravity_derivative",
            (q, *payload),
            (_square(d, "dg_dq", "dg_dq", nj),),
            Doc(
                (
                    "Derivative of ``gravity`` by q (Pinocchio's",
                    "computeGeneralizedGravityDerivatives).",
                    *by_q,
                ),
                (q_doc, *payload_docs),
                (ret("dg_dq", "g"),),
            ),
        ),
    ]
    hessian = d.output("kinematic_hessian")
    if hessian is not None:
        specs.append(
            (
                "kinematic_hessian",
                (q,),
                (Output("H", (6, nj, nj), tuple(hessian)),),
                Doc(
                    (
                        "Derivative of the tip's geometric Jacobian (``jacobian``, base frame) by",
                        "each joint variable: ``H[r, j, k] = d J[r, j] / d q_k`` (Pinocchio's",
                        "getFrameKinematicHessian(..., LOCAL_WORLD_ALIGNED) of the tip, element",
                        "(r, j, k) of its Eigen tensor); ``H @ qd`` is ``jacobian_dot(q, qd)``.",
                        *(_TANGENT_HESSIAN if tangent else ()),
                    ),
                    (q_doc,),
                    (
                        DocEntry(
                            "H", "ndarray", (f"Shape (6, {nj}, {nj}), or (N, 6, {nj}, {nj}).",)
                        ),
                    ),
                ),
            )
        )
    return specs
