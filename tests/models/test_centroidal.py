"""The ``centroidal`` kind against Pinocchio, MuJoCo and finite differences.

``TOTAL_MASS``, ``com``, ``com_jacobian``, ``centroidal_momentum_matrix`` and
``centroidal_bias`` against Pinocchio's ``computeTotalMass``, ``centerOfMass``,
``jacobianCenterOfMass``, ``ccrba`` and ``computeCentroidalMomentumTimeVariation`` (a = 0)
on random trees (arbitrary axes, prismatic and mimic joints, branches, bodies past the
tip, payloads) and the repository's robots; against MuJoCo's subtree centre of mass and
momentum (``mj_subtreeVel``) on MJCF robots with pivots and references; against central
differences of the module's own functions (d com / dq = ``com_jacobian``, d/dt (A qd) at
constant qd = ``centroidal_bias``); batches equal single calls; the C backend equals the
Python one.
"""

from __future__ import annotations

from dataclasses import replace
from functools import partial

import numpy as np
import pytest

from hatch_kinmodels.derive import ModelRequest
from hatch_kinmodels.emit import emit_module
from hatch_kinmodels.errors import DescriptionError
from tests.helpers import REPO, require
from tests.helpers.centroidal import MujocoCentroidal, PinocchioCentroidal
from tests.helpers.dynamics import with_payload
from tests.helpers.robots import (
    generate_module,
    import_source,
    python_module,
    random_model,
    to_mjcf,
)

TOL = 1e-9
KINDS = frozenset({"centroidal"})
require("pinocchio")


generate = partial(generate_module, kinds=KINDS)


def states(n: int, seed: int, count: int = 2):
    rng = np.random.default_rng(seed)
    return rng.uniform(-1.5, 1.5, (count, n)), rng.uniform(-2, 2, (count, n))


def assert_close(got, ref, what, tol=TOL):
    np.testing.assert_allclose(np.asarray(got), np.asarray(ref), rtol=0, atol=tol, err_msg=what)


def central(f, x: np.ndarray, h: float = 1e-3) -> np.ndarray:
    """d f / d x by fourth-order central differences: the last axis is the direction."""
    columns = []
    for e in np.eye(len(x)) * h:
        columns.append((8 * (f(x + e) - f(x - e)) - (f(x + 2 * e) - f(x - 2 * e))) / (12 * h))
    return np.stack(columns, axis=-1)


def along(f, q: np.ndarray, qd: np.ndarray, h: float = 1e-3) -> np.ndarray:
    """d/dt f(q + t qd) at t = 0, by fourth-order central differences."""
    return (8 * (f(q + h * qd) - f(q - h * qd)) - (f(q + 2 * h * qd) - f(q - 2 * h * qd))) / (
        12 * h
    )


def check_finite_differences(mod, q, qd, load, com):
    """The module's functions against each other and central differences (truncation
    ~h^4, rounding ~1e-16/h: 1e-8 of the scale)."""
    mass = mod.TOTAL_MASS + load
    Jc = mod.com_jacobian(q, load, com)
    scale = max(1.0, float(np.abs(Jc).max()))
    assert_close(Jc / scale, central(lambda x: mod.com(x, load, com), q) / scale, "dG/dq", 1e-8)
    A = mod.centroidal_momentum_matrix(q, load, com)
    assert_close(A[:3], mass * Jc, "linear rows = mass * com_jacobian", TOL)
    dh = mod.centroidal_bias(q, qd, load, com)
    fd = along(lambda x: mod.centroidal_momentum_matrix(x, load, com) @ qd, q, qd)
    scale = max(1.0, float(np.abs(fd).max()))
    assert_close(dh / scale, fd / scale, "d/dt (A qd) = centroidal_bias", 1e-8)


def check_against_pinocchio(mod, ref: PinocchioCentroidal, q, qd, load, com, what):
    r = ref(q, qd)
    assert_close(mod.com(q, load, com), r["com"], f"{what}: com")
    assert_close(mod.com_jacobian(q, load, com), r["com_jacobian"], f"{what}: com_jacobian")
    A = mod.centroidal_momentum_matrix(q, load, com)
    assert_close(A, r["A"], f"{what}: centroidal_momentum_matrix")
    assert_close(A @ qd, r["h"], f"{what}: A qd = hg")
    assert_close(mod.centroidal_bias(q, qd, load, com), r["dh"], f"{what}: centroidal_bias")


