"""Denavit-Hartenberg tables: the one reader of a table, and its RobotModel.

A table comes from a spec's ``[dh]`` table, a TOML file of its own (``dh = "x.toml"``)
or the seed's ``gen_kinmodel_dh(robot)`` dict; all three go through
:func:`read_dh_table`, so the same rules and messages apply everywhere.

Row ``i`` (1-based) of a table describes joint ``i`` and DH frame ``i`` (link ``link<i>``):

- standard:  ``T_{i-1,i} = Rz(theta_i + q_i) Tz(d_i) Tx(a_i) Rx(alpha_i)``
- modified:  ``T_{i-1,i} = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i + q_i) Tz(d_i)``, where row
  ``i`` holds ``a_{i-1}, alpha_{i-1}, d_i, theta_i`` (Craig's table layout);

a prismatic joint (``P``) adds ``q_i`` to ``d_i`` instead of ``theta_i``. The model is

    base --base_fixed--> link0 --joint1--> ... --joint<n>--> link<n> --tool_fixed--> tool

with ``base`` and ``tool`` the optional fixed transforms (identity by default). In the
standard convention the joint moves first, so joint ``i`` ends in a massless link
``link<i-1>/joint<i>`` (``Rz(theta_i) Tz(d_i)`` then the motion) and a fixed joint
``joint<i>_a_alpha`` (``Tx(a_i) Rx(alpha_i)``) leads to ``link<i>``. Masses, centres
of mass and inertias (about the centre of mass) are those of ``link1..link<n>``, each in
its DH frame ``i``.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np

from ..errors import SpecError
from ..model import Frame, Joint, Link, RobotModel
from ..model.floats import matmul
from ..model.transforms import Matrix4, Vector3, as_matrix4, make_transform, rot_x, rot_z
from ..options import (
    Where,
    as_list,
    check_keys,
    describe_type,
    is_array,
    number,
    read_numbers,
    read_string,
    read_toml,
    read_transform,
)
from .base import Description, DescriptionFormat, Reference

CONVENTIONS: tuple[str, ...] = ("standard", "modified")
JOINT_LETTERS: dict[str, str] = {"R": "revolute", "P": "prismatic"}
DH_KEYS: tuple[str, ...] = (
    "convention",
    "joints",
    "a",
    "alpha",
    "d",
    "theta",
    "base",
    "tool",
    "masses",
    "coms",
    "inertias",
)


@dataclass(frozen=True)
class DHTable:
    """A validated DH table (lengths in metres, angles in radians); see the module docstring.

    ``joints`` holds one letter per joint, ``R`` (revolute: theta is the variable) or
    ``P`` (prismatic: d is the variable). ``base`` and ``tool`` are fixed frames before
    the first and after the last joint, as given (``{xyz, rpy}`` or a 4x4 matrix).
    ``masses``/``coms`` (com in DH frame i) and ``inertias`` (``[ixx, iyy, izz, ixy,
    ixz, iyz]`` about the com, in DH frame i) belong to ``link1..link<n>``.
    Made by :func:`read_dh_table`.
    """

    a: tuple[float, ...]
    alpha: tuple[float, ...]
    d: tuple[float, ...]
    theta: tuple[float, ...]
    joints: str
    convention: Literal["standard", "modified"] = "standard"
    base: Frame | Matrix4 | None = None
    tool: Frame | Matrix4 | None = None
    masses: tuple[float, ...] | None = None
    coms: tuple[Vector3, ...] | None = None
    inertias: tuple[tuple[float, float, float, float, float, float], ...] | None = None

    @property
    def has_masses(self) -> bool:
        return self.masses is not None and any(m > 0 for m in self.masses)

    def canonical(self) -> dict[str, Any]:
        """A JSON-able dict of the table (what decides the model)."""
        out: dict[str, Any] = {
            "a": list(self.a),
            "alpha": list(self.alpha),
            "convention": self.convention,
            "d": list(self.d),
            "joints": self.joints,
            "theta": list(self.theta),
        }
        for key in ("base", "tool"):
            frame = getattr(self, key)
            if frame is not None:
                out[key] = _canonical_frame(frame)
        if self.masses is not None:
            out["masses"] = list(self.masses)
        if self.coms is not None:
            out["coms"] = [list(c) for c in self.coms]
        if self.inertias is not None:
            out["inertias"] = [list(i) for i in self.inertias]
        return out

    def sha256(self) -> str:
        """The sha256 of the canonical table: the description's hash when it is inline."""
        text = json.dumps(self.canonical(), sort_keys=True)
        return hashlib.sha256(text.encode()).hexdigest()


def _canonical_frame(frame: Frame | Matrix4) -> Any:
    return frame.canonical() if isinstance(frame, Frame) else [list(row) for row in frame]


def frame_matrix(frame: Frame | Matrix4 | None) -> np.ndarray:
    """The 4x4 matrix of a table's ``base`` or ``tool`` (identity for None)."""
    if frame is None:
        return np.eye(4)
    return np.array(frame.matrix() if isinstance(frame, Frame) else frame, dtype=float)


