"""The inverse-kinematics benchmark: this project's ``ik`` (both backends) next to EAIK.

``ik_report(tmp, n_batch)`` generates robots of ``robot_specs/`` with ``"ik"`` for the
Python and C backends from one derivation, and measures on the same random poses: one
pose (every solution), a batch of ``n_batch`` poses, EAIK's ``IK`` (one pose, a Python
loop over the batch, and its threaded ``IK_batched``), the solution counts and the
largest pose error of any solution through the module's own ``fk``. EAIK is optional
(``pip install eaik``); without it its columns say "not installed".
"""

from __future__ import annotations

import dataclasses
import time
import timeit
from pathlib import Path
from types import ModuleType

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
ROBOTS = ("ur5", "puma560")


WALL = ("e3",)
"""Candidates timed by the wall clock: EAIK's IK_batched runs threads (their CPU times
would add up); every other candidate runs on one thread and is timed by the process's
CPU time (``time.process_time``), which does not count the time the shared cores give
to other processes (at a load average of 4-5 on 2 cores the wall clock's best of 15
rounds still moved by 2x between runs)."""


def _interleaved(timed: dict, rounds: int = 15) -> dict[str, float]:
    """Best time per call (us) of each ``name: (fn, number)``, the candidates measured in
    turn in each round, so that a change of the machine's load meets them all alike."""
    best = dict.fromkeys(timed, float("inf"))
    for _ in range(rounds):
        for name, (fn, number) in timed.items():
            clock = time.perf_counter if name in WALL else time.process_time
            seconds = timeit.Timer(fn, timer=clock).timeit(number=number)
            best[name] = min(best[name], seconds / number * 1e6)
    return best


def _modules(name: str, tmp: Path) -> tuple[ModuleType, ModuleType]:
    from bench import import_file, write_module

    from hatch_kinmodels.derive import derive
    from hatch_kinmodels.derive.kinds import closure
    from hatch_kinmodels.pipeline.generate import build_request
    from hatch_kinmodels.spec import load_spec_file

    request = build_request(load_spec_file(ROOT / "robot_specs" / f"{name}.toml", root=ROOT))
    request = dataclasses.replace(request, kinds=closure({"kinematics", "ik"}))
    d = derive(request)
    paths = [write_module(request, backend, tmp, d)[1] for backend in ("python", "c")]
    py, c = (import_file(path, f"ik_{path.parent.name}") for path in paths)
    return py, c


def _eaik(module: ModuleType, poses: np.ndarray):
    """EAIK's robot from the module's chain and the poses in its convention (the tip's
    rotation at the reference taken out), or None when EAIK is not installed."""
    try:
        from eaik.IK_HP import HPRobot
    except ImportError:
        return None, None
    robot = HPRobot(np.array(module._IK_H), np.array(module._IK_P))
    theirs = poses.copy()
    theirs[:, :3, :3] = poses[:, :3, :3] @ np.array(module._IK_R).T
    return robot, theirs


def _worst(module: ModuleType, poses: np.ndarray, solutions, counts) -> float:
    worst = 0.0
    for T, sols, k in zip(poses, solutions, counts, strict=True):
        if k:
            worst = max(worst, float(np.abs(module.fk(sols[:k]) - T).max()))
    return worst


def ik_report(tmp: Path, n_batch: int) -> str:
    """The Markdown table of the IK benchmark."""
    lines = [
        "| robot (IK_CLASS) | Python: one pose | C: one pose | C: batch, per pose | "
        "EAIK: one pose | EAIK: Python loop, per pose | EAIK: IK_batched, per pose | "
        "solutions (ours / EAIK) | max pose error (ours / EAIK) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    rng = np.random.default_rng(21)
    for name in ROBOTS:
        py, c = _modules(name, tmp)
        qs = rng.uniform(np.maximum(py.Q_MIN, -np.pi), np.minimum(py.Q_MAX, np.pi), (n_batch, 6))
        poses = np.ascontiguousarray(py.fk(qs))
        T = poses[0]
        robot, theirs = _eaik(py, poses)
        timed = {
            "py": (lambda: py.ik(T), 200),  # noqa: B023
            "c": (lambda: c.ik(T), 5000),  # noqa: B023
            "cb": (lambda: c.ik(poses), 1),  # noqa: B023
        }
        if robot is not None:
            pose = theirs[0]
            timed["e1"] = (lambda: robot.IK(pose), 5000)  # noqa: B023
            timed["e2"] = (lambda: [robot.IK(p) for p in theirs], 1)  # noqa: B023
            timed["e3"] = (lambda: robot.IK_batched(theirs), 1)  # noqa: B023
        best = _interleaved(timed)
        t_py, t_c, t_cb = best["py"], best["c"], best["cb"] / n_batch
        sols, counts = c.ik(poses)
        ours = f"{counts.sum()}"
        err = _worst(py, poses[:500], sols[:500], counts[:500])
        if robot is None:
            e1 = e2 = e3 = "not installed"
            their_count, their_err = "-", "-"
        else:
            e1 = f"{best['e1']:.2f}"
            e2 = f"{best['e2'] / n_batch:.2f}"
            e3 = f"{best['e3'] / n_batch:.2f}"
            results = [robot.IK(p) for p in theirs]
            their_count = str(sum(int((~r.is_LS).sum()) for r in results))
            worst = 0.0
            for T_i, r in zip(poses[:500], results[:500], strict=True):
                exact = r.Q[~r.is_LS]
                if len(exact):
                    worst = max(worst, float(np.abs(py.fk(exact + py._IK_REF) - T_i).max()))
            their_err = f"{worst:.1e}"
        lines.append(
            f"| {name} ({py.IK_CLASS}) | {t_py:.1f} | {t_c:.2f} | {t_cb:.2f} | {e1} | {e2} | "
            f"{e3} | {ours} / {their_count} | {err:.1e} / {their_err} |"
        )
    return "\n".join(lines)
