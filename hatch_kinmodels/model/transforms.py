"""Numeric rigid transforms (numpy), shared by the loaders and the robot model.

Conventions: 4x4 homogeneous matrices, row-major nested tuples in the model
(hashable, frozen), numpy arrays while computing. Quaternions are (w, x, y, z).
Roll-pitch-yaw follows URDF: R = Rz(yaw) @ Ry(pitch) @ Rx(roll).

Products, norms and trigonometric functions go through :mod:`.floats`, so the same
description gives the same bits on every machine (never NumPy's BLAS ``@``).

Only a cosine or sine within ``SNAP_TOL`` of 0 or +-1 is replaced by the exact
integer; every other number is kept exactly as computed in double precision.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from . import floats

SNAP_TOL = 1e-12
"""A cos/sin (or rotation entry) this close to 0, 1 or -1 becomes exactly that."""

Matrix4 = tuple[tuple[float, float, float, float], ...]
Vector3 = tuple[float, float, float]


def snap(value: float) -> float:
    """Return 0.0, 1.0 or -1.0 when ``value`` is within SNAP_TOL of it, else ``value``."""
    for exact in (0.0, 1.0, -1.0):
        if abs(value - exact) <= SNAP_TOL:
            return exact
    return float(value)


def cos_sin(angle: float) -> tuple[float, float]:
    """Cosine and sine of ``angle``, each snapped to an exact 0/+-1 when within SNAP_TOL."""
    return snap(floats.cos(angle)), snap(floats.sin(angle))


def rot_x(angle: float) -> np.ndarray:
    c, s = cos_sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(angle: float) -> np.ndarray:
    c, s = cos_sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(angle: float) -> np.ndarray:
    c, s = cos_sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rpy_to_matrix(rpy: Sequence[float]) -> np.ndarray:
    """URDF roll-pitch-yaw (fixed axes x, y, z) to a rotation matrix."""
    roll, pitch, yaw = (float(v) for v in rpy)
    return floats.matmul(floats.matmul(rot_z(yaw), rot_y(pitch)), rot_x(roll))


def matrix_to_rpy(rotation: np.ndarray) -> tuple[float, float, float]:
    """Inverse of :func:`rpy_to_matrix` (pitch in [-pi/2, pi/2])."""
    r = np.asarray(rotation, dtype=float)
    pitch = floats.atan2(-r[2, 0], floats.norm((r[0, 0], r[1, 0])))
    if abs(floats.cos(pitch)) < 1e-12:
        roll = 0.0
        yaw = floats.atan2(-r[0, 1], r[1, 1])
    else:
        roll = floats.atan2(r[2, 1], r[2, 2])
        yaw = floats.atan2(r[1, 0], r[0, 0])
    return roll, pitch, yaw


def quat_to_matrix(quat: Sequence[float]) -> np.ndarray:
    """Unit quaternion (w, x, y, z) to a rotation matrix; entries near 0/+-1 snapped."""
    w, x, y, z = (float(v) for v in quat)
    n = math.sqrt(w * w + x * x + y * y + z * z)
    if n == 0.0 or not math.isfinite(n):
        raise ValueError(f"quaternion {tuple(quat)} has no direction")
    w, x, y, z = w / n, x / n, y / n, z / n
    r = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )
    return np.vectorize(snap)(r)


def matrix_to_quat(rotation: np.ndarray) -> tuple[float, float, float, float]:
    """Rotation matrix to a unit quaternion (w, x, y, z) with w >= 0."""
    r = np.asarray(rotation, dtype=float)
    tr = r[0, 0] + r[1, 1] + r[2, 2]
    if tr > 0:
        s = 2.0 * math.sqrt(tr + 1.0)
        w, x, y, z = (
            0.25 * s,
            (r[2, 1] - r[1, 2]) / s,
            (r[0, 2] - r[2, 0]) / s,
            (r[1, 0] - r[0, 1]) / s,
        )
    elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2])
        w, x, y, z = (
            (r[2, 1] - r[1, 2]) / s,
            0.25 * s,
            (r[0, 1] + r[1, 0]) / s,
            (r[0, 2] + r[2, 0]) / s,
        )
    elif r[1, 1] > r[2, 2]:
        s = 2.0 * math.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2])
        w, x, y, z = (
            (r[0, 2] - r[2, 0]) / s,
            (r[0, 1] + r[1, 0]) / s,
            0.25 * s,
            (r[1, 2] + r[2, 1]) / s,
        )
    else:
        s = 2.0 * math.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1])
        w, x, y, z = (
            (r[1, 0] - r[0, 1]) / s,
            (r[0, 2] + r[2, 0]) / s,
            (r[1, 2] + r[2, 1]) / s,
            0.25 * s,
        )
    if w < 0:
        w, x, y, z = -w, -x, -y, -z
    return w, x, y, z


def axis_angle_matrix(axis: Sequence[float], angle: float) -> np.ndarray:
    """Rotation by ``angle`` about the unit ``axis`` (Rodrigues)."""
    k = np.asarray(axis, dtype=float)
    c, s = floats.cos(angle), floats.sin(angle)
    kx = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return c * np.eye(3) + s * kx + (1.0 - c) * np.outer(k, k)


def rotate_inertia(rotation: np.ndarray, inertia: np.ndarray | Sequence) -> np.ndarray:
    """``R I R^T``, each entry exact and rounded once: an inertia in a frame rotated by ``R``."""
    rotated = floats.sandwich(rotation, inertia)
    return 0.5 * (rotated + rotated.T)


def make_transform(
    rotation: np.ndarray | None = None, position: Sequence[float] | None = None
) -> np.ndarray:
    """A 4x4 homogeneous matrix from a 3x3 rotation and a 3-vector position."""
    t = np.eye(4)
    if rotation is not None:
        t[:3, :3] = rotation
    if position is not None:
        t[:3, 3] = np.asarray(position, dtype=float)
    return t


def translation(position: Sequence[float]) -> np.ndarray:
    return make_transform(position=position)


def invert(transform: np.ndarray) -> np.ndarray:
    """Inverse of a rigid 4x4 transform."""
    t = np.asarray(transform, dtype=float)
    r = t[:3, :3]
    return make_transform(r.T, -floats.matmul(r.T, t[:3, 3]))


def as_matrix4(transform: np.ndarray | Sequence[Sequence[float]]) -> Matrix4:
    """A 4x4 array as the model's frozen nested tuple of Python floats."""
    a = np.asarray(transform, dtype=float)
    if a.shape != (4, 4):
        raise ValueError(f"expected a 4x4 transform, got shape {a.shape}")
    return tuple(tuple(float(v) for v in row) for row in a)  # type: ignore[return-value]


