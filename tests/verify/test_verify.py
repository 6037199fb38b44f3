"""verify.py on random robots: generated modules agree with MuJoCo; a wrong model is caught."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hatch_kinmodels.errors import DescriptionError
from hatch_kinmodels.pipeline.generate import generate_one
from hatch_kinmodels.spec import load_hook_config
from hatch_kinmodels.verify.checks import (
    TOLERANCE,
    load_module_text,
    sample_configurations,
    verify_all,
)
from tests.helpers.random_files import random_mjcf, random_urdf, write_files


def robot_spec(root: Path, kind: str, path: str, base: str, tip: str, **extra):
    config = {
        "output": "pkg/models",
        "specs": [],
        "robots": [{"name": "r", kind: path, "base": base, "tip": tip, **extra}],
    }
    return load_hook_config(config, root).robots[0]


@pytest.mark.parametrize("seed", [11, pytest.param(12, marks=pytest.mark.seeds)])
def test_random_urdf_with_mimic_on_chain_verifies(seed, tmp_path):
    text, base, tip = random_urdf(seed, 4, mimic_on_chain=True)
    (tmp_path / "r.urdf").write_text(text)
    spec = robot_spec(tmp_path, "urdf", "r.urdf", base, tip, tcp={"xyz": [0.01, 0.02, 0.1]})
    verify_all(spec, generate_one(spec).text)


@pytest.mark.parametrize("seed", [pytest.param(21, marks=pytest.mark.seeds), 22])
def test_random_mjcf_with_includes_verifies(seed, tmp_path):
    files, base, tip = random_mjcf(seed, 4, files=True)
    (tmp_path / "d").mkdir()
    main = write_files(tmp_path / "d", files)
    spec = robot_spec(tmp_path, "mjcf", f"d/{main.name}", base, tip, gravity={"vector": [1, 2, -9]})
    verify_all(spec, generate_one(spec).text)


def test_a_wrong_jacobian_column_is_named(tmp_path):
    text, base, tip = random_urdf(13, 3)
    (tmp_path / "r.urdf").write_text(text)
    spec = robot_spec(tmp_path, "urdf", "r.urdf", base, tip)
    good = generate_one(spec).text
    module = load_module_text("r", good)
    last = module.JOINT_NAMES[-1]
    bad = good + (
        "\n_jacobian_good = jacobian\n"
        "def jacobian(q):\n"
        "    J = _jacobian_good(q)\n"
        "    J[4, -1] += 1e-8\n"
        "    return J\n"
    )
    with pytest.raises(DescriptionError, match=rf"robot 'r': Jacobian column, joint '{last}'"):
        verify_all(spec, bad)


def test_differences_below_tolerance_pass(tmp_path):
    text, base, tip = random_urdf(14, 3)
    (tmp_path / "r.urdf").write_text(text)
    spec = robot_spec(tmp_path, "urdf", "r.urdf", base, tip)
    good = generate_one(spec).text
    nudged = good + (
        "\n_fk_good = fk\n"
        "def fk(q):\n"
        "    T = _fk_good(q)\n"
        f"    T[1, 3] += {TOLERANCE / 10!r}\n"
        "    return T\n"
    )
    verify_all(spec, nudged)


def test_samples_are_seeded_and_inside_limits(tmp_path):
    text, base, tip = random_urdf(15, 5)
    (tmp_path / "r.urdf").write_text(text)
    spec = robot_spec(tmp_path, "urdf", "r.urdf", base, tip)
    module = load_module_text("r", generate_one(spec).text)
    a = sample_configurations(module, "r", 20)
    b = sample_configurations(module, "r", 20)
    np.testing.assert_array_equal(a, b)
    lo = np.where(np.isfinite(module.Q_MIN), module.Q_MIN, -np.pi)
    hi = np.where(np.isfinite(module.Q_MAX), module.Q_MAX, np.pi)
    assert np.all(a >= lo) and np.all(a <= hi)


def test_unnamed_mujoco_names_follow_the_loader(tmp_path):
    import mujoco

    (tmp_path / "m.xml").write_text(
        '<mujoco><worldbody><body name="body1"/><body><joint/><joint name="joint0" axis="1 0 0"/>'
        '<inertial pos="0 0 0" mass="1" diaginertia="1 1 1"/></body></worldbody></mujoco>'
    )
    from hatch_kinmodels.describe.mjcf import load_mjcf, mujoco_names

    m = mujoco.MjModel.from_xml_path(str(tmp_path / "m.xml"))
    bodies, joints = mujoco_names(m)
    assert bodies == ["world", "body1", "body2"]
    assert joints == ["joint0_", "joint0"]
    model = load_mjcf(tmp_path / "m.xml")
    assert [link.name for link in model.links] == ["world", "body1", "body2", "body2/joint0_"]
    assert [j.name for j in model.joints] == ["body1/weld", "joint0_", "joint0"]


def test_each_format_supplies_its_reference_and_one_without_is_said_not_checked(
    tmp_path, monkeypatch
):
    """URDF and MJCF give MuJoCo's model, DH the closed form; a format with no reference
    (the base class's answer) is not verified, in one line, instead of falling into another
    format's check."""
    from hatch_kinmodels.describe import FORMATS, DescriptionFormat
    from hatch_kinmodels.describe.dh import DH

    dh = {"a": [0.3, 0.2], "alpha": [0.0, 0.0], "d": [0.1, 0.0], "masses": [1.0, 2.0]}
    config = {"output": "pkg/models", "robots": [{"name": "two", "dh": dh}]}
    spec = load_hook_config(config, tmp_path).robots[0]
    assert DH.reference(spec.source).kind == "closed-form"
    text = generate_one(spec).text
    shown: list[str] = []
    verify_all(spec, text, display=shown.append)
    assert shown[-1] == (
        "kinmodels: verified two against closed-form DH at 5 configurations (pose, Jacobian, "
        f"gravity within {TOLERANCE:g})"  # the checks of the module's kinds
    )
    for name in ("urdf", "mjcf"):  # MuJoCo's model: checked by the random robots above
        assert type(FORMATS[name]).reference is not DescriptionFormat.reference
    monkeypatch.setattr(type(DH), "reference", DescriptionFormat.reference)
    shown.clear()
    verify_all(spec, text, display=shown.append)
    assert shown == [
        "kinmodels: two not verified: no independent reference reads DH descriptions yet"
    ]


def test_derivatives_are_checked_against_central_differences(tmp_path):
    """``models`` with derivatives: verify passes them, says it checked them, and names the
    variable of a derivative column that is off by 1e-5."""
    text, base, tip = random_urdf(13, 2)
    (tmp_path / "r.urdf").write_text(text)
    spec = robot_spec(tmp_path, "urdf", "r.urdf", base, tip, models=["kinematics", "derivatives"])
    good = generate_one(spec).text
    shown: list[str] = []
    verify_all(spec, good, display=shown.append)
    assert "derivatives (central differences, 1e-7 of scale)" in shown[-1]
    first = load_module_text("r", good).JOINT_NAMES[0]
    bad = good + (
        "\n_good = inverse_dynamics_derivatives\n"
        "def inverse_dynamics_derivatives(q, qd, qdd, load=0.0, com=(0.0, 0.0, 0.0)):\n"
        "    dq, dqd = _good(q, qd, qdd, load, com)\n"
        "    dqd[1, 0] += 1e-5\n"
        "    return dq, dqd\n"
    )
    with pytest.raises(DescriptionError, match=rf"robot 'r': d tau / d qd, variable '{first}'"):
        verify_all(spec, bad)


# -- floating bases ------------------------------------------------------------------------


@pytest.fixture(scope="module")
def quadruped_spec():
    """The example project's quadruped: MJCF, a free joint on the trunk, floating = true."""
    from hatch_kinmodels.spec import load_spec_file

    root = Path(__file__).resolve().parents[2] / "example_project"
    spec = load_spec_file(root / "robot_specs" / "quadruped.toml", root=root)
    return spec, generate_one(spec).text


def test_a_floating_module_verifies_against_the_free_joint(quadruped_spec):
    spec, good = quadruped_spec
    shown: list[str] = []
    verify_all(spec, good, display=shown.append)
    assert shown[-1].startswith("kinmodels: verified quadruped against MuJoCo at 5")


@pytest.mark.parametrize(
    ("patch", "message"),
    [
        # a base column only: the joint view cannot see it, the free joint can
        ("M[0, 3] += 1e-7; M[3, 0] += 1e-7", r"(mass matrix|inverse dynamics) \w+, joint 'base"),
        ("M[7, 7] += 1e-7", r"mass matrix row, joint 'fl_hip_pitch'"),
    ],
)
def test_a_wrong_floating_mass_matrix_is_named(quadruped_spec, patch, message):
    spec, good = quadruped_spec
    bad = good + (
        "\n_good = mass_matrix\n"
        "def mass_matrix(q, load=0.0, com=(0.0, 0.0, 0.0)):\n"
        "    M = _good(q, load, com)\n"
        f"    {patch}\n"
        "    return M\n"
    )
    with pytest.raises(DescriptionError, match=rf"robot 'quadruped': {message}") as info:
        verify_all(spec, bad)
    assert "\n" not in str(info.value)


def test_a_wrong_world_pose_is_caught_by_the_free_joint(quadruped_spec):
    """Off only away from the world origin: the joint view (base at the origin) cannot see
    it; the comparison over the whole state with MuJoCo's free joint does."""
    spec, good = quadruped_spec
    bad = good + (
        "\n_good = fk_jacobian_frames\n"
        "def fk_jacobian_frames(q):\n"
        "    T, J = _good(q)\n"
        "    T[:, 0, 3] += 1e-7 * q[0]\n"
        "    return T, J\n"
    )
    with pytest.raises(DescriptionError, match=r"robot 'quadruped': pose in the world"):
        verify_all(spec, bad)


# -- ball joints ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "floating",
    [pytest.param(False, id="fixed", marks=pytest.mark.seeds), pytest.param(True, id="floating")],
)
def test_ball_joints_verify_and_a_wrong_column_is_named(tmp_path, floating):
    """An arm with two ball joints (MJCF): verify passes it, fixed or floating, and names
    the ball joint's axis of a wrong Jacobian column."""
    from tests.helpers.ball_joints import ball_arm_mjcf

    (tmp_path / "arm.xml").write_text(ball_arm_mjcf(floating), encoding="utf-8")
    extra = {"floating": True} if floating else {}
    spec = robot_spec(
        tmp_path, "mjcf", "arm.xml", "trunk" if floating else "world", "hand",
        frames=["f"], models=["kinematics", "dynamics", "coriolis"], **extra,
    )  # fmt: skip
    good = generate_one(spec).text
    shown: list[str] = []
    verify_all(spec, good, display=shown.append)
    assert shown[-1].startswith("kinmodels: verified r against MuJoCo at 5")
    column = 6 + 1 if floating else 1  # the shoulder's wy
    bad = good + (
        "\n_jacobian_good = jacobian\n"
        "def jacobian(q):\n"
        "    J = _jacobian_good(q)\n"
        f"    J[2, {column}] += 1e-8\n"
        "    return J\n"
    )
    with pytest.raises(DescriptionError, match=r"robot 'r': Jacobian column, joint 'shoulder wy'"):
        verify_all(spec, bad)


