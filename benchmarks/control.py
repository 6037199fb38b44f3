"""The control-loop benchmark: calls with and without ``out=``, batches on one thread and all.

``control_report(urdf, tmp, n_batch)`` generates the Panda (panda_link0 -> panda_link8)
for both backends, the C one with every link below the base a frame, and measures in
one process, against Pinocchio, the goals of issue 23: one call of ``fk_jacobian`` and
``kinmodel_panda(q, out="pR")`` against forwardKinematics + updateFramePlacement +
computeFrameJacobian, ``gravity`` against computeGeneralizedGravity, ``mass_matrix``
against crba, and batches of ``n_batch`` (``fk_jacobian``, ``fk_frames`` of every frame,
``frame_positions``) against a Python loop over Pinocchio. Every candidate is timed in
turn in each round (a window of calls, or one batch), and the median of the rounds is
reported, so a change of the machine's load meets them all alike. One thread is
``HATCH_KINMODELS_THREADS=1``; all threads is the default (one per CPU).
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

THREADS = "HATCH_KINMODELS_THREADS"
JOINTS = tuple(f"panda_joint{i}" for i in range(1, 8))
BASE, TIP = "panda_link0", "panda_link8"

GOALS = {
    "fk_jacobian(q, out=...)": ("at most", 0.12),
    'kinmodel_panda(q, out="pR")': ("at most", 0.12),
    "gravity(q, out=...)": ("at most", 0.12),
    "mass_matrix(q, out=...)": ("at most", 0.15),
    "fk_jacobian batch, out=, all threads": ("at least", 25.0),
    "fk_frames batch, out=, all threads": ("at least", 10.0),
    "Python backend fk_jacobian batch": ("at least", 5.0),
}
"""Issue 23's goals: ours / Pinocchio for one call, Pinocchio's loop / ours for a batch."""


def _with_threads(threads: str | None, fn: Callable[[], object]) -> Callable[[], object]:
    """``fn`` run with HATCH_KINMODELS_THREADS set to ``threads`` (None: unset, the default)."""

    def run() -> object:
        old = os.environ.pop(THREADS, None)
        if threads is not None:
            os.environ[THREADS] = threads
        try:
            return fn()
        finally:
            os.environ.pop(THREADS, None)
            if old is not None:
                os.environ[THREADS] = old

    return run


def _median_interleaved(timed: dict[str, tuple[Callable[[], object], int]], rounds: int):
    """Median seconds per unit of each ``name: (fn, units)`` (``fn`` does ``units`` calls
    or configurations), all candidates timed in turn in each round."""
    samples: dict[str, list[float]] = {name: [] for name in timed}
    for _ in range(rounds):
        for name, (fn, units) in timed.items():
            start = time.perf_counter()
            fn()
            samples[name].append((time.perf_counter() - start) / units)
    return {name: float(np.median(values)) for name, values in samples.items()}


def _window(fn: Callable[[], object], calls: int) -> Callable[[], None]:
    def run() -> None:
        for _ in range(calls):
            fn()

    return run


def _modules(urdf: Path, tmp: Path) -> tuple[Any, Any, Any]:
    """The Panda's Python module, its C module with dynamics, and its C module with every
    link below the base a frame (which moves the fingers too)."""
    from bench import generate_ours, import_file

    _, py_path = generate_ours(urdf, "ctlpy", BASE, TIP, "python", out=tmp)
    _, c_path = generate_ours(urdf, "ctlc", BASE, TIP, "c", dynamics=True, out=tmp)
    _, f_path = generate_ours(urdf, "ctlf", BASE, TIP, "c", frames=True, out=tmp)
    return tuple(import_file(p, f"control_{p.stem}") for p in (py_path, c_path, f_path))


def measure(urdf: Path, tmp: Path, n_batch: int, rounds: int = 15) -> dict[str, float]:
    """Seconds per call (one configuration) or per configuration (a batch) of every
    candidate, by name."""
    import pinocchio as pin

    py, c, cf = _modules(urdf, tmp)
    full = pin.buildModelFromUrdf(str(urdf))
    locked = [i for i in range(1, full.njoints) if full.names[i] not in JOINTS]
    model = pin.buildReducedModel(full, locked, pin.neutral(full))
    data = model.createData()
    fid = model.getFrameId(TIP)
    world = pin.LOCAL_WORLD_ALIGNED

    def pose_jac(q: np.ndarray) -> Any:
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacement(model, data, fid)
        return pin.computeFrameJacobian(model, data, q, fid, world)

    rng = np.random.default_rng(23)
    q = rng.uniform(-1.5, 1.5, 7)
    big = rng.uniform(-1.5, 1.5, (n_batch, 7))
    # the frames module moves the fingers too (the second mimics the first)
    fingers = rng.uniform(0.0, 0.04, (n_batch, cf.NJ - 7))
    qf = np.hstack([big, fingers])
    fdata = full.createData()
    names = [*cf.JOINT_NAMES, "panda_finger_joint2"]
    order = [full.joints[full.getJointId(n)].idx_q for n in names]
    qfull = np.zeros((n_batch, full.nq))
    qfull[:, order] = np.hstack([qf, qf[:, -1:]])

    def placements(qi: np.ndarray) -> None:
        pin.forwardKinematics(full, fdata, qi)
        pin.updateFramePlacements(full, fdata)

    # the answers agree before anything is timed
    T, J = c.fk_jacobian(q)
    pose_jac(q)
    assert np.abs(data.oMf[fid].homogeneous - T).max() < 1e-12
    assert np.abs(pin.computeFrameJacobian(model, data, q, fid, world) - J).max() < 1e-12
    assert np.abs(pin.computeGeneralizedGravity(model, data, q) - c.gravity(q)).max() < 1e-9

    t_j = (np.empty((4, 4)), np.empty((6, 7)))
    g, m = np.empty(7), np.empty((7, 7))
    t_jb = (np.empty((n_batch, 4, 4)), np.empty((n_batch, 6, 7)))
    frames = np.empty((n_batch, len(cf.FRAMES), 4, 4))
    origins = np.empty((n_batch, len(cf.FRAMES), 3))
    placements(qfull[0])
    ids = [full.getFrameId(name) for name in cf.FRAMES]
    F = cf.fk_frames(qf[0])
    assert max(np.abs(fdata.oMf[i].homogeneous - F[k]).max() for k, i in enumerate(ids)) < 1e-12
    t_jp = (np.empty((4, 4)), np.empty((6, 7)))
    t_jpb = (np.empty((n_batch, 4, 4)), np.empty((n_batch, 6, 7)))
    w = 200  # calls per window
    one = "1"
    single = {
        "Pinocchio FK + frame Jacobian": (_window(lambda: pose_jac(q), w), w),
        "fk_jacobian(q)": (_window(lambda: c.fk_jacobian(q), w), w),
        "fk_jacobian(q, out=...)": (_window(lambda: c.fk_jacobian(q, out=t_j), w), w),
        'kinmodel_panda(q, out="pR")': (_window(lambda: c.kinmodel_ctlc(q, out="pR"), w), w),
        "Pinocchio computeGeneralizedGravity": (
            _window(lambda: pin.computeGeneralizedGravity(model, data, q), w),
            w,
        ),
        "gravity(q)": (_window(lambda: c.gravity(q), w), w),
        "gravity(q, out=...)": (_window(lambda: c.gravity(q, out=g), w), w),
        "Pinocchio crba": (_window(lambda: pin.crba(model, data, q), w), w),
        "mass_matrix(q)": (_window(lambda: c.mass_matrix(q), w), w),
        "mass_matrix(q, out=...)": (_window(lambda: c.mass_matrix(q, out=m), w), w),
        "Python backend fk_jacobian(q)": (_window(lambda: py.fk_jacobian(q), 20), 20),
        "Python backend fk_jacobian(q, out=...)": (
            _window(lambda: py.fk_jacobian(q, out=t_jp), 20),
            20,
        ),
    }
    n = n_batch

    def pin_loop() -> None:
        for qi in big:
            pose_jac(qi)

    def pin_frames_loop() -> None:
        for qi in qfull:
            placements(qi)

    batch = {
        "Pinocchio loop, FK + frame Jacobian": (pin_loop, n),
        "fk_jacobian batch, 1 thread": (_with_threads(one, lambda: c.fk_jacobian(big)), n),
        "fk_jacobian batch, out=, 1 thread": (
            _with_threads(one, lambda: c.fk_jacobian(big, out=t_jb)),
            n,
        ),
        "fk_jacobian batch, all threads": (_with_threads(None, lambda: c.fk_jacobian(big)), n),
        "fk_jacobian batch, out=, all threads": (
            _with_threads(None, lambda: c.fk_jacobian(big, out=t_jb)),
            n,
        ),
        "Pinocchio loop, FK + updateFramePlacements": (pin_frames_loop, n),
        "fk_frames batch, 1 thread": (_with_threads(one, lambda: cf.fk_frames(qf)), n),
        "fk_frames batch, out=, 1 thread": (
            _with_threads(one, lambda: cf.fk_frames(qf, out=frames)),
            n,
        ),
        "fk_frames batch, all threads": (_with_threads(None, lambda: cf.fk_frames(qf)), n),
        "fk_frames batch, out=, all threads": (
            _with_threads(None, lambda: cf.fk_frames(qf, out=frames)),
            n,
        ),
        "frame_positions batch, out=, all threads": (
            _with_threads(None, lambda: cf.frame_positions(qf, out=origins)),
            n,
        ),
        "Python backend fk_jacobian batch": (lambda: py.fk_jacobian(big), n),
        "Python backend fk_jacobian batch, out=": (lambda: py.fk_jacobian(big, out=t_jpb), n),
    }
    found = _median_interleaved(single, rounds * 4)
    found.update(_median_interleaved(batch, rounds))
    found["frames"] = len(cf.FRAMES)
    return found


REFERENCES = {
    "fk_jacobian(q)": "Pinocchio FK + frame Jacobian",
    "fk_jacobian(q, out=...)": "Pinocchio FK + frame Jacobian",
    'kinmodel_panda(q, out="pR")': "Pinocchio FK + frame Jacobian",
    "gravity(q)": "Pinocchio computeGeneralizedGravity",
    "gravity(q, out=...)": "Pinocchio computeGeneralizedGravity",
    "mass_matrix(q)": "Pinocchio crba",
    "mass_matrix(q, out=...)": "Pinocchio crba",
    "Python backend fk_jacobian(q)": "Pinocchio FK + frame Jacobian",
    "Python backend fk_jacobian(q, out=...)": "Pinocchio FK + frame Jacobian",
}
"""What each one-call row is compared with (the ratio: ours / theirs)."""

BATCH_REFERENCES = {
    "fk_jacobian": "Pinocchio loop, FK + frame Jacobian",
    "fk_frames": "Pinocchio loop, FK + updateFramePlacements",
    "frame_positions": "Pinocchio loop, FK + updateFramePlacements",
    "Python backend fk_jacobian": "Pinocchio loop, FK + frame Jacobian",
}
"""What each batch row is compared with (the ratio: their loop / ours)."""


def _verdict(name: str, ratio: float) -> str:
    if name not in GOALS:
        return ""
    sense, goal = GOALS[name]
    met = ratio <= goal if sense == "at most" else ratio >= goal
    return f"{sense} {goal:g}x: {'met' if met else 'not met'}"


def control_report(urdf: Path, tmp: Path, n_batch: int, rounds: int = 31) -> str:
    """The Markdown table of ``measure`` and the list against the goals."""
    try:
        import pinocchio  # noqa: F401
    except ImportError:
        return "Control-loop calls: Pinocchio is not installed, nothing to compare with."
    found = measure(urdf, tmp, n_batch, rounds)
    lines = [
        "| call | us | ratio | goal |",
        "|---|---|---|---|",
    ]
    shown = set()
    for name, reference in REFERENCES.items():
        for row in (reference, name):
            if row in shown:
                continue
            shown.add(row)
            us = found[row] * 1e6
            if row == reference:
                lines.append(f"| {row} | {us:.3f} | | |")
            else:
                ratio = found[row] / found[reference]
                lines.append(f"| {row} | {us:.3f} | {ratio:.3f}x | {_verdict(row, ratio)} |")
    for prefix, reference in BATCH_REFERENCES.items():
        if reference not in shown:
            shown.add(reference)
            lines.append(f"| {reference} (per config) | {found[reference] * 1e6:.3f} | | |")
        for row in [r for r in found if r.startswith(prefix + " batch")]:
            if row in shown:
                continue
            shown.add(row)
            ratio = found[reference] / found[row]
            lines.append(
                f"| {row} (per config) | {found[row] * 1e6:.3f} | {ratio:.1f}x | "
                f"{_verdict(row, ratio)} |"
            )
    head = (
        f"Control-loop calls, the Panda, both backends and Pinocchio in one process "
        f"(median of {rounds * 4} interleaved rounds of 200 calls for one call, of {rounds} "
        f"rounds for batches of {n_batch}; {found['frames']} frames). One call: ours / "
        "Pinocchio's (below 1: faster); a batch: Pinocchio's Python loop / ours (above 1: "
        "faster).\n\n"
    )
    return head + "\n".join(lines)
