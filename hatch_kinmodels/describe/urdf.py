"""Read a URDF file into a RobotModel, exactly, with yourdfpy (no meshes).

URDF conventions, as the URDF specification and urdfdom read them:

- ``<origin xyz rpy>``: ``T = Tr(xyz) @ Rz(yaw) @ Ry(pitch) @ Rx(roll)``, built with
  ``transforms.rpy_to_matrix`` (a cosine or sine within 1e-12 of 0/+-1 is exact);
  a missing ``<origin>`` is the identity.
- ``<axis xyz>`` defaults to (1, 0, 0); a non-unit axis is normalised with a
  KinModelsWarning; a zero, near-zero (norm < 1e-9) or non-finite axis is refused.
- ``<limit lower upper>``: missing attributes are 0 (urdfdom); a joint without
  ``<limit>`` and every continuous joint is unlimited (+-inf).
- ``<mimic joint multiplier offset>`` is kept (multiplier 1, offset 0 by default).
- A link without ``<inertial>`` is massless. The inertia is rotated from the
  ``<inertial><origin rpy>`` frame into the link frame: ``I_link = R I R^T``; the
  com is the inertial origin's ``xyz``.
- ``floating`` and ``planar`` joints are kept as fixed joints held at zero with
  ``Joint.held`` set (the model stays right off a chain); a chain through one is
  refused by ``RobotModel.chain``.

yourdfpy reads the names, types, parents, children, axes, limits, mimics and masses;
origins and inertias are read from the same (safely parsed) XML elements so that
``rpy`` goes through ``rpy_to_matrix``. Every problem is one DescriptionError line
naming the file and the link or joint.
"""

from __future__ import annotations

import io
import math
import os
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import DescriptionError, KinModelsWarning
from ..model import Joint, Link, Mimic, RobotModel
from ..model.transforms import as_matrix4, as_vector3, make_transform, rpy_to_matrix, snap
from .base import Description, DescriptionFormat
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
    robot = _yourdfpy(data, source)
    return _to_model(robot, root, source)


def _yourdfpy(data: bytes, src: str) -> Any:
    """yourdfpy's URDF object for checked bytes; its exceptions become DescriptionError."""
    try:
        import yourdfpy
    except ImportError:  # pragma: no cover - a hard dependency
        from ..errors import KinModelsError

        raise KinModelsError(
            f"{src}: reading URDF needs yourdfpy; install it with `pip install yourdfpy`"
        ) from None
    try:
        return yourdfpy.URDF.load(
            io.BytesIO(data),
            build_scene_graph=False,
            build_collision_scene_graph=False,
            load_meshes=False,
            load_collision_meshes=False,
        )
    except Exception as exc:  # yourdfpy raises KeyError, AttributeError, ValueError, ...
        detail = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise DescriptionError(f"{src}: yourdfpy cannot read the URDF: {detail}") from None


# -- checks on the XML tree, so yourdfpy never meets what it cannot read --------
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
        if origin.get(key) is not None:
            _floats(src, where, f"origin {key}", origin.get(key), 3)


def _origin(origin: Any) -> np.ndarray:
    """``Tr(xyz) @ Rz(yaw) @ Ry(pitch) @ Rx(roll)`` of an ``<origin>`` element."""
    if origin is None:
        return np.eye(4)
    xyz = [float(v) for v in origin.get("xyz", "0 0 0").split()]
    rpy = [float(v) for v in origin.get("rpy", "0 0 0").split()]
    return make_transform(rpy_to_matrix(rpy), xyz)


# -- conversion ----------------------------------------------------------------
def model_from_yourdfpy(robot: Any, *, source: str = "<urdf>") -> RobotModel:
    """The RobotModel of an already parsed yourdfpy ``URDF`` (the seed's input).

    Same mapping as :func:`load_urdf`; only the origins come from yourdfpy's 4x4
    matrices (entries within 1e-12 of 0/+-1 snapped) since there is no XML to read.
    """
    return _to_model(robot, None, source)


def _to_model(robot: Any, root: Any | None, src: str) -> RobotModel:
    """Map yourdfpy's links and joints; origins from ``root``'s XML elements when given."""
    ylinks, yjoints = robot.robot.links, robot.robot.joints
    if root is None:
        link_elements: list[Any] = [None] * len(ylinks)
        joint_elements: list[Any] = [None] * len(yjoints)
    else:
        link_elements, joint_elements = root.findall("link"), root.findall("joint")
    if len(ylinks) != len(link_elements) or len(yjoints) != len(
        joint_elements
    ):  # pragma: no cover - yourdfpy reads the same elements
        raise DescriptionError(f"{src}: yourdfpy read a different number of links or joints")
    links = tuple(
        _link(ylink, element, src) for ylink, element in zip(ylinks, link_elements, strict=True)
    )
    joints = tuple(
        _joint(yjoint, element, src)
        for yjoint, element in zip(yjoints, joint_elements, strict=True)
    )
    return RobotModel(name=str(robot.robot.name), source=src, links=links, joints=joints)


