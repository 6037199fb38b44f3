"""load_mjcf: MuJoCo's compiled model, exactly, against mj_kinematics."""

from __future__ import annotations

import math
import sys

import mujoco
import numpy as np
import pytest

from hatch_kinmodels.describe.mjcf import load_mjcf
from hatch_kinmodels.errors import DescriptionError, KinModelsError
from hatch_kinmodels.model.transforms import quat_to_matrix
from tests import helpers
from tests.helpers import REPO
from tests.helpers.random_files import (
    body_names,
    mujoco_coms,
    mujoco_link_poses,
    mujoco_values,
    random_mjcf,
    write_files,
)


def mjcf(body: str, head: str = "") -> str:
    return f'<mujoco model="m">{head}<worldbody>{body}</worldbody></mujoco>'


@pytest.fixture
def write(tmp_path):
    """``write(data, name="robot.xml")``: an MJCF file in the test's folder."""
    return lambda data, name="robot.xml": helpers.write(tmp_path / name, data)


def compare(model, mj, rng, rounds=3):
    """Every body pose, mass, com and inertia of ``model`` equals MuJoCo's."""
    for _ in range(rounds):
        values = mujoco_values(mj, rng)
        assert values or mj.njnt == 0
        ours = model.link_poses(values)
        theirs = mujoco_link_poses(mj, values)
        coms = mujoco_coms(mj, values)
        for name, pose in theirs.items():
            np.testing.assert_allclose(ours[name], pose, rtol=0, atol=1e-12, err_msg=name)
            link = model.link(name)
            if link.mass > 0:
                com = ours[name][:3, :3] @ np.array(link.com) + ours[name][:3, 3]
                np.testing.assert_allclose(com, coms[name], rtol=0, atol=1e-12, err_msg=name)
    for b, name in enumerate(body_names(mj)):
        link = model.link(name)
        assert link.mass == pytest.approx(mj.body_mass[b], abs=1e-15)
        if link.mass > 0:
            r = quat_to_matrix(mj.body_iquat[b])
            inertia = r @ np.diag(mj.body_inertia[b]) @ r.T
            np.testing.assert_allclose(np.array(link.inertia), inertia, rtol=0, atol=1e-12)


@pytest.mark.parametrize("seed", range(16))
def test_random_robot_matches_mujoco(seed, tmp_path):
    files = seed % 2 == 1
    text, base, tip = random_mjcf(seed, n_bodies=2 + seed % 5, files=files)
    path = write_files(tmp_path, text if files else {"robot.xml": text})
    model = load_mjcf(path)
    mj = mujoco.MjModel.from_xml_path(str(path))
    assert model.root == "world" and model.name == f"random{seed}"
    compare(model, mj, np.random.default_rng(seed))
    chain = model.chain(base, tip)
    assert set(chain.variables) <= set(mujoco_values(mj, np.random.default_rng(0)))
    assert "finger" not in chain.variables


ARM = """
<mujoco model="arm">
  <compiler angle="degree" eulerseq="zyx"/>
  <default>
    <default class="arm"><joint type="hinge" axis="0 1 0" range="-90 90"/></default>
  </default>
  <worldbody>
    <body name="base" pos="0 0 0.1" euler="90 0 0" childclass="arm">
      <geom type="box" size="0.1 0.1 0.05"/>
      <body name="upper" pos="0 0 0.2">
        <joint name="shoulder" pos="0 0 -0.05" ref="30"/>
        <joint name="twist" type="hinge" axis="0 0 1" range="0 0" limited="false"/>
        <joint name="lift" type="slide" axis="0 0 2" range="-0.1 0.1"/>
        <geom type="capsule" fromto="0 0 0 0 0 0.3" size="0.03"/>
        <frame pos="0 0 0.3" euler="0 0 45">
          <body name="tip"><inertial pos="0 0 0.01" mass="0.5" diaginertia="1e-3 1e-3 1e-3"/></body>
        </frame>
        <body><geom size="0.02"/><joint type="ball" range="0 60"/></body>
      </body>
    </body>
  </worldbody>
</mujoco>
"""


