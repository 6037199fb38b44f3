"""Gravity torques of the chain: a backward recursion over what each joint carries.

Each movable joint's frame carries a rigid group (every link reached from its child
without crossing another movable chain joint; off-chain joints held at their
reference, bodies past the tip included). The recursion runs in the chain frames, so
no base-frame rotations are needed: gravity is carried forward into each frame, the
mass and first moment backward, and the torque of joint ``i`` is
``-k . (H_i x g_i)`` (revolute) or ``-M_i k . g_i`` (prismatic).
"""

from __future__ import annotations

import numpy as np

from .chain import Plan, Trig, apply_motion, let3, motion_terms
from .inertia import base_group, rigid_groups
from .request import ModelRequest
from .symbols import Bindings, num, smat

__all__ = ["gravity"]


def gravity(request: ModelRequest, plan: Plan, b: Bindings, trig: Trig, load, com, base=None):
    """The n x 1 gravity torques, with a payload ``load`` at ``com`` in the tip frame.

    A recursion over the steps' own frames (cheap: no base-frame rotations needed):
    gravity forward into every frame, mass and first moment backward, children before
    their parent. With a floating ``base`` (``floating.FloatingBase``) gravity is in the
    world and turned into the base frame first, and the six base entries come first: the
    wrench ``(-m g, -H x g)`` of everything the base carries (mass ``m``, first moment
    ``H`` about the base origin), as Pinocchio's rnea has it.
    """
    import sympy as sp

    n = plan.nv if plan.v_index else len(plan.variables)
    at = plan.v_index or tuple(range(n))
    steps = plan.steps
    groups = rigid_groups(request, plan)
    # gravity in each frame, forward: gv_i = R_i^T gv_parent
    base_gv = sp.Matrix(3, 1, [num(v) for v in request.gravity_vector])
    if base is not None:
        base_gv = base.gravity_in_base(b, base_gv)
    motions = []  # per step: (A, B, C, c, s) of a revolute joint, None for prismatic
    translations = []
    gvs: list[object] = []
    for step in steps:
        Rp = smat(step.P[:3, :3])
        tp = smat(step.P[:3, 3].reshape(3, 1))
        k = smat(np.asarray(step.axis).reshape(3, 1))
        gv = let3(b, Rp.T * (base_gv if step.parent < 0 else gvs[step.parent]))
        if step.joint.ball:  # gravity into the child frame: R^T gv
            R = trig.rotation(step)
            motion = ("ball", R)
            gv = let3(b, R.T * gv)
            t = tp
        elif step.joint.revolute:
            c, s = trig(step)
            A, B, C = motion_terms(step.axis)
            motion = (A, B, C, c, s)
            gv = apply_motion(b, motion, gv, transpose=True)
            t = tp
        else:
            (d,) = trig(step)
            motion = None
            t = let3(b, tp + d * (Rp * k))
        motions.append((Rp, motion))
        translations.append(t)
        gvs.append(gv)
    # what each step's frame carries, backward: children's first moments moved into it
    carried: list[list[tuple[object, object]]] = [[] for _ in steps]  # (H, mass) per child
    on_base: list[tuple[object, object]] = []  # what the base carries (floating)
    if plan.tip_step >= 0 or base is not None:  # the payload, in the tip's step frame
        r = smat(plan.rest[:3, :3]) * sp.Matrix(com) + smat(plan.rest[:3, 3].reshape(3, 1))
        (carried[plan.tip_step] if plan.tip_step >= 0 else on_base).append((load * r, load))
    torques: list[object] = [sp.Integer(0)] * n
    for i in range(len(steps) - 1, -1, -1):
        step, group = steps[i], groups[i]
        total = sp.Add(*(m for _, m in carried[i])) + num(group.mass)
        H = sp.zeros(3, 1)
        for h, _ in carried[i]:
            H = H + h
        H = let3(b, H + sp.Matrix([num(v) for v in group.moment]))
        k = smat(np.asarray(step.axis).reshape(3, 1))
        g = gvs[i]
        cross = sp.Matrix(
            [H[1] * g[2] - H[2] * g[1], H[2] * g[0] - H[0] * g[2], H[0] * g[1] - H[1] * g[0]]
        )
        if step.joint.ball:  # -(H x g) about each axis of the child frame
            for a in range(3):
                torques[at[step.variable] + a] = -cross[a]
        else:
            tau = -(k.T * cross)[0] if step.joint.revolute else -total * (k.T * g)[0]
            column = at[step.variable]
            torques[column] = torques[column] + num(step.multiplier) * tau
        if step.parent < 0 and base is None:
            continue
        # first moment about the parent frame's origin, in the parent frame
        Rp, motion = motions[i]
        if step.joint.ball:
            H = let3(b, motion[1] * H)
        elif motion is not None:
            H = apply_motion(b, motion, H, transpose=False)
        moved = (Rp * H + total * translations[i], total)
        (carried[step.parent] if step.parent >= 0 else on_base).append(moved)
    if base is None:
        return sp.Matrix(n, 1, torques)
    group = base_group(request, plan)
    total = sp.Add(*(m for _, m in on_base)) + num(group.mass)
    H = sp.Matrix([num(v) for v in group.moment])
    for h, _ in on_base:
        H = H + h
    H, g = let3(b, H), base_gv
    cross = [H[1] * g[2] - H[2] * g[1], H[2] * g[0] - H[0] * g[2], H[0] * g[1] - H[1] * g[0]]
    wrench = [-total * g[k] for k in range(3)] + [-e for e in cross]
    return sp.Matrix(6 + n, 1, wrench + torques)
