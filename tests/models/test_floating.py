"""Floating-base modules against Pinocchio's free-flyer and MuJoCo's free joint.

Every function of a floating module (poses and Jacobians in the world frame, gravity, M,
bias, Coriolis matrix, inverse and forward dynamics, J-dot) on random floating trees with
prismatic and mimic joints (Pinocchio: the URDF with ``JointModelFreeFlyer``) and on the
example project's quadruped (MuJoCo: its MJCF, velocities converted: MuJoCo's free joint
has its linear velocity in the world frame). Quaternions are given unnormalised: the
module normalises them. Batches equal their rows; the C backend equals the Python one.
"""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import numpy as np
import pytest

from hatch_kinmodels.derive import ModelRequest
from hatch_kinmodels.errors import KinModelsError
from hatch_kinmodels.verify.checks import full_inertia
from tests.helpers import require
from tests.helpers.floating import (
    PinocchioFloating,
    random_floating_request,
    random_state,
    unit_q,
)
from tests.helpers.robots import (
    assert_batch_is_its_rows,
    python_module,
    random_model,
)

TOL = 1e-9
REPO = Path(__file__).resolve().parents[2]
EXAMPLE = REPO / "example_project"
DYNAMICS = frozenset({"kinematics", "dynamics", "coriolis"})


def floating_request(seed: int, n: int, branches: int, **kw) -> ModelRequest:
    gravity = (0.3, -0.2, -9.81)
    return random_floating_request(
        seed, n, branches, f"float{seed}", DYNAMICS, frames=2, gravity_vector=gravity, **kw
    )


REQUESTS = {
    "mimic": lambda: floating_request(3, 4, 2),
    "plain": lambda: floating_request(11, 3, 2, mimic=False),
}


@pytest.fixture(scope="module", params=["mimic", pytest.param("plain", marks=pytest.mark.seeds)])
def floating(request, tmp_path_factory):
    """(request, module) of a random floating tree (prismatic joints, mimic joints; the
    inner loop's the first)."""
    req = REQUESTS[request.param]()
    return req, python_module(req, tmp_path_factory.mktemp(req.name))


def test_constants_say_what_q_and_v_hold(floating):
    _, mod = floating
    assert mod.FLOATING is True
    assert (mod.NQ, mod.NV) == (mod.NJ + 7, mod.NJ + 6)
    assert {"integrate", "difference", "neutral", "from_mujoco", "to_mujoco"} <= set(mod.__all__)
    assert "quaternion x, y, z, w" in mod.mass_matrix.__doc__


def test_every_function_like_pinocchio(floating):
    require("pinocchio")
    req, mod = floating
    ref = PinocchioFloating(req.model, mod.JOINT_NAMES, req.gravity_vector)
    rng = np.random.default_rng(7)
    names = (mod.TIP, *mod.FRAMES)
    for _ in range(3):
        q, v, a = random_state(rng, mod.NJ, mod.NV)
        r = ref(q, v, a, names)
        T, J = mod.fk_jacobian(q)
        Tf, Jf = mod.fk_jacobian_frames(q)
        Jdf = mod.jacobian_dot(q, v)
        checks = {
            "fk": (T, r["T"][0]),
            "jacobian": (J, r["J"][0]),
            "fk_frames": (Tf, r["T"][1:]),
            "jacobian_frames": (Jf, r["J"][1:]),
            "jacobian_dot": (Jdf, r["Jdot"][0]),
            "gravity": (mod.gravity(q), r["g"]),
            "mass_matrix": (mod.mass_matrix(q), r["M"]),
            "bias": (mod.bias(q, v), r["bias"]),
            "coriolis_matrix": (mod.coriolis_matrix(q, v), r["C"]),
            "inverse_dynamics": (mod.inverse_dynamics(q, v, a), r["tau"]),
            "forward_dynamics": (mod.forward_dynamics(q, v, r["tau"]), a),
        }
        for name, (got, want) in checks.items():
            scale = max(1.0, float(np.abs(want).max()))
            np.testing.assert_allclose(got, want, rtol=0, atol=TOL * scale, err_msg=name)
        if not any(j.mimic for j in req.model.joints):
            tau = rng.normal(size=mod.NV)
            np.testing.assert_allclose(
                mod.forward_dynamics(q, v, tau), ref.aba(q, v, tau), rtol=0, atol=1e-8
            )


