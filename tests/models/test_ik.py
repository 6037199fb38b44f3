"""Analytic inverse kinematics (``models = [..., "ik"]``), through generated modules.

Every solution goes back through the module's own ``fk`` (to 1e-10); the configuration
that made a pose is among its solutions (to 1e-8 after wrapping), on random
configurations and on IKFast's grid; the solution sets equal EAIK's and hand-derived
closed forms (a UR-type and a Puma-type arm); random arms of each class from standard
and modified DH tables; URDF, xacro, MJCF and DH robots of ``robot_specs/``; a chain no
class covers stops the build in one line; bad poses raise one ValueError.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from hatch_kinmodels.derive import ModelRequest
from hatch_kinmodels.describe.dh import DHTable, dh_model
from hatch_kinmodels.errors import DescriptionError
from tests.helpers import require
from tests.helpers.ik import (
    eaik_result,
    ik_module,
    module_of,
    round_trip,
    samples,
    spec_request,
    wrapped_gap,
)
from tests.helpers.robots import seeds

ROBOTS = {
    "ur5": "three_parallel",  # URDF
    "ur5e": "three_parallel",  # xacro
    "ur10e": "three_parallel",  # xacro, other arguments
    "puma560": "spherical_wrist_parallel",  # standard DH
    "arm6": "spherical_wrist_parallel",  # MJCF (refs, pivots)
}
UR5_DH = {"d1": 0.089159, "a2": -0.425, "a3": -0.39225, "d4": 0.10915, "d5": 0.09465, "d6": 0.0823}


def dh_request(name: str, a, alpha, d, convention: str = "standard", theta=None) -> ModelRequest:
    table = DHTable(
        a=tuple(a),
        alpha=tuple(alpha),
        d=tuple(d),
        theta=tuple(theta or (0.0,) * 6),
        joints="RRRRRR",
        convention=convention,  # type: ignore[arg-type]
    )
    return ModelRequest(
        name, dh_model(table, name=name), "base", "tool", kinds=frozenset({"kinematics"})
    )


def ur_request(p: dict[str, float], name: str = "ur_dh") -> ModelRequest:
    a = (0.0, p["a2"], p["a3"], 0.0, 0.0, 0.0)
    d = (p["d1"], 0.0, 0.0, p["d4"], p["d5"], p["d6"])
    return dh_request(name, a, (math.pi / 2, 0.0, 0.0, math.pi / 2, -math.pi / 2, 0.0), d)


# -- the robots of robot_specs/ ----------------------------------------------------------


@pytest.mark.parametrize("name", list(ROBOTS))
def test_robot_specs_round_trip_on_random_configurations_and_ikfast_grid(name):
    module = ik_module(name)
    assert ROBOTS[name] == module.IK_CLASS and module.IK_MAX_SOLUTIONS == 8
    rng = np.random.default_rng(21)
    for grid in (False, True):
        worst, furthest, counts = round_trip(module, samples(module, rng, 40, grid))
        assert worst <= 1e-10, (name, grid, worst)
        assert furthest <= 1e-8, (name, grid, furthest)
        assert min(counts) >= 1 and max(counts) <= 8


def test_ur5_solutions_equal_the_hand_derived_closed_form():
    """Hawkins' UR closed form: q1 = atan2(p5y, p5x) +- acos(d4 / |p5_xy|) + pi/2 with p5 the
    wrist point d6 behind the flange; q5 = +-acos((px sin q1 - py cos q1 - d4) / d6)."""
    module = module_of(ur_request(UR5_DH))
    assert module.IK_CLASS == "three_parallel"
    p = UR5_DH
    rng = np.random.default_rng(5)
    for q in rng.uniform(-math.pi, math.pi, size=(20, 6)):
        T = module.fk(q)
        p5 = T[:3, 3] - p["d6"] * T[:3, 2]
        r = math.hypot(p5[0], p5[1])
        base = math.atan2(p5[1], p5[0]) + math.pi / 2
        q1s = [base + s * math.acos(p["d4"] / r) for s in (1, -1)]
        expected = []
        for q1 in q1s:
            c5 = (T[0, 3] * math.sin(q1) - T[1, 3] * math.cos(q1) - p["d4"]) / p["d6"]
            expected += [(q1, s * math.acos(c5)) for s in (1, -1)]
        solutions = module.ik(T, limits=False)
        got = {_key(s[0], s[4]) for s in solutions}
        assert got <= {_key(a, b) for a, b in expected}  # every solution is a hand-derived branch
        assert _key(q[0], q[4]) in got  # and the sample's branch is there
        assert len(solutions) == 2 * len(got)  # each branch with both elbows


def _key(a: float, b: float) -> tuple[float, float]:
    return (round(math.remainder(a, 2 * math.pi), 7), round(math.remainder(b, 2 * math.pi), 7))


def test_puma_solutions_equal_the_hand_derived_closed_form():
    """Puma 560: the wrist centre's component along the shoulder axis is d3, so
    q1 = phi + asin(d3 / r) or phi + pi - asin(d3 / r) (phi = atan2(py, px)); the elbow
    solves a3 cos q3 - d4 sin q3 = (|p|^2 - d3^2 - a2^2 - a3^2 - d4^2) / (2 a2)."""
    module = ik_module("puma560")
    a2, a3, d3, d4 = 0.4318, 0.0203, 0.15005, 0.4318
    rng = np.random.default_rng(560)
    for q in rng.uniform(-math.pi, math.pi, size=(20, 6)):
        T = module.fk(q)
        px, py, pz = T[:3, 3]
        phi, r = math.atan2(py, px), math.hypot(px, py)
        q1s = {
            round(math.remainder(phi + v, 2 * math.pi), 8)
            for v in (math.asin(d3 / r), math.pi - math.asin(d3 / r))
        }
        k = (px * px + py * py + pz * pz - d3 * d3 - a2 * a2 - a3 * a3 - d4 * d4) / (2 * a2)
        solutions = module.ik(T, limits=False)
        assert len(solutions) == 8
        assert {round(math.remainder(s[0], 2 * math.pi), 8) for s in solutions} == q1s
        for s in solutions:
            assert a3 * math.cos(s[2]) - d4 * math.sin(s[2]) == pytest.approx(k, abs=1e-10)


@pytest.mark.parametrize("name", ["ur5", "puma560", "arm6"])
def test_solution_sets_equal_eaiks(name):
    eaik = require("eaik.IK_HP")
    module = ik_module(name)
    robot = eaik.HPRobot(np.array(module._IK_H), np.array(module._IK_P))
    R_tip = np.array(module._IK_R)
    rng = np.random.default_rng(7)
    for q in samples(module, rng, 30, grid=False):
        T = module.fk(q)
        pose = T.copy()
        pose[:3, :3] = T[:3, :3] @ R_tip.T
        result = robot.IK(pose)
        theirs = [
            s + module._IK_REF for s, ls in zip(result.Q, result.is_LS, strict=True) if not ls
        ]
        ours = module.ik(T, limits=False)
        assert len(ours) == len(theirs), (name, q)
        for s in theirs:
            assert min(wrapped_gap(o, s).max() for o in ours) <= 1e-8


HALF = math.pi / 2
HELD_OUT = {  # published standard DH tables of industrial arms (lengths in m)
    "kuka_kr6_r900": (
        (0.025, 0.455, 0.035, 0.0, 0.0, 0.0),
        (-HALF, 0.0, -HALF, HALF, -HALF, 0.0),
        (0.4, 0.0, 0.0, 0.42, 0.0, 0.08),
    ),
    "abb_irb120": (
        (0.0, 0.27, 0.07, 0.0, 0.0, 0.0),
        (-HALF, 0.0, -HALF, HALF, -HALF, 0.0),
        (0.29, 0.0, 0.0, 0.302, 0.0, 0.072),
    ),
    "ur10": (
        (0.0, -0.612, -0.5723, 0.0, 0.0, 0.0),
        (HALF, 0.0, 0.0, HALF, -HALF, 0.0),
        (0.1273, 0.0, 0.0, 0.163941, 0.1157, 0.0922),
    ),
}


@pytest.mark.parametrize("name", list(HELD_OUT))
def test_held_out_industrial_arms_round_trip_and_equal_eaik(name):
    eaik = require("eaik.IK_HP")
    module = module_of(dh_request(name, *HELD_OUT[name]))
    assert ("three_parallel" if name == "ur10" else "spherical_wrist_parallel") == module.IK_CLASS
    rng = np.random.default_rng(len(name))
    for grid in (False, True):
        worst, furthest, _ = round_trip(module, samples(module, rng, 30, grid))
        assert worst <= 1e-10 and furthest <= 1e-8, (grid, worst, furthest)
    robot = eaik.HPRobot(np.array(module._IK_H), np.array(module._IK_P))
    for q in samples(module, rng, 20, grid=False):
        T = module.fk(q)
        result = eaik_result(robot, module, T)
        theirs = [s for s, ls in zip(result.Q, result.is_LS, strict=True) if not ls]
        ours = module.ik(T, limits=False)
        assert len(ours) == len(theirs)
        for s in theirs:
            assert min(wrapped_gap(o, s).max() for o in ours) <= 1e-8


# -- random arms of each class ------------------------------------------------------------


def _random_arm(rng: np.random.Generator, kind: str, convention: str) -> ModelRequest:
    L = lambda: float(rng.uniform(0.05, 0.6) * rng.choice((-1, 1)))  # noqa: E731
    half = math.pi / 2
    theta = tuple(float(v) for v in rng.uniform(-math.pi, math.pi, 6))
    if kind == "three_parallel":
        d = (L(), 0.0, 0.0, L(), L(), L())
        if convention == "standard":
            a, alpha = (0.0, L(), L(), 0.0, 0.0, 0.0), (half, 0.0, 0.0, half, -half, 0.0)
        else:
            a, alpha = (0.0, 0.0, L(), L(), 0.0, 0.0), (0.0, half, 0.0, 0.0, half, -half)
    elif kind == "spherical_wrist_parallel":
        d = (L(), 0.0, L(), L(), 0.0, L())
        if convention == "standard":
            a, alpha = (L(), L(), L(), 0.0, 0.0, 0.0), (half, 0.0, -half, half, -half, 0.0)
        else:
            a, alpha = (0.0, L(), L(), L(), 0.0, 0.0), (0.0, half, 0.0, -half, half, -half)
    else:  # spherical_wrist_intersecting: axes 1, 2 meet, 2 and 3 do not lie parallel
        d = (L(), L(), L(), L(), 0.0, L())
        if convention == "standard":
            a, alpha = (0.0, L(), L(), 0.0, 0.0, 0.0), (-half, half, -half, half, -half, 0.0)
        else:
            a, alpha = (0.0, 0.0, L(), L(), 0.0, 0.0), (0.0, -half, half, -half, half, -half)
    return dh_request(f"random_{kind}", a, alpha, d, convention, theta)


@pytest.mark.parametrize("convention", ["standard", "modified"])
@pytest.mark.parametrize(
    "kind", ["three_parallel", "spherical_wrist_parallel", "spherical_wrist_intersecting"]
)
@pytest.mark.parametrize("seed", seeds(1, 6))
def test_random_arms_of_each_class_round_trip(kind, convention, seed):
    rng = np.random.default_rng([seed, len(kind), len(convention)])
    module = module_of(_random_arm(rng, kind, convention))
    assert kind == module.IK_CLASS
    for grid in (False, True):
        worst, furthest, _ = round_trip(module, samples(module, rng, 20, grid))
        assert worst <= 1e-10 and furthest <= 1e-8, (worst, furthest)


def _eaik_agrees(module, rng, count: int) -> None:
    """EAIK's exact solutions of ``count`` random poses are ours (to 1e-8, wrapped)."""
    eaik = require("eaik.IK_HP")
    robot = eaik.HPRobot(np.array(module._IK_H), np.array(module._IK_P))
    for q in samples(module, rng, count, grid=False):
        T = module.fk(q)
        result = eaik_result(robot, module, T)
        exact = [s for s, ls in zip(result.Q, result.is_LS, strict=True) if not ls]
        theirs = [s + module._IK_REF for s in exact]
        ours = module.ik(T, limits=False)
        assert len(ours) == len(theirs), q
        for s in theirs:
            assert min(wrapped_gap(o, s).max() for o in ours) <= 1e-8