CASES = [  # (seed, joints, payload): prismatic and mimic joints, branches, payloads
    (0, 3, 1.3),
    (3, 4, 0.0),
    pytest.param(1, 5, 0.7, marks=pytest.mark.seeds),
    pytest.param(2, 6, 0.0, marks=pytest.mark.seeds),
    pytest.param(7, 7, 0.4, marks=pytest.mark.seeds),
]


@pytest.mark.parametrize(("seed", "n", "load"), CASES)
def test_random_trees_against_pinocchio_and_finite_differences(tmp_path, seed, n, load):
    model, base, tip = random_model(seed, n=n)
    assert any(j.mimic for j in model.joints) or seed != 0  # seed 0 has a mimic joint
    mod = generate(tmp_path, model, base, tip, f"c{seed}")
    com = (0.05, -0.02, 0.1)
    ref = PinocchioCentroidal(with_payload(model, tip, load, com), base, tip, mod.JOINT_NAMES)
    assert abs(mod.TOTAL_MASS + load - ref.total_mass) < 1e-12
    for q, qd in zip(*states(mod.NJ, seed), strict=True):
        check_against_pinocchio(mod, ref, q, qd, load, com, f"seed {seed}")
        check_finite_differences(mod, q, qd, load, com)


@pytest.mark.parametrize("seed", [4, pytest.param(5, marks=pytest.mark.seeds)])
def test_mjcf_trees_with_pivots_against_mujoco_subtrees(tmp_path, seed):
    """Pivots and references (MJCF only): MuJoCo's subtree centre of mass and momentum."""
    model, base, tip = random_model(seed, n=5, pivots=True)
    mod = generate(tmp_path, model, base, tip, f"m{seed}")
    ref = MujocoCentroidal(model, to_mjcf(model), base, tip, mod.JOINT_NAMES)
    assert abs(mod.TOTAL_MASS - ref.total_mass) < 1e-12
    for q, qd in zip(*states(mod.NJ, seed), strict=True):
        r = ref(q, qd)
        assert_close(mod.com(q), r["com"], "com")
        assert_close(mod.centroidal_momentum_matrix(q) @ qd, r["h"], "A qd")
        assert_close(mod.com_jacobian(q) @ qd, r["h"][:3] / mod.TOTAL_MASS, "com velocity")
        check_finite_differences(mod, q, qd, 0.0, (0.0, 0.0, 0.0))


def two_arms(seed: int):
    """Two random trees side by side on one base (``b_`` names the second): a model whose
    moving bodies hang from the base in two subtrees; (model, base, tip, frames)."""
    from hatch_kinmodels.model import RobotModel

    a, base, tip = random_model(seed, n=3)
    b, _, b_tip = random_model(seed + 1, n=2)

    def name(n: str) -> str:
        return n if n == "world" else f"b_{n}"

    joints = [
        replace(
            j,
            name=name(j.name),
            parent=name(j.parent),
            child=name(j.child),
            mimic=None if j.mimic is None else replace(j.mimic, leader=name(j.mimic.leader)),
        )
        for j in b.joints
    ]
    links = [replace(link, name=name(link.name)) for link in b.links if link.name != "world"]
    model = RobotModel("two", "two.urdf", (*a.links, *links), (*a.joints, *joints))
    return model, base, tip, (name(b_tip),)


@pytest.mark.parametrize("seed", [0, pytest.param(6, marks=pytest.mark.seeds)])
def test_two_subtrees_on_the_base_against_pinocchio_and_mujoco(tmp_path, seed):
    model, base, tip, frames = two_arms(seed)
    mod = generate(tmp_path, model, base, tip, f"two{seed}", frames=frames)
    load, com = 0.8, (0.0, 0.02, 0.03)
    ref = PinocchioCentroidal(with_payload(model, tip, load, com), base, tip, mod.JOINT_NAMES)
    mj = MujocoCentroidal(model, to_mjcf(model), base, tip, mod.JOINT_NAMES)
    assert len(mj.roots) == 2
    assert abs(mod.TOTAL_MASS - mj.total_mass) < 1e-12
    for q, qd in zip(*states(mod.NJ, seed), strict=True):
        check_against_pinocchio(mod, ref, q, qd, load, com, "two arms")
        r = mj(q, qd)
        assert_close(mod.com(q), r["com"], "two arms: com (MuJoCo)")
        assert_close(mod.centroidal_momentum_matrix(q) @ qd, r["h"], "two arms: A qd (MuJoCo)")
        check_finite_differences(mod, q, qd, load, com)


