"""The ``derivatives`` kind against Pinocchio's analytical derivatives and against central
finite differences of the module's own functions.

``inverse_dynamics_derivatives`` and ``gravity_derivative`` against
``computeRNEADerivatives`` / ``computeGeneralizedGravityDerivatives``,
``forward_dynamics_derivatives`` against ``computeABADerivatives`` (chains without mimic
joints, armature included), ``kinematic_hessian`` against ``getFrameKinematicHessian``
(LOCAL_WORLD_ALIGNED), all mapped through the mimic multipliers ``G``; every one against
fourth-order central differences of the module's values; batches equal single calls; the
C backend equals the Python one, and its batches (wide kernels, several configurations
per vector) equal its single calls bit for bit.
"""

from __future__ import annotations

import re
from functools import partial

import numpy as np
import pytest

from hatch_kinmodels.derive import ModelRequest
from hatch_kinmodels.emit import emit_module
from tests.helpers import REPO, require
from tests.helpers.dynamics import PinocchioDynamics, with_payload
from tests.helpers.robots import DYNAMICS, generate_module, import_source, random_model

TOL = 1e-9
KINDS = DYNAMICS | {"derivatives"}
require("pinocchio")


generate = partial(generate_module, kinds=KINDS)


def states(n: int, seed: int, count: int = 2):
    rng = np.random.default_rng(seed)
    return (
        rng.uniform(-1.5, 1.5, (count, n)),
        rng.uniform(-2, 2, (count, n)),
        rng.uniform(-2, 2, (count, n)),
    )


def parts(result) -> tuple:
    """A function's outputs as a tuple (one output is not one)."""
    return result if isinstance(result, tuple) else (result,)


def central(f, x: np.ndarray, h: float = 1e-3) -> np.ndarray:
    """d f / d x by fourth-order central differences: last axis is the direction."""
    columns = []
    for e in np.eye(len(x)) * h:
        columns.append((8 * (f(x + e) - f(x - e)) - (f(x + 2 * e) - f(x - 2 * e))) / (12 * h))
    return np.stack(columns, axis=-1)


def assert_close(got, ref, what, tol=TOL, relative=False):
    """Entries within ``tol`` (of ``max(1, |ref|)`` when ``relative``)."""
    got, ref = np.asarray(got), np.asarray(ref)
    scale = max(1.0, float(np.abs(ref).max())) if relative else 1.0
    np.testing.assert_allclose(got / scale, ref / scale, rtol=0, atol=tol, err_msg=what)


def check_against_finite_differences(mod, q, qd, qdd, load, com):
    """Every derivative against central differences of the module's own values (truncation
    ~h^4, rounding ~1e-16/h: 1e-8 of the value's scale)."""
    dq, dqd = mod.inverse_dynamics_derivatives(q, qd, qdd, load, com)
    assert_close(
        dq, central(lambda x: mod.inverse_dynamics(x, qd, qdd, load, com), q), "dtau/dq", 1e-8, True
    )
    assert_close(
        dqd,
        central(lambda x: mod.inverse_dynamics(q, x, qdd, load, com), qd),
        "dtau/dqd",
        1e-8,
        True,
    )
    dg = mod.gravity_derivative(q, load, com)
    assert_close(dg, central(lambda x: mod.gravity(x, load, com), q), "dg/dq", 1e-8, True)
    tau = mod.inverse_dynamics(q, qd, qdd, load, com)
    fq, fqd, minv = mod.forward_dynamics_derivatives(q, qd, tau, load, com)
    fd = mod.forward_dynamics
    assert_close(fq, central(lambda x: fd(x, qd, tau, load, com), q), "dqdd/dq", 1e-8, True)
    assert_close(fqd, central(lambda x: fd(q, x, tau, load, com), qd), "dqdd/dqd", 1e-8, True)
    assert_close(minv, central(lambda x: fd(q, qd, x, load, com), tau), "dqdd/dtau", 1e-8, True)
    assert_close(minv @ mod.mass_matrix(q, load, com), np.eye(mod.NJ), "minv M", TOL)
    H = mod.kinematic_hessian(q)
    assert_close(H, central(mod.jacobian, q), "dJ/dq", 1e-8, True)
    assert_close(H @ qd, mod.jacobian_dot(q, qd), "H qd = Jdot", TOL)