def test_the_quaternion_is_normalised(floating):
    _, mod = floating
    rng = np.random.default_rng(3)
    q, v, _ = random_state(rng, mod.NJ, mod.NV)
    scaled = q.copy()
    scaled[3:7] *= 3.5
    for name, args in (("fk", (q,)), ("mass_matrix", (q,)), ("bias", (q, v))):
        f = getattr(mod, name)
        np.testing.assert_allclose(
            f(*((scaled, *args[1:]))), f(*args), rtol=0, atol=1e-12, err_msg=name
        )


def test_a_batch_equals_its_rows(floating):
    _, mod = floating
    rng = np.random.default_rng(5)
    rows = [random_state(rng, mod.NJ, mod.NV) for _ in range(4)]
    Q, V, A = (np.array([r[k] for r in rows]) for k in range(3))
    calls = [
        ("fk_frames", (Q,)),
        ("jacobian", (Q,)),
        ("gravity", (Q,)),
        ("mass_matrix", (Q,)),
        ("coriolis_matrix", (Q, V)),
        ("inverse_dynamics", (Q, V, A)),
        ("forward_dynamics", (Q, V, A)),
        ("jacobian_dot", (Q, V)),
    ]
    assert_batch_is_its_rows(mod, calls)


def test_arguments_have_the_configuration_and_velocity_sizes(floating):
    _, mod = floating
    q, v = mod.neutral(), np.zeros(mod.NV)
    with pytest.raises(ValueError, match=rf"^q must have shape \({mod.NQ},\) or \(N, {mod.NQ}\)"):
        mod.bias(v, v)
    with pytest.raises(ValueError, match=rf"^qd must have shape \({mod.NV},\) or \(N, {mod.NV}\)"):
        mod.bias(q, q)
    with pytest.raises(ValueError, match="must have the same number of configurations"):
        mod.bias(np.array([q, q]), v)
    with pytest.raises(ValueError, match=rf"^q must have shape \({mod.NQ},\)"):
        getattr(mod, f"kinmodel_{mod.NAME}")(v)


# -- configuration helpers ---------------------------------------------------------------------


def test_integrate_and_difference_like_pinocchio(floating):
    """The base's entries against Pinocchio's free-flyer; the joints' are ``q + v dt``."""
    pin = require("pinocchio")
    req, mod = floating
    ref = PinocchioFloating(req.model, mod.JOINT_NAMES)
    rng = np.random.default_rng(11)
    neutral = pin.neutral(ref.m)
    assert np.array_equal(mod.neutral()[:7], neutral[:7]) and not mod.neutral()[7:].any()
    for scale in (1e-9, 0.3, 2.5):
        q, v, _ = random_state(rng, mod.NJ, mod.NV)
        q = unit_q(q)
        v = v * scale
        want = pin.integrate(ref.m, ref.q(q), ref.G @ v * 0.7)
        got = mod.integrate(q, v, 0.7)
        np.testing.assert_allclose(got[:7], want[:7], rtol=0, atol=1e-12)
        np.testing.assert_allclose(got[7:], q[7:] + 0.7 * v[6:], rtol=0, atol=1e-15)
        q1 = unit_q(random_state(rng, mod.NJ, mod.NV)[0])
        want = pin.difference(ref.m, ref.q(q), ref.q(q1))
        np.testing.assert_allclose(mod.difference(q, q1)[:6], want[:6], rtol=0, atol=1e-10)
        if np.linalg.norm(v[3:6]) < 3.0:  # past pi, log6 gives the shorter rotation
            back = mod.difference(q, mod.integrate(q, v))
            np.testing.assert_allclose(back, v, rtol=0, atol=1e-10)
    batch = np.array([unit_q(random_state(rng, mod.NJ, mod.NV)[0]) for _ in range(3)])
    vs = rng.normal(size=(3, mod.NV))
    stepped = mod.integrate(batch, vs, 0.1)
    for k in range(3):
        np.testing.assert_allclose(stepped[k], mod.integrate(batch[k], vs[k], 0.1), atol=1e-15)