@pytest.mark.parametrize(
    ("floating", "column", "name"),
    [
        pytest.param(False, 1, "shoulder wy", id="fixed"),
        pytest.param(True, 4, "base wy", id="floating", marks=pytest.mark.seeds),
    ],
)
def test_ball_and_floating_derivatives_are_checked_along_integrate(
    tmp_path, floating, column, name
):
    """The ball-joint arm with derivatives: verify compares them with central differences
    along ``integrate`` (the tangent space) and passes, and names the velocity entry (a
    ball joint's or the base's axis) of a d tau / d q column off by 1e-5."""
    from tests.helpers.ball_joints import ball_arm_mjcf

    (tmp_path / "arm.xml").write_text(ball_arm_mjcf(floating), encoding="utf-8")
    extra = {"floating": True} if floating else {}
    spec = robot_spec(
        tmp_path, "mjcf", "arm.xml", "trunk" if floating else "world", "hand",
        frames=["f"], models=["kinematics", "derivatives"], **extra,
    )  # fmt: skip
    good = generate_one(spec).text
    shown: list[str] = []
    verify_all(spec, good, display=shown.append)
    assert "derivatives (central differences, 1e-7 of scale)" in shown[-1]
    bad = good + (
        "\n_good = inverse_dynamics_derivatives\n"
        "def inverse_dynamics_derivatives(q, qd, qdd, load=0.0, com=(0.0, 0.0, 0.0)):\n"
        "    dq, dqd = _good(q, qd, qdd, load, com)\n"
        f"    dq[2, {column}] += 1e-5\n"
        "    return dq, dqd\n"
    )
    with pytest.raises(DescriptionError, match=rf"robot 'r': d tau / d q, variable '{name}'"):
        verify_all(spec, bad)


