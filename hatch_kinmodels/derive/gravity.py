"""Gravity torques of the chain: a backward recursion over what each joint carries.

Each movable joint's frame carries a rigid group (every link reached from its child
without crossing another movable chain joint; off-chain joints held at their
reference, bodies past the tip included). The recursion runs in the chain frames, so
no base-frame rotations are needed: gravity is carried forward into each frame, the
mass and first moment backward, and the torque of joint ``i`` is
``-k . (H_i x g_i)`` (revolute) or ``-M_i k . g_i`` (prismatic).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.transforms import translation
from .chain import Plan, Trig, motion_terms
from .request import ModelRequest
from .symbols import Bindings, num, smat

__all__ = ["gravity"]


@dataclass(frozen=True)
class _Group:
    """Links rigidly attached to one chain frame: mass and first moment in that frame."""

    mass: float
    moment: tuple[float, float, float]  # sum of m * com, in the frame


def _groups(request: ModelRequest, plan: Plan) -> list[_Group]:
    """Mass and first moment of what each movable chain joint's frame carries rigidly.

    Group ``i`` (1-based, i = 1..n_steps) belongs to the frame after step ``i-1`` (the
    frame at the pivot of that joint): every link reached from the joint's child without
    crossing another movable chain joint; off-chain joints are held at their reference.
    """
    model = request.model
    chain_movable = {s.joint.name for s in plan.steps}
    groups: list[_Group] = []
    for step in plan.steps:
        joint = step.joint
        pivot = np.asarray(joint.pivot, dtype=float)
        start = translation(-pivot) if pivot.any() else np.eye(4)
        mass, moment = 0.0, np.zeros(3)
        stack: list[tuple[str, np.ndarray]] = [(joint.child, start)]
        while stack:
            name, pose = stack.pop()
            link = model.link(name)
            if request.include_link_masses and link.mass > 0.0:
                mass += link.mass
                moment += link.mass * (pose[:3, :3] @ np.asarray(link.com) + pose[:3, 3])
            for child in model.child_joints(name):
                if child.name in chain_movable:
                    continue
                stack.append((child.child, pose @ child.transform()))
        groups.append(_Group(mass=mass, moment=tuple(float(v) for v in moment)))  # type: ignore[arg-type]
    return groups


def gravity(request: ModelRequest, plan: Plan, b: Bindings, trig: Trig, load, com):
    """The n x 1 gravity torques, with a payload ``load`` at ``com`` in the tip frame.

    A backward recursion in the chain frames (cheap: no base-frame rotations needed).
    """
    import sympy as sp

    n = len(plan.variables)
    steps = plan.steps
    groups = _groups(request, plan)
    # gravity in each frame, forward: gv_i = R_i^T gv_{i-1}
    gv = sp.Matrix(3, 1, [num(v) for v in request.gravity_vector])
    motions = []  # per step: (A, B, C, c, s) of a revolute joint, None for prismatic
    translations = []
    gvs = []
    for step in steps:
        Rp = smat(step.P[:3, :3])
        tp = smat(step.P[:3, 3].reshape(3, 1))
        k = smat(np.asarray(step.axis).reshape(3, 1))
        gv = _let3(b, Rp.T * gv)
        if step.joint.revolute:
            c, s = trig(step)
            A, B, C = motion_terms(step.axis)
            motion = (A, B, C, c, s)
            gv = _apply_motion(b, motion, gv, transpose=True)
            t = tp
        else:
            (d,) = trig(step)
            motion = None
            t = _let3(b, tp + d * (Rp * k))
        motions.append((Rp, motion))
        translations.append(t)
        gvs.append(gv)
    # payload in the last frame
    total = sp.Integer(0)
    H = sp.zeros(3, 1)
    if steps:
        r = smat(plan.rest[:3, :3]) * sp.Matrix(com) + smat(plan.rest[:3, 3].reshape(3, 1))
        H = load * r
        total = load
    torques: list[object] = [sp.Integer(0)] * n
    for i in range(len(steps) - 1, -1, -1):
        step, group = steps[i], groups[i]
        total = total + num(group.mass)
        H = _let3(b, H + sp.Matrix([num(v) for v in group.moment]))
        k = smat(np.asarray(step.axis).reshape(3, 1))
        g = gvs[i]
        if step.joint.revolute:
            cross = sp.Matrix(
                [H[1] * g[2] - H[2] * g[1], H[2] * g[0] - H[0] * g[2], H[0] * g[1] - H[1] * g[0]]
            )
            tau = -(k.T * cross)[0]
        else:
            tau = -total * (k.T * g)[0]
        torques[step.variable] = torques[step.variable] + num(step.multiplier) * tau
        if i == 0:
            break
        # first moment about the previous frame's origin, in the previous frame
        Rp, motion = motions[i]
        if motion is not None:
            H = _apply_motion(b, motion, H, transpose=False)
        H = Rp * H + total * translations[i]
    return sp.Matrix(n, 1, torques)


def _let3(b: Bindings, v):
    import sympy as sp

    return sp.Matrix(3, 1, [b.let(e) for e in v])


def _apply_motion(b: Bindings, motion, v, transpose: bool):
    """``(A + B c + C s) v`` (or the transpose), entries bound."""
    import sympy as sp

    A, B, C, c, s = motion
    if transpose:
        A, B, C = A.T, B.T, C.T
    Av, Bv, Cv = smat(A) * v, smat(B) * v, smat(C) * v
    return sp.Matrix(3, 1, [b.let(Av[i] + c * Bv[i] + s * Cv[i]) for i in range(3)])