def test_mujoco_conversions_round_trip(floating):
    _, mod = floating
    rng = np.random.default_rng(2)
    q, v, _ = random_state(rng, mod.NJ, mod.NV)
    q = unit_q(q)
    qpos, qvel = mod.to_mujoco(q, v)
    assert np.array_equal(qpos[3:7], [q[6], q[3], q[4], q[5]])
    back_q, back_v = mod.from_mujoco(qpos, qvel)
    np.testing.assert_allclose(back_q, q, rtol=0, atol=1e-15)
    np.testing.assert_allclose(back_v, v, rtol=0, atol=1e-14)
    # MuJoCo's linear velocity is the world-frame one: the base origin's dp/dt
    h = 1e-7
    rate = (mod.integrate(q, v, h)[:3] - mod.integrate(q, v, -h)[:3]) / (2 * h)
    np.testing.assert_allclose(qvel[:3], rate, rtol=0, atol=1e-7)
    np.testing.assert_allclose(qvel[3:], v[3:], rtol=0, atol=0)


# -- the quadruped against MuJoCo --------------------------------------------------------------


@pytest.fixture(scope="module")
def quadruped(tmp_path_factory):
    """The example project's quadruped (MJCF, free joint on the trunk, floating = true)."""
    from hatch_kinmodels.pipeline.generate import build_request
    from hatch_kinmodels.spec import load_spec_file

    spec = load_spec_file(EXAMPLE / "robot_specs" / "quadruped.toml", root=EXAMPLE)
    req = build_request(spec)
    folder = tmp_path_factory.mktemp("quadruped")
    return req, python_module(req, folder, "quadruped")


def test_the_free_joint_body_is_the_base(quadruped):
    _, mod = quadruped
    assert mod.BASE == "trunk" and mod.FLOATING and mod.NJ == 12
    assert mod.JOINT_NAMES[:3] == ("fl_abduction", "fl_hip_pitch", "fl_knee")


def test_quadruped_like_mujoco(quadruped):
    mujoco = require("mujoco")
    _, mod = quadruped
    m = mujoco.MjModel.from_xml_path(str(EXAMPLE / "descriptions" / "quadruped.xml"))
    d = mujoco.MjData(m)
    rng = np.random.default_rng(4)
    for _ in range(3):
        q, v, a = random_state(rng, mod.NJ, mod.NV)
        u = unit_q(q)
        xyzw = u[3:7]
        d.qpos[:] = np.concatenate([u[:3], [xyzw[3]], xyzw[:3], u[7:]])
        mujoco.mj_kinematics(m, d)
        R = d.xmat[1].reshape(3, 3)  # the trunk's rotation
        T_mj = np.eye(mod.NV)  # qvel = T v
        T_mj[:3, :3] = R
        d.qvel[:] = T_mj @ v
        mujoco.mj_forward(m, d)
        M_mj = full_inertia(mujoco, m, d)
        # d(T v)/dt = T a + [R (w x v_lin), 0]: the world-frame velocity turns with the base
        turn = np.zeros(mod.NV)
        turn[:3] = R @ np.cross(v[3:6], v[:3])
        checks = {
            "mass_matrix": (mod.mass_matrix(q), T_mj.T @ M_mj @ T_mj),
            "bias": (mod.bias(q, v), T_mj.T @ (M_mj @ turn + d.qfrc_bias)),
        }
        Tf, Jf = mod.fk_jacobian_frames(q)
        jacp, jacr = np.zeros((3, m.nv)), np.zeros((3, m.nv))
        for k, name in enumerate(mod.FRAMES):
            b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)
            mujoco.mj_jac(m, d, jacp, jacr, d.xpos[b], b)
            checks[f"{name} position"] = (Tf[k][:3, 3], d.xpos[b])
            checks[f"{name} rotation"] = (Tf[k][:3, :3], d.xmat[b].reshape(3, 3))
            checks[f"{name} jacobian"] = (Jf[k], np.vstack([jacp, jacr]) @ T_mj)
        d.qvel[:] = 0.0
        mujoco.mj_forward(m, d)
        checks["gravity"] = (mod.gravity(q), T_mj.T @ d.qfrc_bias)
        for name, (got, want) in checks.items():
            scale = max(1.0, float(np.abs(want).max()))
            np.testing.assert_allclose(got, want, rtol=0, atol=TOL * scale, err_msg=name)
        tau = mod.inverse_dynamics(q, v, a)
        np.testing.assert_allclose(mod.forward_dynamics(q, v, tau), a, rtol=0, atol=1e-8)


# -- errors ------------------------------------------------------------------------------------


