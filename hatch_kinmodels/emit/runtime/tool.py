"""The seed-compatible pose API of generated modules: tool frames and output forms.

``kinmodel_<name>(q, tcp=None, out="x")`` computes ``(p, R, J)`` of the tip in
generated code, then these move it to a tool point ``tcp`` (a 3-vector offset, a 4x4,
a 7-vector position + quaternion w first, or a 6-vector position + roll-pitch-yaw, all
in the tip frame) and select the output form ``out``.
"""

import math as _math

import numpy as _np

# -- pasted into generated modules below this line --


def _rotation_rpy(roll, pitch, yaw):
    cr, sr = _math.cos(roll), _math.sin(roll)
    cp, sp = _math.cos(pitch), _math.sin(pitch)
    cy, sy = _math.cos(yaw), _math.sin(yaw)
    return _np.array(
        (
            (cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr),
            (sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr),
            (-sp, cp * sr, cp * cr),
        )
    )


def _rotation_quat(w, x, y, z):
    n = _math.sqrt(w * w + x * x + y * y + z * z)
    if not n > 0.0:
        raise ValueError("tcp quaternion must not be zero")
    w, x, y, z = w / n, x / n, y / n, z / n
    return _np.array(
        (
            (1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)),
            (2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)),
            (2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)),
        )
    )


def _tool(tcp):
    """(R_tip_tool, p_tip_tool) from a 3-vector, 4x4, 7-vector (p, quat w first) or 6-vector
    (p, roll-pitch-yaw)."""
    t = _np.asarray(tcp, dtype=float)
    if t.shape == (4, 4):
        return t[:3, :3], t[:3, 3]
    t = t.reshape(-1)
    if t.shape == (3,):
        return _np.eye(3), t
    if t.shape == (7,):
        return _rotation_quat(*t[3:].tolist()), t[:3]
    if t.shape == (6,):
        return _rotation_rpy(*t[3:].tolist()), t[:3]
    raise ValueError(
        f"tcp must be a 3-vector, a 4x4 matrix, a 7-vector or a 6-vector, got shape {t.shape}"
    )


def _with_tool(p, R, J, tcp):
    """Pose and Jacobian of the tool point ``tcp`` given in the tip frame."""
    Rt, pt = _tool(tcp)
    r = R @ pt
    Jv = J[:3] + _np.cross(J[3:].T, r).T
    return p + r, R @ Rt, _np.vstack((Jv, J[3:]))


def _quaternion(R):
    """Unit quaternion (w, x, y, z), w >= 0, of a rotation matrix."""
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = R.tolist()
    tr = r00 + r11 + r22
    if tr > 0.0:
        s = 2.0 * _math.sqrt(tr + 1.0)
        w, x, y, z = 0.25 * s, (r21 - r12) / s, (r02 - r20) / s, (r10 - r01) / s
    elif r00 > r11 and r00 > r22:
        s = 2.0 * _math.sqrt(1.0 + r00 - r11 - r22)
        w, x, y, z = (r21 - r12) / s, 0.25 * s, (r01 + r10) / s, (r02 + r20) / s
    elif r11 > r22:
        s = 2.0 * _math.sqrt(1.0 + r11 - r00 - r22)
        w, x, y, z = (r02 - r20) / s, (r01 + r10) / s, 0.25 * s, (r12 + r21) / s
    else:
        s = 2.0 * _math.sqrt(1.0 + r22 - r00 - r11)
        w, x, y, z = (r10 - r01) / s, (r02 + r20) / s, (r12 + r21) / s, 0.25 * s
    if w < 0.0:
        w, x, y, z = -w, -x, -y, -z
    return (w, x, y, z)


def _select(p, R, J, out):
    if out == "pR":
        return p, R, J
    if out == "x":
        return _np.array((*p.tolist(), *_quaternion(R))), J
    if out == "T":
        T = _np.eye(4)
        T[:3, :3] = R
        T[:3, 3] = p
        return T, J
    if out == "p":
        return p, J
    if out == "R":
        return R, J
    raise ValueError(f"out must be one of 'x', 'pR', 'T', 'p', 'R', got {out!r}")