def _program(request: ModelRequest):
    import dataclasses

    from hatch_kinmodels.derive import derive
    from hatch_kinmodels.derive.kinds import closure
    from hatch_kinmodels.routines.ik import ik_program

    g = derive(dataclasses.replace(request, kinds=closure({"kinematics", "ik"}))).output("ik")
    return ik_program(g)


def _statements(body, kind) -> int:
    return sum(isinstance(s, kind) + _statements(getattr(s, "body", ()), kind) for s in body)


def _flips(body) -> int:
    """The flipped twins of a program: its When statements and its candidates with a twin."""
    from hatch_kinmodels.routines.ik import Keep, When

    return sum(
        isinstance(s, When) + (bool(s.twin) if isinstance(s, Keep) else _flips(s.body))
        if hasattr(s, "body") or isinstance(s, Keep)
        else 0
        for s in body
    )


@pytest.mark.parametrize("convention", ["standard", "modified"])
@pytest.mark.parametrize(
    "kind", ["three_parallel", "spherical_wrist_parallel", "spherical_wrist_intersecting"]
)
def test_random_arms_of_each_class_equal_eaik_after_specialisation(kind, convention):
    """The solver printed with a random arm's constants folded in finds EAIK's solutions:
    the three-parallel arms' rotation checked once per wrist (their axes 2-4 exactly
    parallel), the wrists solved both ways (none of these flips)."""
    from hatch_kinmodels.routines.ik import Guard

    rng = np.random.default_rng([21, len(kind), len(convention)])
    request = _random_arm(rng, kind, convention)
    program = _program(request)
    assert _statements(program.body, Guard) == (kind == "three_parallel")
    assert _flips(program.body) == 0
    _eaik_agrees(module_of(request), rng, 20)


