"""``derive(request) -> Derivation``: the expressions of one robot model.

A Derivation is the bindings (in dependency order) and the output matrices written in
their symbols: ``pose`` is ``T_base_tip`` (4x4); ``jacobian`` is 6 x n in the base
frame, rows 0-2 the linear velocity of the tip origin, rows 3-5 the angular velocity;
``jacobian_dot`` its time derivative along ``qd``; ``gravity`` holds the torques
(forces for prismatic joints) that hold the robot still, ``g = dV/dq`` with V the
potential energy in the request's gravity vector (the sign of Pinocchio's
``computeGeneralizedGravity`` and MuJoCo's ``qfrc_bias``); ``mass_matrix``,
``coriolis``, ``bias``, ``inverse_dynamics`` and ``forward_dynamics`` are the rigid-body
dynamics (``dynamics``). The tip is the request's tool frame when ``request.tcp`` is
given. No ``simplify``/``trigsimp`` runs.
"""

from __future__ import annotations

from dataclasses import dataclass

from .autodiff import Differentiator
from .chain import Trig, plan_chain
from .dynamics import ChainDynamics, solve_ldlt
from .gravity import gravity as derive_gravity_torques
from .kinematics import kinematics as derive_pose_jacobian
from .passes import prune
from .request import ModelRequest
from .symbols import Bindings, rate_symbols, symbols

__all__ = ["Derivation", "derive", "derive_gravity", "derive_kinematics"]


@dataclass(frozen=True)
class Derivation:
    """What ``derive`` found for one chain.

    ``assignments`` are in dependency order; the outputs are sympy matrices in the
    assigned symbols (None when not asked for). ``variables`` are the joint names of
    ``q``; ``qd``, ``qdd`` and ``tau`` the rate, acceleration and torque symbols.
    """

    variables: tuple[str, ...]
    q: tuple[object, ...]
    load: object
    com: tuple[object, object, object]
    assignments: tuple[tuple[object, object], ...]
    pose: object | None
    jacobian: object | None
    gravity: object | None
    qd: tuple[object, ...] = ()
    qdd: tuple[object, ...] = ()
    tau: tuple[object, ...] = ()
    jacobian_dot: object | None = None
    frames: tuple[tuple[object, object], ...] = ()
    """``(T_base_frame, J)`` of each of the request's frames, in its order."""
    mass_matrix: object | None = None
    coriolis: object | None = None
    bias: object | None = None
    inverse_dynamics: object | None = None
    forward_dynamics: object | None = None


def _trig_rewrite(b: Bindings) -> dict:
    """``sin(v) -> s<j>``, ``cos(v) -> c<j>`` for the bound joint trigonometry."""
    import sympy as sp

    return {e: s for s, e in b.assignments if isinstance(e, (sp.sin, sp.cos))}


def _derive(
    request: ModelRequest, kinematics: bool, gravity: bool, dynamics: bool, rates: bool
) -> Derivation:
    """The asked-for outputs; ``rates`` adds the Jacobian's time derivative."""
    import sympy as sp

    plan = plan_chain(request)
    n = len(plan.variables)
    q, load, com = symbols(n)
    qd, qdd, tau = rate_symbols(n)
    b = Bindings()
    trig = Trig(b, request.model, q)
    out: dict[str, object] = {}
    if kinematics:
        (T, J), frames = derive_pose_jacobian(plan, request.model, b, trig)
        out["pose"], out["jacobian"], out["frames"] = T, J, tuple(frames)
    if gravity:
        out["gravity"] = derive_gravity_torques(request, plan, b, trig, load, com)
    if kinematics and rates:
        entries = list(out["jacobian"])
        ad = Differentiator(b, prune(b.assignments, entries), _trig_rewrite(b))
        seeds = dict(zip(q, qd, strict=True))
        out["jacobian_dot"] = sp.Matrix(6, n, ad.along(seeds, entries))
    if dynamics:
        dyn = ChainDynamics(request, plan, b, trig)
        armature = request.armature
        M = dyn.mass_matrix(load, com, armature)
        bias = dyn.rnea(qd, [sp.Integer(0)] * n, load, com)
        out["mass_matrix"], out["bias"] = M, bias
        out["inverse_dynamics"] = dyn.rnea(qd, qdd, load, com, armature)
        # C = (1/2) d(bias)/d(qd): the bias is quadratic in qd (Christoffel symbols)
        entries = list(bias)
        ad = Differentiator(b, prune(b.assignments, entries), _trig_rewrite(b))
        columns = [ad.along({qd[k]: sp.Float(0.5)}, entries) for k in range(n)]
        out["coriolis"] = sp.Matrix(n, n, lambda i, k: columns[k][i])
        rhs = [tau[i] - bias[i] for i in range(n)]
        solution = solve_ldlt(b, M, rhs, plan.variables, request.model.source)
        out["forward_dynamics"] = sp.Matrix(n, 1, solution)
    return Derivation(
        variables=plan.variables,
        q=q,
        load=load,
        com=com,
        assignments=tuple(b.assignments),
        pose=out.get("pose"),
        jacobian=out.get("jacobian"),
        gravity=out.get("gravity"),
        qd=qd,
        qdd=qdd,
        tau=tau,
        jacobian_dot=out.get("jacobian_dot"),
        frames=out.get("frames", ()),  # type: ignore[arg-type]
        mass_matrix=out.get("mass_matrix"),
        coriolis=out.get("coriolis"),
        bias=out.get("bias"),
        inverse_dynamics=out.get("inverse_dynamics"),
        forward_dynamics=out.get("forward_dynamics"),
    )


def derive(request: ModelRequest) -> Derivation:
    """Everything the request asks for: kinematics (pose, Jacobian and its derivative),
    gravity, dynamics."""
    return _derive(request, request.kinematics, request.gravity, request.dynamics, True)


def derive_kinematics(request: ModelRequest) -> Derivation:
    """Pose and Jacobian only."""
    return _derive(request, True, False, False, False)


def derive_gravity(request: ModelRequest) -> Derivation:
    """Gravity torques only."""
    return _derive(request, False, True, False, False)
