"""Configuration helpers of a floating-base module: Pinocchio's free-flyer conventions.

``q = (p, x, y, z, w, joints)`` (base position in the world, unit quaternion), ``v =
(v_lin, w_ang, rates)`` (the base's twist in the base frame). ``integrate`` is the SE(3)
exponential (``pinocchio.integrate``: ``M1 = M0 exp6(v dt)``, joints ``q + v dt``),
``difference`` its inverse (``log6(M0^-1 M1)``), ``neutral`` the identity pose with the
joints at zero. MuJoCo's free joint keeps the quaternion w first and the linear velocity
in the world frame (angular in the body frame): ``from_mujoco``/``to_mujoco`` convert.
Each takes one configuration or a batch (a leading axis N).
"""

import numpy as _np

NQ = NV = 1  # each generated module defines its own NQ and NV (not pasted)


def _array(q, name="q", size=None):  # the argument check every module has (arguments.py)
    return _np.asarray(q, dtype=float)


# -- pasted into generated modules below this line --


def _qmul(a, b):
    """Hamilton products of quaternions (x, y, z, w) on the last axis."""
    ax, ay, az, aw = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    bx, by, bz, bw = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    return _np.stack(
        (
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ),
        axis=-1,
    )


def _unit(quat):
    return quat / _np.linalg.norm(quat, axis=-1, keepdims=True)


def _rotate(quat, v):
    """``R(quat) v`` for unit quaternions (x, y, z, w) and vectors on the last axis."""
    u, w = quat[..., :3], quat[..., 3:]
    t = 2.0 * _np.cross(u, v)
    return v + w * t + _np.cross(u, t)


def _se3_terms(w):
    """``theta``, ``(1 - cos) / theta^2`` and ``(theta - sin) / theta^3`` of rotation
    vectors ``w`` (Taylor series near 0)."""
    t2 = _np.sum(w * w, axis=-1, keepdims=True)
    t = _np.sqrt(t2)
    small = t < 1e-4
    safe = _np.where(small, 1.0, t)
    a = _np.where(small, 0.5 - t2 / 24.0, (1.0 - _np.cos(safe)) / (safe * safe))
    b = _np.where(small, 1.0 / 6.0 - t2 / 120.0, (safe - _np.sin(safe)) / safe**3)
    return t, a, b


def integrate(q, v, dt=1.0):
    """The configuration reached from ``q`` moving at velocity ``v`` for ``dt``.

    Parameters
    ----------
    q : array_like
        Configuration, shape (NQ,), or (N, NQ) for a batch.
    v : array_like
        Velocity (base twist in the base frame, then joint rates), shape (NV,) or (N, NV).
    dt : float
        Duration.

    Returns
    -------
    q : ndarray
        ``pinocchio.integrate(model, q, v * dt)``: the base by the SE(3) exponential
        (its quaternion normalised), the joints by ``q + v dt``.
    """
    q = _array(q, "q")
    v = _array(v, "v", NV) * float(dt)
    quat = _unit(q[..., 3:7])
    lin, ang = v[..., 0:3], v[..., 3:6]
    t, a, b = _se3_terms(ang)
    cross = _np.cross(ang, lin)
    moved = lin + a * cross + b * _np.cross(ang, cross)  # V(w) v_lin
    half = 0.5 * t
    safe = _np.where(t < 1e-8, 1.0, t)
    s = _np.where(t < 1e-8, 0.5 - t * t / 48.0, _np.sin(half) / safe)
    step = _np.concatenate((ang * s, _np.cos(half)), axis=-1)
    out = _np.array(q, dtype=float)
    out[..., 0:3] = q[..., 0:3] + _rotate(quat, moved)
    out[..., 3:7] = _unit(_qmul(quat, step))
    out[..., 7:] = q[..., 7:] + v[..., 6:]
    return out


def difference(q0, q1):
    """The velocity that ``integrate`` turns ``q0`` into ``q1`` with (``dt = 1``).

    Parameters
    ----------
    q0, q1 : array_like
        Configurations, shape (NQ,), or (N, NQ) for a batch.

    Returns
    -------
    v : ndarray
        Shape (NV,) or (N, NV): ``pinocchio.difference``, the base's ``log6(M0^-1 M1)``
        (the shorter rotation), the joints' ``q1 - q0``.
    """
    q0, q1 = _array(q0, "q0"), _array(q1, "q1")
    a0, a1 = _unit(q0[..., 3:7]), _unit(q1[..., 3:7])
    conj = a0 * _np.array([-1.0, -1.0, -1.0, 1.0])
    rel = _qmul(conj, a1)
    rel = _np.where(rel[..., 3:] < 0.0, -rel, rel)
    u = rel[..., :3]
    norm = _np.linalg.norm(u, axis=-1, keepdims=True)
    angle = 2.0 * _np.arctan2(norm, rel[..., 3:])
    tiny = norm < 1e-12  # angle / norm -> 2 / w
    ang = u * _np.where(tiny, 2.0 / rel[..., 3:], angle / _np.where(tiny, 1.0, norm))
    lin = _rotate(conj, q1[..., 0:3] - q0[..., 0:3])  # R0^T (p1 - p0)
    t2 = _np.sum(ang * ang, axis=-1, keepdims=True)
    t = _np.sqrt(t2)
    safe = _np.where(t < 1e-4, 1.0, t)
    c = _np.where(
        t < 1e-4,
        1.0 / 12.0 + t2 / 720.0,
        (1.0 - safe * _np.sin(safe) / (2.0 * (1.0 - _np.cos(safe)))) / (safe * safe),
    )
    cross = _np.cross(ang, lin)
    lin = lin - 0.5 * cross + c * _np.cross(ang, cross)  # V(w)^-1
    return _np.concatenate((lin, ang, q1[..., 7:] - q0[..., 7:]), axis=-1)


def neutral():
    """The configuration at the world origin, identity orientation, joints at zero (NQ,)."""
    q = _np.zeros(NQ)
    q[6] = 1.0
    return q


def from_mujoco(qpos, qvel):
    """``(q, v)`` of MuJoCo's ``qpos``/``qvel`` for this robot on a free joint.

    Parameters
    ----------
    qpos : array_like
        MuJoCo's qpos: position, quaternion w, x, y, z, then ``JOINT_NAMES``; (NQ,) or
        (N, NQ).
    qvel : array_like
        MuJoCo's qvel: linear velocity in the world frame, angular in the base frame,
        then the joint rates; (NV,) or (N, NV).

    Returns
    -------
    q, v : ndarray
        This module's configuration (quaternion x, y, z, w) and velocity (linear in the
        base frame).
    """
    qpos, qvel = _array(qpos, "qpos"), _array(qvel, "qvel", NV)
    q = _np.array(qpos, dtype=float)
    q[..., 3:6], q[..., 6] = qpos[..., 4:7], qpos[..., 3]
    v = _np.array(qvel, dtype=float)
    conj = _unit(q[..., 3:7]) * _np.array([-1.0, -1.0, -1.0, 1.0])
    v[..., 0:3] = _rotate(conj, qvel[..., 0:3])
    return q, v


def to_mujoco(q, v):
    """MuJoCo's ``(qpos, qvel)`` of this module's ``(q, v)``: ``from_mujoco``'s inverse."""
    q, v = _array(q, "q"), _array(v, "v", NV)
    qpos = _np.array(q, dtype=float)
    qpos[..., 3], qpos[..., 4:7] = q[..., 6], q[..., 3:6]
    qvel = _np.array(v, dtype=float)
    qvel[..., 0:3] = _rotate(_unit(q[..., 3:7]), v[..., 0:3])
    return qpos, qvel