def test_a_three_parallel_arm_parallel_only_within_rounding_round_trips():
    """Axis 3 parallel to axes 2 and 4 within 2e-12 (inside the class's 1e-9) but not as
    numbers: every candidate's rotation is checked through the chain, not through
    rot(h2, t2 + t3 + t4). (EAIK refuses this arm; at 3e-10 the poses are off by 6e-10,
    at 2e-11 the joints by 7e-8: the class's tolerance is wider than the accuracy goal.)"""
    from hatch_kinmodels.routines.ik import Guard

    p = UR5_DH
    a = (0.0, p["a2"], p["a3"], 0.0, 0.0, 0.0)
    d = (p["d1"], 0.0, 0.0, p["d4"], p["d5"], p["d6"])
    alpha = (math.pi / 2, 2e-12, -2e-12, math.pi / 2, -math.pi / 2, 0.0)
    request = dh_request("ur_skewed", a, alpha, d)
    assert _statements(_program(request).body, Guard) == 0
    module = module_of(request)
    assert module.IK_CLASS == "three_parallel"
    rng = np.random.default_rng(12)
    for grid in (False, True):
        worst, furthest, _ = round_trip(module, samples(module, rng, 30, grid))
        assert worst <= 1e-10 and furthest <= 1e-8, (grid, worst, furthest)