# -- the one reader ------------------------------------------------------------------


def read_dh_table(table: Mapping[str, Any], where: Where) -> DHTable:
    """Validate a DH table (a TOML table or the seed's dict, without ``nj``/``name``).

    ``where`` names the table in messages. Accepted: columns as arrays of finite numbers
    (lists, tuples or numpy arrays), ``joints`` as ``"RRP"`` or ``["R", "R", "P"]`` (any
    case), ``base``/``tool`` as ``{xyz, rpy}`` or a 4x4 rigid transform. Every problem is
    one SpecError line naming the key.
    """
    if not isinstance(table, Mapping):
        raise SpecError(f"{where.file}: a DH table must be a table, not {describe_type(table)}")
    check_keys(table, DH_KEYS, where)
    for required in ("a", "alpha", "d"):
        if required not in table:
            raise SpecError(
                f"{where.option(required)} is required: a DH table needs a, alpha and d "
                "(one number per joint)"
            )
    a = read_numbers(table, "a", where)
    n = len(a)
    if n == 0:
        raise SpecError(f"{where.option('a')} is empty; a DH table needs at least one joint")
    columns = {"a": a}
    for name in ("alpha", "d", "theta"):
        if name in table and table[name] is not None:
            columns[name] = read_numbers(table, name, where)
            if len(columns[name]) != n:
                raise SpecError(
                    f"{where.option(name)} has {len(columns[name])} entries but `a` has {n}; "
                    "every DH column needs one entry per joint"
                )
    return DHTable(
        a=a,
        alpha=columns["alpha"],
        d=columns["d"],
        theta=columns.get("theta", (0.0,) * n),
        joints=_joints(table, where, n),
        convention=_convention(table, where),
        base=read_transform(table, "base", where) if table.get("base") is not None else None,
        tool=read_transform(table, "tool", where) if table.get("tool") is not None else None,
        masses=_masses(table, where, n),
        coms=_coms(table, where, n),
        inertias=_inertias(table, where, n),
    )


def _joints(table: Mapping[str, Any], where: Where, n: int) -> str:
    raw = table.get("joints")
    if raw is None:
        return "R" * n
    if is_array(raw) and all(isinstance(j, str) for j in as_list(raw)):
        raw = "".join(as_list(raw))
    if not isinstance(raw, str):
        raise SpecError(
            f'{where.option("joints")} must be a string of joint letters like "RRPRRR", '
            f"not {describe_type(raw)}"
        )
    joints = raw.upper()
    bad = ", ".join(repr(c) for c in sorted({c for c in joints if c not in JOINT_LETTERS}))
    if bad:
        raise SpecError(
            f"{where.option('joints')} has unknown joint letter(s) {bad}; "
            "use R (revolute) or P (prismatic)"
        )
    if len(joints) != n:
        raise SpecError(
            f"{where.option('joints')} has {len(joints)} letters but `a` has {n} entries; "
            "give one letter per joint"
        )
    return joints


def _convention(table: Mapping[str, Any], where: Where) -> Any:
    if table.get("convention") is None:
        return "standard"
    convention = read_string(table, "convention", where)
    if convention not in CONVENTIONS:
        raise SpecError(
            f"{where.option('convention')} is {convention!r}; valid conventions are: "
            f"{', '.join(CONVENTIONS)}"
        )
    return convention


def _masses(table: Mapping[str, Any], where: Where, n: int) -> tuple[float, ...] | None:
    if table.get("masses") is None:
        return None
    masses = read_numbers(table, "masses", where)
    if len(masses) != n:
        raise SpecError(
            f"{where.option('masses')} has {len(masses)} entries but the table has {n} "
            "joints; give one mass per link"
        )
    for i, m in enumerate(masses):
        if m < 0:
            raise SpecError(f"{where.option('masses')} item {i} is negative ({m!r})")
    return masses


def _link_rows(
    table: Mapping[str, Any], key: str, where: Where, n: int, form: str
) -> list[tuple[float, ...]] | None:
    """``key``: one row of ``len(form)`` numbers per link (``form`` names them, e.g.
    ``("x", "y", "z")``), given only together with ``masses``; None when absent."""
    if table.get(key) is None:
        return None
    raw = table[key]
    what = where.option(key)
    shape = f"[{', '.join(form)}]"
    if not is_array(raw) or not all(is_array(c) for c in as_list(raw)):
        raise SpecError(f"{what} must be an array of {shape} arrays, one per link")
    rows = as_list(raw)
    if len(rows) != n:
        raise SpecError(
            f"{what} has {len(rows)} entries but the table has {n} joints; give one "
            f"{shape} per link"
        )
    out = []
    for i, row in enumerate(rows):
        values = as_list(row)
        if len(values) != len(form):
            raise SpecError(
                f"{what} item {i} must hold exactly {len(form)} numbers, not {len(values)}"
            )
        out.append(tuple(number(v, f"{what} item {i}") for v in values))
    if table.get("masses") is None:
        raise SpecError(f"{what} is given without `masses`; give both or neither")
    return out