def test_hand_written_arm(write):
    path = write(ARM)
    model = load_mjcf(path)
    mj = mujoco.MjModel.from_xml_path(str(path))
    compare(model, mj, np.random.default_rng(0))
    shoulder = model.joint("shoulder")
    assert shoulder.type == "revolute"
    assert shoulder.parent == "base" and shoulder.child == "upper/shoulder"
    assert shoulder.axis == (0.0, 1.0, 0.0) and shoulder.pivot == (0.0, 0.0, -0.05)
    assert shoulder.reference == pytest.approx(math.radians(30), abs=1e-15)
    assert (shoulder.lower, shoulder.upper) == pytest.approx((-math.pi / 2, math.pi / 2))
    twist, lift = model.joint("twist"), model.joint("lift")
    assert twist.type == "continuous" and twist.parent == "upper/shoulder"
    assert twist.child == "upper/twist" and np.array_equal(np.array(twist.origin), np.eye(4))
    assert lift.type == "prismatic" and lift.child == "upper" and lift.axis == (0.0, 0.0, 1.0)
    assert model.link("upper/shoulder").mass == 0.0
    assert model.joint("tip/weld").type == "fixed"
    chain = model.chain("world", "tip")
    assert chain.variables == ("shoulder", "twist", "lift")
    # the unnamed ball body: deterministic names, a ball joint (its range is not read)
    ball = model.joint("joint3")
    assert ball.type == "ball" and ball.held is None and ball.child == "body4"
    assert (ball.nq, ball.nv) == (4, 3) and ball.lower == -math.inf
    assert model.chain("world", "body4").variables[-1] == "joint3"


def test_generated_names_do_not_collide(write):
    text = mjcf(
        '<body><joint/><geom size="0.1"/></body>'
        '<body name="body1"><joint name="joint0" type="slide"/><joint/><geom size="0.1"/></body>'
    )
    model = load_mjcf(write(text))
    names = {link.name for link in model.links}
    assert names == {"world", "body1_", "body1", "body1/joint0"}
    assert {j.name for j in model.joints} == {"joint0", "joint0_", "joint2"}
    assert model.joint("joint0_").child == "body1_"


def test_free_joint_held_at_qpos0(write):
    text = mjcf(
        '<body name="f" pos="1 2 3" euler="0.1 0.2 0.3"><freejoint name="fj"/>'
        '<geom size="0.1"/><body name="g" pos="0 0 1"><joint name="h"/><geom size="0.1"/>'
        "</body></body>"
    )
    path = write(text)
    model = load_mjcf(path)
    mj = mujoco.MjModel.from_xml_path(str(path))
    assert model.joint("fj").held == "free"
    compare(model, mj, np.random.default_rng(1))
    assert model.chain("f", "g").variables == ("h",)
    with pytest.raises(DescriptionError, match=r"joint 'fj' is a free joint on the chain"):
        model.chain("world", "g")


def test_compile_error_is_one_line(write):
    path = write(mjcf('<body><joint type="hinge" foo="1"/><geom size="1"/></body>'))
    with pytest.raises(DescriptionError) as info:
        load_mjcf(path)
    message = str(info.value)
    assert message.startswith(f"{path}: MuJoCo cannot compile the model: Schema violation")
    assert "unrecognized attribute: 'foo'" in message and "line 1" in message
    assert "\n" not in message


def test_massless_moving_body_error_passed_on(write):
    path = write(mjcf('<body name="b"><joint name="j"/></body>'))
    with pytest.raises(DescriptionError, match=r"mass and inertia of moving bodies .* 'b'"):
        load_mjcf(path)


def test_not_xml(write):
    path = write("<mujoco><worldbody></mujoco>")
    with pytest.raises(DescriptionError, match=r"robot.xml: line 1: XML does not parse"):
        load_mjcf(path)


def test_source_and_default_name(write):
    path = write('<mujoco><worldbody><body name="a"/></worldbody></mujoco>', "thing.xml")
    model = load_mjcf(path, source="descr/thing.xml")
    assert model.source == "descr/thing.xml" and model.name == "thing"
    assert load_mjcf(path).source == str(path)


def test_missing_mujoco(write, monkeypatch):
    monkeypatch.setitem(sys.modules, "mujoco", None)
    path = write(mjcf(""))
    with pytest.raises(
        KinModelsError, match=r'needs MuJoCo.*pip install "hatch-kinmodels\[mjcf\]"'
    ):
        load_mjcf(path)


def test_missing_file():
    with pytest.raises(DescriptionError, match=r"^nothere.xml: file not found$"):
        load_mjcf("nothere.xml")


def test_spec_arm6_matches_mujoco():
    path = REPO / "robot_specs" / "arm6" / "arm6.xml"
    model = load_mjcf(path)
    compare(model, mujoco.MjModel.from_xml_path(str(path)), np.random.default_rng(2))
    chain = model.chain("base", "flange")
    assert chain.variables == tuple(f"joint{i}" for i in range(1, 7))
    assert model.joint("joint3").reference == pytest.approx(math.pi / 2, abs=1e-15)
    assert model.joint("camera_ball").type == "ball"
