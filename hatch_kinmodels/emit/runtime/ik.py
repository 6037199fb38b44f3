"""Analytic inverse kinematics of 6R chains: the runtime of a generated ``ik``.

A generated module holds its chain in the product-of-exponentials form at q = reference
(``_IK_H``: the six unit axes in the base frame, ``_IK_P``: the offsets between chosen
points on them, first from the base origin, last to the tip; ``_IK_R``: the tip's
rotation) and its class's solver, printed at build time as straight-line code with these
constants folded in (``_ik_solve``: ``routines/ik.py`` records it, ``emit/ik.py`` prints
it). The solver calls these helpers, which find the up to two roots of a subproblem as
(angle, cosine, sine), so that no sine or cosine is taken per branch:

- ``_ik_trig``: every t with a cos t + b sin t = c (SP3 and SP4), ``_ik_arc`` the same
  with a, b constant (their radius and angle folded in);
- ``_ik_cone``: the heights z of SP2's two cones' meeting points (``_ik_halfcone``: the
  first, and whether there is a second: a wrist whose second solution is its first
  flipped);
- ``_ik_slide``: the slides of the Stanford arm's joint 3 (a quadratic).

Every candidate is checked against the forward kinematics of the same constants (the
pose it gives must match to ``_IK_TOL``), so no wrong solution leaves; a family of
solutions (wrist axes aligned, the wrist centre on the first axis) gives the free joint
``q_near``'s value (0 from its reference without it). Pure Python floats per pose, no
NumPy call per branch. ``_ik_prepare`` and ``_ik_place`` serve a module with held joints
(``[ik] free``: the motion of a first or last joint taken out of T; a held joint in the
middle passes its cosine and sine in T's last row, which the solver reads) or a chain
solved from the tip (T inverted, the solver's joints in reverse order), for both backends.
"""

import itertools as _itertools
import math as _math

import numpy as _np

NJ = 6  # defined by the generated module
JOINT_NAMES = ()  # defined by the generated module
_IK_REF = ()  # defined by the generated module
_IK_N = 6  # the number of solved joints (3: position only): defined by the generated module
_IK_ORDER = _IK_FREE = ()  # defined by a generated module with free joints or reversed
_IK_REVERSED = False
_IK_PIVOT = False  # a held joint in the middle: defined by the generated module


def _ik_solve(T, hint, limits):  # defined by the generated module
    return []


# -- pasted into generated modules below this line --

_IK_TOL = 1e-9
"""A candidate is kept when its pose differs from T by at most this (m, and rotation)."""
_IK_EPS = 1e-10
"""Slack of a subproblem's existence test (|cos| <= 1 + eps) and of the family test."""
_TWO_PI = 2.0 * _math.pi
_PI = _math.pi
_sqrt, _atan2, _acos, _cos, _sin = _math.sqrt, _math.atan2, _math.acos, _math.cos, _math.sin
_remainder, _ceil = _math.remainder, _math.ceil
_chain = _itertools.chain.from_iterable


def _ik_arc(ratio, phi, ca, sa):
    """Every (t, cos t, sin t) with cos(t - phi) = ratio (cos phi = ca, sin phi = sa); a
    double root within rounding (|ratio| within 1e-14 of 1) is one root."""
    if ratio > 1.0 + _IK_EPS or ratio < -1.0 - _IK_EPS:
        return ()
    if ratio >= 1.0 - 1e-14:
        return ((phi, ca, sa),)
    if ratio <= -1.0 + 1e-14:
        return ((phi + _PI, -ca, -sa),)
    delta = _acos(ratio)
    sd = _sqrt((1.0 - ratio) * (1.0 + ratio))
    return (
        (phi + delta, ca * ratio - sa * sd, sa * ratio + ca * sd),
        (phi - delta, ca * ratio + sa * sd, sa * ratio - ca * sd),
    )


def _ik_trig(a, b, c, free):
    """Every (t, cos t, sin t) with a cos t + b sin t = c (``free`` for a family:
    a = b = c = 0)."""
    r = _sqrt(a * a + b * b)
    if r <= _IK_EPS:
        return ((free, _cos(free), _sin(free)),) if abs(c) <= _IK_EPS else ()
    return _ik_arc(c / r, _atan2(b, a), a / r, b / r)


def _ik_halfarc(ratio, phi, ca, sa):
    """``_ik_arc``'s first root, with 1.0 when there is a second (else 0.0)."""
    roots = _ik_arc(ratio, phi, ca, sa)
    return ((*roots[0], float(len(roots) - 1)),) if roots else ()


def _ik_halftrig(a, b, c, free):
    """``_ik_trig``'s first root, with 1.0 when there is a second (else 0.0)."""
    roots = _ik_trig(a, b, c, free)
    return ((*roots[0], float(len(roots) - 1)),) if roots else ()


def _ik_cone(gap, size, nn):
    """SP2's heights z (gap = z^2 nn): none, one (tangent cones) or two."""
    if gap < -_IK_EPS * (1.0 + size):
        return ()
    if gap <= 1e-14 * size:
        return (0.0,)
    z = _sqrt(gap / nn)
    return (z, -z)