@pytest.mark.parametrize("name, flip", [("puma560", "_flips"), ("ur5", "_t5_flips")])
def test_a_flipped_branch_gives_the_solutions_of_the_branch_solved_both_ways(
    name, flip, monkeypatch
):
    """The Puma's second wrist solution is its first flipped (t4 + pi, -t5, t6 + pi), the
    UR's second t5 its first's (-t5, t6 + pi, t2 + t3 + t4 + pi): the same solutions as
    the subproblem solved for both of its roots."""
    from hatch_kinmodels.routines import ik

    request = spec_request(name)
    assert _flips(_program(request).body) == 1
    flipped = module_of(request)
    monkeypatch.setattr(ik, flip, lambda *axes: False)
    assert _flips(_program(request).body) == 0
    both = module_of(request)
    rng = np.random.default_rng(4)
    for q in samples(flipped, rng, 40, grid=True):
        T = flipped.fk(q)
        ours, theirs = flipped.ik(T, q_near=q), both.ik(T, q_near=q)
        assert ours.shape == theirs.shape
        assert wrapped_gap(ours, theirs).max(initial=0.0) <= 1e-12


def test_candidates_distinct_by_construction_are_so_on_the_grid(monkeypatch):
    """The Puma's candidates are appended without the duplicate test (each differs from
    the others by an arc function's roots or a twin's pi): the same solutions as with
    the test, on IKFast's grid (where roots come closest) and at random."""
    from hatch_kinmodels.routines import ik

    request = spec_request("puma560")
    assert "distinct=True" in repr(_program(request).body)
    unchecked = module_of(request)
    keep = ik.Keep
    monkeypatch.setattr(ik, "Keep", lambda *a: keep(*a[:4]))
    checked = module_of(request)
    assert "distinct=False" in repr(_program(request).body)
    rng = np.random.default_rng(8)
    for grid in (True, False):
        for q in samples(unchecked, rng, 60, grid=grid):
            T = unchecked.fk(q)
            ours, theirs = unchecked.ik(T, limits=False), checked.ik(T, limits=False)
            assert ours.shape == theirs.shape and np.array_equal(ours, theirs)


def test_an_elbow_solved_once_for_both_shoulders_gives_the_elbows_of_each(monkeypatch):
    """The Puma's elbow (SP3) found once before its shoulder (P2 along axis 1): the
    solutions of the elbow solved per shoulder, on the grid and at random."""
    from hatch_kinmodels.routines import ik

    request = spec_request("puma560")
    once = module_of(request)
    monkeypatch.setattr(ik, "_shared_elbow", lambda *a: False)
    assert "Store" not in repr(_program(request).body)
    each = module_of(request)
    rng = np.random.default_rng(9)
    for grid in (True, False):
        for q in samples(once, rng, 60, grid=grid):
            T = once.fk(q)
            ours, theirs = once.ik(T, limits=False), each.ik(T, limits=False)
            assert ours.shape == theirs.shape
            assert wrapped_gap(ours, theirs).max(initial=0.0) <= 1e-12


# -- three joints: the position of the tip -------------------------------------------------


def _three_joint_arm(rng: np.random.Generator, kind: str) -> ModelRequest:
    """A random 3R chain (standard DH): axes 2, 3 parallel (a shoulder offset, two links)
    or axes 1, 2 meeting (an elbow off the plane of the shoulder)."""
    L = lambda: float(rng.uniform(0.05, 0.6) * rng.choice((-1, 1)))  # noqa: E731
    half = math.pi / 2
    theta = tuple(float(v) for v in rng.uniform(-math.pi, math.pi, 3))
    if kind == "position_parallel":
        a, alpha, d = (L(), L(), L()), (half, 0.0, 0.0), (L(), L(), L())
    else:
        a, alpha, d = (0.0, L(), L()), (-half, half, 0.0), (L(), 0.0, L())
    table = DHTable(a=a, alpha=alpha, d=d, theta=theta, joints="RRR", convention="standard")
    name = f"random_{kind}"
    model = dh_model(table, name=name)
    return ModelRequest(name, model, "base", "tool", kinds=frozenset({"kinematics"}))


def _position_round_trip(module, q: np.ndarray) -> tuple[float, float]:
    worst, furthest = 0.0, 0.0
    for row in q:
        T = module.fk(row)
        solutions = module.ik(T, q_near=row, limits=False)
        for s in solutions:
            worst = max(worst, float(np.abs(module.fk(s)[:3, 3] - T[:3, 3]).max()))
        furthest = max(
            furthest, min((wrapped_gap(s, row).max() for s in solutions), default=math.inf)
        )
    return worst, furthest


