"""``ik`` of chains of 1, 2, 4 and 5 joints (the 3-joint position classes: test_ik.py).

Random arms of each class (standard DH, random lengths, offsets and references): every
solution reproduces the whole pose through the module's own ``fk`` (1e-10), the sampled
configuration is among the solutions (1e-8 after wrapping), on random configurations and
IKFast's grid; a pose the chain cannot reach (another rotation) has none; the solutions
of the 4- and 5-joint chains are EAIK's (those that reach the pose); the C backend gives
Python's, to the last bit; chains no class fits stop the build in one line.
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
from tests.helpers.ik import eaik_result, module_of, samples, wrapped_gap
from tests.helpers.robots import seeds

HALF = math.pi / 2
KINDS = {
    "one_axis": 1,
    "two_axes": 2,
    "two_parallel": 2,
    "roll_parallel": 4,
    "roll_intersecting": 4,
    "wrist2_parallel": 5,
    "wrist2_intersecting": 5,
}


def _request(name: str, a, alpha, d, theta) -> ModelRequest:
    n = len(a)
    table = DHTable(a=tuple(a), alpha=tuple(alpha), d=tuple(d), theta=tuple(theta), joints="R" * n)
    return ModelRequest(name, dh_model(table, name=name), "base", "tool", kinds=frozenset())


def _random_short(rng: np.random.Generator, kind: str) -> ModelRequest:
    """A random chain of ``kind`` (standard DH): joints 1-3 as the 3-joint position classes
    (axes 2, 3 parallel, or axes 1, 2 meeting), then a roll (4 joints) or a 2-axis wrist
    (5: axes 4, 5 meeting); one joint; two joints at a random angle or parallel."""
    L = lambda: float(rng.uniform(0.05, 0.6) * rng.choice((-1, 1)))  # noqa: E731
    s = lambda: HALF * float(rng.choice((-1, 1)))  # noqa: E731
    n = KINDS[kind]
    theta = rng.uniform(-math.pi, math.pi, n)
    if n == 1:
        a, alpha, d = (L(),), (float(rng.uniform(-3, 3)),), (L(),)
    elif kind == "two_axes":
        a, alpha, d = (L(), L()), (float(rng.uniform(0.3, 2.8)), s()), (L(), L())
    elif kind == "two_parallel":
        a, alpha, d = (L(), L()), (0.0, s()), (L(), L())
    else:
        if kind.endswith("parallel"):
            a, alpha, d = [L(), L(), L()], [HALF, 0.0, s()], [L(), L(), L()]
        else:
            a, alpha, d = [0.0, L(), L()], [-HALF, HALF, s()], [L(), 0.0, L()]
        if n == 4:
            a, alpha, d = [*a, L()], [*alpha, s()], [*d, L()]
        else:  # axes 4, 5 meet: d4 to the wrist point, no offset after it
            a, alpha, d = [*a, 0.0, L()], [*alpha, s(), s()], [*d, L(), L()]
    return dataclasses.replace(
        _request(f"random_{kind}", a, alpha, d, theta), kinds=frozenset({"kinematics"})
    )


def _round_trips(module, q: np.ndarray) -> list[int]:
    counts = []
    for row in q:
        T = module.fk(row)
        solutions = module.ik(T, q_near=row, limits=False)
        counts.append(len(solutions))
        assert 1 <= len(solutions) <= module.IK_MAX_SOLUTIONS, row
        assert np.abs(module.fk(solutions) - T).max() <= 1e-10
        assert min(wrapped_gap(s, row).max() for s in solutions) <= 1e-8, row
    return counts


@pytest.mark.parametrize("kind", list(KINDS))
@pytest.mark.parametrize("seed", seeds(2, 5))
def test_random_short_chains_round_trip_the_whole_pose(kind, seed):
    rng = np.random.default_rng([seed, len(kind), KINDS[kind]])
    module = module_of(_random_short(rng, kind))
    assert kind == module.IK_CLASS and KINDS[kind] == module.NJ
    for grid in (False, True):
        _round_trips(module, samples(module, rng, 20, grid))
    q = samples(module, rng, 6, grid=False)
    T = module.fk(q)
    sols, counts = module.ik(T, limits=False)
    assert sols.shape == (6, module.IK_MAX_SOLUTIONS, module.NJ)
    for i, pose in enumerate(T):
        np.testing.assert_array_equal(sols[i, : counts[i]], module.ik(pose, limits=False))
    turned = T[0].copy()  # another rotation about a random axis: no chain of < 6 joints
    w = rng.normal(size=3)
    w *= 0.3 / np.linalg.norm(w)
    K = np.array(((0.0, -w[2], w[1]), (w[2], 0.0, -w[0]), (-w[1], w[0], 0.0)))
    turned[:3, :3] = T[0][:3, :3] @ (np.eye(3) + K + K @ K / 2 + K @ K @ K / 6 + K @ K @ K @ K / 24)
    U, _, Vt = np.linalg.svd(turned[:3, :3])
    turned[:3, :3] = U @ Vt
    assert module.ik(turned, limits=False).shape == (0, module.NJ)


@pytest.mark.parametrize("kind", ["roll_parallel", "wrist2_parallel", "wrist2_intersecting"])
def test_four_and_five_joint_chains_equal_eaik(kind):
    """(Not roll_intersecting: EAIK 1.2.2 names those arms 4R-THIRD_FOURTH_INTERSECTING,
    their axes 3, 4 0.38 m apart, and returns no solution that reaches their poses.)"""
    eaik = require("eaik.IK_HP")
    rng = np.random.default_rng([23, len(kind)])
    module = module_of(_random_short(rng, kind))
    robot = eaik.HPRobot(np.array(module._IK_H), np.array(module._IK_P))
    for q in samples(module, rng, 20, grid=False):
        T = module.fk(q)
        result = eaik_result(robot, module, T)
        # EAIK's solutions that reach the pose (flagged exact, or least-squares ones that do)
        theirs = [s + module._IK_REF for s in result.Q]
        theirs = [s for s in theirs if np.abs(module.fk(s) - T).max() <= 1e-9]
        assert any(not ls for ls in result.is_LS)
        ours = module.ik(T, limits=False)
        for s in theirs:
            assert min(wrapped_gap(o, s).max() for o in ours) <= 1e-8, (q, s)
        for o in ours:
            assert min(wrapped_gap(o, s).max() for s in theirs) <= 1e-8, (q, o)


def test_short_chains_no_class_fits_stop_the_build_in_one_line():
    cases = [
        # 5 joints, axes 4 and 5 apart (a5 offset between them: d5 along axis 5 ok, a4 not)
        (((0.1, 0.4, 0.1, 0.2, 0.0), (HALF, 0.0, HALF, HALF, 0.0), (0.3, 0.0, 0.1, 0.3, 0.1)),
         "axes 4, 5 miss by 0.2 m"),
        # 2 parallel joints, the tip on axis 2
        (((0.3, 0.0), (0.0, 0.0), (0.1, 0.1)), "the tip lies on axis 2"),
        # 4 joints, three parallel axes first
        (((0.3, 0.3, 0.1, 0.0), (0.0, 0.0, HALF, 0.0), (0.1, 0.0, 0.0, 0.1)),
         "axes 1, 2 are 0 from parallel"),
    ]  # fmt: skip
    for (a, alpha, d), message in cases:
        request = dataclasses.replace(
            _request("short", a, alpha, d, (0.0,) * len(a)), kinds=frozenset({"kinematics"})
        )
        with pytest.raises(DescriptionError) as info:
            module_of(request)
        text = str(info.value)
        assert "\n" not in text and message in text and "[ik] free" in text, text


@pytest.mark.compiler
def test_the_c_backend_solves_short_chains_as_python_does(tmp_path):
    from tests.helpers.ik import assert_c_solves_as_python

    rng = np.random.default_rng(29)
    for kind in KINDS:
        assert_c_solves_as_python(_random_short(rng, kind), tmp_path / kind, rng, 20)