def _coms(table: Mapping[str, Any], where: Where, n: int) -> tuple[Vector3, ...] | None:
    rows = _link_rows(table, "coms", where, n, ("x", "y", "z"))
    return None if rows is None else tuple(rows)  # type: ignore[arg-type]


def _inertias(table: Mapping[str, Any], where: Where, n: int):
    rows = _link_rows(table, "inertias", where, n, ("ixx", "iyy", "izz", "ixy", "ixz", "iyz"))
    if rows is None:
        return None
    what = where.option("inertias")
    for i, (ixx, iyy, izz, ixy, ixz, iyz) in enumerate(rows):
        inertia = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
        if np.linalg.eigvalsh(inertia).min() < -1e-12 * max(1.0, abs(inertia).max()):
            raise SpecError(
                f"{what} item {i} is not a physical inertia (it has a negative principal moment)"
            )
    return tuple(rows)


# -- the model -------------------------------------------------------------------------


def dh_model(table: DHTable, *, name: str = "dh", source: str = "<dh>") -> RobotModel:
    """The RobotModel of a validated DH table (see the module docstring)."""
    n = len(table.a)
    links: list[Link] = [Link("base"), Link("link0")]
    joints: list[Joint] = [
        Joint("base_fixed", "fixed", "base", "link0", origin=as_matrix4(frame_matrix(table.base)))
    ]
    for i in range(1, n + 1):
        a, alpha, d, theta = table.a[i - 1], table.alpha[i - 1], table.d[i - 1], table.theta[i - 1]
        jtype: Any = JOINT_LETTERS[table.joints[i - 1]]
        parent, child = f"link{i - 1}", f"link{i}"
        motion = make_transform(rot_z(theta), (0.0, 0.0, d))  # Rz(theta) Tz(d)
        twist = make_transform(rot_x(alpha), (a, 0.0, 0.0))  # Rx(alpha) Tx(a) = Tx(a) Rx(alpha)
        axis = (0.0, 0.0, 1.0)
        if table.convention == "standard":
            mid = f"link{i - 1}/joint{i}"
            links.append(Link(mid))
            joints.append(
                Joint(f"joint{i}", jtype, parent, mid, origin=as_matrix4(motion), axis=axis)
            )
            joints.append(Joint(f"joint{i}_a_alpha", "fixed", mid, child, origin=as_matrix4(twist)))
        else:
            origin = as_matrix4(matmul(twist, motion))
            joints.append(Joint(f"joint{i}", jtype, parent, child, origin=origin, axis=axis))
        mass = table.masses[i - 1] if table.masses is not None else 0.0
        com = table.coms[i - 1] if table.coms is not None else (0.0, 0.0, 0.0)
        inertia = ((0.0,) * 3,) * 3
        if table.inertias is not None:
            ixx, iyy, izz, ixy, ixz, iyz = table.inertias[i - 1]
            inertia = ((ixx, ixy, ixz), (ixy, iyy, iyz), (ixz, iyz, izz))
        links.append(Link(child, mass=mass, com=com, inertia=inertia))
    links.append(Link("tool"))
    joints.append(
        Joint(
            "tool_fixed", "fixed", f"link{n}", "tool", origin=as_matrix4(frame_matrix(table.tool))
        )
    )
    return RobotModel(name=name, source=source, links=tuple(links), joints=tuple(joints))


# -- the format --------------------------------------------------------------------------


class DHFormat(DescriptionFormat):
    """A ``dh`` table in the spec, or the path of a TOML file holding one."""

    key = "dh"
    title = "DH"
    default_tip = "tool"
    accepts_table = True
    can_float = False

    def default_base(self, model: RobotModel) -> str:
        return "base"

    def reference(self, description: Description) -> Reference:
        """The closed-form product of the table's transforms (MuJoCo reads no DH table)."""
        return Reference("closed-form", "closed-form DH")

    def from_table(self, table: Mapping[str, Any], where: Where, root: Path) -> Description:
        return Description(
            self.key, None, root, table=read_dh_table(table, where), shown=where.file
        )

    def from_file(self, path: str, root: Path, *, shown: str = "", **_: Any) -> Description:
        table = read_dh_table(read_toml(root / path, shown or path), Where(shown or path))
        return Description(self.key, path, root, table=table, shown=shown)

    def load(self, description: Description, *, name: str = "dh") -> RobotModel:
        return dh_model(description.table, name=name, source=description.shown)

    def input_files(self, description: Description) -> tuple[Path, ...]:
        return () if description.path is None else (description.file,)  # type: ignore[return-value]

    def canonical(self, description: Description) -> dict[str, Any]:
        out: dict[str, Any] = {"dh": description.table.canonical()}
        if description.path is not None:
            out["dh_file"] = description.path
        return out


DH = DHFormat()