def _matrix(origin: Any) -> np.ndarray:
    """A yourdfpy 4x4 origin (None: identity), entries within 1e-12 of 0/+-1 snapped."""
    if origin is None:
        return np.eye(4)
    return np.vectorize(snap)(np.asarray(origin, dtype=float))


def _link(ylink: Any, element: Any, src: str) -> Link:
    inertial = ylink.inertial
    if inertial is None or inertial.mass is None:
        return Link(name=ylink.name)
    if element is None:
        t = _matrix(inertial.origin)
        inertia = np.zeros((3, 3)) if inertial.inertia is None else np.asarray(inertial.inertia)
        return _inertial_link(ylink.name, float(inertial.mass), t, inertia)
    xml_inertial = element.find("inertial")
    t = _origin(xml_inertial.find("origin"))
    inertia_el = xml_inertial.find("inertia")
    if inertia_el is None:
        inertia = np.zeros((3, 3))
    else:
        v = {key: float(inertia_el.get(key)) for key in _INERTIA_KEYS}
        inertia = np.array(
            [
                [v["ixx"], v["ixy"], v["ixz"]],
                [v["ixy"], v["iyy"], v["iyz"]],
                [v["ixz"], v["iyz"], v["izz"]],
            ]
        )
    return _inertial_link(ylink.name, float(inertial.mass), t, inertia)


def _inertial_link(name: str, mass: float, t: np.ndarray, inertia: np.ndarray) -> Link:
    """A link whose inertial frame is ``t`` in the link frame: I_link = R I R^T."""
    r = t[:3, :3]
    inertia_link = r @ inertia @ r.T
    inertia_link = 0.5 * (inertia_link + inertia_link.T)
    return Link(
        name=name,
        mass=mass,
        com=as_vector3(t[:3, 3]),
        inertia=tuple(as_vector3(row) for row in inertia_link),  # type: ignore[arg-type]
    )


def _joint(yjoint: Any, element: Any, src: str) -> Joint:
    name = str(yjoint.name)
    jtype = str(yjoint.type)
    origin = as_matrix4(
        _matrix(yjoint.origin) if element is None else _origin(element.find("origin"))
    )
    common = {"name": name, "parent": str(yjoint.parent), "child": str(yjoint.child)}
    if jtype in HELD_TYPES:
        return Joint(type="fixed", origin=origin, held=jtype, **common)
    if jtype == "fixed":
        return Joint(type="fixed", origin=origin, **common)
    axis_values = (1.0, 0.0, 0.0) if yjoint.axis is None else yjoint.axis
    axis = _unit_axis(np.asarray(axis_values, dtype=float), name, src)
    lower, upper = -math.inf, math.inf
    if jtype != "continuous" and yjoint.limit is not None:
        lower = 0.0 if yjoint.limit.lower is None else float(yjoint.limit.lower)
        upper = 0.0 if yjoint.limit.upper is None else float(yjoint.limit.upper)
    mimic = None
    if yjoint.mimic is not None:
        m = yjoint.mimic
        mimic = Mimic(
            leader=str(m.joint),
            multiplier=1.0 if m.multiplier is None else float(m.multiplier),
            offset=0.0 if m.offset is None else float(m.offset),
        )
    return Joint(
        type=jtype,  # type: ignore[arg-type]
        origin=origin,
        axis=axis,
        lower=lower,
        upper=upper,
        mimic=mimic,
        **common,
    )


def _unit_axis(axis: np.ndarray, name: str, src: str) -> tuple[float, float, float]:
    """The unit axis; DescriptionError for a zero or non-finite one, a warning if not unit."""
    shown = tuple(float(v) for v in axis)
    norm = float(np.linalg.norm(axis)) if np.all(np.isfinite(axis)) else math.nan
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
    from lxml import etree

    root = load_xml(source, source.name)
    for element in list(root.iter("visual", "collision")):
        element.getparent().remove(element)
    for element in list(root.findall("mujoco")):
        root.remove(element)
    extension = root.makeelement("mujoco", {})
    extension.append(
        extension.makeelement(
            "compiler",
            {
                "fusestatic": "false",
                "discardvisual": "true",
                "boundmass": "1e-12",
                "boundinertia": "1e-12",
            },
        )
    )
    root.insert(0, extension)
    path = folder / "robot.urdf"
    path.write_bytes(etree.tostring(root))
    return path


URDF = URDFFormat()
