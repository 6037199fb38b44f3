"""Poses and geometric Jacobians of the tip and the frames, built joint by joint.

Every step's frame is its parent's times the step's transform, entries bound after
every step (each joint's transform is computed once, shared by every frame below it);
a frame's Jacobian column of a revolute joint is ``z x (p - o)`` over ``z``, of a
prismatic one ``z`` over zeros (base frame), for the joints on its path, and a mimic
joint's column adds to its leader's, times the multiplier.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..model import RobotModel
from .chain import Plan, Target, Trig, motion_terms, rotate_by_motion, transform
from .symbols import Bindings, num, smat

__all__ = ["kinematics"]


def step_poses(plan: Plan, b: Bindings, trig: Trig) -> list[tuple[Any, Any, Any]]:
    """Per step, parents first: ``(T_base_frame, z, o)``: the step's frame after its
    motion, its axis in the base frame and a point on the axis (its pivot)."""
    import sympy as sp

    out: list[tuple[Any, Any, Any]] = []
    for step in plan.steps:
        T = sp.eye(4) if step.parent < 0 else out[step.parent][0]
        T = transform(b, T, step.P)  # joint frame at the pivot, before the motion
        k = smat(np.asarray(step.axis).reshape(3, 1))
        o = T[:3, 3]
        if step.joint.ball:  # its axes are the child frame's: z holds the rotation
            R = T[:3, :3] * trig.rotation(step)
            T = T.copy()
            T[:3, :3] = sp.Matrix(3, 3, [b.let(e) for e in R])
            out.append((T, T[:3, :3], o))
            continue
        z = sp.Matrix(3, 1, [b.let(e) for e in T[:3, :3] * k])
        if step.joint.revolute:
            c, s = trig(step)
            A, B, C = motion_terms(step.axis)
            R = rotate_by_motion(b, T[:3, :3], A, B, C, c, s)
            T = T.copy()
            T[:3, :3] = R
        else:
            (d,) = trig(step)
            p = sp.Matrix(3, 1, [b.let(T[i, 3] + d * z[i]) for i in range(3)])
            T = T.copy()
            T[:3, 3] = p
        out.append((T, z, o))
    return out


def frame_kinematics(
    plan: Plan, poses: list[tuple[Any, Any, Any]], b: Bindings, target: Target
) -> tuple[Any, Any]:
    """``(T_base_frame, J)`` of one target: its pose, and the Jacobian columns of the
    steps on its path (each added into its variable's column, times the multiplier)."""
    import sympy as sp

    n = plan.nv if plan.v_index else len(plan.variables)
    at = plan.v_index or tuple(range(n))
    T = sp.eye(4) if target.step < 0 else poses[target.step][0]
    T = transform(b, T, target.rest)
    p_tip = T[:3, 3]
    columns: list[list[object]] = [[sp.Integer(0)] * 6 for _ in range(n)]
    for i in plan.path(target.step):
        step, (_, z, o) = plan.steps[i], poses[i]
        col = columns[at[step.variable]]
        mult = num(step.multiplier)
        if step.joint.ball:  # one revolute column per axis of the child frame
            r = [b.let(p_tip[k] - o[k]) for k in range(3)]
            for a in range(3):
                axis = z[:, a]
                lin = [
                    axis[1] * r[2] - axis[2] * r[1],
                    axis[2] * r[0] - axis[0] * r[2],
                    axis[0] * r[1] - axis[1] * r[0],
                ]
                columns[at[step.variable] + a] = [*lin, *axis]
            continue
        if step.joint.revolute:
            r = [b.let(p_tip[k] - o[k]) for k in range(3)]
            lin = [z[1] * r[2] - z[2] * r[1], z[2] * r[0] - z[0] * r[2], z[0] * r[1] - z[1] * r[0]]
            ang = list(z)
        else:
            lin = list(z)
            ang = [sp.Integer(0)] * 3
        for k, e in enumerate(lin + ang):
            col[k] = col[k] + mult * e
    J = sp.Matrix(6, n, lambda i, j: columns[j][i])
    return T, J


def kinematics(plan: Plan, model: RobotModel, b: Bindings, trig: Trig, base=None):
    """``(T_base_tip, J)`` of the tip, and ``[(T, J)]`` of each frame of the plan; with a
    floating ``base`` (``floating.FloatingBase``) the poses in the world and the
    Jacobians with the base's six columns first, in world axes."""
    poses = step_poses(plan, b, trig)
    targets = (Target("tip", plan.tip_step, plan.rest), *plan.frames)
    out = [frame_kinematics(plan, poses, b, target) for target in targets]
    if base is not None:
        out = [(base.world_pose(b, T), base.world_jacobian(b, T, J)) for T, J in out]
    return out[0], out[1:]
