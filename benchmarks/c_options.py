"""Measurements behind the C backend's fixed choices: ABI, optimisation level, FMA, threads.

Run ``python benchmarks/c_options.py`` (``--quick`` for fewer rounds). For the Panda
(kinematics, gravity and dynamics) it compiles the same generated C source in several
ways (the stable ABI of 3.11, as built, against this Python's own ABI, -O1, FMA
contraction allowed) and prints one Markdown table: compile time and the time of one
call (and of a batch) for each, then the batch on 1 and 2 threads. The extension uses
NumPy's C API, compiled against the headers of this environment's numpy (>= 2).

The machine may be shared: every variant is timed in many short windows, the variants
and functions interleaved, and each time is the best window's, in microseconds (per
configuration for batches). Compare the variants within one run.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
import sysconfig
import tempfile
import time
import timeit
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from hatch_kinmodels.emit import emit_sources  # noqa: E402
from hatch_kinmodels.emit.backends import extension_name  # noqa: E402
from hatch_kinmodels.pipeline.generate import build_request  # noqa: E402
from hatch_kinmodels.pipeline.toolchain import compile_extension, find_toolchain  # noqa: E402
from hatch_kinmodels.spec import load_spec_file  # noqa: E402


def load(folder: Path, name: str, text: str, binary: bytes, suffix: str):
    import importlib.util

    folder.mkdir(parents=True, exist_ok=True)
    (folder / f"{extension_name('panda')}{suffix}").write_bytes(binary)
    path = folder / "panda.py"
    path.write_text(text, encoding="utf-8")
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def best_of(calls: dict, rounds: int, number: int) -> dict:
    """The best time per call of each ``(key) -> (function, per)`` over ``rounds`` short
    windows of ``number`` calls (one call of a batch), all interleaved."""
    best = {key: float("inf") for key in calls}
    for _ in range(rounds):
        for key, (fn, per) in calls.items():
            n = number if per == 1 else 1
            best[key] = min(best[key], timeit.timeit(fn, number=n) / n / per)
    return best


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer rounds, smaller batch")
    args = parser.parse_args(argv)
    rounds, number, n = (30, 200, 2000) if args.quick else (300, 300, 20_000)
    spec = load_spec_file(ROOT / "robot_specs" / "panda.toml", root=ROOT)
    spec = dataclasses.replace(spec, models=("kinematics", "gravity", "dynamics"))
    start = time.perf_counter()
    text, source = emit_sources(build_request(spec), "c")
    generation = time.perf_counter() - start
    base = find_toolchain()
    no_contract = tuple(f for f in base.flags if f != "-ffp-contract=off")
    o1 = tuple("-O1" if f == "-O2" else f for f in base.flags)
    full = dataclasses.replace(
        base, limited_api=None, suffix=str(sysconfig.get_config_var("EXT_SUFFIX"))
    )
    chosen = f"{base.abi}, -O2 (chosen)"
    variants = {chosen: base}
    if base.limited_api is not None:
        variants["this Python's ABI, -O2"] = full
    variants[f"{base.abi}, -O1"] = dataclasses.replace(base, flags=o1)
    variants[f"{base.abi}, -O2, FMA contraction allowed"] = dataclasses.replace(
        base, flags=no_contract
    )
    rng = np.random.default_rng(3)
    q = rng.uniform(-1.5, 1.5, 7)
    qd = rng.uniform(-1.5, 1.5, 7)
    big = rng.uniform(-1.5, 1.5, (n, 7))
    columns = {
        'kinmodel_panda(q, out="pR")': lambda m: m.kinmodel_panda(q, out="pR"),
        "kinmodel_panda(q)": lambda m: m.kinmodel_panda(q),
        "fk_jacobian": lambda m: m.fk_jacobian(q),
        "gravity": lambda m: m.gravity(q),
        "mass_matrix": lambda m: m.mass_matrix(q),
        "coriolis_matrix": lambda m: m.coriolis_matrix(q, qd),
        f"fk_jacobian batch {n} (per config)": lambda m: m.fk_jacobian(big),
    }
    os.environ.pop("HATCH_KINMODELS_THREADS", None)
    modules, seconds = {}, {}
    with tempfile.TemporaryDirectory() as tmp:
        for i, (label, toolchain) in enumerate(variants.items()):
            start = time.perf_counter()
            binary = compile_extension(toolchain, extension_name("panda"), source)
            seconds[label] = time.perf_counter() - start
            modules[label] = load(Path(tmp, str(i)), f"panda_{i}", text, binary, toolchain.suffix)
            print(f"  {label}: compiled in {seconds[label]:.1f} s", file=sys.stderr)
        calls = {
            (label, column): (lambda m=mod, f=fn: f(m), n if "batch" in column else 1)
            for label, mod in modules.items()
            for column, fn in columns.items()
        }
        best = best_of(calls, rounds, number)
        threads = {}
        mod = modules[chosen]
        for k in ("1", "2"):
            os.environ["HATCH_KINMODELS_THREADS"] = k
            for name in ("fk_jacobian", "mass_matrix"):
                fn = getattr(mod, name)
                t = min(timeit.repeat(lambda fn=fn: fn(big), number=1, repeat=rounds // 10))
                threads[(k, name)] = t / n
        os.environ.pop("HATCH_KINMODELS_THREADS", None)
    print(
        f"Python {sys.version.split()[0]}, numpy {np.__version__} (headers), "
        f"{os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}, {base.version}\n"
    )
    print(f"Panda with dynamics: generation (derive + print) {generation:.1f} s.\n")
    print("| build | compile (s) | " + " | ".join(f"{c} (us)" for c in columns) + " |")
    print("|---" * (len(columns) + 2) + "|")
    for label in variants:
        times = " | ".join(f"{best[(label, c)] * 1e6:.3f}" for c in columns)
        print(f"| {label} | {seconds[label]:.1f} | {times} |")
    print("\n| HATCH_KINMODELS_THREADS | function | batch (us/config) |")
    print("|---|---|---|")
    for (k, name), t in threads.items():
        print(f"| {k} | {name} | {t * 1e6:.3f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