def as_vector3(values: Sequence[float]) -> Vector3:
    a = np.asarray(values, dtype=float).reshape(-1)
    if a.shape != (3,):
        raise ValueError(f"expected 3 numbers, got {a.shape[0]}")
    return (float(a[0]), float(a[1]), float(a[2]))


IDENTITY4: Matrix4 = as_matrix4(np.eye(4))


@dataclass(frozen=True)
class Frame:
    """A fixed frame as specs write it: translation ``xyz``, then URDF roll-pitch-yaw ``rpy``."""

    xyz: Vector3 = (0.0, 0.0, 0.0)
    rpy: Vector3 = (0.0, 0.0, 0.0)

    def matrix(self) -> Matrix4:
        """The 4x4 homogeneous matrix ``Tr(xyz) Rz(yaw) Ry(pitch) Rx(roll)``."""
        return as_matrix4(make_transform(rpy_to_matrix(self.rpy), self.xyz))

    def canonical(self) -> dict[str, list[float]]:
        return {"xyz": list(self.xyz), "rpy": list(self.rpy)}


def is_rigid(matrix: Sequence[Sequence[float]], tol: float = 1e-9) -> bool:
    """True for a 4x4 rigid transform: orthonormal rotation (det +1) and last row 0 0 0 1."""
    t = np.asarray(matrix, dtype=float)
    if t.shape != (4, 4) or not np.all(np.isfinite(t)):
        return False
    rot = t[:3, :3]
    return bool(
        np.allclose(floats.matmul(rot.T, rot), np.eye(3), rtol=0, atol=tol)
        and floats.det3(rot) > 0
        and np.array_equal(t[3], [0.0, 0.0, 0.0, 1.0])
    )
