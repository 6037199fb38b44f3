"""Configuration helpers of a floating-base module (or one with ball joints): Pinocchio's.

``q = (p, x, y, z, w, joints)`` (base position in the world, unit quaternion), ``v =
(v_lin, w_ang, rates)`` (the base's twist in the base frame). ``integrate`` is the SE(3)
exponential (``pinocchio.integrate``: ``M1 = M0 exp6(v dt)``, joints ``q + v dt``),
``difference`` its inverse (``log6(M0^-1 M1)``), ``neutral`` the identity pose with the
joints at zero. MuJoCo's free joint keeps the quaternion w first and the linear velocity
in the world frame (angular in the body frame): ``from_mujoco``/``to_mujoco`` convert.
A ball joint is Pinocchio's spherical joint: a quaternion x, y, z, w in ``q`` moved by
the exponential of its angular velocity in the child frame (MuJoCo: w first, the same
velocity). Each takes one configuration or a batch (a leading axis N).
"""

import numpy as _np

NQ = NV = 1  # each generated module defines its own NQ and NV (not pasted)
FLOATING = True  # and FLOATING, _BALLS and _LINEAR_Q/_LINEAR_V (model.py: _helper_constants)
_BALLS: tuple = ()  # (start in q, start in a velocity) of each ball joint
_LINEAR_Q: tuple = ()  # the other joints' entries of q ...
_LINEAR_V: tuple = ()  # ... and of a velocity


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
    out = _np.array(q, dtype=float)
    out[..., list(_LINEAR_Q)] = q[..., list(_LINEAR_Q)] + v[..., list(_LINEAR_V)]
    for qi, vi in _BALLS:
        quat = _unit(q[..., qi : qi + 4])
        out[..., qi : qi + 4] = _unit(_qmul(quat, _exp3(v[..., vi : vi + 3])))
    if FLOATING:
        quat = _unit(q[..., 3:7])
        lin, ang = v[..., 0:3], v[..., 3:6]
        _, a, b = _se3_terms(ang)
        cross = _np.cross(ang, lin)
        moved = lin + a * cross + b * _np.cross(ang, cross)  # V(w) v_lin
        out[..., 0:3] = q[..., 0:3] + _rotate(quat, moved)
        out[..., 3:7] = _unit(_qmul(quat, _exp3(ang)))
    return out


def _exp3(ang):
    """Unit quaternions (x, y, z, w) of rotation vectors ``ang`` on the last axis."""
    t = _np.sqrt(_np.sum(ang * ang, axis=-1, keepdims=True))
    safe = _np.where(t < 1e-8, 1.0, t)
    s = _np.where(t < 1e-8, 0.5 - t * t / 48.0, _np.sin(0.5 * t) / safe)
    return _np.concatenate((ang * s, _np.cos(0.5 * t)), axis=-1)


def _log3(a0, a1):
    """The rotation vectors of ``conj(a0) a1`` (unit quaternions on the last axis): the
    shorter rotation, as Pinocchio's log3."""
    conj = a0 * _np.array([-1.0, -1.0, -1.0, 1.0])
    rel = _qmul(conj, a1)
    rel = _np.where(rel[..., 3:] < 0.0, -rel, rel)
    u = rel[..., :3]
    norm = _np.linalg.norm(u, axis=-1, keepdims=True)
    angle = 2.0 * _np.arctan2(norm, rel[..., 3:])
    tiny = norm < 1e-12  # angle / norm -> 2 / w
    return u * _np.where(tiny, 2.0 / rel[..., 3:], angle / _np.where(tiny, 1.0, norm))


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
    out = _np.zeros((*q0.shape[:-1], NV))
    out[..., list(_LINEAR_V)] = q1[..., list(_LINEAR_Q)] - q0[..., list(_LINEAR_Q)]
    for qi, vi in _BALLS:
        a0, a1 = _unit(q0[..., qi : qi + 4]), _unit(q1[..., qi : qi + 4])
        out[..., vi : vi + 3] = _log3(a0, a1)
    if FLOATING:
        a0, a1 = _unit(q0[..., 3:7]), _unit(q1[..., 3:7])
        ang = _log3(a0, a1)
        conj = a0 * _np.array([-1.0, -1.0, -1.0, 1.0])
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
        out[..., 0:3] = lin - 0.5 * cross + c * _np.cross(ang, cross)  # V(w)^-1
        out[..., 3:6] = ang
    return out


def neutral():
    """The configuration at the world origin, identity orientation, joints at zero (NQ,)."""
    q = _np.zeros(NQ)
    for qi, _ in _BALLS:
        q[qi + 3] = 1.0
    if FLOATING:
        q[6] = 1.0
    return q


def _quaternions():
    """Where each quaternion starts in ``q``: the floating base's, then the ball joints'."""
    return [3] * bool(FLOATING) + [qi for qi, _ in _BALLS]


def from_mujoco(qpos, qvel):
    """``(q, v)`` of MuJoCo's ``qpos``/``qvel`` for this robot (on a free joint when
    ``FLOATING``; each ball joint's quaternion w first there).

    Parameters
    ----------
    qpos : array_like
        MuJoCo's qpos: position, quaternion w, x, y, z (floating), then ``JOINT_NAMES``;
        (NQ,) or (N, NQ).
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
    q, v = _np.array(qpos, dtype=float), _np.array(qvel, dtype=float)
    for at in _quaternions():
        q[..., at : at + 3], q[..., at + 3] = qpos[..., at + 1 : at + 4], qpos[..., at]
    if FLOATING:
        conj = _unit(q[..., 3:7]) * _np.array([-1.0, -1.0, -1.0, 1.0])
        v[..., 0:3] = _rotate(conj, qvel[..., 0:3])
    return q, v


def to_mujoco(q, v):
    """MuJoCo's ``(qpos, qvel)`` of this module's ``(q, v)``: ``from_mujoco``'s inverse."""
    q, v = _array(q, "q"), _array(v, "v", NV)
    qpos, qvel = _np.array(q, dtype=float), _np.array(v, dtype=float)
    for at in _quaternions():
        qpos[..., at], qpos[..., at + 1 : at + 4] = q[..., at + 3], q[..., at : at + 3]
    if FLOATING:
        qvel[..., 0:3] = _rotate(_unit(q[..., 3:7]), v[..., 0:3])
    return qpos, qvel
