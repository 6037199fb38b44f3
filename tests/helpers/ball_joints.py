"""An arm with two ball joints, a hinge and a slide in MJCF (on a floating trunk or not)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

BODY = """<body name="a" pos="0 0 1" quat="0.9 0.1 0.2 0.3">
  <joint name="shoulder" type="ball" pos="0 0 0.1" armature="0.01"/>
  <inertial pos="0.1 0.2 0.3" mass="2" diaginertia="0.1 0.2 0.3"/>
  <body name="c" pos="0.3 0 0"><joint name="elbow" type="hinge" axis="0 1 0"/>
    <inertial pos="0.1 0 0" mass="1" diaginertia="0.01 0.02 0.03"/>
    <body name="e" pos="0.2 0.1 0"><joint name="wrist" type="ball" pos="0.05 0 0"/>
      <inertial pos="0.1 0 0.05" mass="0.7" diaginertia="0.01 0.02 0.03"/>
      <body name="hand" pos="0.2 0 0"/></body>
    <body name="f" pos="0.1 0 0.1"><joint name="slider" type="slide" axis="0 0 1"/>
      <inertial pos="0 0 0.05" mass="0.3" diaginertia="0.001 0.002 0.003"/></body>
  </body></body>"""


TRUNK = """<body name="trunk" pos="0.2 0.1 0.5"><freejoint name="root"/>
  <inertial pos="0 0 0.05" mass="4" diaginertia="0.05 0.06 0.07"/>{}</body>"""


def ball_arm_mjcf(floating: bool) -> str:
    """The MJCF text: the arm on the world, or on a trunk with a free joint."""
    body = TRUNK.format(BODY) if floating else BODY
    return f"<mujoco><worldbody>{body}</worldbody></mujoco>"


def ball_arm_request(floating: bool, name: str, kinds: frozenset[str]) -> Any:
    """The request of the arm's module ``name`` of ``kinds``: the trunk its base when
    ``floating`` (else the world), its tip the hand and ``f`` a frame."""
    from hatch_kinmodels.derive import ModelRequest
    from hatch_kinmodels.describe.mjcf import model_from_mujoco
    from tests.helpers import require

    mujoco = require("mujoco")
    m = mujoco.MjModel.from_xml_string(ball_arm_mjcf(floating))
    return ModelRequest(
        name=name,
        model=model_from_mujoco(m, name=name, source="ball.xml"),
        base="trunk" if floating else "world",
        tip="hand",
        frames=("f",),
        kinds=kinds,
        floating=floating,
    )


def ball_arm(folder: Path, floating: bool, name: str, kinds: frozenset[str]) -> tuple[Any, Any]:
    """(MuJoCo model, generated module) of ``ball_arm_request``."""
    from tests.helpers import require
    from tests.helpers.robots import python_module

    mujoco = require("mujoco")
    m = mujoco.MjModel.from_xml_string(ball_arm_mjcf(floating))
    return m, python_module(ball_arm_request(floating, name, kinds), folder, name)


def pinocchio_ball_arm(folder: Path, floating: bool) -> Any:
    """Pinocchio's model of the arm, read from the same MJCF (``buildModelFromMJCF``: the
    ball joints as ``JointModelSpherical``, the free joint as ``JointModelFreeFlyer``, the
    shoulder's armature on its three velocity entries); its q and v are the module's."""
    from tests.helpers import require

    pin = require("pinocchio")
    path = folder / ("ball_arm_floating.xml" if floating else "ball_arm.xml")
    path.write_text(ball_arm_mjcf(floating), encoding="utf-8")
    return pin.buildModelFromMJCF(str(path))


def unit_quaternions(mod: Any, q) -> Any:
    """``q`` of module ``mod`` with its base's and ball joints' quaternions normalised
    (what Pinocchio and MuJoCo take)."""
    import numpy as np

    out = np.array(q, dtype=float)
    for at in [3] * bool(mod.FLOATING) + [b[0] for b in mod._BALLS]:
        out[at : at + 4] /= np.linalg.norm(out[at : at + 4])
    return out
