"""load_urdf: URDF conventions exactly, against MuJoCo's URDF import and closed forms."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from hatch_kinmodels.describe.urdf import load_urdf
from hatch_kinmodels.errors import DescriptionError, KinModelsWarning
from hatch_kinmodels.model.transforms import quat_to_matrix, rpy_to_matrix
from tests.helpers import REPO, require
from tests.helpers.random_files import (
    mujoco_coms,
    mujoco_link_poses,
    mujoco_urdf,
    mujoco_values,
    random_urdf,
)
from tests.helpers.robots import dh_robot

LIMIT = '<limit lower="-1" upper="1" effort="1" velocity="1"/>'


def urdf(body: str, name: str = "r") -> str:
    return f'<robot name="{name}">{body}</robot>'


def two_links(joint: str = "", *, jtype: str = "revolute", extra: str = "") -> str:
    return urdf(
        '<link name="a"/><link name="b"/>'
        f'<joint name="j" type="{jtype}"><parent link="a"/><child link="b"/>{joint}</joint>' + extra
    )


# -- against MuJoCo on random robots ------------------------------------------------
@pytest.mark.parametrize("seed", range(12))
def test_random_robot_matches_mujoco(seed, write):
    text, base, tip = random_urdf(seed, n_joints=int(3 + seed % 5), mimic_on_chain=seed % 3 == 0)
    model = load_urdf(write(text))
    mj = mujoco.MjModel.from_xml_string(text)
    assert model.root == "root"
    rng = np.random.default_rng(seed)
    for _ in range(3):
        values = mujoco_values(mj, rng)
        assert len(values) >= len(model.chain(base, tip).variables)
        full = model.joint_values(values)
        for joint in model.joints:  # MuJoCo's qpos of mimic followers follows the model
            if joint.mimic is not None:
                values[joint.name] = full[joint.name]
        ours = model.link_poses(values)
        theirs = mujoco_link_poses(mj, values)
        assert set(ours) == {link.name for link in model.links}
        for name, pose in ours.items():
            np.testing.assert_allclose(pose, theirs[name], rtol=0, atol=1e-12, err_msg=name)
        coms = mujoco_coms(mj, values)
        for link in model.links:
            com_world = ours[link.name][:3, :3] @ np.array(link.com) + ours[link.name][:3, 3]
            b = mj.body(link.name).id
            if link.mass > 0:
                np.testing.assert_allclose(com_world, coms[link.name], rtol=0, atol=1e-12)
            assert abs(mj.body_mass[b] - link.mass) <= 1e-12
    for link in model.links:
        if link.mass > 0:
            b = mj.body(link.name).id
            r = quat_to_matrix(mj.body_iquat[b])
            inertia = r @ np.diag(mj.body_inertia[b]) @ r.T
            np.testing.assert_allclose(np.array(link.inertia), inertia, rtol=0, atol=1e-12)
    chain = model.chain(base, tip)
    assert chain.joints[0].parent == base and chain.joints[-1].child == tip


def test_chain_and_branches(write):
    text, base, tip = random_urdf(3, n_joints=5)
    model = load_urdf(write(text))
    chain = model.chain(base, tip)
    assert [j.name for j in chain.movable] == [f"j{i}" for i in range(1, 6)]
    assert "finger_b_joint" not in [j.name for j in chain.joints]
    assert model.joint("finger_b_joint").mimic.leader == "finger_a_joint"
    assert "hand" in model.subtree(tip)


# -- conventions ----------------------------------------------------------------------
def test_origin_rpy_and_axis_default(write):
    rpy = (0.3, -1.1, 2.5)
    model = load_urdf(
        write(two_links(f'<origin xyz="0.1 -0.2 0.3" rpy="{rpy[0]} {rpy[1]} {rpy[2]}"/>{LIMIT}'))
    )
    joint = model.joint("j")
    expected = np.eye(4)
    expected[:3, :3] = rpy_to_matrix(rpy)
    expected[:3, 3] = (0.1, -0.2, 0.3)
    assert np.array_equal(np.array(joint.origin), expected)
    assert joint.axis == (1.0, 0.0, 0.0)
    assert (joint.lower, joint.upper) == (-1.0, 1.0)
    # closed form: Rz Ry Rx
    cr, sr, cp, sp, cy, sy = (f(a) for a in rpy for f in (math.cos, math.sin))
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    np.testing.assert_allclose(expected[:3, :3], rz @ ry @ rx, atol=1e-15)


def test_exact_quarter_turns(write):
    model = load_urdf(write(two_links(f'<origin rpy="0 {math.pi / 2} 0"/>{LIMIT}')))
    r = np.array(model.joint("j").origin)[:3, :3]
    assert np.array_equal(r, [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])


def test_no_origin_is_identity(write):
    model = load_urdf(write(two_links(LIMIT, jtype="revolute")))
    assert np.array_equal(np.array(model.joint("j").origin), np.eye(4))


def test_non_unit_axis_normalised_with_warning(write):
    with pytest.warns(KinModelsWarning, match=r"joint 'j' has a non-unit axis"):
        model = load_urdf(write(two_links(f'<axis xyz="0 3 4"/>{LIMIT}')))
    assert model.joint("j").axis == (0.0, 0.6, 0.8)


@pytest.mark.parametrize("axis", ["0 0 0", "1e-12 0 0", "nan 0 1", "inf 0 0"])
def test_bad_axis_refused(axis, write):
    with pytest.raises(DescriptionError, match=r"robot.urdf: joint 'j' has axis .* non-zero"):
        load_urdf(write(two_links(f'<axis xyz="{axis}"/>{LIMIT}')))


def test_axis_of_fixed_joint_ignored(write):
    model = load_urdf(write(two_links('<axis xyz="0 0 0"/>', jtype="fixed")))
    assert model.joint("j").type == "fixed"


def test_continuous_unlimited_and_missing_limit(write):
    model = load_urdf(write(two_links(LIMIT, jtype="continuous")))
    assert (model.joint("j").lower, model.joint("j").upper) == (-math.inf, math.inf)
    model = load_urdf(write(two_links("", jtype="prismatic")))
    assert (model.joint("j").lower, model.joint("j").upper) == (-math.inf, math.inf)
    model = load_urdf(write(two_links('<limit effort="1" velocity="1"/>')))
    assert (model.joint("j").lower, model.joint("j").upper) == (0.0, 0.0)


def test_mimic_defaults_and_values(write):
    text = urdf(
        '<link name="a"/><link name="b"/><link name="c"/>'
        f'<joint name="j1" type="revolute"><parent link="a"/><child link="b"/>{LIMIT}</joint>'
        '<joint name="j2" type="continuous"><parent link="b"/><child link="c"/>'
        '<mimic joint="j1"/></joint>'
    )
    model = load_urdf(write(text))
    mimic = model.joint("j2").mimic
    assert (mimic.leader, mimic.multiplier, mimic.offset) == ("j1", 1.0, 0.0)
    text = text.replace('<mimic joint="j1"/>', '<mimic joint="j1" multiplier="-2" offset="0.5"/>')
    model = load_urdf(write(text))
    assert model.joint_values({"j1": 0.25})["j2"] == pytest.approx(0.0)
    assert model.chain("a", "c").variables == ("j1",)


def test_inertial_rotated_into_link_frame(write):
    rpy = (0.4, 0.2, -0.7)
    text = urdf(
        '<link name="a"><inertial>'
        f'<origin xyz="0.1 0.2 0.3" rpy="{rpy[0]} {rpy[1]} {rpy[2]}"/><mass value="2.5"/>'
        '<inertia ixx="1" ixy="0.1" ixz="0.2" iyy="2" iyz="0.3" izz="3"/></inertial></link>'
    )
    link = load_urdf(write(text)).link("a")
    r = rpy_to_matrix(rpy)
    inertia = np.array([[1, 0.1, 0.2], [0.1, 2, 0.3], [0.2, 0.3, 3]])
    assert link.mass == 2.5
    assert link.com == (0.1, 0.2, 0.3)
    np.testing.assert_allclose(np.array(link.inertia), r @ inertia @ r.T, rtol=0, atol=1e-15)


def test_link_without_inertial_is_massless(write):
    model = load_urdf(write(two_links(LIMIT)))
    assert model.link("b").mass == 0.0 and model.link("b").com == (0.0, 0.0, 0.0)


def test_robot_name_and_source(write):
    path = write(two_links(LIMIT, extra=""), "arm.urdf")
    model = load_urdf(path)
    assert model.name == "r" and model.source == str(path)
    assert load_urdf(path, source="descr/arm.urdf").source == "descr/arm.urdf"


@pytest.mark.parametrize("jtype", ["floating", "planar"])
def test_floating_and_planar_held(jtype, write):
    text = urdf(
        '<link name="w"/><link name="a"/><link name="b"/>'
        f'<joint name="free" type="{jtype}"><parent link="w"/><child link="a"/>'
        '<origin xyz="1 2 3"/></joint>'
        f'<joint name="j" type="revolute"><parent link="a"/><child link="b"/>{LIMIT}</joint>'
    )
    model = load_urdf(write(text))
    joint = model.joint("free")
    assert joint.type == "fixed" and joint.held == jtype
    assert np.array_equal(model.link_poses()["b"][:3, 3], [1.0, 2.0, 3.0])
    assert model.chain("a", "b").variables == ("j",)
    with pytest.raises(DescriptionError, match=rf"joint 'free' is a {jtype} joint on the chain"):
        model.chain("w", "b")


# -- bad input: one line naming the file and the joint or link -------------------------
BAD = [
    ("<robot name='r'><link name='a'></robot>", r"line 1: XML does not parse"),
    ("<robots name='r'/>", r"root element is <robots>"),
    ("<robot><link name='a'/></robot>", r"<robot> has no name"),
    ("<robot name='r'><link/></robot>", r"a <link> without a name \(line 1\) has no name"),
    ("<robot name='r'><link name='a'/><link name='a'/></robot>", r"link 'a' is defined twice"),
    (two_links(LIMIT, jtype="hinge"), r"joint 'j' \(line 1\) has type 'hinge'; URDF joint"),
    (
        urdf('<link name="a"/><joint name="j" type="fixed"><child link="a"/></joint>'),
        r"joint 'j' \(line 1\) has no <parent link=...>",
    ),
    (
        urdf(
            '<link name="a"/><joint name="j" type="fixed"><parent link="a"/>'
            '<child link="zz"/></joint>'
        ),
        r"joint 'j' names child link 'zz', which is not defined; links are: a",
    ),
    (two_links(f'<origin xyz="1 2"/>{LIMIT}'), r"joint 'j' \(line 1\) has origin xyz='1 2'"),
    (two_links(f'<origin rpy="a b c"/>{LIMIT}'), r"has origin rpy='a b c'; expected 3 numbers"),
    (
        two_links(f'<origin xyz="nan 0 0"/>{LIMIT}'),
        r"joint 'j' \(line 1\) has a non-finite origin xyz='nan 0 0'",
    ),
    (two_links('<limit lower="x" effort="1" velocity="1"/>'), r"has limit lower='x'"),
    (two_links('<mimic multiplier="2"/>' + LIMIT), r"has <mimic> without joint"),
    (two_links('<mimic joint="nope"/>' + LIMIT), r"joint 'j' mimics joint 'nope', which is not"),
    (
        urdf('<link name="a"><inertial><mass value="-1"/></inertial></link>'),
        r"link 'a' has a negative mass -1.0",
    ),
    (
        urdf('<link name="a"><inertial><inertia ixx="1"/></inertial></link>'),
        r"link 'a' \(line 1\) has <inertial> without <mass>",
    ),
    (
        urdf('<link name="a"><inertial><mass value="1"/><inertia ixx="1"/></inertial></link>'),
        r"link 'a' \(line 1\) has inertia ixy=None; expected 1 number",
    ),
    (
        urdf(
            '<link name="a"/><link name="b"/>'
            '<joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>'
            '<joint name="k" type="fixed"><parent link="b"/><child link="a"/></joint>'
        ),
        r"(cycle|links have no parent|two parents)",
    ),
    (
        urdf('<link name="a"/><link name="b"/>'),
        r"the links must form one tree, but 2 links have no parent: a, b",
    ),
    (
        urdf(
            '<link name="a"/><link name="b"/><link name="c"/>'
            '<joint name="j" type="fixed"><parent link="a"/><child link="c"/></joint>'
            '<joint name="k" type="fixed"><parent link="b"/><child link="c"/></joint>'
        ),
        r"link 'c' has two parents: joint 'j' and joint 'k'",
    ),
    (
        urdf(
            '<link name="a"/><link name="b"/><link name="c"/>'
            f'<joint name="j" type="revolute"><parent link="a"/><child link="b"/>{LIMIT}'
            '<mimic joint="k"/></joint>'
            f'<joint name="k" type="revolute"><parent link="b"/><child link="c"/>{LIMIT}'
            '<mimic joint="j"/></joint>'
        ),
        r"mimic joints form a loop through joint",
    ),
    (
        urdf(
            '<link name="a"/><link name="b"/><link name="c"/>'
            '<joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>'
            f'<joint name="k" type="revolute"><parent link="b"/><child link="c"/>{LIMIT}'
            '<mimic joint="j"/></joint>'
        ),
        r"joint 'k' mimics joint 'j', which is fixed",
    ),
    (
        urdf('<link name="a"><inertial><mass value="nan"/></inertial></link>'),
        r"link 'a' has a non-finite mass, com or inertia",
    ),
    (two_links('<limit lower="nan" upper="1" effort="1" velocity="1"/>'), r"has a NaN limit"),
]


@pytest.mark.parametrize(("text", "message"), BAD)
def test_bad_urdf_one_line(text, message, write):
    with pytest.raises(DescriptionError, match=message) as info:
        load_urdf(write(text))
    line = str(info.value)
    assert line.startswith(str(write(text))) and "\n" not in line


def test_missing_file(tmp_path):
    with pytest.raises(DescriptionError, match=r"^nothere.urdf: file not found$"):
        load_urdf("nothere.urdf")


# -- the description files in robot_specs/ ---------------------------------------------------
SPECS = REPO / "robot_specs"
HALF = math.pi / 2
UR5_DH = dict(
    a=[0, -0.425, -0.39225, 0, 0, 0],
    alpha=[HALF, 0, 0, HALF, -HALF, 0],
    d=[0.089159, 0, 0, 0.10915, 0.09465, 0.0823],
    masses=[3.7, 8.393, 2.275, 1.219, 1.219, 0.1879],
    coms=[[0, -0.02561, 0.00193], [0.2125, 0, 0.11336], [0.15, 0, 0.0265],
          [0, -0.0018, 0.01634], [0, 0.0018, 0.01634], [0, 0, -0.001159]],
)  # fmt: skip
UR5_JOINTS = ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint"]
UR5_JOINTS += ["wrist_1_joint", "wrist_2_joint", "wrist_3_joint"]
UR5_LINKS = ["shoulder_link", "upper_arm_link", "forearm_link"]
UR5_LINKS += ["wrist_1_link", "wrist_2_link", "wrist_3_link"]


@pytest.mark.parametrize("robot", ["ur5/ur5.urdf", "panda/panda.urdf"])
def test_spec_urdfs_match_mujoco(robot):
    path = SPECS / robot
    model = load_urdf(path)
    mj = mujoco_urdf(path.read_text())
    rng = np.random.default_rng(7)
    for _ in range(3):
        values = mujoco_values(mj, rng)
        values.update({k: v for k, v in model.joint_values(values).items() if k in values})
        ours, theirs = model.link_poses(values), mujoco_link_poses(mj, values)
        for name, pose in ours.items():
            np.testing.assert_allclose(pose, theirs[name], rtol=0, atol=1e-12, err_msg=name)


def test_ur5_urdf_matches_published_dh():
    model = load_urdf(SPECS / "ur5/ur5.urdf")
    dh = dh_robot(UR5_DH)
    chain = model.chain("base_link", "tool0")
    assert chain.variables == tuple(UR5_JOINTS)
    rng = np.random.default_rng(5)
    for _ in range(5):
        q = rng.uniform(-3, 3, 6)
        ours = model.link_poses(dict(zip(UR5_JOINTS, q, strict=True)))
        ref = dh.link_poses({f"joint{i + 1}": q[i] for i in range(6)})
        np.testing.assert_allclose(ours["tool0"], ref["tool"], rtol=0, atol=1e-12)
        for i, name in enumerate(UR5_LINKS):  # published coms are in DH frames
            link, ref_link = model.link(name), dh.link(f"link{i + 1}")
            com = ours[name][:3, :3] @ np.array(link.com) + ours[name][:3, 3]
            ref_com = ref[f"link{i + 1}"][:3, :3] @ np.array(ref_link.com)
            ref_com += ref[f"link{i + 1}"][:3, 3]
            np.testing.assert_allclose(com, ref_com, rtol=0, atol=1e-12)
            assert link.mass == ref_link.mass


def test_panda_urdf_matches_published_dh():
    model = load_urdf(SPECS / "panda/panda.urdf")
    dh = dh_robot(
        dict(
            a=[0, 0, 0, 0.0825, -0.0825, 0, 0.088],
            d=[0.333, 0, 0.316, 0, 0.384, 0, 0],
            alpha=[0, -HALF, HALF, HALF, -HALF, HALF, HALF],
            convention="modified",
            tool=[[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0.107], [0, 0, 0, 1]],
        )
    )
    joints = [f"panda_joint{i}" for i in range(1, 8)]
    assert model.chain("panda_link0", "panda_link8").variables == tuple(joints)
    np.testing.assert_allclose(
        model.link_poses()["panda_link8"][:3, 3], [0.088, 0.0, 0.926], rtol=0, atol=1e-15
    )
    rng = np.random.default_rng(6)
    for _ in range(5):
        q = rng.uniform(-2.8, 2.8, 7)
        ours = model.link_poses(dict(zip(joints, q, strict=True)))
        ref = dh.link_poses({f"joint{i + 1}": q[i] for i in range(7)})
        np.testing.assert_allclose(ours["panda_link8"], ref["tool"], rtol=0, atol=1e-12)
    finger = model.joint("panda_finger_joint2")
    assert finger.mimic.leader == "panda_finger_joint1"
    assert {"panda_hand", "panda_leftfinger"} <= set(model.subtree("panda_link8"))


def test_hostile_names_come_back_exactly(write):
    """Quotes, backslashes, newlines and non-ASCII in names are kept as they are."""
    odd = "a&quot;b'c\\d&#10;e ü &lt;&amp;"
    text = urdf(
        f'<link name="{odd}"/><link name="x"/>'
        f'<joint name="{odd}j" type="fixed"><parent link="{odd}"/><child link="x"/></joint>'
    )
    model = load_urdf(write(text))
    expected = "a\"b'c\\d\ne ü <&"
    assert model.root == expected
    assert model.joint(expected + "j").parent == expected


@pytest.mark.parametrize("seed", range(6))
def test_random_robot_matches_pinocchio(seed, write):
    """A second, independent URDF reader: Pinocchio's frame placements."""
    pin = require("pinocchio")
    text, _, _ = random_urdf(seed, n_joints=5, mujoco=False, mimic_on_chain=seed % 2 == 0)
    model = load_urdf(write(text))
    reference = pin.buildModelFromXML(text)
    data = reference.createData()
    rng = np.random.default_rng(seed)
    for _ in range(3):
        values = {j.name: rng.uniform(-2, 2) for j in model.joints if j.movable and not j.mimic}
        full = model.joint_values(values)
        q = pin.neutral(reference)
        for jid in range(1, reference.njoints):
            joint, value = reference.joints[jid], full[reference.names[jid]]
            if joint.nq == 2:  # continuous: (cos, sin)
                q[joint.idx_q : joint.idx_q + 2] = [math.cos(value), math.sin(value)]
            else:
                q[joint.idx_q] = value
        pin.framesForwardKinematics(reference, data, q)
        ours = model.link_poses(values)
        bodies = [f for f in range(reference.nframes) if reference.frames[f].type == pin.BODY]
        assert len(bodies) == len(model.links)
        for f in bodies:
            np.testing.assert_allclose(
                data.oMf[f].homogeneous, ours[reference.frames[f].name], rtol=0, atol=1e-12
            )