def _spec(tmp_path: Path, text: str):
    from hatch_kinmodels.pipeline.generate import build_request
    from hatch_kinmodels.spec import load_spec_file

    (tmp_path / "descriptions").mkdir(exist_ok=True)
    xml = (EXAMPLE / "descriptions" / "quadruped.xml").read_text(encoding="utf-8")
    (tmp_path / "descriptions" / "quadruped.xml").write_text(xml, encoding="utf-8")
    (tmp_path / "robot.toml").write_text(text, encoding="utf-8")
    return build_request(load_spec_file(tmp_path / "robot.toml", root=tmp_path))


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            'floating = true\n[dh]\njoints = "RR"\na = [0.1, 0.1]\nalpha = [0, 0]\nd = [0, 0]\n',
            r"^option `floating` in robot.toml is true, but a dh description is a fixed chain",
        ),
        (
            'mjcf = "descriptions/quadruped.xml"\ntip = "fl_foot"\nfloating = "yes"\n',
            r"^option `floating` in robot.toml must be true or false, not a string$",
        ),
        (
            'mjcf = "descriptions/quadruped.xml"\ntip = "fl_foot"\nfloating = true\n'
            'models = ["kinematics", "ik"]\n',
            r"asks for 'ik', which floating-base modules do not have yet; remove it$",
        ),
        (
            'mjcf = "descriptions/quadruped.xml"\ntip = "trunk"\nbase = "fl_shank"\n'
            "floating = true\n",
            r"^robot.toml: option `tip` of robot 'robot': .*'trunk'",
        ),
        (
            'mjcf = "descriptions/quadruped.xml"\ntip = "fl_foot"\n',  # not floating
            r"joint 'root' is a free joint on the chain",
        ),
    ],
)
def test_errors_are_one_line(tmp_path, text, message):
    with pytest.raises(KinModelsError, match=message) as info:
        _spec(tmp_path, text)
    assert "\n" not in str(info.value)


def test_a_fixed_base_module_says_so(tmp_path):
    model, base, tip = random_model(1, 2, 1)
    req = ModelRequest(name="fixed", model=model, base=base, tip=tip)
    mod = python_module(req, tmp_path, "fixed")
    assert mod.FLOATING is False and mod.NQ == mod.NV == mod.NJ
    assert "integrate" not in mod.__all__


# -- the C backend -----------------------------------------------------------------------------


def test_c_batches_of_a_floating_module_run_wide_kernels():
    """A floating module's dynamics keep their wide kernels (the batches of a floating
    humanoid are what they are for)."""
    from hatch_kinmodels.emit import emit_sources

    req = dataclasses.replace(REQUESTS["plain"](), kinds=frozenset({"dynamics"}))
    _, source = emit_sources(req, "c")
    assert source is not None
    for name in ("gravity", "mass_matrix", "bias", "inverse_dynamics", "forward_dynamics"):
        assert f"KM_WIDE static void w_{name}(" in source
        assert re.search(rf'f_{name} = {{"{name}", .*, w_{name}, [\w()]+, \d+}};', source), name


@pytest.mark.compiler
def test_c_backend_equals_python(tmp_path):
    from tests.helpers.compiled import both

    req = dataclasses.replace(REQUESTS["mimic"](), name="floatc")
    py, c = both(req, tmp_path)
    rng = np.random.default_rng(9)
    rows = [random_state(rng, py.NJ, py.NV) for _ in range(3)]
    Q, V, A = (np.array([r[k] for r in rows]) for k in range(3))
    for name, args in (
        ("fk", (Q,)),
        ("jacobian_frames", (Q,)),
        ("gravity", (Q,)),
        ("mass_matrix", (Q,)),
        ("bias", (Q, V)),
        ("coriolis_matrix", (Q, V)),
        ("inverse_dynamics", (Q, V, A)),
        ("forward_dynamics", (Q, V, A)),
        ("jacobian_dot", (Q, V)),
    ):
        want = getattr(py, name)(*args)
        np.testing.assert_allclose(getattr(c, name)(*args), want, rtol=0, atol=1e-12)
        one = getattr(c, name)(*(x[0] for x in args))
        np.testing.assert_allclose(one, want[0], rtol=0, atol=1e-12, err_msg=name)
    np.testing.assert_allclose(c.integrate(Q[0], V[0]), py.integrate(Q[0], V[0]))
    # the dynamics' batches run wide kernels (KM_LANES rows at a time, the one-configuration
    # kernel for the rest): every row is the one-configuration call, bit for bit
    for count in range(1, 10):
        rows = [random_state(rng, py.NJ, py.NV) for _ in range(count)]
        Q, V, A = (np.array([r[k] for r in rows]) for k in range(3))
        for name, args in (
            ("gravity", (Q,)),
            ("mass_matrix", (Q,)),
            ("bias", (Q, V)),
            ("inverse_dynamics", (Q, V, A)),
            ("forward_dynamics", (Q, V, A)),
        ):
            batch = getattr(c, name)(*args)
            for i in range(count):
                one = getattr(c, name)(*(x[i] for x in args))
                np.testing.assert_array_equal(batch[i], one, err_msg=f"{name} {count} {i}")
    p, R, J = c.kinmodel_floatc(Q[0], out="pR")
    T = py.fk(Q[0])
    np.testing.assert_allclose(J, py.jacobian(Q[0]), rtol=0, atol=1e-12)
    np.testing.assert_allclose(p, T[:3, 3], rtol=0, atol=1e-12)
    np.testing.assert_allclose(R, T[:3, :3], rtol=0, atol=1e-12)


