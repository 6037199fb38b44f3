"""Pose and geometric Jacobian of the chain's tip, built joint by joint.

``T_base_tip`` is the running product of the steps' transforms, entries bound after
every step; the Jacobian column of a revolute joint is ``z x (p_tip - o)`` over ``z``,
of a prismatic one ``z`` over zeros (base frame), and a mimic joint's column adds to
its leader's, times the multiplier.
"""

from __future__ import annotations

import numpy as np

from ..model import RobotModel
from .chain import Plan, Step, Trig, motion_terms, rotate_by_motion, transform
from .symbols import Bindings, num, smat

__all__ = ["kinematics"]


def kinematics(plan: Plan, model: RobotModel, b: Bindings, trig: Trig):
    """``(T_base_tip, J)`` as sympy matrices in the bound symbols."""
    import sympy as sp

    n = len(plan.variables)
    T = sp.eye(4)
    columns: list[list[object]] = [[sp.Integer(0)] * 6 for _ in range(n)]
    axes: list[tuple[Step, object, object]] = []  # (step, z in base, point on axis)
    for step in plan.steps:
        T = transform(b, T, step.P)  # joint frame at the pivot, before the motion
        k = smat(np.asarray(step.axis).reshape(3, 1))
        z = sp.Matrix(3, 1, [b.let(e) for e in T[:3, :3] * k])
        axes.append((step, z, T[:3, 3]))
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
    T = transform(b, T, plan.rest)
    p_tip = T[:3, 3]
    for step, z, o in axes:
        col = columns[step.variable]
        mult = num(step.multiplier)
        if step.joint.revolute:
            r = [b.let(p_tip[i] - o[i]) for i in range(3)]
            lin = [z[1] * r[2] - z[2] * r[1], z[2] * r[0] - z[0] * r[2], z[0] * r[1] - z[1] * r[0]]
            ang = list(z)
        else:
            lin = list(z)
            ang = [sp.Integer(0)] * 3
        for i, e in enumerate(lin + ang):
            col[i] = col[i] + mult * e
    J = sp.Matrix(6, n, lambda i, j: columns[j][i])
    return T, J