@pytest.mark.parametrize("kind", ["position_parallel", "position_intersecting"])
@pytest.mark.parametrize("seed", seeds(2, 6))
def test_three_joint_chains_are_solved_for_the_position_of_the_tip(kind, seed):
    rng = np.random.default_rng([seed, len(kind)])
    module = module_of(_three_joint_arm(rng, kind))
    assert kind == module.IK_CLASS and module.IK_MAX_SOLUTIONS == 4 and module.NJ == 3
    for grid in (False, True):
        worst, furthest = _position_round_trip(module, samples(module, rng, 30, grid))
        assert worst <= 1e-10 and furthest <= 1e-8, (grid, worst, furthest)
    q = samples(module, rng, 5, grid=False)
    sols, counts = module.ik(module.fk(q), limits=False)
    assert sols.shape == (5, 4, 3) and counts.min() >= 1
    T = module.fk(q[0])
    T[:3, :3] = np.eye(3)  # the rotation is not solved for: any rotation reaches it
    assert len(module.ik(T, limits=False)) == counts[0]
    far = T.copy()
    far[:3, 3] = 10.0
    assert module.ik(far).shape == (0, 3)


def test_a_planar_three_joint_chain_stops_the_build_in_one_line():
    table = DHTable(
        a=(0.3, 0.2, 0.1),
        alpha=(0.0, 0.0, 0.0),
        d=(0.0, 0.0, 0.0),
        theta=(0.0,) * 3,
        joints="RRR",
        convention="standard",
    )
    request = ModelRequest(
        "planar", dh_model(table, name="planar"), "base", "tool", kinds=frozenset({"kinematics"})
    )
    with pytest.raises(DescriptionError) as info:
        module_of(request)
    text = str(info.value)
    assert "\n" not in text and "the position of the tip alone" in text
    assert "axes 1, 2 are 0 from parallel" in text
    table = DHTable(
        a=(0.0, 0.3, 0.0),
        alpha=(math.pi / 2, 0.0, 0.0),
        d=(0.2, 0.0, 0.1),
        theta=(0.0,) * 3,
        joints="RRR",
        convention="standard",
    )  # the tip on axis 3: its angle does not move the tip
    request = ModelRequest(
        "on_axis", dh_model(table, name="on_axis"), "base", "tool", kinds=frozenset({"kinematics"})
    )
    with pytest.raises(DescriptionError, match="the tip lies on axis 3"):
        module_of(request)


@pytest.mark.compiler
def test_the_c_backend_solves_three_joint_chains_as_python_does(tmp_path):
    from tests.helpers.ik import assert_c_solves_as_python

    rng = np.random.default_rng(3)
    for kind in ("position_parallel", "position_intersecting"):
        request = _three_joint_arm(rng, kind)
        solutions, _ = assert_c_solves_as_python(request, tmp_path / kind, rng, 30)
        assert solutions.shape == (30, 4, 3)


# -- what the function returns ------------------------------------------------------------


def test_batch_pads_with_nan_and_counts_and_unreachable_poses_have_no_solution():
    module = ik_module("ur5")
    q = np.array([[0.1, -1.0, 1.2, 0.3, 0.8, -0.4], [1.0, -0.5, 0.7, -1.3, 0.4, 2.0]])
    T = module.fk(q)
    far = T[0].copy()
    far[:3, 3] = (5.0, 0.0, 0.0)
    assert module.ik(far).shape == (0, 6)
    solutions, counts = module.ik(np.stack([T[0], far, T[1]]))
    assert solutions.shape == (3, 8, 6) and counts.tolist() == [
        len(module.ik(T[0])),
        0,
        len(module.ik(T[1])),
    ]
    assert np.isnan(solutions[1]).all() and not np.isnan(solutions[0, : counts[0]]).any()
    np.testing.assert_array_equal(solutions[2, : counts[2]], module.ik(T[1]))


def test_q_near_sorts_nearest_first_and_limits_drop_or_shift():
    module = ik_module("arm6")
    q = np.radians([20.0, -30.0, 40.0, 50.0, 60.0, 70.0])
    T = module.fk(q)
    near = module.ik(T, q_near=q)
    assert np.abs(near[0] - q).max() <= 1e-8
    distances = ((near - q) ** 2).sum(axis=1)
    assert (np.diff(distances) >= 0).all()
    every = module.ik(T, limits=False)
    assert len(every) >= len(near)
    lo, hi = np.asarray(module.Q_MIN), np.asarray(module.Q_MAX)
    assert ((near >= lo - 1e-12) & (near <= hi + 1e-12)).all()
    outside = [s for s in every if ((s < lo) | (s > hi)).any()]
    assert len(near) + len(outside) == len(every)
    assert (np.abs(every) <= math.pi).all()


def test_degenerate_poses_give_one_representative_without_nan():
    for name, q in (
        ("puma560", [0.3, -0.4, 0.5, 0.6, 0.0, -0.7]),  # wrist axes 4 and 6 aligned
        ("ur5", [0.3, -0.4, 0.5, 0.6, 0.0, -0.7]),  # axes 6 and 2-4 parallel
    ):
        module = ik_module(name)
        T = module.fk(np.array(q))
        solutions = module.ik(T)
        assert len(solutions) >= 1 and not np.isnan(solutions).any()
        for s in solutions:
            assert np.abs(module.fk(s) - T).max() <= 1e-10


