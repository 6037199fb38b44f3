"""Seed-compatible inspection and helper functions (robotblockset ``gen_models``).

Names, parameters and defaults are the seed's. The ``show_*`` functions are thin
wrappers that load a RobotModel and print ``inspect_text``'s views of it; the
sympy helpers are exact (nothing is rounded: only a cosine, sine or rotation entry
within 1e-12 of 0 or +-1 is taken as exact, as everywhere in this package).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..model import floats
from ..model.floats import matmul
from ..model.transforms import SNAP_TOL, cos_sin, matrix_to_rpy, rot_x, rot_y, rot_z
from ..model.views import format_joint_table, format_tree

if TYPE_CHECKING:  # pragma: no cover
    import sympy as sp

__all__ = [
    "dh_transform",
    "get_joint_chain",
    "infer_joint_type",
    "joint_transform",
    "replace_trig_expressions",
    "show_mjcf",
    "show_mjcf_tree",
    "show_urdf",
    "show_urdf_tree",
    "subsincos",
    "symbolic_origin_matrix",
]


# -- description inspection ------------------------------------------------------------
def _load(key: str, path: str | Path):
    from ..describe import get_format

    return get_format(key).load_file(path)


def show_urdf(urdf_path: str | Path) -> None:
    """Print the URDF joint table (index, type, name, parent, child)."""
    print(format_joint_table(_load("urdf", urdf_path)))


def show_urdf_tree(
    urdf_path: str | Path, start_link: str | None = None, max_depth: int | None = None
) -> None:
    """Print the URDF link tree with the joints between, from ``start_link`` (default:
    the root link) down ``max_depth`` levels (default: all)."""
    print(format_tree(_load("urdf", urdf_path), start_link, max_depth))


def show_mjcf(xml_path: str | Path) -> None:
    """Print the MJCF joint table (index, type, name, parent, child) as compiled by MuJoCo."""
    print(format_joint_table(_load("mjcf", xml_path)))


def show_mjcf_tree(
    xml_path: str | Path, start_body: str | None = None, max_depth: int | None = None
) -> None:
    """Print the MJCF body tree with the joints between, from ``start_body`` (default:
    the world body) down ``max_depth`` levels (default: all)."""
    print(format_tree(_load("mjcf", xml_path), start_body, max_depth))


# -- sympy helpers -------------------------------------------------------------------------
def dh_transform(a: Any, alpha: Any, d: Any, theta: Any) -> sp.Matrix:
    """Standard DH transform ``Rz(theta) Tz(d) Tx(a) Rx(alpha)`` as a sympy 4x4 matrix."""
    import sympy as sp

    a, alpha, d, theta = (sp.sympify(v) for v in (a, alpha, d, theta))
    ct, st, ca, sa = sp.cos(theta), sp.sin(theta), sp.cos(alpha), sp.sin(alpha)
    return sp.Matrix(
        [
            [ct, -st * ca, st * sa, a * ct],
            [st, ct * ca, -ct * sa, a * st],
            [0, sa, ca, d],
            [0, 0, 0, 1],
        ]
    )


def subsincos(s: str, n: int) -> str:
    """In ``s``, ``cos(qi)``, ``sin(qi)``, ``cos(alphai)``, ``sin(alphai)`` for i in
    0..n-1 become ``ci``, ``si``, ``cai``, ``sai``."""
    for i in range(n):
        s = s.replace(f"cos(q{i})", f"c{i}").replace(f"sin(q{i})", f"s{i}")
        s = s.replace(f"cos(alpha{i})", f"ca{i}").replace(f"sin(alpha{i})", f"sa{i}")
    return s


def replace_trig_expressions(expr_str: str, nq: int, na: int) -> str:
    """``cos(qi)``, ``sin(qi)`` for i in 1..nq become ``ci``, ``si``; ``cos(ai)``,
    ``sin(ai)`` for i in 1..na become ``cai``, ``sai``."""
    for i in range(1, nq + 1):
        expr_str = expr_str.replace(f"cos(q{i})", f"c{i}").replace(f"sin(q{i})", f"s{i}")
    for i in range(1, na + 1):
        expr_str = expr_str.replace(f"cos(a{i})", f"ca{i}").replace(f"sin(a{i})", f"sa{i}")
    return expr_str


def _rpy_candidates(r: np.ndarray) -> list[tuple[float, float, float]]:
    """Roll-pitch-yaw decompositions of ``r`` that fail in different places."""
    hyx = floats.norm((r[0, 0], r[1, 0]))
    pitch = floats.atan2(-r[2, 0], hyx)
    yaw = floats.atan2(r[1, 0], r[0, 0]) if hyx > 0 else 0.0
    rest = matmul(matmul(rot_y(pitch).T, rot_z(yaw).T), r)  # yaw first, roll from what is left
    out = [(floats.atan2(rest[2, 1], rest[1, 1]), pitch, yaw)]
    pitch2 = floats.atan2(-r[2, 0], floats.norm((r[2, 1], r[2, 2])))
    roll2 = floats.atan2(r[2, 1], r[2, 2]) if floats.norm((r[2, 1], r[2, 2])) > 0 else 0.0
    rest = matmul(matmul(r, rot_x(roll2).T), rot_y(pitch2).T)  # roll first, yaw from what is left
    out.append((roll2, pitch2, floats.atan2(rest[1, 0], rest[0, 0])))
    out.append(matrix_to_rpy(r))
    return out


def _snapped_rpy_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """``Rz(yaw) Ry(pitch) Rx(roll)`` as the loaders build it (cos/sin snapped)."""
    return matmul(matmul(rot_z(yaw), rot_y(pitch)), rot_x(roll))


def _best_rpy(r: np.ndarray) -> tuple[tuple[float, float, float], bool]:
    """The roll-pitch-yaw and rule (snapped cos/sin or plain) that rebuild ``r`` best:
    several decompositions, as each loses digits somewhere near gimbal lock."""
    best = None
    for rpy in _rpy_candidates(r):
        for snap, build in ((True, _snapped_rpy_matrix), (False, _plain_rpy_matrix)):
            error = float(np.max(np.abs(build(*rpy) - r)))
            if best is None or error < best[0]:
                best = (error, rpy, snap)
    assert best is not None
    return best[1], best[2]


def _plain_rpy_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """``Rz(yaw) Ry(pitch) Rx(roll)`` with unsnapped cosines and sines."""
    cr, sr, cp, sp_, cy, sy = (f(a) for a in (roll, pitch, yaw) for f in (floats.cos, floats.sin))
    rx = np.array([[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]])
    ry = np.array([[cp, 0.0, sp_], [0.0, 1.0, 0.0], [-sp_, 0.0, cp]])
    rz = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
    return matmul(matmul(rz, ry), rx)


def symbolic_origin_matrix(
    origin_np: np.ndarray,
    pos_prefix: str = "p",
    pos_index: int = 0,
    angle_prefix: str = "a",
    angle_index: int = 0,
) -> tuple[sp.Matrix, list[tuple[sp.Symbol, float]], int, list[tuple[sp.Symbol, float]], int]:
    """A symbolic 4x4 ``Tr(p) Rz(yaw) Ry(pitch) Rx(roll)`` for the numeric ``origin_np``.

    Every non-zero translation entry becomes a symbol ``<pos_prefix><k>`` and every
    roll/pitch/yaw angle that is not a multiple of pi/2 a symbol ``<angle_prefix><k>``
    (numbered from ``pos_index`` / ``angle_index``; the returned indices are the next
    free ones). Nothing is rounded: as in ``transforms.rot_*`` (and so in every origin
    the loaders build), only a cosine or sine within 1e-12 of 0/+-1 is that integer, and
    not even that when ``origin_np`` was built otherwise. Substituting the returned
    values gives ``origin_np`` back to rounding error (1e-15).
    """
    import sympy as sp

    t = np.asarray(origin_np, dtype=float)
    if t.shape != (4, 4) or not np.all(np.isfinite(t)):
        raise ValueError(f"origin_np must be a finite 4x4 matrix, got shape {t.shape}")
    pos_vars: list[tuple[sp.Symbol, float]] = []
    position = []
    for value in t[:3, 3]:
        if value == 0.0:
            position.append(sp.Integer(0))
        else:
            sym = sp.Symbol(f"{pos_prefix}{pos_index}", real=True)
            pos_index += 1
            pos_vars.append((sym, float(value)))
            position.append(sym)
    # As in transforms.rot_*, a cosine or sine within SNAP_TOL of 0/+-1 is that integer,
    # unless origin_np was not built that way and plain trigonometry rebuilds it better.
    (roll, pitch, yaw), use_snap = _best_rpy(t[:3, :3])
    angle_vars: list[tuple[sp.Symbol, float]] = []
    cs = []
    for angle in (roll, pitch, yaw):
        c, s = cos_sin(angle) if use_snap else (floats.cos(angle), floats.sin(angle))
        exact_c, exact_s = c in (0.0, 1.0, -1.0), s in (0.0, 1.0, -1.0)
        if exact_c and exact_s:
            cs.append((sp.Integer(int(c)), sp.Integer(int(s))))
            continue
        sym = sp.Symbol(f"{angle_prefix}{angle_index}", real=True)
        angle_index += 1
        angle_vars.append((sym, float(angle)))
        cs.append(
            (
                sp.Integer(int(c)) if exact_c else sp.cos(sym),
                sp.Integer(int(s)) if exact_s else sp.sin(sym),
            )
        )
    (cr, sr), (cp, sp_), (cy, sy) = cs
    rx = sp.Matrix([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = sp.Matrix([[cp, 0, sp_], [0, 1, 0], [-sp_, 0, cp]])
    rz = sp.Matrix([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    rot = rz * ry * rx
    t_sym = sp.eye(4)
    t_sym[:3, :3] = rot
    t_sym[:3, 3] = sp.Matrix(position)
    return t_sym, pos_vars, pos_index, angle_vars, angle_index


_JOINT_TYPES = ("Rx", "Ry", "Rz", "-Rx", "-Ry", "-Rz", "R", "-R")
_JOINT_TYPES += ("Px", "Py", "Pz", "-Px", "-Py", "-Pz", "P", "-P", "F")


def joint_transform(joint_type: str, q: Any) -> sp.Matrix:
    """The 4x4 sympy transform of a joint rotating about / sliding along a principal
    axis by ``q``: ``Rx Ry Rz -Rx -Ry -Rz R -R Px Py Pz -Px -Py -Pz P -P F`` (``R``/``P``
    mean z, a leading ``-`` the negative axis, ``F`` fixed); ValueError otherwise."""
    import sympy as sp

    if joint_type not in _JOINT_TYPES:
        raise ValueError(
            f"unknown joint type {joint_type!r}; valid types are: {', '.join(_JOINT_TYPES)}"
        )
    if joint_type == "F":
        return sp.eye(4)
    q = sp.sympify(q)
    sign = -1 if joint_type.startswith("-") else 1
    kind = joint_type.lstrip("-")
    axis = kind[1:] or "z"
    v = sign * q
    t = sp.eye(4)
    if kind[0] == "P":
        t["xyz".index(axis), 3] = v
        return t
    c, s = sp.cos(v), sp.sin(v)
    rot = {
        "x": sp.Matrix([[1, 0, 0], [0, c, -s], [0, s, c]]),
        "y": sp.Matrix([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
        "z": sp.Matrix([[c, -s, 0], [s, c, 0], [0, 0, 1]]),
    }[axis]
    t[:3, :3] = rot
    return t


def get_joint_chain(robot: Any, start_link: str, end_link: str) -> list[str]:
    """Joint names from ``start_link`` down to ``end_link`` of a yourdfpy URDF, fixed
    joints included; ValueError when either link is unknown or end is not below start.

    Needs yourdfpy (``pip install "hatch-kinmodels[yourdfpy]"``); ImportError saying so
    when it is not installed."""
    from ..describe.urdf import import_yourdfpy

    import_yourdfpy("get_joint_chain")
    joints = list(robot.robot.joints)
    links = {link.name for link in robot.robot.links}
    for name in (start_link, end_link):
        if name not in links:
            raise ValueError(f"link {name!r} is not in the URDF; links are: {sorted(links)}")
    parent_joint = {joint.child: joint for joint in joints}
    path: list[str] = []
    current = end_link
    seen = {current}
    while current != start_link:
        joint = parent_joint.get(current)
        if joint is None or joint.parent in seen:
            raise ValueError(
                f"no kinematic chain from {start_link!r} to {end_link!r}: "
                f"{end_link!r} is not below {start_link!r}"
            )
        path.append(joint.name)
        current = joint.parent
        seen.add(current)
    return path[::-1]


def infer_joint_type(joint_type: str, axis: np.ndarray) -> str:
    """The symbolic type (``Rx``, ``-Pz``, ``F``, ...) of a URDF joint type and axis.

    Revolute and continuous give ``R<axis>``, prismatic ``P<axis>``, fixed ``F``. The
    axis must be a principal direction (normalised, within 1e-12 per entry); any other
    raises ValueError, as does an unknown joint type (``load_urdf`` handles any axis).
    """
    kinds = {"revolute": "R", "continuous": "R", "prismatic": "P", "fixed": "F"}
    if joint_type not in kinds:
        raise ValueError(f"unknown joint type {joint_type!r}; valid types are: {', '.join(kinds)}")
    if joint_type == "fixed":
        return "F"
    a = np.asarray(axis, dtype=float).reshape(-1)
    norm = floats.norm(a) if a.shape == (3,) and np.all(np.isfinite(a)) else 0.0
    if norm == 0.0:
        raise ValueError(f"axis {axis!r} is not a 3-vector with a direction")
    u = a / norm
    for k, name in enumerate("xyz"):
        for sign, prefix in ((1.0, ""), (-1.0, "-")):
            target = np.zeros(3)
            target[k] = sign
            if np.max(np.abs(u - target)) <= SNAP_TOL:
                return f"{prefix}{kinds[joint_type]}{name}"
    raise ValueError(
        f"axis {tuple(float(v) for v in a)} is not a principal axis (+-x, +-y, +-z); "
        "the general loaders (load_urdf, load_mjcf) handle any axis"
    )
