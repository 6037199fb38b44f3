"""``derive(request) -> Derivation``: the expressions of one robot model.

A Derivation is the bindings (in dependency order) and the output matrices written in
their symbols: ``pose`` is ``T_base_tip`` (4x4); ``jacobian`` is 6 x n in the base
frame, rows 0-2 the linear velocity of the tip origin, rows 3-5 the angular velocity;
``gravity`` holds the torques (forces for prismatic joints) that hold the robot still,
``g = dV/dq`` with V the potential energy in the request's gravity vector (the sign of
Pinocchio's ``computeGeneralizedGravity`` and MuJoCo's ``qfrc_bias``). The tip is the
request's tool frame when ``request.tcp`` is given. No ``simplify``/``trigsimp`` runs.
"""

from __future__ import annotations

from dataclasses import dataclass

from .chain import Trig, plan_chain
from .gravity import gravity as derive_gravity_torques
from .kinematics import kinematics as derive_pose_jacobian
from .request import ModelRequest
from .symbols import Bindings, symbols

__all__ = ["Derivation", "derive", "derive_gravity", "derive_kinematics"]


@dataclass(frozen=True)
class Derivation:
    """What ``derive`` found for one chain.

    ``assignments`` are in dependency order; ``pose`` (4x4), ``jacobian`` (6 x n)
    and ``gravity`` (n x 1) are sympy matrices in the assigned symbols (None when not
    asked for). ``variables`` are the joint names of ``q``.
    """

    variables: tuple[str, ...]
    q: tuple[object, ...]
    load: object
    com: tuple[object, object, object]
    assignments: tuple[tuple[object, object], ...]
    pose: object | None
    jacobian: object | None
    gravity: object | None


def _derive(request: ModelRequest, kinematics: bool, gravity: bool) -> Derivation:
    plan = plan_chain(request)
    q, load, com = symbols(len(plan.variables))
    b = Bindings()
    trig = Trig(b, request.model, q)
    T = J = G = None
    if kinematics:
        T, J = derive_pose_jacobian(plan, request.model, b, trig)
    if gravity:
        G = derive_gravity_torques(request, plan, b, trig, load, com)
    return Derivation(
        variables=plan.variables,
        q=q,
        load=load,
        com=com,
        assignments=tuple(b.assignments),
        pose=T,
        jacobian=J,
        gravity=G,
    )


def derive(request: ModelRequest) -> Derivation:
    """Pose + Jacobian (when ``request.kinematics``) and gravity (when ``request.gravity``)."""
    return _derive(request, request.kinematics, request.gravity)


def derive_kinematics(request: ModelRequest) -> Derivation:
    """Pose and Jacobian only."""
    return _derive(request, True, False)


def derive_gravity(request: ModelRequest) -> Derivation:
    """Gravity torques only."""
    return _derive(request, False, True)