@pytest.mark.parametrize(
    "value, message",
    [
        (np.eye(3), "4x4 pose"),
        (np.zeros((2, 4, 5)), "4x4 pose"),
        (np.full((4, 4), np.nan), "NaN"),
        (np.diag([1.0, 1.0, -1.0, 1.0]), "rotation"),
        (np.diag([2.0, 1.0, 1.0, 1.0]), "rotation"),
    ],
)
def test_bad_poses_raise_one_value_error(value, message):
    with pytest.raises(ValueError, match=message):
        ik_module("puma560").ik(value)


# -- chains no class covers ---------------------------------------------------------------


def test_a_chain_no_class_covers_stops_the_build_in_one_line():
    request = dh_request(
        "general",
        (0.1, 0.3, 0.05, 0.02, 0.04, 0.0),
        (0.7, -0.4, 1.1, 0.9, -1.3, 0.0),
        (0.2, 0.1, 0.03, 0.3, 0.05, 0.1),
    )
    with pytest.raises(DescriptionError) as info:
        module_of(request)
    text = str(info.value)
    assert "\n" not in text and "[ik] free" in text
    assert "axes 4, 5, 6 miss one point by" in text and "axes 2-3 and 3-4" in text
    with pytest.raises(DescriptionError, match="7 joint variables and 0 free, not 6 to solve"):
        module_of(spec_request("panda"))


def _same_solutions(ours: np.ndarray, theirs: np.ndarray, slide: tuple[int, ...] = ()) -> None:
    """The same solutions in the same order, to 1e-12, revolute angles modulo 2 pi (the
    backends' roundings may put an angle of pi on either side of the cut) and NaN padding
    in the same places."""
    assert ours.shape == theirs.shape
    np.testing.assert_array_equal(np.isnan(ours), np.isnan(theirs))
    a, b = np.nan_to_num(ours), np.nan_to_num(theirs)
    gap = wrapped_gap(a, b)
    for k in slide:
        gap[..., k] = np.abs(a[..., k] - b[..., k])
    assert gap.max(initial=0.0) <= 1e-12, gap.max()


# -- the C backend --------------------------------------------------------------------------


@pytest.mark.compiler
@pytest.mark.parametrize("name", ["ur5", "arm6", "puma560"])
def test_the_c_backend_gives_the_python_solutions(name, tmp_path):
    import dataclasses

    from hatch_kinmodels.derive.kinds import closure
    from tests.helpers.compiled import both

    request = dataclasses.replace(spec_request(name), kinds=closure({"kinematics", "ik"}))
    py, c = both(request, tmp_path)
    assert c.BACKEND == "c" and c.IK_CLASS == py.IK_CLASS
    rng = np.random.default_rng(11)
    q = samples(py, rng, 60, grid=True)
    worst, furthest, _ = round_trip(c, q)
    assert worst <= 1e-10 and furthest <= 1e-8
    T = py.fk(q)
    for row, pose in zip(q, T, strict=True):
        _same_solutions(c.ik(pose, q_near=row), py.ik(pose, q_near=row))
        # the same operations in the same order: the same numbers
        np.testing.assert_array_equal(c.ik(pose, limits=False), py.ik(pose, limits=False))
    (s_py, n_py), (s_c, n_c) = py.ik(T), c.ik(T.tolist())  # a list: converted, then strict
    np.testing.assert_array_equal(n_py, n_c)
    # the public ik is the extension's own (no Python call in between), keywords included
    assert type(c.ik).__name__ == "builtin_function_or_method"
    np.testing.assert_array_equal(c.ik(T=T[0], limits=False, q_near=q[0]), py.ik(T[0], q[0], False))
    with pytest.raises(TypeError, match="unexpected keyword argument 'qnear'"):
        c.ik(T[0], qnear=q[0])
    _same_solutions(s_c, s_py)
    assert np.isnan(s_c[0, n_c[0] :]).all()
    for bad, message in ((np.eye(3), "4x4 pose"), (np.full((4, 4), np.nan), "NaN")):
        with pytest.raises(ValueError, match=message):
            c.ik(bad)
    with pytest.raises(ValueError, match="rotation"):
        c.ik(np.diag([1.0, 1.0, -1.0, 1.0]))
    with pytest.raises(ValueError, match="q_near"):
        c.ik(T[0], q_near=[0.0, 1.0])
    far = T[0].copy()
    far[:3, 3] = 9.0
    assert c.ik(far).shape == (0, 6)


def test_verify_checks_ik_against_fk_and_fails_on_a_wrong_solver():
    from hatch_kinmodels.spec import load_spec_file
    from hatch_kinmodels.verify.checks import verify_ik
    from tests.helpers.ik import REPO

    spec = load_spec_file(REPO / "robot_specs" / "puma560.toml", root=REPO)
    module = module_of(spec_request("puma560"))
    verify_ik(spec, module)
    right = module.ik
    module.ik = lambda T, q_near=None, limits=True: right(T, q_near, limits) + 1e-6
    with pytest.raises(DescriptionError, match="the pose of an ik solution differs"):
        verify_ik(spec, module)
    module.ik = lambda T, q_near=None, limits=True: right(T, q_near, limits)[1:]
    with pytest.raises(DescriptionError, match="the nearest ik solution differs"):
        verify_ik(spec, module)


