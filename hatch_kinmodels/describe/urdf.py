"""Read a URDF file into a RobotModel, exactly, with the standard library's XML parser.

A strict reader of the URDF specification (as urdfdom reads it) over the tree that the
hostile-XML guard (``describe.xml``) parses; no third-party URDF or mesh library:

- ``<origin xyz rpy>``: ``T = Tr(xyz) @ Rz(yaw) @ Ry(pitch) @ Rx(roll)``, built with
  ``transforms.rpy_to_matrix`` (a cosine or sine within 1e-12 of 0/+-1 is exact);
  a missing ``<origin>`` (or a missing ``xyz``/``rpy``) is the identity (zeros).
- ``<axis xyz>`` defaults to (1, 0, 0); a non-unit axis is normalised with a
  KinModelsWarning; a zero, near-zero (norm < 1e-9) or non-finite axis is refused.
- ``<limit lower upper>``: missing attributes are 0 (urdfdom); a joint without
  ``<limit>`` and every continuous joint is unlimited (+-inf). ``effort`` and
  ``velocity`` are checked to be numbers when given, and not used.
- ``<mimic joint multiplier offset>`` is kept (multiplier 1, offset 0 by default).
- A link without ``<inertial>`` is massless; an ``<inertial>`` needs ``<mass value>``;
  without ``<inertia>`` the inertia is zero, with it all six ``ixx ... izz`` are
  required. The inertia is rotated from the ``<inertial><origin rpy>`` frame into the
  link frame: ``I_link = R I R^T``; the com is the inertial origin's ``xyz``.
- ``floating`` and ``planar`` joints are kept as fixed joints held at zero with
  ``Joint.held`` set (the model stays right off a chain); a chain through one is
  refused by ``RobotModel.chain``.
- Numbers are Python floats of the whitespace-separated words (scientific notation,
  ``inf``/``nan`` spelled out; a non-finite origin, mass or limit is refused later).
- ``<visual>``, ``<collision>``, ``<material>``, ``<transmission>``, ``<gazebo>``,
  ``<dynamics>``, ``<calibration>`` and ``<safety_controller>`` do not enter a model
  and are not read; names and numbers are what yourdfpy reads from the same file
  (the tests compare the two readers on every URDF they have).

Every problem is one DescriptionError line naming the file and the link or joint
(with its line). :func:`model_from_yourdfpy` maps an already parsed yourdfpy ``URDF``
(the seed's input) the same way; yourdfpy itself is an optional extra.
"""

from __future__ import annotations

import math
import os
import warnings
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import DescriptionError, KinModelsWarning
from ..model import Joint, Link, Mimic, RobotModel, floats
from ..model.transforms import (
    as_matrix4,
    as_vector3,
    make_transform,
    rotate_inertia,
    rpy_to_matrix,
    snap,
)
from .base import Description, DescriptionFormat, Reference
from .xml import load_xml, parse_xml, read_xml_bytes

URDF_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")
HELD_TYPES = ("floating", "planar")
AXIS_MIN_NORM = 1e-9
"""An axis shorter than this is refused: its direction would be noise."""
UNIT_TOL = 1e-9
"""An axis whose norm differs from 1 by more than this is normalised with a warning."""

_INERTIA_KEYS = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")


def load_urdf(path: str | os.PathLike[str], *, source: str | None = None) -> RobotModel:
    """The RobotModel of the URDF file ``path``.

    ``source`` names the file in error messages and in the model (default:
    ``str(path)`` as given; it is never made absolute).
    """
    src = str(path) if source is None else source
    return load_urdf_bytes(read_xml_bytes(path, src), source=src)


def load_urdf_bytes(data: bytes, *, source: str) -> RobotModel:
    """The RobotModel of a URDF document held in memory (a xacro expansion), named
    ``source``; the same checks as a file (``parse_xml`` runs the hostile-XML guard)."""
    root = parse_xml(data, source)
    _check_tree(root, source)
    return _read_robot(root, source)


# -- checks on the XML tree: every element and number a model reads, before reading it --
def _where(kind: str, name: str | None, element: Any) -> str:
    label = f"{kind} {name!r}" if name else f"a <{kind}> without a name"
    line = getattr(element, "sourceline", None)
    return f"{label} (line {line})" if line else label


def _floats(src: str, where: str, what: str, text: str | None, n: int) -> list[float]:
    """``n`` numbers from an attribute; DescriptionError naming where it is."""
    parts = (text or "").split()
    try:
        values = [float(v) for v in parts]
    except ValueError:
        values = []
    if len(values) != n:
        raise DescriptionError(
            f"{src}: {where} has {what}={text!r}; expected {n} number{'s' if n > 1 else ''}"
        )
    return values


