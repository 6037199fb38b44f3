"""Throwaway downstream projects for the hook and build tests (small robots, fast to derive).

``write_project(root)`` writes a package ``demo_robots`` with three robots:

- ``arm``: a URDF 2R arm with masses and a fixed tool link (``robot_specs/arm.toml``,
  with a tcp);
- ``mj``: an MJCF 2R arm whose assets come through an ``<include>`` and a mesh file
  under ``meshdir`` (``robot_specs/mj.toml``);
- ``rp``: an inline DH robot (one revolute, one prismatic joint) with masses.
"""

from __future__ import annotations

from pathlib import Path

ARM_URDF = """<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <link name="upper">
    <inertial><origin xyz="0.15 0 0.01"/><mass value="2.0"/>
      <inertia ixx="0.01" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="fore">
    <inertial><origin xyz="0.1 0.01 0"/><mass value="1.25"/>
      <inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <link name="hand"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.2" rpy="0.1 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="fore"/>
    <origin xyz="0.3 0 0" rpy="0 0 0.2"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="10" velocity="1"/>
  </joint>
  <joint name="wrist" type="fixed">
    <parent link="fore"/><child link="hand"/><origin xyz="0.25 0 0"/>
  </joint>
</robot>
"""

MJ_XML = """<mujoco model="mj">
  <compiler angle="radian" meshdir="meshes"/>
  <include file="mj_assets.xml"/>
  <worldbody>
    <body name="b1" pos="0 0 0.1">
      <inertial pos="0.1 0 0" mass="1.5" diaginertia="0.01 0.01 0.01"/>
      <joint name="h1" axis="0 0 1"/>
      <geom type="mesh" mesh="tet"/>
      <body name="b2" pos="0.3 0 0" euler="0.2 0 0">
        <inertial pos="0.1 0 0.02" mass="0.75" diaginertia="0.01 0.01 0.01"/>
        <joint name="h2" axis="0 1 0" range="-1.5 1.5"/>
        <body name="hand" pos="0.2 0 0"/>
      </body>
    </body>
  </worldbody>
</mujoco>
"""

MJ_ASSETS = """<mujoco>
  <asset>
    <mesh name="tet" file="tet.obj"/>
  </asset>
</mujoco>
"""

TET_OBJ = """v 0 0 0
v 0.05 0 0
v 0 0.05 0
v 0 0 0.05
f 1 3 2
f 1 2 4
f 1 4 3
f 2 3 4
"""

ARM_SPEC = """name = "arm"
description = "2R test arm"
urdf = "../descriptions/arm.urdf"
tip = "hand"

[tcp]
xyz = [0.0, 0.0, 0.05]
"""

MJ_SPEC = """name = "mj"
mjcf = "../descriptions/mj.xml"
tip = "hand"
"""

PYPROJECT = """[build-system]
requires = ["hatchling", "hatch-kinmodels"]
build-backend = "hatchling.build"

[project]
name = "demo-robots"
version = "1.0.0"
requires-python = ">=3.10"
dependencies = ["numpy"]

[tool.hatch.build.targets.wheel]
packages = ["demo_robots"]

[tool.hatch.build.targets.sdist]
include = ["demo_robots"]

[tool.hatch.build.hooks.kinmodels]
output = "demo_robots/models"
{extra}
[[tool.hatch.build.hooks.kinmodels.robots]]
name = "rp"
[tool.hatch.build.hooks.kinmodels.robots.dh]
joints = "RP"
a = [0.2, 0.0]
alpha = [1.5707963267948966, 0.0]
d = [0.1, 0.05]
masses = [1.0, 0.5]
coms = [[-0.1, 0.0, 0.0], [0.0, 0.0, -0.02]]
"""

HOOK_CONFIG = {
    "output": "demo_robots/models",
    "robots": [
        {
            "name": "rp",
            "dh": {
                "joints": "RP",
                "a": [0.2, 0.0],
                "alpha": [1.5707963267948966, 0.0],
                "d": [0.1, 0.05],
                "masses": [1.0, 0.5],
                "coms": [[-0.1, 0.0, 0.0], [0.0, 0.0, -0.02]],
            },
        }
    ],
}
"""The hook table of ``PYPROJECT`` as hatchling hands it to the hook."""

MODEL_FILES = ("__init__.py", "_kinmodels.json", "arm.py", "mj.py", "rp.py")


def write_project(root: Path, *, extra: str = "") -> Path:
    """Write the demo project into ``root`` (created); returns ``root``."""
    files = {
        "pyproject.toml": PYPROJECT.format(extra=extra),
        "demo_robots/__init__.py": '"""Demo robots."""\n',
        "descriptions/arm.urdf": ARM_URDF,
        "descriptions/mj.xml": MJ_XML,
        "descriptions/mj_assets.xml": MJ_ASSETS,
        "descriptions/meshes/tet.obj": TET_OBJ,
        "robot_specs/arm.toml": ARM_SPEC,
        "robot_specs/mj.toml": MJ_SPEC,
    }
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return root
