"""``[ik] free`` holding a joint in the middle of a chain (a 7-joint arm solved as six).

The KUKA iiwa 14 (``robot_specs/iiwa14.toml``, URDF) with joint 3 held, and random
7-joint arms of two families (a spherical shoulder, an elbow and a spherical wrist with
joint 3 held: the joints before it turn with the held value; a Puma-like arm with a joint
through the wrist centre held: the joints after it turn): every solution reproduces the
pose through the module's own ``fk`` (1e-10), carries the held value, the configuration
that made the pose is among the solutions (1e-8), a batch is the poses one by one, and
the solutions are EAIK's on the 6-joint chain with the held joint fixed (its axes read
from ``fk`` alone, not from the generator).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from hatch_kinmodels.derive import ModelRequest
from hatch_kinmodels.describe.dh import DHTable, dh_model
from hatch_kinmodels.errors import DescriptionError
from tests.helpers import require
from tests.helpers.ik import module_of, samples, spec_request, wrapped_gap
from tests.helpers.robots import seeds

HALF = math.pi / 2


def _held(module) -> list[int]:
    return [j[0] for j in module._IK_FREE]


def _round_trips(module, q: np.ndarray) -> None:
    """Every solution's pose is T's (1e-10) with the held values kept, the sample among
    the solutions (1e-8), the batch the poses one by one."""
    held = _held(module)
    for row in q:
        T = module.fk(row)
        solutions = module.ik(T, q_near=row, limits=False, free=row[held])
        assert 1 <= len(solutions) <= module.IK_MAX_SOLUTIONS, row
        assert (solutions[:, held] == row[held]).all()
        assert np.abs(module.fk(solutions) - T).max() <= 1e-10
        assert min(wrapped_gap(s, row).max() for s in solutions) <= 1e-8, row
    T = module.fk(q)
    sols, counts = module.ik(T, free=q[:, held])
    for i, pose in enumerate(T):
        np.testing.assert_array_equal(sols[i, : counts[i]], module.ik(pose, free=q[i, held]))
        assert np.isnan(sols[i, counts[i] :]).all()


def _axis_of(module, q0: np.ndarray, j: int) -> tuple[np.ndarray, np.ndarray]:
    """Joint j's unit axis and a point on it in the base frame at q0, from ``fk`` alone:
    the displacement of a quarter turn of joint j is a rotation about its line."""
    q = q0.copy()
    q[j] += HALF
    D = module.fk(q) @ np.linalg.inv(module.fk(q0))
    R, d = D[:3, :3], D[:3, 3]
    axis = np.array((R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1])) / 2.0
    point = np.linalg.lstsq(np.eye(3) - R, d, rcond=None)[0]
    return axis / np.linalg.norm(axis), point


def _eaik_agrees(module, rng, count: int) -> None:
    """At random held values, EAIK's solutions of the 6-joint chain (the held joint fixed,
    its H and P read from ``fk``) are ours, to 1e-8 after wrapping."""
    eaik = require("eaik.IK_HP")
    held = _held(module)
    solved = [j for j in range(module.NJ) if j not in held]
    for q in samples(module, rng, count, grid=False):
        q0 = np.zeros(module.NJ)
        q0[solved] = [module._IK_REF[module._IK_ORDER.index(j)] for j in solved]
        q0[held] = q[held]
        axes, points = zip(*(_axis_of(module, q0, j) for j in solved), strict=True)
        tip = module.fk(q0)
        P = [points[0], *np.diff(np.array(points), axis=0), tip[:3, 3] - points[-1]]
        robot = eaik.HPRobot(np.array(axes), np.array(P))
        T = module.fk(q)
        pose = T.copy()
        pose[:3, :3] = T[:3, :3] @ tip[:3, :3].T
        result = robot.IK(pose)
        theirs = [s + q0[solved] for s, ls in zip(result.Q, result.is_LS, strict=True) if not ls]
        ours = module.ik(T, limits=False, free=q[held])
        assert len(ours) == len(theirs), q
        for s in theirs:
            assert min(wrapped_gap(o[solved], s).max() for o in ours) <= 1e-8


# -- the iiwa 14 ----------------------------------------------------------------------------


def test_the_iiwa_with_joint_3_held_round_trips_on_random_configurations_and_the_grid():
    module = module_of(spec_request("iiwa14"))
    assert module.IK_CLASS == "spherical_wrist_intersecting" and not module._IK_REVERSED
    assert module._IK_PIVOT and _held(module) == [2]
    rng = np.random.default_rng(3)
    for grid in (False, True):
        _round_trips(module, samples(module, rng, 40, grid))
    inside = module.ik(module.fk(np.full(7, 0.3)), free=[0.3])  # limits: each within them
    assert len(inside) >= 1 and (inside >= np.array(module.Q_MIN) - 1e-12).all()
    assert (inside <= np.array(module.Q_MAX) + 1e-12).all()
    with pytest.raises(ValueError, match="ik needs free=: the values of the free joints"):
        module.ik(np.eye(4))
    bad = np.eye(4)
    bad[3, 0] = 0.5
    with pytest.raises(ValueError, match="last row must be 0 0 0 1"):
        module.ik(bad, free=[0.1])


def test_the_iiwa_equals_eaik_with_joint_3_fixed():
    module = module_of(spec_request("iiwa14"))
    _eaik_agrees(module, np.random.default_rng(5), 25)


def test_the_iiwa_holding_its_elbow_returns_a_member_of_its_family():
    """Holding joint 4 leaves joints 1-3 a ball (axis 3 through the shoulder): the arm
    turns about the shoulder-wrist line (a family), joint 3 the free joint of the elbow's
    SP3, at q_near's value. Each solution reproduces the pose; on random configurations the
    sample is among them (on the grid a second family at once may hide it)."""
    request = dataclasses.replace(spec_request("iiwa14"), ik_free=("iiwa_joint_4",))
    module = module_of(request)
    assert module.IK_CLASS == "spherical_wrist_intersecting" and _held(module) == [3]
    rng = np.random.default_rng(13)
    for q in samples(module, rng, 30, grid=False):
        T = module.fk(q)
        solutions = module.ik(T, q_near=q, limits=False, free=[q[3]])
        assert np.abs(module.fk(solutions) - T).max() <= 1e-10
        assert min(wrapped_gap(s, q).max() for s in solutions) <= 1e-8


def test_either_side_of_the_held_joint_may_turn():
    """The iiwa solved with the joints after the held one turned (not the two before it,
    as chosen): the same solutions, within rounding."""
    from hatch_kinmodels.routines import ik

    request = spec_request("iiwa14")
    chosen = module_of(request)
    original = ik.turns_before
    try:
        ik.turns_before = lambda split, n: not original(split, n)
        other = module_of(request)
    finally:
        ik.turns_before = original
    rng = np.random.default_rng(11)
    for q in samples(chosen, rng, 20, grid=True):
        T = chosen.fk(q)
        ours, theirs = chosen.ik(T, q_near=q, free=[q[2]]), other.ik(T, q_near=q, free=[q[2]])
        assert ours.shape == theirs.shape and np.abs(ours - theirs).max() <= 1e-9


# -- random 7-joint arms --------------------------------------------------------------------


def _random_seven(rng: np.random.Generator, family: str) -> ModelRequest:
    """A random 7-joint arm (standard DH): ``shoulder``: axes 1-3 meet, an elbow, axes 5-7
    meet (held: joint 3); ``wrist``: a Puma-like arm, then axes 4-7 through one point
    (held: joint 4)."""
    L = lambda: float(rng.uniform(0.05, 0.6) * rng.choice((-1, 1)))  # noqa: E731
    s = lambda: HALF * float(rng.choice((-1, 1)))  # noqa: E731
    theta = tuple(float(v) for v in rng.uniform(-math.pi, math.pi, 7))
    if family == "shoulder":
        d = (L(), 0.0, L(), L(), L(), 0.0, L())
        a = (0.0, 0.0, L(), L(), 0.0, 0.0, L())
        alpha = (s(), s(), s(), s(), s(), s(), 0.0)
        held = "joint3"
    else:
        d = (L(), 0.0, L(), L(), 0.0, 0.0, L())
        a = (L(), L(), L(), 0.0, 0.0, 0.0, 0.0)
        alpha = (HALF, 0.0, -HALF, s(), s(), s(), 0.0)
        held = "joint4"
    table = DHTable(a=a, alpha=alpha, d=d, theta=theta, joints="R" * 7)
    model = dh_model(table, name=f"seven_{family}")
    request = ModelRequest(f"seven_{family}", model, "base", "tool")
    return dataclasses.replace(request, kinds=frozenset({"kinematics"}), ik_free=(held,))


@pytest.mark.parametrize("family", ["shoulder", "wrist"])
@pytest.mark.parametrize("seed", seeds(1, 4))
def test_random_seven_joint_arms_with_a_middle_joint_held_round_trip(family, seed):
    from hatch_kinmodels.routines.ik import turns_before

    rng = np.random.default_rng([seed, len(family)])
    module = module_of(_random_seven(rng, family))
    kind = "spherical_wrist_intersecting" if family == "shoulder" else "spherical_wrist_parallel"
    assert kind == module.IK_CLASS and module._IK_PIVOT
    split = 2 if family == "shoulder" else 3
    assert turns_before(split, 6) == (family == "shoulder")  # both sides turn, one each
    for grid in (False, True):
        _round_trips(module, samples(module, rng, 15, grid))


@pytest.mark.parametrize("family", ["shoulder", "wrist"])
def test_random_seven_joint_arms_equal_eaik(family):
    rng = np.random.default_rng([17, len(family)])
    _eaik_agrees(module_of(_random_seven(rng, family)), rng, 15)


def test_a_class_that_fits_only_at_the_held_reference_is_refused():
    """A Puma-like arm with a joint held between axes 2 and 3, normal to both: at its
    reference axes 2 and 3 are parallel (a spherical_wrist_parallel chain), at no other
    held value; the build stops in one line saying so."""
    table = DHTable(
        a=(0.1, 0.4, 0.0, 0.05, 0.0, 0.0, 0.0),
        alpha=(HALF, HALF, -HALF, -HALF, HALF, -HALF, 0.0),
        d=(0.5, 0.0, 0.0, 0.1, 0.4, 0.0, 0.1),
        theta=(0.0,) * 7,
        joints="R" * 7,
    )
    request = ModelRequest("kinked", dh_model(table, name="kinked"), "base", "tool")
    request = dataclasses.replace(request, kinds=frozenset({"kinematics"}), ik_free=("joint3",))
    with pytest.raises(DescriptionError) as info:
        module_of(request)
    text = str(info.value)
    assert "\n" not in text and "none fits either" in text
    assert "spherical_wrist_parallel fit at the held joint's reference but not at its other" in text


def test_two_held_joints_in_the_middle_are_refused():
    table = DHTable(a=(0.0,) * 8, alpha=(HALF,) * 8, d=(0.3,) * 8, theta=(0.0,) * 8, joints="R" * 8)
    request = ModelRequest("eight", dh_model(table, name="eight"), "base", "tool")
    request = dataclasses.replace(
        request, kinds=frozenset({"kinematics"}), ik_free=("joint3", "joint5")
    )
    with pytest.raises(DescriptionError, match="'joint3' and 'joint5' are both in the middle"):
        module_of(request)


@pytest.mark.compiler
def test_the_c_backend_holds_a_middle_joint_as_python_does(tmp_path):
    from hatch_kinmodels.derive.kinds import closure
    from tests.helpers.compiled import both

    request = dataclasses.replace(spec_request("iiwa14"), kinds=closure({"kinematics", "ik"}))
    py, c = both(request, tmp_path)
    rng = np.random.default_rng(19)
    q = samples(py, rng, 25, grid=True)
    T = py.fk(q)
    for row, pose in zip(q, T, strict=True):
        ours = c.ik(pose, q_near=row, free=[row[2]])
        np.testing.assert_array_equal(ours, py.ik(pose, q_near=row, free=[row[2]]))
        assert min(wrapped_gap(s, row).max() for s in ours) <= 1e-8
    (s_c, n_c), (s_py, n_py) = c.ik(T, free=q[:, 2:3]), py.ik(T, free=q[:, 2:3])
    np.testing.assert_array_equal(n_c, n_py)
    np.testing.assert_array_equal(s_c, s_py)


def test_verify_passes_the_held_values_and_fails_on_a_wrong_solver():
    from hatch_kinmodels.spec import load_spec_file
    from hatch_kinmodels.verify.checks import verify_ik
    from tests.helpers.ik import REPO

    spec = load_spec_file(REPO / "robot_specs" / "iiwa14.toml", root=REPO)
    module = module_of(spec_request("iiwa14"))
    verify_ik(spec, module)
    right = module.ik
    module.ik = lambda T, q_near=None, limits=True, free=None: right(T, q_near, limits, free) + 1e-6
    with pytest.raises(DescriptionError, match="the pose of an ik solution differs"):
        verify_ik(spec, module)