def _named(element: Any, kind: str, seen: set[str], src: str) -> str:
    """Where ``element`` is, for messages; DescriptionError when unnamed or a duplicate."""
    name = element.get("name")
    where = _where(kind, name, element)
    if not name:
        raise DescriptionError(f"{src}: {where} has no name; write <{kind} name=...>")
    if name in seen:
        raise DescriptionError(f"{src}: {kind} {name!r} is defined twice")
    seen.add(name)
    return where


def _check_tree(root: Any, src: str) -> None:
    """Structure and numbers of every link and joint, with names and line numbers."""
    if not isinstance(root.tag, str) or root.tag != "robot":
        raise DescriptionError(
            f"{src}: the root element is <{root.tag}>; a URDF file starts with <robot name=...>"
        )
    if not root.get("name"):
        raise DescriptionError(f"{src}: <robot> has no name attribute; write <robot name=...>")
    seen: dict[str, set[str]] = {"link": set(), "joint": set()}
    for element in root.findall("link"):
        where = _named(element, "link", seen["link"], src)
        inertial = element.find("inertial")
        if inertial is not None:
            _check_origin(src, where, inertial.find("origin"))
            mass = inertial.find("mass")
            if mass is None:
                raise DescriptionError(
                    f"{src}: {where} has <inertial> without <mass>; write <mass value=...>"
                )
            _floats(src, where, "mass value", mass.get("value"), 1)
            inertia = inertial.find("inertia")
            if inertia is not None:
                for key in _INERTIA_KEYS:
                    _floats(src, where, f"inertia {key}", inertia.get(key), 1)
    for element in root.findall("joint"):
        where = _named(element, "joint", seen["joint"], src)
        jtype = element.get("type")
        if jtype not in URDF_JOINT_TYPES:
            raise DescriptionError(
                f"{src}: {where} has type {jtype!r}; URDF joint types are: "
                f"{', '.join(URDF_JOINT_TYPES)}"
            )
        for role in ("parent", "child"):
            sub = element.find(role)
            if sub is None or not sub.get("link"):
                raise DescriptionError(
                    f"{src}: {where} has no <{role} link=...>; every joint names its "
                    "parent and child links"
                )
        _check_origin(src, where, element.find("origin"))
        axis = element.find("axis")
        if axis is not None and axis.get("xyz") is not None:
            _floats(src, where, "axis xyz", axis.get("xyz"), 3)
        limit = element.find("limit")
        if limit is not None:
            for key in ("lower", "upper", "effort", "velocity"):
                if limit.get(key) is not None:
                    _floats(src, where, f"limit {key}", limit.get(key), 1)
        mimic = element.find("mimic")
        if mimic is not None:
            if not mimic.get("joint"):
                raise DescriptionError(
                    f"{src}: {where} has <mimic> without joint; write <mimic joint=...>"
                )
            for key in ("multiplier", "offset"):
                if mimic.get(key) is not None:
                    _floats(src, where, f"mimic {key}", mimic.get(key), 1)


def _check_origin(src: str, where: str, origin: Any) -> None:
    if origin is None:
        return
    for key in ("xyz", "rpy"):
        text = origin.get(key)
        if text is not None and not all(
            math.isfinite(v) for v in _floats(src, where, f"origin {key}", text, 3)
        ):
            raise DescriptionError(
                f"{src}: {where} has a non-finite origin {key}={text!r}; an origin needs "
                "finite numbers"
            )


def _origin(origin: Any) -> np.ndarray:
    """``Tr(xyz) @ Rz(yaw) @ Ry(pitch) @ Rx(roll)`` of an ``<origin>`` element."""
    if origin is None:
        return np.eye(4)
    xyz = _numbers(origin.get("xyz", "0 0 0"))
    return make_transform(rpy_to_matrix(_numbers(origin.get("rpy", "0 0 0"))), xyz)


# -- the model ---------------------------------------------------------------------
def _read_robot(root: Any, src: str) -> RobotModel:
    """The RobotModel of a tree that passed ``_check_tree``."""
    links = tuple(_read_link(element) for element in root.findall("link"))
    joints = tuple(_read_joint(element, src) for element in root.findall("joint"))
    return RobotModel(name=root.get("name"), source=src, links=links, joints=joints)