CASES = [  # (seed, joints, payload): prismatic and mimic joints, branches, payloads
    (3, 2, 0.7),
    (0, 3, 1.3),
    pytest.param(1, 4, 1.3, marks=pytest.mark.seeds),
    pytest.param(2, 5, 0.0, marks=pytest.mark.seeds),
    pytest.param(7, 6, 0.4, marks=pytest.mark.seeds),
]


@pytest.mark.parametrize(("seed", "n", "load"), CASES)
def test_random_trees_against_pinocchio_and_finite_differences(tmp_path, seed, n, load):
    model, base, tip = random_model(seed, n=n)
    mod = generate(tmp_path, model, base, tip, f"d{seed}")
    com = (0.05, -0.02, 0.1)
    ref = PinocchioDynamics(with_payload(model, tip, load, com), base, tip, mod.JOINT_NAMES)
    for q, qd, qdd in zip(*states(mod.NJ, seed), strict=True):
        r = ref.derivatives(q, qd, qdd)
        dq, dqd = mod.inverse_dynamics_derivatives(q, qd, qdd, load, com)
        assert_close(dq, r["dtau_dq"], f"seed {seed}: dtau/dq")
        assert_close(dqd, r["dtau_dqd"], f"seed {seed}: dtau/dqd")
        assert_close(mod.gravity_derivative(q, load, com), r["dg_dq"], f"seed {seed}: dg/dq")
        assert_close(mod.kinematic_hessian(q), r["H"], f"seed {seed}: kinematic Hessian")
        check_against_finite_differences(mod, q, qd, qdd, load, com)


@pytest.mark.parametrize("seed", [4, pytest.param(5, marks=pytest.mark.seeds)])
def test_forward_dynamics_derivatives_against_aba_derivatives_with_armature(tmp_path, seed):
    """``computeABADerivatives`` on the chain's joints (no mimic joints: Pinocchio's ABA
    sees them as free), the spec's armature on Pinocchio's model.armature."""
    model, base, tip = random_model(seed, n=3, mimic=False)
    n = len(model.chain(base, tip).variables)
    armature = tuple(0.1 * (i + 1) for i in range(n))
    mod = generate(tmp_path, model, base, tip, f"a{seed}", armature=armature)
    ref = PinocchioDynamics(model, base, tip, mod.JOINT_NAMES)
    for q, qd, qdd in zip(*states(n, seed), strict=True):
        tau = mod.inverse_dynamics(q, qd, qdd)
        names = ("dqdd_dq", "dqdd_dqd", "minv")
        got = dict(zip(names, mod.forward_dynamics_derivatives(q, qd, tau), strict=True))
        for key, value in ref.forward_derivatives(q, qd, tau, armature).items():
            assert_close(got[key], value, f"seed {seed}: {key}", TOL, relative=True)
        dq, dqd = mod.inverse_dynamics_derivatives(q, qd, qdd)  # the armature has none
        r = ref.derivatives(q, qd, qdd)
        assert_close(dq, r["dtau_dq"], "dtau/dq")
        assert_close(dqd, r["dtau_dqd"], "dtau/dqd")
        check_against_finite_differences(mod, q, qd, qdd, 0.0, (0.0, 0.0, 0.0))


