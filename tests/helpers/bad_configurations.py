"""The bad configurations a user's build meets: the demo project with one file edited
(``BAD``: case -> file, edit, the line the build must end with) and :func:`bad_project`.
Run in process by tests/hatch/test_bad_configurations.py and a few through a real
``pip wheel`` by tests/hatch/test_wheels.py."""

from __future__ import annotations

import sys
from pathlib import Path

from tests.helpers.projects import write_project

if sys.version_info >= (3, 11):
    pass
else:  # pragma: no cover
    pass

BAD = {
    "toml_syntax": (
        "robot_specs/arm.toml",
        lambda t: t.replace('name = "arm"', 'name = "arm'),
        "kinmodels: robot_specs/arm.toml: invalid TOML: ",
    ),
    "unknown_key": (
        "robot_specs/arm.toml",
        lambda t: 'bsae = "base"\n' + t,
        "kinmodels: unknown key `bsae` in robot_specs/arm.toml; did you mean `base`?",
    ),
    "wrong_type": (
        "pyproject.toml",
        lambda t: t.replace("a = [0.2, 0.0]", 'a = "0.2"'),
        "kinmodels: pyproject.toml: option `robots[0].dh.a` of build hook `kinmodels` must be "
        "an array of numbers, not a string",
    ),
    "unknown_tip": (
        "robot_specs/arm.toml",
        lambda t: t.replace('tip = "hand"', 'tip = "hnad"'),
        "kinmodels: robot_specs/arm.toml: option `tip` of robot 'arm': descriptions/arm.urdf: "
        "link 'hnad' is not in the description; links are: ",
    ),
    "outside_root": (
        "robot_specs/arm.toml",
        lambda t: t.replace("../descriptions/arm.urdf", "../../arm.urdf"),
        "kinmodels: option `urdf` in robot_specs/arm.toml = '../../arm.urdf' points outside "
        "the project root",
    ),
    "bad_xml": (
        "descriptions/arm.urdf",
        lambda t: t.replace("</robot>", ""),
        "kinmodels: robot_specs/arm.toml: robot 'arm': descriptions/arm.urdf: ",
    ),
    "contradictory_sources": (
        "robot_specs/arm.toml",
        lambda t: 'mjcf = "../descriptions/mj.xml"\n' + t,
        "kinmodels: robot_specs/arm.toml: robot 'arm' gives `urdf` and `mjcf`; give exactly one",
    ),
    "keyword_name": (
        "robot_specs/arm.toml",
        lambda t: t.replace('name = "arm"', 'name = "class"'),
        "kinmodels: option `name` in robot_specs/arm.toml is 'class', a Python keyword",
    ),
    "duplicate_name": (
        "robot_specs/mj.toml",
        lambda t: t.replace('name = "mj"', 'name = "arm"'),
        "kinmodels: robot_specs/mj.toml: robot name 'arm' (key `name`) is also used in "
        "robot_specs/arm.toml",
    ),
    "base_not_above_tip": (
        "robot_specs/arm.toml",
        lambda t: t.replace('tip = "hand"', 'tip = "upper"\nbase = "fore"'),
        "kinmodels: robot_specs/arm.toml: option `tip` of robot 'arm': descriptions/arm.urdf: "
        "link 'upper' is not below link 'fore'",
    ),
    "unknown_model_kind": (
        "robot_specs/arm.toml",
        lambda t: 'models = ["kinematcs"]\n' + t,
        "kinmodels: option `models` in robot_specs/arm.toml has unknown model kind 'kinematcs'",
    ),
    "bad_tcp": (
        "robot_specs/arm.toml",
        lambda t: t.replace("xyz = [0.0, 0.0, 0.05]", "xyz = [0.0, 0.05]"),
        "kinmodels: option `tcp.xyz` in robot_specs/arm.toml must hold exactly 3 numbers, not 2",
    ),
    "gravity_nan": (
        "robot_specs/mj.toml",
        lambda t: t + "[gravity]\nvector = [0, 0, nan]\n",
        "kinmodels: option `gravity.vector` in robot_specs/mj.toml item 2 must be a finite number",
    ),
    "dh_unequal_lengths": (
        "pyproject.toml",
        lambda t: t.replace("d = [0.1, 0.05]", "d = [0.1]"),
        "kinmodels: pyproject.toml: option `robots[0].dh.d` of build hook `kinmodels` has 1 "
        "entries but `a` has 2",
    ),
    "dh_joint_letter": (
        "pyproject.toml",
        lambda t: t.replace('joints = "RP"', 'joints = "RQ"'),
        "kinmodels: pyproject.toml: option `robots[0].dh.joints` of build hook `kinmodels` has "
        "unknown joint letter(s) 'Q'",
    ),
    "mjcf_mujoco_refuses": (
        "descriptions/mj.xml",
        lambda t: t.replace('axis="0 1 0"', 'axis="0 1"'),
        "kinmodels: robot_specs/mj.toml: robot 'mj': descriptions/mj.xml: MuJoCo cannot compile",
    ),
    "missing_mesh": (
        "descriptions/mj_assets.xml",
        lambda t: t.replace("tet.obj", "nope.obj"),
        "kinmodels: robot_specs/mj.toml: robot 'mj': descriptions/mj.xml: MuJoCo cannot compile",
    ),
    "floating_joint_on_chain": (
        "descriptions/arm.urdf",
        lambda t: t.replace('name="elbow" type="revolute"', 'name="elbow" type="floating"'),
        "kinmodels: robot_specs/arm.toml: option `tip` of robot 'arm': descriptions/arm.urdf: "
        "joint 'elbow' is a floating joint on the chain",
    ),
    "zero_axis": (
        "descriptions/arm.urdf",
        lambda t: t.replace('<axis xyz="0 0 1"/>', '<axis xyz="0 0 0"/>'),
        "kinmodels: robot_specs/arm.toml: robot 'arm': descriptions/arm.urdf: joint 'elbow' has "
        "axis",
    ),
    "negative_mass": (
        "descriptions/arm.urdf",
        lambda t: t.replace('value="2.0"', 'value="-2.0"'),
        "kinmodels: robot_specs/arm.toml: robot 'arm': descriptions/arm.urdf: link 'upper' has "
        "a negative mass",
    ),
    "two_parents": (
        "descriptions/arm.urdf",
        lambda t: t.replace(
            "</robot>",
            '<joint name="extra" type="fixed"><parent link="base"/><child link="fore"/></joint>'
            "</robot>",
        ),
        "kinmodels: robot_specs/arm.toml: robot 'arm': descriptions/arm.urdf: link 'fore' has "
        "two parents",
    ),
    "mimic_points_nowhere": (
        "descriptions/arm.urdf",
        lambda t: t.replace('<axis xyz="0 0 1"/>', '<axis xyz="0 0 1"/><mimic joint="nothing"/>'),
        "kinmodels: robot_specs/arm.toml: robot 'arm': descriptions/arm.urdf: joint 'elbow' "
        "mimics joint 'nothing'",
    ),
    "entity_expansion": (
        "descriptions/arm.urdf",
        lambda t: t.replace(
            '<?xml version="1.0"?>',
            '<?xml version="1.0"?><!DOCTYPE r [<!ENTITY a "aaaaaaaaaa">'
            '<!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">]>',
        ),
        "kinmodels: robot_specs/arm.toml: robot 'arm': descriptions/arm.urdf: line 1: a DOCTYPE",
    ),
    "non_finite_origin": (
        "descriptions/arm.urdf",
        lambda t: t.replace('xyz="0.3 0 0"', 'xyz="0.3 0 nan"'),
        "kinmodels: robot_specs/arm.toml: robot 'arm': descriptions/arm.urdf: joint 'elbow' "
        "(line 18) has a non-finite origin",
    ),
    "missing_output": (
        "pyproject.toml",
        lambda t: t.replace('output = "demo_robots/models"', ""),
        "kinmodels: pyproject.toml: option `output` of build hook `kinmodels` is required",
    ),
}


def bad_project(tmp_path: Path, kind: str) -> tuple[Path, str]:
    """The demo project with case ``kind``'s edit, and the line the build must end with."""
    project = write_project(tmp_path / "bad")
    (tmp_path / "arm.urdf").write_text("<robot/>")  # for outside_root: exists, but outside
    file, edit, expected = BAD[kind]
    path = project / file
    path.write_text(edit(path.read_text()))
    return project, expected