def _read_link(element: Any) -> Link:
    name = element.get("name")
    inertial = element.find("inertial")
    if inertial is None:
        return Link(name=name)
    inertia_el = inertial.find("inertia")
    inertia = None
    if inertia_el is not None:
        v = {key: float(inertia_el.get(key)) for key in _INERTIA_KEYS}
        inertia = np.array(
            [
                [v["ixx"], v["ixy"], v["ixz"]],
                [v["ixy"], v["iyy"], v["iyz"]],
                [v["ixz"], v["iyz"], v["izz"]],
            ]
        )
    mass = float(inertial.find("mass").get("value"))
    return _make_link(name, mass, _origin(inertial.find("origin")), inertia)


def _read_joint(element: Any, src: str) -> Joint:
    axis = element.find("axis")
    limit = element.find("limit")
    mimic = element.find("mimic")
    return _make_joint(
        src,
        name=element.get("name"),
        jtype=element.get("type"),
        parent=element.find("parent").get("link"),
        child=element.find("child").get("link"),
        origin=_origin(element.find("origin")),
        axis=(1.0, 0.0, 0.0) if axis is None else _numbers(axis.get("xyz", "1 0 0")),
        limit=None if limit is None else (_number(limit.get("lower")), _number(limit.get("upper"))),
        mimic=None
        if mimic is None
        else (
            mimic.get("joint"),
            float(mimic.get("multiplier", "1")),
            float(mimic.get("offset", "0")),
        ),
    )


def _numbers(text: str) -> list[float]:
    return [float(v) for v in text.split()]


def _number(text: str | None) -> float | None:
    return None if text is None else float(text)


YOURDFPY_HINT = 'pip install "hatch-kinmodels[yourdfpy]" (or pip install yourdfpy)'


def import_yourdfpy(what: str) -> Any:
    """The yourdfpy module (an optional extra); ImportError naming the install command."""
    try:
        import yourdfpy
    except ImportError:
        raise ImportError(
            f"{what} needs yourdfpy, which is not installed; {YOURDFPY_HINT}"
        ) from None
    return yourdfpy


def model_from_yourdfpy(robot: Any, *, source: str = "<urdf>") -> RobotModel:
    """The RobotModel of an already parsed yourdfpy ``URDF`` (the seed's input).

    Same mapping as :func:`load_urdf`; only the origins come from yourdfpy's 4x4
    matrices (entries within 1e-12 of 0/+-1 snapped) since there is no XML to read.
    Reads the object's attributes only: yourdfpy is not imported here.
    """
    links = tuple(_yourdfpy_link(link) for link in robot.robot.links)
    joints = tuple(_yourdfpy_joint(joint, source) for joint in robot.robot.joints)
    return RobotModel(name=str(robot.robot.name), source=source, links=links, joints=joints)


def _matrix(origin: Any) -> np.ndarray:
    """A yourdfpy 4x4 origin (None: identity), entries within 1e-12 of 0/+-1 snapped."""
    if origin is None:
        return np.eye(4)
    return np.vectorize(snap)(np.asarray(origin, dtype=float))


def _yourdfpy_link(ylink: Any) -> Link:
    inertial = ylink.inertial
    if inertial is None or inertial.mass is None:
        return Link(name=str(ylink.name))
    inertia = None if inertial.inertia is None else np.asarray(inertial.inertia, dtype=float)
    return _make_link(str(ylink.name), float(inertial.mass), _matrix(inertial.origin), inertia)


def _yourdfpy_joint(yjoint: Any, src: str) -> Joint:
    limit, mimic = yjoint.limit, yjoint.mimic
    return _make_joint(
        src,
        name=str(yjoint.name),
        jtype=str(yjoint.type),
        parent=str(yjoint.parent),
        child=str(yjoint.child),
        origin=_matrix(yjoint.origin),
        axis=(1.0, 0.0, 0.0) if yjoint.axis is None else yjoint.axis,
        limit=None if limit is None else (limit.lower, limit.upper),
        mimic=None
        if mimic is None
        else (
            str(mimic.joint),
            1.0 if mimic.multiplier is None else float(mimic.multiplier),
            0.0 if mimic.offset is None else float(mimic.offset),
        ),
    )


def _make_link(name: str, mass: float, t: np.ndarray, inertia: np.ndarray | None) -> Link:
    """A link whose inertial frame is ``t`` in the link frame: I_link = R I R^T."""
    inertia_link = rotate_inertia(t[:3, :3], np.zeros((3, 3)) if inertia is None else inertia)
    return Link(
        name=name,
        mass=mass,
        com=as_vector3(t[:3, 3]),
        inertia=tuple(as_vector3(row) for row in inertia_link),  # type: ignore[arg-type]
    )