@pytest.mark.compiler
def test_c_batches_too_large_for_the_caches_are_their_rows_bit_for_bit(tmp_path, monkeypatch):
    """A mass matrix of at least STREAM_ENTRIES entries (NV = 16) over a batch of more than
    KM_STREAM_BYTES is stored non-temporally by its wide kernel, in groups of four aligned
    to 32 bytes (from entry 2 for rows 16 bytes off): every row is the one-configuration
    call, bit for bit, into a new array and into out= 0, 16 and 8 bytes off a multiple of
    32 (8: ordinary stores), on one thread and on two."""
    from hatch_kinmodels.emit import emit_sources
    from hatch_kinmodels.emit.c import STREAM_ENTRIES
    from hatch_kinmodels.emit.runtime import c_helper
    from tests.helpers.compiled import both

    req = random_floating_request(13, 10, 2, "streamed", {"dynamics"}, mimic=False)
    _, source = emit_sources(req, "c")
    assert "km_stream2(o, 0, 0," in source and "if (stream & 2) {" in source
    py, c = both(req, tmp_path)
    size = c.NV * c.NV
    assert size >= STREAM_ENTRIES and size % 4 == 0
    text = c_helper("extension").text
    limit = int(re.search(r"#define KM_STREAM_BYTES \((\d+)L << 20\)", text)[1])
    n = (limit << 20) // (8 * size) + 7  # over the limit, and three rows past the wide kernel's
    rng = np.random.default_rng(17)
    Q = np.array([random_state(rng, py.NJ, py.NV)[0] for _ in range(n)])
    want = np.array([c.mass_matrix(q) for q in Q])
    assert want.nbytes >= limit << 20
    buffer = np.empty(n * size + 8)
    for threads in ("1", "2"):
        monkeypatch.setenv("HATCH_KINMODELS_THREADS", threads)
        np.testing.assert_array_equal(c.mass_matrix(Q), want)
        for offset in (0, 16, 8):
            start = (offset - buffer.ctypes.data % 32) % 32 // 8
            out = buffer[start : start + n * size].reshape(n, c.NV, c.NV)
            assert out.ctypes.data % 32 == offset
            out[...] = np.nan
            assert c.mass_matrix(Q, out=out) is out
            np.testing.assert_array_equal(out, want, err_msg=f"{threads} {offset}")


# -- a URDF floating joint ---------------------------------------------------------------------

URDF = """<robot name="hopper">
  <link name="world"/>
  <link name="pelvis"><inertial><origin xyz="0 0 0.02"/><mass value="3"/>
    <inertia ixx="0.02" iyy="0.03" izz="0.04" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="thigh"><inertial><origin xyz="0 0.01 -0.2"/><mass value="1.5"/>
    <inertia ixx="0.01" iyy="0.01" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="shank"><inertial><origin xyz="0 0 -0.2"/><mass value="0.5"/>
    <inertia ixx="0.004" iyy="0.004" izz="0.001" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="foot"/>
  <joint name="root" type="floating"><parent link="world"/><child link="pelvis"/></joint>
  <joint name="hip" type="revolute"><parent link="pelvis"/><child link="thigh"/>
    <origin xyz="0 0.1 0" rpy="0.1 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="1" velocity="1"/></joint>
  <joint name="knee" type="prismatic"><parent link="thigh"/><child link="shank"/>
    <origin xyz="0 0 -0.4"/><axis xyz="0 0 1"/>
    <limit lower="-0.1" upper="0.1" effort="1" velocity="1"/></joint>
  <joint name="ankle" type="fixed"><parent link="shank"/><child link="foot"/>
    <origin xyz="0 0 -0.4"/></joint>
</robot>
"""


