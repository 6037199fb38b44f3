"""The same module bytes on every machine: generation under other BLAS kernels and CPU features.

NumPy hands small matrix products to OpenBLAS, which picks its kernel by CPU (with or
without fused multiply-adds), and dispatches ``sin``/``cos`` by the CPU's SIMD features:
generation-time constants computed that way differed in the last bit between an Intel
and an AMD machine. Here every golden robot and a set of random robots (arbitrary
angles, inertias, axes) are generated in a child process as this machine is, and in
one with another OpenBLAS kernel (``OPENBLAS_CORETYPE``) and NumPy limited to its
baseline features (``NPY_DISABLE_CPU_FEATURES``); the modules, and a C extension, must
be byte-identical. A canary (products and sines computed with NumPy in each child) shows
that the environments really changed NumPy's results; a machine where none does skips,
saying so.
"""

from __future__ import annotations

import json
import os
import platform
import subprocess
import sys
from pathlib import Path

import pytest

from tests.helpers import REPO, write
from tests.helpers.random_files import random_mjcf, random_urdf

DH_TOML = """\
name = "dh_odd"
models = ["kinematics", "dynamics"]
[dh]
a = [0.1, 0.31, 0.0, 0.07]
alpha = [0.3, -1.1, 2.0, 0.7]
d = [0.2, 0.0, 0.13, 0.05]
theta = [0.0, 0.4, -0.9, 0.0]
masses = [1.3, 2.2, 0.7, 0.4]
coms = [[0.01, 0.02, 0.03], [0.1, 0.0, -0.02], [0.0, 0.03, 0.01], [0.0, 0.0, 0.02]]
"""


def _cpu_features() -> tuple[dict[str, bool], list[str]]:
    try:
        from numpy._core import _multiarray_umath as umath
    except ImportError:  # NumPy 1.x
        from numpy.core import _multiarray_umath as umath  # type: ignore[no-redef]
    return dict(umath.__cpu_features__), list(umath.__cpu_dispatch__)


def environments() -> dict[str, dict[str, str]]:
    """Name -> environment variables: this machine's own, and another that changes both
    NumPy's BLAS kernel (one without fused multiply-adds: what a machine with another CPU
    would pick) and its SIMD dispatch (the baseline features only)."""
    features, dispatch = _cpu_features()
    other: dict[str, str] = {}
    if platform.machine().lower() in ("x86_64", "amd64"):
        other["OPENBLAS_CORETYPE"] = "Sandybridge" if features.get("AVX") else "Prescott"
    dispatched = [f for f in dispatch if features.get(f)]
    if dispatched:
        other["NPY_DISABLE_CPU_FEATURES"] = " ".join(dispatched)
    shown = ", ".join(f"{k}={v}" for k, v in other.items())
    return {"as is": {}, **({shown: other} if other else {})}


def _run(folder: Path, env: dict[str, str], *extra: str) -> dict | None:
    """The child's report; None when the environment cannot run here (killed by a signal)."""
    full = {**os.environ, **env}
    proc = subprocess.run(
        [sys.executable, "-m", "tests.helpers.same_bytes", str(folder), *extra],
        cwd=REPO,
        env=full,
        capture_output=True,
        text=True,
        timeout=600,
    )
    if proc.returncode < 0:
        return None
    assert proc.returncode == 0, proc.stderr[-3000:]
    return json.loads(proc.stdout)


def _compare(reports: dict[str, dict | None]) -> None:
    ran = {name: r for name, r in reports.items() if r is not None}
    assert "as is" in ran
    if len({r["canary"] for r in ran.values()}) < 2:
        pytest.skip(f"none of {sorted(reports)} changes NumPy's results on this machine")
    base = ran["as is"]["modules"]
    assert len(base) >= 2
    for name, report in ran.items():
        differ = sorted(k for k in base if report["modules"].get(k) != base[k])
        assert not differ, f"under {name}: these modules have other bytes: {differ}"


@pytest.fixture(scope="module")
def robots(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Random robots written once (their files are fixed before any child runs)."""
    folder = tmp_path_factory.mktemp("same-bytes")
    spec = 'base = "{}"\ntip = "{}"\nmodels = ["kinematics", "dynamics"]\n'
    for seed in (11, 12, 13):
        text, base, tip = random_urdf(seed, 6, massless=0.0)
        write(folder / f"u{seed}.urdf", text)
        write(
            folder / f"u{seed}.toml",
            f'urdf = "u{seed}.urdf"\nframes = "all"\n' + spec.format(base, tip),
        )
    for seed in (11, 12):
        text, base, tip = random_mjcf(seed)
        write(folder / f"m{seed}.xml", text)
        write(folder / f"m{seed}.toml", f'mjcf = "m{seed}.xml"\n' + spec.format(base, tip))
    write(folder / "dh_odd.toml", DH_TOML)
    return folder


@pytest.mark.seeds  # generation again under every kernel and feature set
def test_modules_are_byte_identical_under_every_kernel_and_feature_set(robots: Path) -> None:
    _compare({name: _run(robots, env) for name, env in environments().items()})


@pytest.mark.compiler
def test_c_extension_is_byte_identical_under_every_kernel_and_feature_set(
    tmp_path: Path,
) -> None:
    text, base, tip = random_urdf(21, 4, massless=0.0, branches=0)
    write(tmp_path / "c21.urdf", text)
    write(
        tmp_path / "c21.toml",
        f'urdf = "c21.urdf"\nbase = "{base}"\ntip = "{tip}"\nbackend = "c"\n'
        'models = ["kinematics", "gravity"]\n',
    )
    reports = {name: _run(tmp_path, env, "--folder-only") for name, env in environments().items()}
    assert any(k.endswith(":extension") for k in reports["as is"]["modules"])
    _compare(reports)