# -- free joints ----------------------------------------------------------------------------


def _panda(free: tuple[str, ...] = ("panda_joint7",)) -> ModelRequest:
    import dataclasses

    return dataclasses.replace(spec_request("panda"), ik_free=free)


def test_a_seven_joint_arm_with_its_last_joint_free_round_trips():
    """The Panda (URDF) holding joint 7: joints 1-6 have a spherical shoulder, so the chain
    is solved from the tip (reversed); every solution keeps joint 7 at the given value."""
    module = module_of(_panda())
    assert module.IK_CLASS == "spherical_wrist_intersecting" and module._IK_REVERSED
    rng = np.random.default_rng(7)
    q = samples(module, rng, 40, grid=False)
    for row in q:
        T = module.fk(row)
        solutions = module.ik(T, q_near=row, limits=False, free=[row[6]])
        assert 1 <= len(solutions) <= 8 and (solutions[:, 6] == row[6]).all()
        assert np.abs(module.fk(solutions) - T).max() <= 1e-10
        assert wrapped_gap(solutions[0], row).max() <= 1e-8
        inside = module.ik(T, free=[row[6]])  # limits: a subset, each within them
        assert len(inside) <= len(solutions) and (inside >= np.array(module.Q_MIN) - 1e-12).all()
    T = module.fk(q[:5])
    sols, counts = module.ik(T, q_near=q[:5], free=q[:5, 6:])  # one free value per pose
    assert sols.shape == (5, 8, 7) and counts.min() >= 1
    np.testing.assert_array_equal(sols[np.arange(5), 0, 6], q[:5, 6])
    assert np.isnan(sols[0, counts[0] :]).all()
    with pytest.raises(
        ValueError, match="ik needs free=: the values of the free joints panda_joint7"
    ):
        module.ik(T[0])
    with pytest.raises(ValueError, match="one value per free joint"):
        module.ik(T[0], free=[0.1, 0.2])


def test_free_joints_are_checked_against_the_chain():
    with pytest.raises(DescriptionError, match=r"panda_joint3, panda_joint5, .*none fits either"):
        module_of(_panda(("panda_joint4",)))  # the middle held, no class (the wrist's offset)
    with pytest.raises(DescriptionError, match="'elbow', which is no joint of the chain"):
        module_of(_panda(("elbow",)))
    with pytest.raises(DescriptionError, match=r"of its joints panda_joint2, .*none fits either"):
        module_of(_panda(("panda_joint1",)))


@pytest.mark.parametrize(
    "table, message",
    [
        ({"ik": {"free": ["j7"]}}, 'does not ask for "ik"'),
        ({"models": ["kinematics", "ik"], "ik": {"free": "j7"}}, "must be an array of joint names"),
        ({"models": ["kinematics", "ik"], "ik": {"free": ["j", "j"]}}, "lists a joint twice"),
        ({"models": ["kinematics", "ik"], "ik": {"fre": ["j"]}}, "fre"),
    ],
)
def test_the_ik_free_option_is_read_with_one_line_errors(table, message, tmp_path):
    import shutil

    from hatch_kinmodels.errors import SpecError
    from hatch_kinmodels.spec import load_spec_file
    from tests.helpers.ik import REPO

    shutil.copy(REPO / "robot_specs" / "panda" / "panda.urdf", tmp_path / "panda.urdf")
    lines = ['name = "panda"', 'urdf = "panda.urdf"', 'base = "panda_link0"', 'tip = "panda_hand"']
    if "models" in table:
        lines.append(f"models = {table['models']!r}".replace("'", '"'))
    value = table["ik"]
    lines += ["[ik]", *(f"{k} = {v!r}".replace("'", '"') for k, v in value.items())]
    spec = tmp_path / "panda.toml"
    spec.write_text("\n".join(lines) + "\n", encoding="utf-8")
    with pytest.raises(SpecError, match=message) as info:
        load_spec_file(spec, root=tmp_path)
    assert "\n" not in str(info.value) and "panda.toml" in str(info.value)

    if "models" not in table:
        lines.insert(4, 'models = ["kinematics", "ik"]')
    spec.write_text(
        "\n".join([*lines[:5], "[ik]", 'free = ["panda_joint7"]']) + "\n", encoding="utf-8"
    )
    assert load_spec_file(spec, root=tmp_path).ik_free == ("panda_joint7",)