def _spec_request(name: str, kinds=KINDS) -> ModelRequest:
    """The request of ``robot_specs/<name>.toml`` with ``kinds``."""
    from hatch_kinmodels.pipeline.generate import build_request
    from hatch_kinmodels.spec import load_spec_file

    request = build_request(load_spec_file(REPO / "robot_specs" / f"{name}.toml", root=REPO))
    return replace(request, kinds=frozenset(kinds))


@pytest.mark.parametrize(
    "name",
    [
        "panda",
        pytest.param("ur5", marks=pytest.mark.seeds),
        pytest.param("puma560", marks=pytest.mark.seeds),
    ],
)
def test_repository_robots_against_pinocchio(tmp_path, name):
    """The URDF robots and the DH Puma (its model written to URDF for Pinocchio)."""
    request = _spec_request(name)
    mod = import_source(emit_module(request), tmp_path / f"{name}.py", f"spec_{name}")
    ref = PinocchioCentroidal(request.model, request.base, request.tip, mod.JOINT_NAMES)
    assert abs(mod.TOTAL_MASS - ref.total_mass) < 1e-12
    for load, com in ((0.0, (0.0, 0.0, 0.0)), (0.9, (0.01, -0.03, 0.05))):
        payload = with_payload(request.model, request.tip, load, com)
        ref = PinocchioCentroidal(payload, request.base, request.tip, mod.JOINT_NAMES)
        for q, qd in zip(*states(mod.NJ, 11), strict=True):
            check_against_pinocchio(mod, ref, q, qd, load, com, name)


def test_repository_mjcf_robot_against_mujoco(tmp_path):
    """arm6 (defaults, frames, pivots, refs) against MuJoCo's compiled model of its file."""
    request = _spec_request("arm6")
    mod = import_source(emit_module(request), tmp_path / "arm6.py", "spec_arm6")
    xml = (REPO / "robot_specs" / "arm6" / "arm6.xml").read_text(encoding="utf-8")
    ref = MujocoCentroidal(request.model, xml, request.base, request.tip, mod.JOINT_NAMES)
    assert abs(mod.TOTAL_MASS - ref.total_mass) < 1e-12 * ref.total_mass
    for q, qd in zip(*states(mod.NJ, 5), strict=True):
        r = ref(q, qd)
        assert_close(mod.com(q), r["com"], "arm6: com")
        assert_close(mod.centroidal_momentum_matrix(q) @ qd, r["h"], "arm6: A qd")
        check_finite_differences(mod, q, qd, 0.0, (0.0, 0.0, 0.0))


def test_batches_equal_single_calls_and_defaults_are_no_payload(tmp_path):
    model, base, tip = random_model(3, n=3)
    mod = generate(tmp_path, model, base, tip, "b3")
    q, qd = states(mod.NJ, 9, count=5000)  # more than one chunk of 4096
    load, com = 0.6, (0.01, 0.02, -0.03)
    shapes = {
        "com": (3,),
        "com_jacobian": (3, mod.NJ),
        "centroidal_momentum_matrix": (6, mod.NJ),
        "centroidal_bias": (6,),
    }
    for name, shape in shapes.items():
        f = getattr(mod, name)
        args = (q, qd) if name == "centroidal_bias" else (q,)
        batch = f(*args, load, com)
        assert batch.shape == (len(q), *shape)
        for i in (0, 4095, 4096, len(q) - 1):  # the same numbers, up to the inlining's order
            single = f(*(a[i] for a in args), load, com)
            np.testing.assert_allclose(batch[i], single, rtol=0, atol=1e-12, err_msg=name)
        first = tuple(a[0] for a in args)
        np.testing.assert_array_equal(f(*first), f(*first, 0.0, (0.0, 0.0, 0.0)))
        assert np.abs(f(*first, load, com) - f(*first)).max() > 1e-3  # the payload counts


def test_the_kind_holds_exactly_its_functions_and_needs_mass(tmp_path):
    from hatch_kinmodels.routines.model import model_module

    model, base, tip = random_model(3, n=2)
    exports = set(model_module(ModelRequest("k", model, base, tip, kinds=KINDS)).exports)
    assert {"TOTAL_MASS", "com", "com_jacobian", "centroidal_momentum_matrix"} <= exports
    assert "centroidal_bias" in exports and not exports & {"fk", "gravity", "mass_matrix"}
    default = set(model_module(ModelRequest("k", model, base, tip)).exports)
    assert not default & {"TOTAL_MASS", "com", "centroidal_bias"}
    massless, base, tip = random_model(3, n=2, massless=1.0)
    with pytest.raises(DescriptionError, match=r"move no mass.*centroidal"):
        model_module(ModelRequest("k", massless, base, tip, kinds=KINDS))


