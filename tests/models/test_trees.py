"""Several frames and branching robots in one model, against Pinocchio and MuJoCo.

A module covers the subtree from its base to its tip and every frame: the joint
variables are the movable joints on those paths (depth first, in the description's
order), a variable moves every joint it drives (a mimic leader off the paths with it),
and gravity and dynamics count every body the variables move: a torso joint carries
both arms, a gripper variable both fingers.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from hatch_kinmodels.errors import KinModelsError
from hatch_kinmodels.model import Joint, Link, Mimic, RobotModel
from hatch_kinmodels.model.transforms import as_matrix4, make_transform, rpy_to_matrix
from tests.helpers import require
from tests.helpers.dynamics import MujocoDynamics, PinocchioDynamics, assert_frames_like_mujoco
from tests.helpers.robots import CORIOLIS, generate_module, random_model, to_mjcf

TOL = 1e-9
require("pinocchio")


generate = generate_module


def _origin(xyz, rpy=(0.0, 0.0, 0.0)):
    return as_matrix4(make_transform(rpy_to_matrix(rpy), xyz))


def _body(name, mass, com):
    d = 0.002 + 0.01 * mass
    return Link(name, mass=mass, com=com, inertia=((d, 0, 0), (0, 1.3 * d, 0), (0, 0, 0.7 * d)))


def bimanual() -> RobotModel:
    """A torso joint carrying two 3-joint arms, each ending in a two-finger gripper whose
    second finger mimics the first."""
    links = [Link("world"), _body("torso", 8.0, (0.0, 0.0, 0.3))]
    joints = [Joint("waist", "revolute", "world", "torso", _origin((0, 0, 0.8)), (0.0, 0.0, 1.0))]
    for side, y in (("left", 0.25), ("right", -0.25)):
        parent = "torso"
        for k, axis in enumerate(((0.0, 1.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0))):
            child = f"{side}_l{k}"
            xyz = (0.0, y, 0.45) if k == 0 else (0.28, 0.0, 0.0)
            links.append(_body(child, 2.0 - 0.4 * k, (0.12, 0.01 * (k + 1), 0.0)))
            joints.append(Joint(f"{side}_j{k}", "revolute", parent, child, _origin(xyz), axis))
            parent = child
        links.append(Link(f"{side}_hand"))
        joints.append(Joint(f"{side}_wrist", "fixed", parent, f"{side}_hand", _origin((0.1, 0, 0))))
        for f, sign in ((1, 1.0), (2, -1.0)):
            finger = f"{side}_finger{f}"
            links.append(_body(finger, 0.15, (0.03, 0.0, 0.0)))
            mimic = Mimic(f"{side}_finger_joint1", -1.0, 0.0) if f == 2 else None
            joints.append(
                Joint(f"{side}_finger_joint{f}", "prismatic", f"{side}_hand", finger,
                      _origin((0.02, 0.0, 0.0)), (0.0, sign, 0.0), lower=0.0, upper=0.04,
                      mimic=mimic)
            )  # fmt: skip
    return RobotModel(
        name="bimanual", source="bimanual.urdf", links=tuple(links), joints=tuple(joints)
    )


def states(mod, seed, count=3):
    rng = np.random.default_rng(seed)
    n = mod.NJ
    return [tuple(rng.uniform(-1.0, 1.0, n) for _ in range(3)) for _ in range(count)]


def frames_reference(ref: PinocchioDynamics, frames, q):
    """Poses and Jacobians (base = root frame here) of ``frames`` from Pinocchio."""
    pin, m, d = ref.pin, ref.m, ref.d
    qq = ref._q(q)
    pin.forwardKinematics(m, d, qq)
    pin.updateFramePlacements(m, d)
    Ts, Js = [], []
    for name in frames:
        fid = m.getFrameId(name)
        Ts.append(d.oMf[fid].homogeneous)
        Js.append(pin.computeFrameJacobian(m, d, qq, fid, pin.LOCAL_WORLD_ALIGNED) @ ref.G)
    return np.array(Ts), np.array(Js)


def test_bimanual_hands_against_pinocchio(tmp_path):
    """Both hands and a finger of each: the waist carries both arms; each gripper
    variable moves both of its fingers."""
    model = bimanual()
    frames = ("left_hand", "right_hand", "left_finger2", "right_finger2")
    mod = generate(tmp_path, model, "world", "left_hand", "bim", frames, kinds=CORIOLIS)
    assert mod.JOINT_NAMES == (
        "waist", "left_j0", "left_j1", "left_j2", "left_finger_joint1",
        "right_j0", "right_j1", "right_j2", "right_finger_joint1",
    )  # fmt: skip
    assert frames == mod.FRAMES and mod.TIP == "left_hand"
    ref = PinocchioDynamics(model, "world", "left_hand", mod.JOINT_NAMES)
    for q, qd, qdd in states(mod, 1):
        T, J = mod.fk_jacobian_frames(q)
        T_ref, J_ref = frames_reference(ref, frames, q)
        np.testing.assert_allclose(T, T_ref, rtol=0, atol=TOL)
        np.testing.assert_allclose(J, J_ref, rtol=0, atol=TOL)
        np.testing.assert_allclose(mod.fk(q), T_ref[0], rtol=0, atol=TOL)
        r = ref(q, qd, qdd)
        np.testing.assert_allclose(mod.gravity(q), r["g"], rtol=0, atol=TOL)
        np.testing.assert_allclose(mod.mass_matrix(q), r["M"], rtol=0, atol=TOL)
        np.testing.assert_allclose(mod.bias(q, qd), r["bias"], rtol=0, atol=TOL)
        np.testing.assert_allclose(mod.inverse_dynamics(q, qd, qdd), r["tau"], rtol=0, atol=TOL)
        np.testing.assert_allclose(mod.coriolis_matrix(q, qd), r["C"], rtol=0, atol=TOL)
    # columns of joints that do not move a frame are zero: the left hand and the right arm
    _, J = mod.fk_jacobian_frames(states(mod, 2)[0][0])
    assert not J[0][:, 5:].any() and not J[1][:, 1:5].any()


def test_mimic_leader_off_the_chain_moves(tmp_path):
    """A chain to the mimic finger: its leader (the other finger) is the variable, and
    its own joint moves too, so gravity counts both fingers (the 0.3 N of issue 15)."""
    model = bimanual()
    mod = generate(tmp_path, model, "torso", "left_finger2", "grip")
    assert mod.JOINT_NAMES == ("left_j0", "left_j1", "left_j2", "left_finger_joint1")
    ref = PinocchioDynamics(model, "torso", "left_finger2", mod.JOINT_NAMES)
    for q, _, _ in states(mod, 3):
        np.testing.assert_allclose(mod.gravity(q), ref(q, q, q)["g"], rtol=0, atol=TOL)
    # closed form: both fingers (0.15 kg each) slide along the hand's y axis, which the
    # x joint tilts up by 0.5 rad; holding the leader would count one finger only
    q = np.array([0.0, 0.5, 0.0, 0.02])
    np.testing.assert_allclose(mod.gravity(q)[3], 2 * 0.15 * 9.81 * math.sin(0.5), atol=1e-12)


@pytest.mark.parametrize(
    "seed", [0, pytest.param(5, marks=pytest.mark.seeds), pytest.param(9, marks=pytest.mark.seeds)]
)
def test_random_trees_all_frames_against_mujoco(tmp_path, seed):
    """Random trees, every link a frame: poses, Jacobians and dynamics against MuJoCo."""
    require("mujoco")
    model, base, tip = random_model(seed, n=3, branches=3, pivots=True)
    frames = tuple(name for name in model.subtree(base)[1:])
    mod = generate(tmp_path, model, base, tip, f"t{seed}", frames, kinds=CORIOLIS)
    assert frames == mod.FRAMES
    xml = to_mjcf(model)
    ref = MujocoDynamics(model, xml, base, tip, mod.JOINT_NAMES)

    for q, qd, qdd in states(mod, seed):
        r = ref(q, qd, qdd)
        np.testing.assert_allclose(mod.mass_matrix(q), r["M"], rtol=0, atol=TOL)
        np.testing.assert_allclose(mod.bias(q, qd), r["bias"], rtol=0, atol=TOL)
        assert_frames_like_mujoco(mod, ref, q, TOL)


def test_frames_batch_equals_single_calls(tmp_path):
    model = bimanual()
    frames = ("left_hand", "right_finger1", "torso")
    mod = generate(tmp_path, model, "world", "right_hand", "b2", frames)
    Q = np.random.default_rng(4).uniform(-1, 1, (4200, mod.NJ))
    T, J = mod.fk_jacobian_frames(Q)
    assert T.shape == (4200, 3, 4, 4) and J.shape == (4200, 3, 6, mod.NJ)
    np.testing.assert_array_equal(mod.fk_frames(Q), T)
    np.testing.assert_array_equal(mod.jacobian_frames(Q), J)
    for k in (0, 4095, 4096, 4199):
        np.testing.assert_allclose(T[k], mod.fk_frames(Q[k]), rtol=0, atol=1e-15)
        np.testing.assert_allclose(J[k], mod.jacobian_frames(Q[k]), rtol=0, atol=1e-15)
    # the torso frame moves with the waist only
    assert not J[:, 2, :, 1:].any()


# -- specs --------------------------------------------------------------------------------


def write_project(tmp_path: Path, frames_toml: str, tip: str | None = "left_hand") -> Path:
    from tests.helpers.robots import to_urdf

    (tmp_path / "robot_specs").mkdir()
    (tmp_path / "bim.urdf").write_text(to_urdf(bimanual()))
    tip_line = f'tip = "{tip}"\n' if tip else ""
    (tmp_path / "robot_specs" / "bim.toml").write_text(
        f'urdf = "../bim.urdf"\n{tip_line}{frames_toml}\n'
    )
    (tmp_path / "pyproject.toml").write_text('[project]\nname = "x"\nversion = "1"\n')
    return tmp_path / "robot_specs" / "bim.toml"


def load(tmp_path, frames_toml, tip="left_hand"):
    from hatch_kinmodels.pipeline.generate import build_request
    from hatch_kinmodels.spec import load_spec_file

    spec = load_spec_file(write_project(tmp_path, frames_toml, tip), root=tmp_path)
    return spec, build_request(spec)


def test_frames_all_is_every_link_below_the_base_depth_first(tmp_path):
    _, request = load(tmp_path, 'frames = "all"\nbase = "torso"')
    model = bimanual()
    assert request.frames == model.subtree("torso")[1:]
    assert request.frames[:5] == ("left_l0", "left_l1", "left_l2", "left_hand", "left_finger1")


def test_frames_without_tip_make_the_first_the_tip(tmp_path):
    spec, request = load(tmp_path, 'frames = ["right_hand", "left_hand"]', tip=None)
    assert spec.tip == "right_hand" and request.tip == "right_hand"
    assert request.frames == ("right_hand", "left_hand")


@pytest.mark.parametrize(
    ("frames_toml", "message"),
    [
        ('frames = ["left_hand", "left_hand"]', r"`frames` .* lists frame 'left_hand' twice"),
        ('frames = ["nowhere"]', r"`frames` .*link 'nowhere' is not in the description"),
        ('frames = ["world"]\nbase = "torso"', r"`frames` .*'world' is not below link 'torso'"),
        ("frames = []", r"`frames` .* is empty"),
        ("frames = 3", r'`frames` .* must be "all" or an array of link names'),
    ],
)
def test_frame_errors_name_the_key_and_the_link(tmp_path, frames_toml, message):
    with pytest.raises(KinModelsError, match=message) as info:
        load(tmp_path, frames_toml)
    assert "\n" not in str(info.value) and "robot_specs/bim.toml" in str(info.value)


def test_all_frames_need_a_tip(tmp_path):
    with pytest.raises(KinModelsError, match=r'`tip` .* is required with frames = "all"'):
        load(tmp_path, 'frames = "all"', tip=None)


def test_frame_behind_a_floating_joint_is_refused(tmp_path):
    from hatch_kinmodels.pipeline.generate import build_request
    from hatch_kinmodels.spec import load_spec_file

    urdf = (
        '<robot name="f"><link name="a"/><link name="b"/><link name="c"/>'
        '<joint name="free" type="floating"><parent link="a"/><child link="b"/></joint>'
        '<joint name="j" type="revolute"><parent link="a"/><child link="c"/><axis xyz="0 0 1"/>'
        '<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>'
    )
    (tmp_path / "f.urdf").write_text(urdf)
    (tmp_path / "f.toml").write_text('urdf = "f.urdf"\ntip = "c"\nframes = ["c", "b"]\n')
    spec = load_spec_file(tmp_path / "f.toml", root=tmp_path)
    with pytest.raises(KinModelsError, match=r"`frames`.*'free' is a floating joint on the path"):
        build_request(spec)
    # "all" leaves such links out
    (tmp_path / "f.toml").write_text('urdf = "f.urdf"\ntip = "c"\nframes = "all"\n')
    assert build_request(load_spec_file(tmp_path / "f.toml", root=tmp_path)).frames == ("c",)


def test_angle_units_sanity():
    """The bimanual model's arms are where the description puts them (self-check)."""
    poses = bimanual().link_poses({"waist": math.pi / 2})
    np.testing.assert_allclose(poses["left_l0"][:3, 3], [-0.25, 0.0, 1.25], atol=1e-12)