def test_a_urdf_floating_joint_is_the_base(tmp_path):
    """The floating joint on the root is read as the base (its child, ``pelvis``): the
    module agrees with Pinocchio's URDF model (which reads the joint as its free-flyer) and
    verifies against MuJoCo's (which reads it as a free joint)."""
    pin = require("pinocchio")
    require("mujoco")
    from hatch_kinmodels.pipeline.generate import build_request, generate_one
    from hatch_kinmodels.spec import load_spec_file
    from hatch_kinmodels.verify.checks import load_module_text, verify_all

    (tmp_path / "hopper.urdf").write_text(URDF, encoding="utf-8")
    (tmp_path / "hopper.toml").write_text(
        'urdf = "hopper.urdf"\ntip = "foot"\nfloating = true\n'
        'models = ["kinematics", "dynamics", "coriolis"]\n',
        encoding="utf-8",
    )
    spec = load_spec_file(tmp_path / "hopper.toml", root=tmp_path)
    assert build_request(spec).base == "pelvis"
    result = generate_one(spec)
    shown: list[str] = []
    verify_all(spec, result, shown.append)
    assert shown[-1].startswith("kinmodels: verified hopper against MuJoCo")
    mod = load_module_text("hopper", result.text)
    m = pin.buildModelFromUrdf(str(tmp_path / "hopper.urdf"))
    d = m.createData()
    assert (m.nq, m.nv) == (mod.NQ, mod.NV)
    rng = np.random.default_rng(8)
    q, v, a = random_state(rng, mod.NJ, mod.NV)
    u = unit_q(q)
    M = pin.crba(m, d, u)
    M = np.triu(M) + np.triu(M, 1).T
    pin.framesForwardKinematics(m, d, u)
    checks = {
        "fk": (mod.fk(q), d.oMf[m.getFrameId("foot")].homogeneous),
        "mass_matrix": (mod.mass_matrix(q), M),
        "inverse_dynamics": (mod.inverse_dynamics(q, v, a), pin.rnea(m, d, u, v, a)),
        "coriolis_matrix": (mod.coriolis_matrix(q, v), pin.computeCoriolisMatrix(m, d, u, v)),
    }
    for name, (got, want) in checks.items():
        np.testing.assert_allclose(got, want, rtol=0, atol=TOL * 10, err_msg=name)


@pytest.mark.parametrize("origin", ['<origin xyz="0 0 1"/>', '<origin rpy="0 0 0.5"/>'])
def test_a_urdf_floating_joint_with_an_origin_is_refused_in_one_line(tmp_path, origin):
    """q holds the base's pose in the world: the joint's origin would be dropped (Pinocchio
    composes its free-flyer with it), so it is refused, naming the file and the joint; an
    identity origin written out is the joint without one."""
    from hatch_kinmodels.pipeline.generate import build_request
    from hatch_kinmodels.spec import load_spec_file

    joint = '<joint name="root" type="floating"><parent link="world"/><child link="pelvis"/>'
    (tmp_path / "hopper.toml").write_text(
        'urdf = "hopper.urdf"\ntip = "foot"\nfloating = true\n', encoding="utf-8"
    )
    (tmp_path / "hopper.urdf").write_text(URDF.replace(joint, joint + origin), encoding="utf-8")
    spec = load_spec_file(tmp_path / "hopper.toml", root=tmp_path)
    with pytest.raises(KinModelsError) as info:
        build_request(spec)
    assert str(info.value) == (
        "hopper.urdf: joint 'root' carries the floating base 'pelvis' but has an <origin> "
        "that is not the identity (q holds the base's pose in the world); remove the origin"
    )
    (tmp_path / "hopper.urdf").write_text(
        URDF.replace(joint, joint + '<origin xyz="0 0 0" rpy="0 0 0"/>'), encoding="utf-8"
    )
    spec = load_spec_file(tmp_path / "hopper.toml", root=tmp_path)
    assert build_request(spec).base == "pelvis"


def test_a_floating_request_with_ik_is_refused():
    """The spec refuses it first; a request made in code gets the same one line."""
    from hatch_kinmodels.routines import model_module

    req = dataclasses.replace(REQUESTS["plain"](), kinds=frozenset({"ik"}))
    with pytest.raises(KinModelsError, match=r'^rand.urdf: a floating base has no "ik" yet'):
        model_module(req)