@pytest.mark.compiler
def test_the_c_backend_holds_free_joints_as_python_does(tmp_path):
    import dataclasses

    from hatch_kinmodels.derive.kinds import closure
    from tests.helpers.compiled import both

    request = dataclasses.replace(_panda(), kinds=closure({"kinematics", "ik"}))
    py, c = both(request, tmp_path)
    rng = np.random.default_rng(17)
    q = samples(py, rng, 20, grid=True)
    T = py.fk(q)
    for row, pose in zip(q, T, strict=True):
        ours = c.ik(pose, q_near=row, free=[row[6]])
        _same_solutions(ours, py.ik(pose, q_near=row, free=[row[6]]))
        assert wrapped_gap(ours[0], row).max() <= 1e-8
    (s_c, n_c), (s_py, n_py) = c.ik(T, free=q[:, 6:]), py.ik(T, free=q[:, 6:])
    np.testing.assert_array_equal(n_c, n_py)
    _same_solutions(s_c, s_py)


# -- a prismatic joint ----------------------------------------------------------------------


def _stanford() -> ModelRequest:
    """The Stanford arm (Spong's standard DH table): joint 3 prismatic, axes 1 and 2
    meeting, a spherical wrist."""
    table = DHTable(
        a=(0.0,) * 6,
        alpha=(-HALF, HALF, 0.0, -HALF, HALF, 0.0),
        d=(0.412, 0.154, 0.1, 0.0, 0.0, 0.263),
        theta=(0.0,) * 6,
        joints="RRPRRR",
    )
    model = dh_model(table, name="stanford")
    return ModelRequest("stanford", model, "base", "tool", kinds=frozenset({"kinematics"}))


def _stanford_samples(rng: np.random.Generator, count: int) -> np.ndarray:
    q = samples(ik_module("puma560"), rng, count, grid=True)  # revolute joints on the grid
    q[:, 2] = rng.uniform(-0.5, 0.8, count)  # the slide, m
    return q


def _gap(solution: np.ndarray, q: np.ndarray) -> float:
    revolute = [0, 1, 3, 4, 5]
    return max(float(wrapped_gap(solution[revolute], q[revolute]).max()), abs(solution[2] - q[2]))


def test_the_stanford_arm_round_trips_with_its_slide_unwrapped():
    module = module_of(_stanford())
    assert module.IK_CLASS == "spherical_wrist_prismatic"
    rng = np.random.default_rng(3)
    for q in _stanford_samples(rng, 60):
        T = module.fk(q)
        solutions = module.ik(T, q_near=q)
        assert 1 <= len(solutions) <= 8
        assert np.abs(module.fk(solutions) - T).max() <= 1e-10
        assert _gap(solutions[0], q) <= 1e-8
    far = module.fk(np.zeros(6))
    far[:3, 3] = (0.0, 0.0, 0.412)  # the shoulder point: the slide would need |w| = 0.154 < 0.263
    assert all(abs(s[2]) < 10 for s in module.ik(far))


@pytest.mark.compiler
def test_the_c_backend_solves_the_stanford_arm_as_python_does(tmp_path):
    from tests.helpers.compiled import both

    py, c = both(dataclasses_replace_ik(_stanford()), tmp_path)
    rng = np.random.default_rng(4)
    q = _stanford_samples(rng, 30)
    T = py.fk(q)
    for row, pose in zip(q, T, strict=True):
        _same_solutions(c.ik(pose, q_near=row), py.ik(pose, q_near=row), (2,))
    (s_c, n_c), (s_py, n_py) = c.ik(T), py.ik(T)
    np.testing.assert_array_equal(n_c, n_py)
    _same_solutions(s_c, s_py, (2,))


def dataclasses_replace_ik(request: ModelRequest) -> ModelRequest:
    import dataclasses

    from hatch_kinmodels.derive.kinds import closure

    return dataclasses.replace(request, kinds=closure({"kinematics", "ik"}))


def test_a_prismatic_joint_elsewhere_stops_the_build_in_one_line():
    table = DHTable(
        a=(0.0, 0.3, 0.0, 0.0, 0.0, 0.0),
        alpha=(HALF, 0.0, HALF, -HALF, HALF, 0.0),
        d=(0.3, 0.0, 0.0, 0.3, 0.0, 0.1),
        theta=(0.0,) * 6,
        joints="PRRRRR",
    )
    request = ModelRequest("rail", dh_model(table, name="rail"), "base", "tool")
    with pytest.raises(DescriptionError, match="only as joint 3 of a Stanford-like arm") as info:
        module_of(request)
    assert "\n" not in str(info.value)


def test_the_build_names_the_file_and_the_robot_once(tmp_path, run_cli):
    import shutil

    from tests.helpers.ik import REPO

    shutil.copytree(REPO / "robot_specs" / "panda", tmp_path / "panda")
    spec = tmp_path / "panda.toml"
    spec.write_text(
        'name = "panda"\nurdf = "panda/panda.urdf"\nbase = "panda_link0"\ntip = "panda_hand"\n'
        'models = ["kinematics", "ik"]\n',
        encoding="utf-8",
    )
    result = run_cli("generate", "--output", tmp_path / "out", spec, cwd=tmp_path)
    line = result.error_line()
    assert (
        "Traceback" not in result.stderr
        and line.count("robot 'panda'") == 1
        and "panda.toml" in line
    )
    assert "7 joint variables and 0 free, not 6 to solve" in line and "[ik] free" in line