def _make_joint(
    src: str,
    *,
    name: str,
    jtype: str,
    parent: str,
    child: str,
    origin: np.ndarray,
    axis: Any,
    limit: tuple[float | None, float | None] | None,
    mimic: tuple[str, float, float] | None,
) -> Joint:
    """The model's joint; ``limit`` is (lower, upper) of a ``<limit>`` (None: no element,
    a None bound: no attribute, i.e. 0), ``mimic`` (leader, multiplier, offset)."""
    common = {"name": name, "parent": parent, "child": child, "origin": as_matrix4(origin)}
    if jtype in HELD_TYPES:
        return Joint(type="fixed", held=jtype, **common)
    if jtype == "fixed":
        return Joint(type="fixed", **common)
    unit = _unit_axis(np.asarray(axis, dtype=float), name, src)
    lower, upper = -math.inf, math.inf
    if jtype != "continuous" and limit is not None:
        lower = 0.0 if limit[0] is None else float(limit[0])
        upper = 0.0 if limit[1] is None else float(limit[1])
    return Joint(
        type=jtype,  # type: ignore[arg-type]
        axis=unit,
        lower=lower,
        upper=upper,
        mimic=None if mimic is None else Mimic(*mimic),
        **common,
    )


def _unit_axis(axis: np.ndarray, name: str, src: str) -> tuple[float, float, float]:
    """The unit axis; DescriptionError for a zero or non-finite one, a warning if not unit."""
    shown = tuple(float(v) for v in axis)
    norm = floats.norm(axis) if np.all(np.isfinite(axis)) else math.nan
    if not math.isfinite(norm) or norm < AXIS_MIN_NORM:
        raise DescriptionError(
            f"{src}: joint {name!r} has axis {shown}; a joint axis needs a finite, non-zero "
            "direction such as (0, 0, 1)"
        )
    unit = axis / norm
    if abs(norm - 1.0) > UNIT_TOL:
        warnings.warn(
            f"{src}: joint {name!r} has a non-unit axis {shown} (norm {norm:.6g}); "
            "normalised to unit length",
            KinModelsWarning,
            stacklevel=3,
        )
    return as_vector3(unit)


# -- the format --------------------------------------------------------------------


class URDFFormat(DescriptionFormat):
    """A ``.urdf`` file (``urdf = "arm.urdf"``); meshes are not read."""

    key = "urdf"
    title = "URDF"
    suffixes = (".urdf",)
    root_tag = "robot"

    def load(self, description: Description, *, name: str = "robot") -> RobotModel:
        return load_urdf(description.file, source=description.shown)  # type: ignore[arg-type]

    def reference(self, description: Description) -> Reference:
        """MuJoCo's compiled model of the same description."""
        return Reference("mujoco", "MuJoCo", model=self.mujoco_model(description))

    def mujoco_model(self, description: Description) -> Any:
        """MuJoCo's model of the URDF, every link kept as a body (see ``urdf_for_mujoco``)."""
        import tempfile

        import mujoco

        with tempfile.TemporaryDirectory(prefix="hatch-kinmodels-mujoco-") as folder:
            path = urdf_for_mujoco(description.file, Path(folder))  # type: ignore[arg-type]
            return mujoco.MjModel.from_xml_path(str(path))


def urdf_for_mujoco(source: Path, folder: Path) -> Path:
    """A copy of the URDF in ``folder`` that MuJoCo compiles with every link as a body.

    ``<mujoco><compiler fusestatic="false" discardvisual="true"/></mujoco>`` keeps fixed
    links as bodies with their names; visual and collision geometry is dropped (meshes do
    not matter to the model); ``boundmass``/``boundinertia`` of 1e-12 let massless moving
    links compile (they change a torque by far less than any tolerance used here).
    """
    root = load_xml(source, source.name)
    for parent in list(root.iter()):
        for element in [e for e in parent if e.tag in ("visual", "collision")]:
            parent.remove(element)
    for element in root.findall("mujoco"):
        root.remove(element)
    extension = ET.Element("mujoco")
    ET.SubElement(
        extension,
        "compiler",
        {
            "fusestatic": "false",
            "discardvisual": "true",
            "boundmass": "1e-12",
            "boundinertia": "1e-12",
        },
    )
    root.insert(0, extension)
    path = folder / "robot.urdf"
    path.write_bytes(ET.tostring(root))
    return path


URDF = URDFFormat()
