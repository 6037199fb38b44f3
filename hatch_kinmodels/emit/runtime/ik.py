"""Analytic inverse kinematics of 6R chains from IK-Geo's canonical subproblems.

A generated module holds its chain in the product-of-exponentials form at q = reference
(``_IK_H``: the six unit axes in the base frame, ``_IK_P``: the offsets between chosen
points on them, first from the base origin, last to the tip; ``_IK_R``: the tip's
rotation) and the decomposition its class was given at build time (``derive/ik.py``);
these functions solve it:

- SP1 ``_sp1``: the angle that rotates p onto q about k;
- SP2 ``_sp2``: rot(k1, t1) p1 = rot(k2, t2) p2 (up to two pairs);
- SP3 and SP4 ``_sp4``: h . rot(k, t) p = d (a distance is this form: up to two angles);
- the classes: a spherical wrist with joints 2 and 3 parallel (``_sw_parallel``) or
  joints 1 and 2 intersecting (``_sw_intersecting``), and three parallel axes 2-3-4
  with axes 5 and 6 intersecting (``_three_parallel``).

Every candidate is checked against the forward kinematics of the same constants (the
pose it gives must match to ``_IK_TOL``), so no wrong solution leaves; a family of
solutions (wrist axes aligned, the wrist centre on the first axis) gives the free joint
``q_near``'s value (0 from its reference without it). Pure Python floats per pose, no
NumPy call per branch. ``_ik_prepare`` and ``_ik_place`` serve a module with held joints
(``[ik] free``: their motion taken out of T) or a chain solved from the tip (T inverted,
the solver's joints in reverse order), for both backends.
"""

import math as _math

import numpy as _np

NJ = 6  # defined by the generated module
JOINT_NAMES = ()  # defined by the generated module
_IK_H = _IK_P = _IK_R = _IK_REF = _IK_LO = _IK_HI = ()  # defined by the generated module
_IK_ORDER = _IK_FREE = ()  # defined by a generated module with free joints or reversed
_IK_REVERSED = False

# -- pasted into generated modules below this line --

_IK_TOL = 1e-9
"""A candidate is kept when its pose differs from T by at most this (m, and rotation)."""
_IK_EPS = 1e-10
"""Slack of a subproblem's existence test (|cos| <= 1 + eps) and of the family test."""
_TWO_PI = 2.0 * _math.pi
_IK_SLIDE = (False,) * 6
"""Which solved joints are prismatic (a module with one defines its own, below)."""


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def _rot(k, t):
    """Rotation matrix (rows) about the unit axis k by t (Rodrigues)."""
    c, s = _math.cos(t), _math.sin(t)
    v = 1.0 - c
    x, y, z = k
    return (
        (c + x * x * v, x * y * v - z * s, x * z * v + y * s),
        (x * y * v + z * s, c + y * y * v, y * z * v - x * s),
        (x * z * v - y * s, y * z * v + x * s, c + z * z * v),
    )


def _mv(m, v):
    return (_dot(m[0], v), _dot(m[1], v), _dot(m[2], v))


def _mtv(m, v):
    return (
        m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
        m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
        m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
    )


def _mm(a, b):
    (a0, a1, a2), (b0, b1, b2) = a, b
    return (
        (
            a0[0] * b0[0] + a0[1] * b1[0] + a0[2] * b2[0],
            a0[0] * b0[1] + a0[1] * b1[1] + a0[2] * b2[1],
            a0[0] * b0[2] + a0[1] * b1[2] + a0[2] * b2[2],
        ),
        (
            a1[0] * b0[0] + a1[1] * b1[0] + a1[2] * b2[0],
            a1[0] * b0[1] + a1[1] * b1[1] + a1[2] * b2[1],
            a1[0] * b0[2] + a1[1] * b1[2] + a1[2] * b2[2],
        ),
        (
            a2[0] * b0[0] + a2[1] * b1[0] + a2[2] * b2[0],
            a2[0] * b0[1] + a2[1] * b1[1] + a2[2] * b2[1],
            a2[0] * b0[2] + a2[1] * b1[2] + a2[2] * b2[2],
        ),
    )


def _tr(a):
    return ((a[0][0], a[1][0], a[2][0]), (a[0][1], a[1][1], a[2][1]), (a[0][2], a[1][2], a[2][2]))


def _mtm(a, b):
    """a^T b."""
    return _mm(_tr(a), b)


