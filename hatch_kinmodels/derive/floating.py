"""A floating base: the base as a 6-DOF joint, as Pinocchio's free-flyer has it.

The configuration starts with the base's pose in the world, ``q = (p, x, y, z, w, ...)``
(position of the base origin, then a quaternion, normalised here), the velocity with the
base's twist in the base frame, ``v = (v_lin, w, ...)``. The joint's motion subspace is
the identity in the base frame, so the recursions (CRBA, RNEA, gravity) run unchanged
below the base: only the base's pose enters, as the rotation ``R_world_base`` and the
position ``p``, bound once to symbols (nine entries of R, from the quaternion divided by
its squared norm: no square root), which the world-frame outputs and the gravity
direction in the base frame (``R^T g``) are written in.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from .symbols import Bindings, mmul

__all__ = [
    "NQ_BASE",
    "NV_BASE",
    "FloatingBase",
    "dof_names",
    "floating_base",
    "motion_seeds",
    "quaternion_rotation",
    "rotation_rates",
]

NQ_BASE = 7
"""Configuration entries of the base: position (3) and quaternion x, y, z, w (4)."""
NV_BASE = 6
"""Velocity entries of the base: linear then angular velocity, in the base frame."""


@dataclass(frozen=True)
class FloatingBase:
    """The base pose as bound symbols: ``R`` (3x3, ``R_world_base``) and ``p`` (3x1)."""

    R: Any
    p: Any

    def world_pose(self, b: Bindings, T) -> Any:
        """``T_world_frame = T_world_base @ T_base_frame`` with its entries bound."""
        import sympy as sp

        R, p = self.R, self.p
        Rw = mmul(R, T[:3, :3])
        pw = mmul(R, T[:3, 3:4])
        out = sp.eye(4)
        for i in range(3):
            for j in range(3):
                out[i, j] = b.let(Rw[i, j])
            out[i, 3] = b.let(pw[i] + p[i])
        return out

    def world_jacobian(self, b: Bindings, T, J) -> Any:
        """The 6 x (6 + n) Jacobian of a frame at ``T_base_frame`` with joint columns ``J``
        (base frame), in world axes at the frame origin (LOCAL_WORLD_ALIGNED): the base's
        columns ``[[R, -R [r]x], [0, R]]`` with ``r`` the frame origin in the base frame,
        then ``blockdiag(R, R) J``."""
        import sympy as sp

        R = self.R
        r = T[:3, 3]
        skew = sp.Matrix([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])
        RS = mmul(R, skew)
        n = J.cols
        out = sp.zeros(6, 6 + n)
        for i in range(3):
            for j in range(3):
                out[i, j] = R[i, j]
                out[i, 3 + j] = b.let(-RS[i, j])
                out[3 + i, 3 + j] = R[i, j]
        lin, ang = mmul(R, J[:3, :]), mmul(R, J[3:, :])
        for i in range(3):
            for j in range(n):
                out[i, 6 + j] = b.let(lin[i, j])
                out[3 + i, 6 + j] = b.let(ang[i, j])
        return out

    def gravity_in_base(self, b: Bindings, g) -> Any:
        """``R^T g``: a world-frame vector in the base frame, entries bound."""
        import sympy as sp

        R = self.R
        return sp.Matrix(3, 1, [b.let(sum(R[k, i] * g[k] for k in range(3))) for i in range(3)])

    def rates(self, b: Bindings, qd) -> dict[Any, Any]:
        """The time derivatives of ``R`` and ``p`` at the base twist ``qd[:6]``:
        ``dR/dt = R [w]x``, ``dp/dt = R v`` (the seeds of a derivative along the motion)."""
        import sympy as sp

        out = rotation_rates(b, self.R, qd[3:6])
        pd = mmul(self.R, sp.Matrix(qd[0:3]))
        out.update({self.p[i]: b.let(pd[i]) for i in range(3)})
        return out


def quaternion_rotation(b: Bindings, quat, first: int = 0, prefix: str = "r") -> Any:
    """The rotation of the normalised quaternion ``quat`` (x, y, z, w) as nine symbols
    ``<prefix><first> .. <prefix><first + 8>`` bound once: ``R = 1 + (2 / |q|^2) (...)``,
    no square root."""
    import sympy as sp

    x, y, z, w = quat
    s = b.let(2 / (x * x + y * y + z * z + w * w))
    xs, ys, zs = b.let(x * s), b.let(y * s), b.let(z * s)
    xx, yy, zz = b.let(x * xs), b.let(y * ys), b.let(z * zs)
    xy, xz, yz = b.let(x * ys), b.let(x * zs), b.let(y * zs)
    wx, wy, wz = b.let(w * xs), b.let(w * ys), b.let(w * zs)
    R = sp.Matrix(
        [
            [1 - (yy + zz), xy - wz, xz + wy],
            [xy + wz, 1 - (xx + zz), yz - wx],
            [xz - wy, yz + wx, 1 - (xx + yy)],
        ]
    )
    return sp.Matrix(3, 3, [b.bind(f"{prefix}{first + i}", e) for i, e in enumerate(R)])


def rotation_rates(b: Bindings, R, w) -> dict[Any, Any]:
    """``dR/dt = R [w]x`` for an angular velocity ``w`` in the rotated frame: the seeds of
    a derivative along the motion, entries bound."""
    import sympy as sp

    skew = sp.Matrix([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
    Rd = mmul(R, skew)
    return {R[i, j]: b.let(Rd[i, j]) for i in range(3) for j in range(3)}


def floating_base(b: Bindings, q) -> FloatingBase:
    """The base pose of configuration ``q`` (its first seven symbols): the rotation of the
    normalised quaternion ``q[3:7]`` (x, y, z, w), bound."""
    import sympy as sp

    return FloatingBase(R=quaternion_rotation(b, q[3:7]), p=sp.Matrix(q[0:3]))


def motion_seeds(c: Any, v) -> dict[Any, Any]:
    """The derivatives of a ``kinds.Context``'s configuration symbols along the velocity
    ``v`` (NV entries): each joint variable's rate; a floating base's rotation and
    position, and a ball joint's rotation, by their angular (and linear) velocity
    (``rotation_rates``). At ``v = qd`` these are the time derivatives along the motion;
    at a unit ``v = e_k`` the tangent along ``integrate(q, e_k t)`` at ``t = 0``
    (``R [e_k]x``, ``R e_k``): the derivatives' k-th direction."""
    plan, o = c.plan, 0 if c.base is None else NV_BASE
    if c.base is None and plan.nq == plan.nv:  # one rate per variable
        return dict(zip(c.q, v, strict=True))
    seeds = {} if c.base is None else c.base.rates(c.bindings, v)
    balls = {s.variable: s for s in plan.steps if s.joint.ball}
    for i, start in enumerate(plan.q_index):
        at = o + plan.v_index[i]
        if i in balls:
            R = c.trig.rotation(balls[i])
            seeds.update(rotation_rates(c.bindings, R, v[at : at + 3]))
        else:
            seeds[c.joint_q[start]] = v[at]
    return seeds


_BASE_NAMES = tuple(f"base {x}" for x in ("vx", "vy", "vz", "wx", "wy", "wz"))
"""The floating base's velocity entries, as messages name them."""


def dof_names(model: Any, variables: tuple[str, ...], floating: bool) -> tuple[str, ...]:
    """The name of each velocity entry, as messages give them: the floating base's six,
    then each variable (a ball joint's three as ``<name> wx``, ``wy``, ``wz``)."""
    out = list(_BASE_NAMES) if floating else []
    for name in variables:
        if model.joint(name).ball:
            out += [f"{name} {a}" for a in ("wx", "wy", "wz")]
        else:
            out.append(name)
    return tuple(out)
