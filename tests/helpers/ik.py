"""Modules with ``"ik"`` for tests, and the checks every IK test makes through them.

``ik_module`` generates the module of a spec file of ``robot_specs/`` (or of a request)
with kinematics and ik, imported from its text; ``round_trip`` samples configurations,
asks ``ik`` for every solution of their poses and compares with the module's own ``fk``.
"""

from __future__ import annotations

import dataclasses
import math
from functools import cache
from pathlib import Path
from types import ModuleType

import numpy as np

from hatch_kinmodels.derive import ModelRequest
from hatch_kinmodels.derive.kinds import closure
from hatch_kinmodels.emit import emit_sources
from hatch_kinmodels.verify.checks import load_module_text

REPO = Path(__file__).resolve().parents[2]
GRID = (0.0, math.pi / 2, -math.pi / 2, math.pi)
"""IKFast's test grid: every joint at one of these, or at a random value between."""


def module_of(request: ModelRequest, backend: str = "python") -> ModuleType:
    """The generated module of ``request`` with kinematics and ik, imported from its text."""
    request = dataclasses.replace(request, kinds=closure({*request.kinds, "ik"}))
    text, _ = emit_sources(request, backend)
    return load_module_text(request.name, text)


@cache
def spec_request(name: str) -> ModelRequest:
    """The request of ``robot_specs/<name>.toml``, as a build makes it."""
    from hatch_kinmodels.pipeline.generate import build_request
    from hatch_kinmodels.spec import load_spec_file

    return build_request(load_spec_file(REPO / "robot_specs" / f"{name}.toml", root=REPO))


@cache
def ik_module(name: str) -> ModuleType:
    """The module of ``robot_specs/<name>.toml`` with kinematics and ik."""
    return module_of(spec_request(name))


def wrapped_gap(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """|a - b| per entry with revolute angles compared modulo 2 pi."""
    d = np.asarray(a, dtype=float) - np.asarray(b, dtype=float)
    return np.abs((d + math.pi) % (2 * math.pi) - math.pi)


def samples(module: ModuleType, rng: np.random.Generator, count: int, grid: bool) -> np.ndarray:
    """``count`` configurations inside the limits (at most +-pi): uniform, or on IKFast's
    grid (each joint at 0, +-pi/2, pi, or a random value, one in five)."""
    lo = np.maximum(np.asarray(module.Q_MIN), -math.pi)
    hi = np.minimum(np.asarray(module.Q_MAX), math.pi)
    q = rng.uniform(lo, hi, size=(count, module.NJ))
    if grid:
        pick = rng.choice(np.array(GRID), size=q.shape)
        q = np.where(rng.random(q.shape) < 0.8, pick, q)
        q = np.clip(q, lo, hi)
    return q


def round_trip(module: ModuleType, q: np.ndarray) -> tuple[float, float, list[int]]:
    """(worst fk error of any solution, worst distance from each sample to its nearest
    solution after wrapping, solution counts) over the configurations ``q``; each is its
    own ``q_near``, so that a family of solutions (a singular sample) is represented by
    the member nearest it."""
    worst, furthest, counts = 0.0, 0.0, []
    for row in q:
        T = module.fk(row)
        solutions = module.ik(T, q_near=row)
        counts.append(len(solutions))
        for s in solutions:
            worst = max(worst, float(np.abs(module.fk(s) - T).max()))
        near = min((wrapped_gap(s, row).max() for s in solutions), default=math.inf)
        furthest = max(furthest, float(near))
    return worst, furthest, counts


def assert_c_solves_as_python(
    request: ModelRequest, folder: Path, rng: np.random.Generator, count: int
) -> tuple[np.ndarray, np.ndarray]:
    """Both backends of ``request`` with ``"ik"`` give the same solutions bit for bit, one
    pose (sorted by ``q_near``) and a batch, on ``count`` samples (the grid too); returns
    the C batch's (solutions, counts)."""
    from tests.helpers.compiled import both

    request = dataclasses.replace(request, kinds=closure({"kinematics", "ik"}))
    py, c = both(request, folder)
    q = samples(py, rng, count, grid=True)
    for row in q:
        T = py.fk(row)
        np.testing.assert_array_equal(c.ik(T, q_near=row), py.ik(T, q_near=row))
    (s_py, n_py), (s_c, n_c) = py.ik(py.fk(q)), c.ik(py.fk(q))
    np.testing.assert_array_equal(n_py, n_c)
    np.testing.assert_array_equal(s_py, s_c)
    return s_c, n_c


def eaik_result(robot, module: ModuleType, T: np.ndarray):
    """EAIK's ``IK`` of the module's pose ``T`` (its tool rotation ``_IK_R`` taken off: EAIK's
    chain ends at the last joint's frame); its solutions are ``q - _IK_REF``."""
    pose = T.copy()
    pose[:3, :3] = T[:3, :3] @ np.array(module._IK_R).T
    return robot.IK(pose)