def test_with_dynamics_the_composite_inertias_are_shared(tmp_path):
    """Beside ``dynamics`` the centroidal functions are the same numbers, and the module
    binds their composite inertias once (value numbering): fewer bindings than apart."""
    from hatch_kinmodels.derive import derive

    model, base, tip = random_model(0, n=3)
    both, dynamics = frozenset({"dynamics", "centroidal"}), frozenset({"dynamics"})
    requests = {
        kinds: ModelRequest(name, model, base, tip, kinds=kinds)
        for name, kinds in (("both", both), ("alone", KINDS), ("dyn", dynamics))
    }
    derived = {kinds: derive(request) for kinds, request in requests.items()}
    mod = python_module(requests[both], tmp_path, derivation=derived[both])
    alone = python_module(requests[KINDS], tmp_path, derivation=derived[KINDS])
    q, qd = states(mod.NJ, 3, count=1)
    assert_close(mod.centroidal_bias(q[0], qd[0]), alone.centroidal_bias(q[0], qd[0]), "bias")
    sizes = {kinds: len(d.assignments) for kinds, d in derived.items()}
    assert sizes[both] < sizes[KINDS] + sizes[dynamics]


@pytest.mark.compiler
def test_c_backend_equals_python(tmp_path):
    from tests.helpers.compiled import both

    model, base, tip = random_model(0, n=3)
    request = ModelRequest("ccen", model, base, tip, kinds=KINDS)
    py, c = both(request, tmp_path)
    assert c.BACKEND == "c" and c.TOTAL_MASS == py.TOTAL_MASS
    q, qd = states(py.NJ, 2, count=3)
    payload = (0.5, (0.0, 0.1, 0.0))
    for name in ("com", "com_jacobian", "centroidal_momentum_matrix", "centroidal_bias"):
        args = (q, qd) if name == "centroidal_bias" else (q,)
        for given in (args, tuple(a[0] for a in args)):
            for extra in ((), payload):
                ours, theirs = getattr(py, name)(*given, *extra), getattr(c, name)(*given, *extra)
                np.testing.assert_allclose(theirs, ours, rtol=1e-12, atol=1e-12, err_msg=name)


MASSLESS_URDF = """\
<robot name="bare">
  <link name="base"/><link name="a"/><link name="b"/>
  <joint name="j1" type="continuous"><parent link="base"/><child link="a"/></joint>
  <joint name="j2" type="continuous"><parent link="a"/><child link="b"/>
    <origin xyz="0.3 0 0"/></joint>
</robot>
"""


def test_a_spec_asks_for_it_and_a_massless_robot_is_one_error_line(tmp_path, run_cli):
    from tests.helpers import write
    from tests.helpers.random_files import random_urdf
    from tests.helpers.robots import import_path

    text, base, tip = random_urdf(11, n_joints=3)
    write(tmp_path / "arm.urdf", text)
    spec = f'urdf = "arm.urdf"\nbase = "{base}"\ntip = "{tip}"\nmodels = ["centroidal"]\n'
    write(tmp_path / "arm.toml", spec)
    result = run_cli("generate", "arm.toml", "--output", tmp_path / "out", cwd=tmp_path)
    assert result.status == 0, result.stderr
    mod = import_path(tmp_path / "out" / "arm.py", "cli_arm")
    assert {"TOTAL_MASS", "com", "centroidal_bias"} <= set(mod.__all__) and mod.TOTAL_MASS > 0
    assert "fk" not in mod.__all__ and mod.com(np.zeros(mod.NJ)).shape == (3,)
    write(tmp_path / "bare.urdf", MASSLESS_URDF)
    write(tmp_path / "bare.toml", 'urdf = "bare.urdf"\ntip = "b"\nmodels = ["centroidal"]\n')
    line = run_cli("generate", "bare.toml", "--output", tmp_path / "bad", cwd=tmp_path).error_line()
    assert "bare.urdf" in line and "move no mass" in line and '"centroidal"' in line, line
    assert not (tmp_path / "bad").exists()