@pytest.mark.parametrize("kind", ["urdf", "mjcf"])
def test_centroidal_quantities_are_checked_against_mujocos_subtrees(kind, tmp_path):
    """``models`` with centroidal: verify compares the centre of mass and the momentum with
    MuJoCo's subtrees and passes, says so, and catches a centre of mass off by 1e-8 and a
    centroidal bias off by 1e-5 (central differences)."""
    if kind == "urdf":
        text, base, tip = random_urdf(13, 3)
        (tmp_path / "r.urdf").write_text(text)
        path = "r.urdf"
    else:
        files, base, tip = random_mjcf(22, 3, files=True)
        (tmp_path / "d").mkdir()
        path = f"d/{write_files(tmp_path / 'd', files).name}"
    spec = robot_spec(tmp_path, kind, path, base, tip, models=["kinematics", "centroidal"])
    good = generate_one(spec).text
    shown: list[str] = []
    verify_all(spec, good, display=shown.append)
    assert "centre of mass and centroidal momentum" in shown[-1]
    off_com = good + (
        "\n_good = com\n"
        "def com(q, load=0.0, com=(0.0, 0.0, 0.0)):\n"
        "    c = _good(q, load, com)\n"
        "    c[2] += 1e-8\n"
        "    return c\n"
    )
    with pytest.raises(DescriptionError, match=r"robot 'r': centre of mass differs"):
        verify_all(spec, off_com)
    off_bias = good + (
        "\n_good = centroidal_bias\n"
        "def centroidal_bias(q, qd, load=0.0, com=(0.0, 0.0, 0.0)):\n"
        "    dh = _good(q, qd, load, com)\n"
        "    dh[4] += 1e-5\n"
        "    return dh\n"
    )
    with pytest.raises(DescriptionError, match=r"robot 'r': centroidal bias differs from central"):
        verify_all(spec, off_bias)