def _ik_halfcone(gap, size, nn):
    """SP2's first height z and whether there is a second (-z): as ``_ik_cone``."""
    if gap < -_IK_EPS * (1.0 + size):
        return ()
    if gap <= 1e-14 * size:
        return ((0.0, 0.0),)
    return ((_sqrt(gap / nn), 1.0),)


def _ik_slide(b, c, scale):
    """Every d with d^2 + 2 b d + c = 0 (one for a double root within rounding)."""
    disc = b * b - c
    if disc < -_IK_EPS * (1.0 + scale):
        return ()
    root = _sqrt(disc if disc > 0.0 else 0.0)
    if root > 1e-14 * (1.0 + abs(b)):
        return (-b + root, -b - root)
    return (-b,)


def _check_pose(T):
    """T as rows of floats, or one ValueError saying what is wrong."""
    a = _np.asarray(T, dtype=float)
    if a.shape != (4, 4):
        raise ValueError(f"T must be a 4x4 pose or an (N, 4, 4) batch, got shape {a.shape}")
    m = a.tolist()
    (a0, a1, a2, x), (b0, b1, b2, y), (c0, c1, c2, z), last = m
    total = a0 + a1 + a2 + x + b0 + b1 + b2 + y + c0 + c1 + c2 + z + sum(last)
    if total - total != 0.0 and not _np.isfinite(a).all():
        raise ValueError("T holds NaN or infinite values")
    # each entry of T^T T - I within 1e-6 (a test per entry: no abs() or max() calls)
    det = a0 * (b1 * c2 - b2 * c1) - a1 * (b0 * c2 - b2 * c0) + a2 * (b0 * c1 - b1 * c0)
    if not (
        -1e-6 <= a0 * a0 + b0 * b0 + c0 * c0 - 1.0 <= 1e-6
        and -1e-6 <= a1 * a1 + b1 * b1 + c1 * c1 - 1.0 <= 1e-6
        and -1e-6 <= a2 * a2 + b2 * b2 + c2 * c2 - 1.0 <= 1e-6
        and -1e-6 <= a0 * a1 + b0 * b1 + c0 * c1 <= 1e-6
        and -1e-6 <= a0 * a2 + b0 * b2 + c0 * c2 <= 1e-6
        and -1e-6 <= a1 * a2 + b1 * b2 + c1 * c2 <= 1e-6
        and det > 0.0
        and last[2:] == [0.0, 1.0]
        and (_IK_PIVOT or last[:2] == [0.0, 0.0])
    ):
        raise ValueError(
            "T is not a pose: its upper-left 3x3 must be a rotation (orthonormal, det +1) and "
            "its last row 0 0 0 1"
        )
    return m


def _ik_one(m, q_near, limits, solve):
    """Every solution of one checked pose (rows ``m``), as an (K, _IK_N) array."""
    hint = (0.0,) * _IK_N
    if q_near is not None:
        near = _np.asarray(q_near, dtype=float)
        if near.shape != (_IK_N,) or not _np.isfinite(near).all():
            raise ValueError(f"q_near must hold {NJ} finite joint values, got shape {near.shape}")
        hint = tuple(v - ref for v, ref in zip(near.tolist(), _IK_REF, strict=True))
    found = solve(m, hint, limits)
    if not found:
        return _np.empty((0, _IK_N))
    out = _np.fromiter(_chain(found), float, len(found) * _IK_N).reshape(len(found), _IK_N)
    if q_near is not None and len(found) > 1:
        out = out[_np.argsort(((out - near) ** 2).sum(axis=1), kind="stable")]
    return out


def _ik(T, q_near, limits, solve, kmax):
    """One pose: (K, _IK_N); a batch (N, 4, 4): (solutions (N, kmax, _IK_N) NaN-padded, counts);
    a batch's ``q_near`` is one configuration for all, or one per pose."""
    a = _np.asarray(T, dtype=float)
    if a.ndim == 3:
        n = a.shape[0]
        sols = _np.full((n, kmax, _IK_N), _np.nan)
        counts = _np.zeros(n, dtype=_np.intp)
        near = None if q_near is None else _np.asarray(q_near, dtype=float)
        each = near is not None and near.ndim == 2 and near.shape[0] == n
        for i in range(n):
            one = _ik_one(_check_pose(a[i]), near[i] if each else near, limits, solve)
            sols[i, : len(one)] = one
            counts[i] = len(one)
        return sols, counts
    return _ik_one(_check_pose(a), q_near, limits, solve)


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
        if _IK_PIVOT and not (a[..., 3, :] == (0.0, 0.0, 0.0, 1.0)).all():
            raise ValueError("T is not a pose: its last row must be 0 0 0 1")
        for k, (_, last, axis, point, ref) in enumerate(_IK_FREE):
            if last is not None:
                M = _ik_motion(axis, point, -(f[..., k] - ref))
                a = a @ M if last else M @ a
    if _IK_REVERSED:
        R = _np.swapaxes(a[..., :3, :3], -1, -2).copy()
        a[..., :3, 3] = -(R @ a[..., :3, 3, None])[..., 0]
        a[..., :3, :3] = R
    for k, (_, last, _, _, ref) in enumerate(_IK_FREE):
        if last is None:  # the held middle joint: its cosine and sine in T's last row
            a[..., 3, 0], a[..., 3, 1] = _np.cos(f[..., k] - ref), _np.sin(f[..., k] - ref)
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
