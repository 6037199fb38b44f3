"""The reference URDF reader: yourdfpy, as hatch-kinmodels read URDF before it had its own.

    load_urdf_yourdfpy(path, source=None) -> RobotModel

yourdfpy (in the test extra) parses the file with lxml; the names, types, parents,
children, axes, limits, mimics, masses and inertia values of the model are its objects,
mapped by ``model_from_yourdfpy`` (the seed's input path). yourdfpy keeps an origin only
as a composed 4x4 matrix, so the exact origin numbers are the file's ``xyz``/``rpy`` (read
here with lxml, not with the package's parser) built as every loader builds origins
(``rpy_to_matrix``, inertias ``rotate_inertia``), after checking that they give yourdfpy's
own matrix (and NumPy's product) to 1e-12: this
is how the package read URDF when yourdfpy was its reader, so a model equal to this one
generates the same module bytes.

Only for files both readers accept: the structural checks and their messages are the
package's alone (tests/describe/test_urdf.py).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from hatch_kinmodels.describe.urdf import model_from_yourdfpy
from hatch_kinmodels.model import Link, RobotModel
from hatch_kinmodels.model.transforms import (
    as_matrix4,
    as_vector3,
    make_transform,
    rotate_inertia,
    rpy_to_matrix,
)


def _exact_origin(element) -> np.ndarray:
    """``Tr(xyz) Rz(yaw) Ry(pitch) Rx(roll)`` of an lxml ``<origin>`` (None: identity)."""
    if element is None:
        return np.eye(4)
    xyz = [float(v) for v in element.get("xyz", "0 0 0").split()]
    rpy = [float(v) for v in element.get("rpy", "0 0 0").split()]
    return make_transform(rpy_to_matrix(rpy), xyz)


def _close(exact: np.ndarray, theirs, what: str) -> None:
    theirs = np.eye(4) if theirs is None else np.asarray(theirs, dtype=float)
    np.testing.assert_allclose(exact, theirs, rtol=0, atol=1e-12, err_msg=what)


def load_urdf_yourdfpy(path: str | Path, *, source: str | None = None) -> RobotModel:
    """The RobotModel of ``path`` as yourdfpy reads it (exact origins from the file)."""
    import yourdfpy
    from lxml import etree

    src = str(path) if source is None else source
    robot = yourdfpy.URDF.load(
        str(path),
        build_scene_graph=False,
        build_collision_scene_graph=False,
        load_meshes=False,
        load_collision_meshes=False,
    )
    model = model_from_yourdfpy(robot, source=src)
    root = etree.parse(str(path), etree.XMLParser(remove_comments=True)).getroot()
    joint_elements = root.findall("joint")
    link_elements = root.findall("link")
    assert [j.name for j in model.joints] == [e.get("name") for e in joint_elements]
    assert [link.name for link in model.links] == [e.get("name") for e in link_elements]
    joints = []
    for joint, yjoint, element in zip(
        model.joints, robot.robot.joints, joint_elements, strict=True
    ):
        exact = _exact_origin(element.find("origin"))
        _close(exact, yjoint.origin, f"origin of joint {joint.name!r}")
        joints.append(dataclasses.replace(joint, origin=as_matrix4(exact)))
    links = []
    for link, ylink, element in zip(model.links, robot.robot.links, link_elements, strict=True):
        if ylink.inertial is None or ylink.inertial.mass is None:
            links.append(link)
            continue
        frame = _exact_origin(element.find("inertial").find("origin"))
        _close(frame, ylink.inertial.origin, f"inertial origin of link {link.name!r}")
        inertia = ylink.inertial.inertia
        inertia = np.zeros((3, 3)) if inertia is None else np.asarray(inertia, dtype=float)
        r = frame[:3, :3]
        rotated = rotate_inertia(r, inertia)  # the URDF rule: inertial frame into the link's
        np.testing.assert_allclose(rotated, r @ inertia @ r.T, rtol=1e-12, atol=1e-15)
        links.append(
            Link(
                name=link.name,
                mass=link.mass,
                com=as_vector3(frame[:3, 3]),
                inertia=tuple(as_vector3(row) for row in rotated),  # type: ignore[arg-type]
            )
        )
    return RobotModel(name=model.name, source=src, links=tuple(links), joints=tuple(joints))