def _sp1(k, p, q, free=0.0):
    """The angle t with rot(k, t) p = q (``free`` for a family: p or q on the axis)."""
    pp = _sub(p, tuple(_dot(k, p) * x for x in k))
    qp = _sub(q, tuple(_dot(k, q) * x for x in k))
    y, x = _dot(k, _cross(pp, qp)), _dot(pp, qp)
    if abs(x) + abs(y) <= _IK_EPS * _IK_EPS:
        return free
    return _math.atan2(y, x)


def _trig(a, b, c, free=0.0):
    """Every t with a cos t + b sin t = c (``free`` for a family: a = b = c = 0); a double
    root within rounding (|c / r| within 1e-14 of 1) is one root."""
    r = _math.hypot(a, b)
    if r <= _IK_EPS:
        return (free,) if abs(c) <= _IK_EPS else ()
    ratio = c / r
    if abs(ratio) > 1.0 + _IK_EPS:
        return ()
    phi = _math.atan2(b, a)
    if abs(ratio) >= 1.0 - 1e-14:
        return (phi if ratio > 0 else phi + _math.pi,)
    delta = _math.acos(ratio)
    return (phi + delta, phi - delta)


def _sp4(h, k, p, d, free=0.0):
    """Every t with h . rot(k, t) p = d (SP4; SP3's distance is this form)."""
    kp = _dot(k, p)
    pp = _sub(p, tuple(kp * x for x in k))
    return _trig(_dot(h, pp), _dot(h, _cross(k, p)), d - _dot(h, k) * kp, free)


def _sp3(k, p, q, d):
    """Every t with |rot(k, t) p - q| = d (SP3), as SP4 over q."""
    return _sp4(q, k, p, 0.5 * (_dot(p, p) + _dot(q, q) - d * d))


def _sp2(k1, p1, k2, p2, free=0.0):
    """Every (t1, t2) with rot(k1, t1) p1 = rot(k2, t2) p2 (k1 and k2 not parallel;
    t1 = ``free`` for a family: p1 on k1)."""
    c12 = _dot(k1, k2)
    a1, a2 = _dot(k1, p1), _dot(k2, p2)
    det = 1.0 - c12 * c12
    x = (a1 - c12 * a2) / det
    y = (a2 - c12 * a1) / det
    base = tuple(x * u + y * w for u, w in zip(k1, k2, strict=True))
    n = _cross(k1, k2)
    size = 0.5 * (_dot(p1, p1) + _dot(p2, p2))
    gap = size - _dot(base, base)  # = z^2 |n|^2: the cones meet where it is >= 0
    if gap < -_IK_EPS * (1.0 + size):
        return ()
    if gap <= 1e-14 * size:  # tangent cones, within rounding: one (double) solution
        zs = (0.0,)
    else:
        z = _math.sqrt(gap / _dot(n, n))
        zs = (z, -z)
    out = []
    for z in zs:
        v = tuple(b + z * m for b, m in zip(base, n, strict=True))
        out.append((_sp1(k1, p1, v, free), _sp1(k2, p2, v)))
    return out


def _unit_normal(k):
    """A unit vector normal to the unit vector k."""
    a = (1.0, 0.0, 0.0) if abs(k[0]) < 0.9 else (0.0, 1.0, 0.0)
    n = _cross(k, a)
    s = _math.sqrt(_dot(n, n))
    return (n[0] / s, n[1] / s, n[2] / s)


def _wrist(R03, R06, hint):
    """Every (t4, t5, t6) of a spherical wrist: rot4 rot5 rot6 = R03^T R06."""
    h4, h5, h6 = _IK_H[3], _IK_H[4], _IK_H[5]
    M = _mtm(R03, R06)
    target = _mv(M, h6)
    x = _unit_normal(h6)
    out = []
    for a, t5 in _sp2(h4, target, h5, h6, -hint[3]):
        t4 = -a
        N = _mtm(_mm(_rot(h4, t4), _rot(h5, t5)), M)
        out.append((t4, t5, _sp1(h6, x, _mv(N, x))))
    return out


