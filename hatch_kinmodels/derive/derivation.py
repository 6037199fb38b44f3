"""``derive(request) -> Derivation``: the expressions of one robot model.

A Derivation is the bindings (in dependency order) and the output matrices written in
their symbols: ``pose`` is ``T_base_tip`` (4x4); ``jacobian`` is 6 x n in the base
frame, rows 0-2 the linear velocity of the tip origin, rows 3-5 the angular velocity;
``jacobian_dot`` its time derivative along ``qd``; ``gravity`` holds the torques
(forces for prismatic joints) that hold the robot still, ``g = dV/dq`` with V the
potential energy in the request's gravity vector (the sign of Pinocchio's
``computeGeneralizedGravity`` and MuJoCo's ``qfrc_bias``); ``mass_matrix``,
``coriolis``, ``bias``, ``inverse_dynamics`` and ``forward_dynamics`` are the rigid-body
dynamics (``dynamics``); ``total_mass``, ``com``, ``com_jacobian``,
``centroidal_momentum_matrix`` and ``centroidal_bias`` the centroidal quantities
(``centroidal``, by name: ``Derivation.output``). Which are derived is the request's
kinds' choice (``kinds``: each kind names its parts, run in their fixed order). The tip
is the request's tool frame when ``request.tcp`` is given. No ``simplify``/``trigsimp`` runs.
"""

from __future__ import annotations

from dataclasses import dataclass

from .chain import Trig, plan_chain
from .kinds import Context, ordered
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
    outputs: tuple[tuple[str, object], ...] = ()
    """Every output the kinds' parts made, by name (the fields above among them), so that a
    new kind's outputs need no new field: ``output(name)``."""

    def output(self, name: str) -> object | None:
        """The output ``name`` of a kind's part (None when no part made it)."""
        return dict(self.outputs).get(name)


def _derive(request: ModelRequest, kinds: frozenset[str], rates: bool) -> Derivation:
    """The outputs of ``kinds``: their derivation parts in order (``kinds.Part``);
    ``rates`` adds time derivatives (the Jacobian's)."""
    plan = plan_chain(request)
    n = len(plan.variables)
    q, load, com = symbols(n)
    qd, qdd, tau = rate_symbols(n)
    b = Bindings()
    context = Context(
        request=request,
        plan=plan,
        bindings=b,
        trig=Trig(b, request.model, q),
        q=q,
        load=load,
        com=com,
        qd=qd,
        qdd=qdd,
        tau=tau,
        out={},
        rates=rates,
    )
    parts = sorted((p for kind in ordered(kinds) for p in kind.parts), key=lambda p: p.order)
    for part in parts:
        part.run(context)
    out = context.out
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
        frames=out.get("frames", ()),
        mass_matrix=out.get("mass_matrix"),
        coriolis=out.get("coriolis"),
        bias=out.get("bias"),
        inverse_dynamics=out.get("inverse_dynamics"),
        forward_dynamics=out.get("forward_dynamics"),
        outputs=tuple(out.items()),
    )


def derive(request: ModelRequest) -> Derivation:
    """Everything the request's kinds ask for (kinematics: pose, Jacobian and its
    derivative; gravity; dynamics)."""
    return _derive(request, request.kinds, True)


def derive_kinematics(request: ModelRequest) -> Derivation:
    """Pose and Jacobian only."""
    return _derive(request, frozenset({"kinematics"}), False)


def derive_gravity(request: ModelRequest) -> Derivation:
    """Gravity torques only."""
    return _derive(request, frozenset({"gravity"}), False)