def test_batches_equal_single_calls_and_defaults_are_no_payload(tmp_path):
    model, base, tip = random_model(3, n=2, prismatic=False)
    mod = generate(tmp_path, model, base, tip, "b3")
    q, qd, qdd = states(mod.NJ, 9, count=4)
    load, com = 0.6, (0.01, 0.02, -0.03)
    calls = (
        (mod.inverse_dynamics_derivatives, (q, qd, qdd)),
        (mod.forward_dynamics_derivatives, (q, qd, qdd)),
        (mod.gravity_derivative, (q,)),
    )
    for f, args in calls:
        batch = parts(f(*args, load, com))
        for i in range(len(q)):
            single = parts(f(*(a[i] for a in args), load, com))
            assert len(single) == len(batch) and single[0].shape == (mod.NJ, mod.NJ)
            for b, s in zip(batch, single, strict=True):
                np.testing.assert_array_equal(b[i], s)
        default = parts(f(*(a[0] for a in args)))
        explicit = parts(f(*(a[0] for a in args), 0.0, (0.0, 0.0, 0.0)))
        for d, e in zip(default, explicit, strict=True):
            np.testing.assert_array_equal(d, e)
    loaded = mod.inverse_dynamics_derivatives(q[0], qd[0], qdd[0], load, com)[0]
    assert np.abs(loaded - mod.inverse_dynamics_derivatives(q[0], qd[0], qdd[0])[0]).max() > 1e-3
    H = mod.kinematic_hessian(q)
    assert H.shape == (4, 6, mod.NJ, mod.NJ)
    for i in range(len(q)):
        np.testing.assert_array_equal(H[i], mod.kinematic_hessian(q[i]))


def _spec_module(tmp_path, name: str):
    """The module of ``robot_specs/<name>.toml`` with derivatives."""
    from dataclasses import replace

    from hatch_kinmodels.pipeline.generate import build_request
    from hatch_kinmodels.spec import load_spec_file

    request = build_request(load_spec_file(REPO / "robot_specs" / f"{name}.toml", root=REPO))
    request = replace(request, kinds=frozenset(KINDS))
    return import_source(emit_module(request), tmp_path / f"{name}.py", f"spec_{name}"), request


@pytest.mark.seeds
@pytest.mark.parametrize("name", ["panda", "ur5"])
def test_repository_robots_against_pinocchio(tmp_path, name):
    mod, request = _spec_module(tmp_path, name)
    ref = PinocchioDynamics(
        request.model, request.base, request.tip, mod.JOINT_NAMES, request.gravity_vector
    )
    for q, qd, qdd in zip(*states(mod.NJ, 11), strict=True):
        r = ref.derivatives(q, qd, qdd)
        dq, dqd = mod.inverse_dynamics_derivatives(q, qd, qdd)
        assert_close(dq, r["dtau_dq"], f"{name}: dtau/dq")
        assert_close(dqd, r["dtau_dqd"], f"{name}: dtau/dqd")
        assert_close(mod.gravity_derivative(q), r["dg_dq"], f"{name}: dg/dq")
        if request.tcp is None:
            assert_close(mod.kinematic_hessian(q), r["H"], f"{name}: kinematic Hessian")
        tau = mod.inverse_dynamics(q, qd, qdd)
        got = mod.forward_dynamics_derivatives(q, qd, tau)
        aba = ref.forward_derivatives(q, qd, tau, request.armature or None)
        for key, value in zip(("dqdd_dq", "dqdd_dqd", "minv"), got, strict=True):
            assert_close(value, aba[key], f"{name}: {key}", TOL, relative=True)
        check_against_finite_differences(mod, q, qd, qdd, 0.0, (0.0, 0.0, 0.0))


@pytest.mark.compiler
def test_c_backend_equals_python(tmp_path):
    from tests.helpers.compiled import both

    model, base, tip = random_model(0, n=3)
    request = ModelRequest("cder", model, base, tip, kinds=frozenset(KINDS))
    py, c = both(request, tmp_path)
    q, qd, qdd = states(py.NJ, 2, count=3)
    for f, args in (
        ("inverse_dynamics_derivatives", (q, qd, qdd, 0.5, (0.0, 0.1, 0.0))),
        ("forward_dynamics_derivatives", (q, qd, qdd, 0.5, (0.0, 0.1, 0.0))),
        ("gravity_derivative", (q,)),
        ("kinematic_hessian", (q,)),
    ):
        for args_ in (args, tuple(a[0] if isinstance(a, np.ndarray) else a for a in args)):
            ours, theirs = parts(getattr(py, f)(*args_)), parts(getattr(c, f)(*args_))
            assert len(ours) == len(theirs)
            for a, b in zip(ours, theirs, strict=True):
                np.testing.assert_allclose(b, a, rtol=1e-12, atol=1e-12, err_msg=f)