def _sw_parallel(R06, w, hint):
    """Spherical wrist, axes 2 and 3 parallel: SP4 (t1), SP3 (t3), SP1 (t2), the wrist."""
    h1, h2, h3 = _IK_H[0], _IK_H[1], _IK_H[2]
    p01, p12, p23, p34 = _IK_P[0], _IK_P[1], _IK_P[2], _IK_P[3]
    w1 = _sub(w, p01)
    out = []
    for a in _sp4(h2, h1, w1, _dot(h2, _add(_add(p12, p23), p34)), -hint[0]):
        t1 = -a
        R1 = _rot(h1, t1)
        g = _sub(_mtv(R1, w1), p12)
        for t3 in _sp3(h3, p34, tuple(-x for x in p23), _math.sqrt(_dot(g, g))):
            R3 = _rot(h3, t3)
            t2 = _sp1(h2, _add(p23, _mv(R3, p34)), g)
            R03 = _mm(_mm(R1, _rot(h2, t2)), R3)
            out += [(t1, t2, t3, *wrist) for wrist in _wrist(R03, R06, hint)]
    return out


def _sw_intersecting(R06, w, hint):
    """Spherical wrist, axes 1 and 2 intersecting: SP3 (t3), SP2 (t1, t2), the wrist."""
    h1, h2, h3 = _IK_H[0], _IK_H[1], _IK_H[2]
    p01, p23, p34 = _IK_P[0], _IK_P[2], _IK_P[3]
    w1 = _sub(w, p01)
    out = []
    for t3 in _sp3(h3, p34, tuple(-x for x in p23), _math.sqrt(_dot(w1, w1))):
        R3 = _rot(h3, t3)
        for a, t2 in _sp2(h1, w1, h2, _add(p23, _mv(R3, p34)), -hint[0]):
            t1 = -a
            R03 = _mm(_mm(_rot(h1, t1), _rot(h2, t2)), R3)
            out += [(t1, t2, t3, *wrist) for wrist in _wrist(R03, R06, hint)]
    return out


def _sw_prismatic(R06, w, hint):
    """Spherical wrist, axes 1 and 2 intersecting, joint 3 prismatic (Stanford arm): the
    slide from the distance to the shoulder (a quadratic), SP2 (t1, t2), the wrist."""
    h1, h2, h3 = _IK_H[0], _IK_H[1], _IK_H[2]
    u = _add(_IK_P[2], _IK_P[3])
    w1 = _sub(w, _IK_P[0])
    b, c = _dot(h3, u), _dot(u, u) - _dot(w1, w1)
    disc = b * b - c
    if disc < -_IK_EPS * (1.0 + _dot(w1, w1)):
        return []
    root = _math.sqrt(max(disc, 0.0))
    out = []
    for d in (-b + root, -b - root) if root > 1e-14 * (1.0 + abs(b)) else (-b,):
        v = _add(u, (d * h3[0], d * h3[1], d * h3[2]))
        for a, t2 in _sp2(h1, w1, h2, v, -hint[0]):
            t1 = -a
            R03 = _mm(_rot(h1, t1), _rot(h2, t2))
            out += [(t1, t2, d, *wrist) for wrist in _wrist(R03, R06, hint)]
    return out


def _three_parallel(R06, e, hint):
    """Axes 2, 3, 4 parallel and axes 5, 6 intersecting (UR): SP4 (t1), SP4 (t5), SP1 (t6),
    SP1 (t2 + t3 + t4), SP3 (t3), SP1 (t2)."""
    h1, h2, h3, h4, h5, h6 = _IK_H
    p01, p12, p23, p34, p45 = _IK_P[:5]
    s3, s4 = _dot(h2, h3), _dot(h2, h4)  # +-1: the sense of axes 3 and 4 along axis 2
    e1 = _sub(e, p01)
    x = _unit_normal(h2)
    out = []
    for a in _sp4(h2, h1, e1, _dot(h2, _add(_add(_add(p12, p23), p34), p45)), -hint[0]):
        t1 = -a
        R1 = _rot(h1, t1)
        M = _mtm(R1, R06)  # rot2 rot3 rot4 rot5 rot6
        for t5 in _sp4(h2, h5, h6, _dot(h2, _mv(M, h6))):
            R5 = _rot(h5, t5)
            t6 = _sp1(h6, _mtv(M, h2), _mtv(R5, h2), hint[5])
            N = _mm(M, _tr(_mm(R5, _rot(h6, t6))))  # rot2 rot3 rot4
            total = _sp1(h2, x, _mv(N, x))  # t2 + s3 t3 + s4 t4
            g = _sub(_sub(_mtv(R1, e1), p12), _mv(N, p45))
            for t3 in _sp3(h3, p34, tuple(-v for v in p23), _math.sqrt(_dot(g, g))):
                t2 = _sp1(h2, _add(p23, _mv(_rot(h3, t3), p34)), g)
                out.append((t1, t2, t3, (total - t2 - s3 * t3) * s4, t5, t6))
    return out


def _ik_pose(t):
    """(R_tip, p_tip) of the chain at joint values t (relative to the reference; a
    prismatic joint slides along its axis)."""
    R = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))
    p = _IK_P[0]
    for k, h in enumerate(_IK_H):
        if _IK_SLIDE[k]:
            p = _add(p, _mv(R, (t[k] * h[0], t[k] * h[1], t[k] * h[2])))
        else:
            R = _mm(R, _rot(h, t[k]))
        p = _add(p, _mv(R, _IK_P[k + 1]))
    return _mm(R, _IK_R), p


def _wrap(x):
    r = _math.remainder(x, _TWO_PI)
    return _math.pi if r <= -_math.pi else r


def _in_limits(q):
    """q shifted by multiples of 2 pi into the joint limits, or None."""
    out = []
    for v, lo, hi, slide in zip(q, _IK_LO, _IK_HI, _IK_SLIDE, strict=True):
        if slide and not lo - 1e-12 <= v <= hi + 1e-12:
            return None
        if v > hi + 1e-12:
            v -= _TWO_PI * _math.ceil((v - hi - 1e-12) / _TWO_PI)
        if v < lo - 1e-12:
            v += _TWO_PI * _math.ceil((lo - 1e-12 - v) / _TWO_PI)
        if v > hi + 1e-12:
            return None
        out.append(v)
    return tuple(out)


def _check_pose(T):
    """T as (R, p) of floats, or one ValueError saying what is wrong."""
    a = _np.asarray(T, dtype=float)
    if a.shape != (4, 4):
        raise ValueError(f"T must be a 4x4 pose or an (N, 4, 4) batch, got shape {a.shape}")
    if not _np.isfinite(a).all():
        raise ValueError("T holds NaN or infinite values")
    m = a.tolist()
    R = (tuple(m[0][:3]), tuple(m[1][:3]), tuple(m[2][:3]))
    RtR = _mtm(R, R)
    off = max(abs(RtR[i][j] - (i == j)) for i in range(3) for j in range(3))
    if off > 1e-6 or _np.linalg.det(a[:3, :3]) <= 0.0 or m[3] != [0.0, 0.0, 0.0, 1.0]:
        raise ValueError(
            "T is not a pose: its upper-left 3x3 must be a rotation (orthonormal, det +1) and "
            "its last row 0 0 0 1"
        )
    return R, (m[0][3], m[1][3], m[2][3])


def _ik_one(R, p, q_near, limits, solve):
    """Every solution of one checked pose, as an (K, 6) array."""
    hint = (0.0,) * 6
    if q_near is not None:
        near = _np.asarray(q_near, dtype=float)
        if near.shape != (6,) or not _np.isfinite(near).all():
            raise ValueError(f"q_near must hold {NJ} finite joint values, got shape {near.shape}")
        hint = tuple(v - ref for v, ref in zip(near.tolist(), _IK_REF, strict=True))
    R06 = _mm(R, _tr(_IK_R))
    found = []
    for t in solve(R06, _sub(p, _mv(R06, _IK_P[6])), hint):
        Rk, pk = _ik_pose(t)
        err = max(
            abs(a - b) for ra, rb in zip(Rk, R, strict=True) for a, b in zip(ra, rb, strict=True)
        )
        if max(err, max(abs(a - b) for a, b in zip(pk, p, strict=True))) > _IK_TOL:
            continue
        q = tuple(
            v + ref if slide else _wrap(v + ref)
            for v, ref, slide in zip(t, _IK_REF, _IK_SLIDE, strict=True)
        )
        if limits:
            q = _in_limits(q)
            if q is None:
                continue
        if all(max(abs(a - b) for a, b in zip(q, other, strict=True)) > 1e-9 for other in found):
            found.append(q)
    out = _np.array(found, dtype=float).reshape(len(found), 6)
    if q_near is not None and len(found) > 1:
        out = out[_np.argsort(((out - near) ** 2).sum(axis=1), kind="stable")]
    return out