WIDE = ("inverse_dynamics_derivatives", "forward_dynamics_derivatives", "gravity_derivative")


def test_c_batches_of_derivatives_run_wide_kernels():
    """The C source of a module with derivatives gives each derivative function a wide
    kernel (KM_LANES configurations at a time, one per vector lane) and, on x86, a fast
    kernel (its statements compiled for AVX) that its descriptor names; the dynamics
    functions a wide kernel (an AVX copy only when small); no other function has a wide
    kernel (their batches run the kernel row by row), and these small ones have a fast
    kernel too (emit/c.py FAST_LINES)."""
    from hatch_kinmodels.emit import emit_sources

    model, base, tip = random_model(0, n=2)
    _, source = emit_sources(ModelRequest("wide", model, base, tip, kinds=frozenset(KINDS)), "c")
    assert source is not None
    descriptor = r'static const km_function f_(\w+) = \{"\w+", .*, (\w+), ([\w()]+), \d+\};'
    named = {name: rest for name, *rest in re.findall(descriptor, source)}
    for name in (*WIDE, "kinematic_hessian"):
        assert named.pop(name) == [f"w_{name}", f"KM_X86_ONLY(x_{name})"]
        assert f"KM_WIDE static void w_{name}(" in source
        assert f"#ifdef KM_X86\nKM_WIDE static void x_{name}(" in source
    dynamics = ("gravity", "mass_matrix", "bias", "inverse_dynamics", "forward_dynamics")
    for name in (*dynamics, "gravity_zero", "mass_matrix_zero"):  # (payload-free variants)
        assert named.pop(name)[0] == f"w_{name}"  # wide batches (AVX copy: FAST_LINES)
    assert named and all(rest == ["NULL", f"KM_X86_ONLY(x_{n})"] for n, rest in named.items())


@pytest.mark.compiler
def test_c_wide_batches_equal_one_configuration_at_a_time(tmp_path):
    """Every row of a C batch (the wide kernel over KM_LANES rows, the kernel for the rest)
    is the C one-configuration call bit for bit, for every batch length up to 9."""
    from tests.helpers.compiled import both

    model, base, tip = random_model(5, n=3)
    _, c = both(ModelRequest("cwide", model, base, tip, kinds=frozenset(KINDS)), tmp_path)
    for count in range(1, 10):
        q, qd, qdd = states(c.NJ, 20 + count, count=count)
        for name in WIDE:
            args = (q,) if name == "gravity_derivative" else (q, qd, qdd)
            for payload in ((), (0.4, (0.02, -0.01, 0.03))):
                batch = parts(getattr(c, name)(*args, *payload))
                for i in range(count):
                    single = parts(getattr(c, name)(*(a[i] for a in args), *payload))
                    for b, one in zip(batch, single, strict=True):
                        np.testing.assert_array_equal(b[i], one, err_msg=f"{name} {count} {i}")
        H = c.kinematic_hessian(q)
        for i in range(count):
            np.testing.assert_array_equal(H[i], c.kinematic_hessian(q[i]))


def test_without_kinematics_there_is_no_kinematic_hessian():
    """``models = ["derivatives"]`` brings dynamics and gravity, not kinematics."""
    from hatch_kinmodels.routines.model import model_module

    model, base, tip = random_model(3, n=2)
    request = ModelRequest("k", model, base, tip, kinds=frozenset({"derivatives"}))
    assert request.kinds == {"derivatives", "dynamics", "gravity"}
    exports = set(model_module(request).exports)
    assert {"inverse_dynamics_derivatives", "forward_dynamics_derivatives"} <= exports
    assert "gravity_derivative" in exports and "kinematic_hessian" not in exports