def _ik(T, q_near, limits, solve, kmax):
    """One pose: (K, 6); a batch (N, 4, 4): (solutions (N, kmax, 6) NaN-padded, counts);
    a batch's ``q_near`` is one configuration for all, or one per pose."""
    a = _np.asarray(T, dtype=float)
    if a.ndim == 3:
        n = a.shape[0]
        sols = _np.full((n, kmax, 6), _np.nan)
        counts = _np.zeros(n, dtype=_np.intp)
        near = None if q_near is None else _np.asarray(q_near, dtype=float)
        each = near is not None and near.ndim == 2 and near.shape[0] == n
        for i in range(n):
            one = _ik_one(*_check_pose(a[i]), near[i] if each else near, limits, solve)
            sols[i, : len(one)] = one
            counts[i] = len(one)
        return sols, counts
    return _ik_one(*_check_pose(a), q_near, limits, solve)


def _ik_motion(axis, point, angles):
    """(..., 4, 4) rotations by ``angles`` about the line through ``point`` along ``axis``."""
    t = _np.asarray(angles, dtype=float)
    k = _np.asarray(axis, dtype=float)
    c, s = _np.cos(t)[..., None, None], _np.sin(t)[..., None, None]
    K = _np.array(((0.0, -k[2], k[1]), (k[2], 0.0, -k[0]), (-k[1], k[0], 0.0)))
    R = _np.eye(3) + s * K + (1.0 - c) * (K @ K)
    out = _np.zeros((*t.shape, 4, 4))
    out[..., :3, :3] = R
    out[..., :3, 3] = point - R @ _np.asarray(point, dtype=float)
    out[..., 3, 3] = 1.0
    return out


def _ik_prepare(T, q_near, free):
    """(T, q_near, free values) in the solving chain's frame and order: each free joint's
    motion taken out of T (first joints from the left, last from the right), T inverted
    when the chain is solved reversed, q_near's solved joints in the solver's order."""
    a = _np.array(T, dtype=float)
    if a.ndim not in (2, 3) or a.shape[-2:] != (4, 4):
        raise ValueError(f"T must be a 4x4 pose or an (N, 4, 4) batch, got shape {a.shape}")
    f = None
    if _IK_FREE:
        names = ", ".join(JOINT_NAMES[j[0]] for j in _IK_FREE)
        if free is None:
            raise ValueError(f"ik needs free=: the values of the free joints {names}")
        f = _np.asarray(free, dtype=float)
        rows = f.ndim == 1 or (a.ndim == 3 and f.ndim == 2 and f.shape[0] == a.shape[0])
        if f.shape[-1:] != (len(_IK_FREE),) or not rows:
            raise ValueError(f"free must hold one value per free joint ({names}), shape {f.shape}")
        if not _np.isfinite(f).all():
            raise ValueError("free holds NaN or infinite values")
        if not _np.isfinite(a).all():
            raise ValueError("T holds NaN or infinite values")
        for k, (_, last, axis, point, ref) in enumerate(_IK_FREE):
            M = _ik_motion(axis, point, -(f[..., k] - ref))
            a = a @ M if last else M @ a
    if _IK_REVERSED:
        R = _np.swapaxes(a[..., :3, :3], -1, -2).copy()
        a[..., :3, 3] = -(R @ a[..., :3, 3, None])[..., 0]
        a[..., :3, :3] = R
    near = None
    if q_near is not None:
        near = _np.asarray(q_near, dtype=float)
        if near.shape[-1:] != (NJ,):
            raise ValueError(f"q_near must hold {NJ} finite joint values, got shape {near.shape}")
        near = _np.ascontiguousarray(near[..., list(_IK_ORDER)])
    return _np.ascontiguousarray(a), near, f


def _ik_place(result, f):
    """The solver's solutions (one pose, or (solutions, counts)) in ``q`` order, the free
    joints at their given values."""
    batch = isinstance(result, tuple)
    sols = result[0] if batch else result
    out = _np.full((*sols.shape[:-1], NJ), _np.nan)
    out[..., list(_IK_ORDER)] = sols
    for k, joint in enumerate(_IK_FREE):
        value = f[..., k] if f.ndim == 1 else f[..., k][:, None]
        out[..., joint[0]] = _np.where(_np.isnan(sols[..., 0]), _np.nan, value)
    return (out, result[1]) if batch else out
