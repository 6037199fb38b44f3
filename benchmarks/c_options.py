"""Measurements behind the C backend's fixed choices: ABI, optimisation level, FMA, threads.

Run ``python benchmarks/c_options.py`` (``--quick`` for fewer repeats). For the Panda
(kinematics, gravity and dynamics) it compiles the same generated C source in several
ways and prints one Markdown table: compile time and the time of one call (and of a
batch) for each. It also times ``ndarray.tobytes()``, the least an ABI3-for-3.10
extension would add to each call (the 3.10 stable ABI has no buffer protocol, so the
wrapper would have to hand the extension bytes), and the batch on 1 and 2 threads.
Timings are the best of several repeats, in microseconds (per configuration for
batches).
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
import tempfile
import time
import timeit
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from hatch_kinmodels.build.compile import compile_extension, find_toolchain  # noqa: E402
from hatch_kinmodels.build.pipeline import build_request  # noqa: E402
from hatch_kinmodels.emit import emit_sources  # noqa: E402
from hatch_kinmodels.emit.c import extension_name  # noqa: E402
from hatch_kinmodels.spec import load_spec_file  # noqa: E402


def per_call(fn, repeat: int) -> float:
    timer = timeit.Timer(fn)
    number, _ = timer.autorange()
    return min(timer.repeat(repeat=repeat, number=number)) / number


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


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repeats, smaller batch")
    args = parser.parse_args(argv)
    repeat, n = (3, 2000) if args.quick else (7, 20_000)
    spec = load_spec_file(ROOT / "robot_specs" / "panda.toml", root=ROOT)
    spec = dataclasses.replace(spec, models=("kinematics", "gravity", "dynamics"))
    start = time.perf_counter()
    text, source = emit_sources(build_request(spec), "c")
    generation = time.perf_counter() - start
    base = find_toolchain()
    no_contract = tuple(f for f in base.flags if f != "-ffp-contract=off")
    o1 = tuple("-O1" if f == "-O2" else f for f in base.flags)
    full = dataclasses.replace(
        base, limited_api=None, suffix=str(__import__("sysconfig").get_config_var("EXT_SUFFIX"))
    )
    variants = {
        "abi3 (3.11), -O2 (chosen)": base,
        "this Python's ABI, -O2": full,
        "abi3 (3.11), -O1": dataclasses.replace(base, flags=o1),
        "abi3, -O2, FMA contraction allowed": dataclasses.replace(base, flags=no_contract),
    }
    rng = np.random.default_rng(3)
    q = rng.uniform(-1.5, 1.5, 7)
    qd = rng.uniform(-1.5, 1.5, 7)
    big = rng.uniform(-1.5, 1.5, (n, 7))
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for i, (label, toolchain) in enumerate(variants.items()):
            start = time.perf_counter()
            binary = compile_extension(toolchain, extension_name("panda"), source)
            seconds = time.perf_counter() - start
            mod = load(Path(tmp, str(i)), f"panda_{i}", text, binary, toolchain.suffix)
            os.environ.pop("HATCH_KINMODELS_THREADS", None)
            rows.append(
                (
                    label,
                    f"{seconds:.1f}",
                    per_call(lambda m=mod: m.kinmodel_panda(q, out="pR"), repeat),
                    per_call(lambda m=mod: m.fk_jacobian(q), repeat),
                    per_call(lambda m=mod: m.gravity(q), repeat),
                    per_call(lambda m=mod: m.mass_matrix(q), repeat),
                    per_call(lambda m=mod: m.coriolis_matrix(q, qd), repeat),
                    min(timeit.repeat(lambda m=mod: m.fk_jacobian(big), number=1, repeat=repeat))
                    / n,
                )
            )
            print(f"  {label}: compiled in {seconds:.1f} s", file=sys.stderr)
        threads = []
        for k in ("1", "2"):
            os.environ["HATCH_KINMODELS_THREADS"] = k
            for name in ("fk_jacobian", "mass_matrix"):
                fn = getattr(mod, name)
                t = min(timeit.repeat(lambda fn=fn: fn(big), number=1, repeat=repeat)) / n
                threads.append((k, name, t))
        os.environ.pop("HATCH_KINMODELS_THREADS", None)
    tobytes = per_call(lambda: q.tobytes(), repeat)
    print(f"Python {sys.version.split()[0]}, {os.cpu_count()} cores, {base.version}\n")
    print(f"Panda with dynamics: generation (derive + print) {generation:.1f} s.\n")
    print(
        "| build | compile (s) | kinmodel_panda pR (us) | fk_jacobian (us) | gravity (us) "
        f"| mass_matrix (us) | coriolis_matrix (us) | fk_jacobian batch {n} (us/config) |"
    )
    print("|---" * 8 + "|")
    for label, seconds, *times in rows:
        print(f"| {label} | {seconds} | " + " | ".join(f"{t * 1e6:.3f}" for t in times) + " |")
    print(
        f"\n`q.tobytes()` (what an abi3-for-3.10 wrapper would add per argument): "
        f"{tobytes * 1e6:.3f} us\n"
    )
    print("| HATCH_KINMODELS_THREADS | function | batch (us/config) |")
    print("|---|---|---|")
    for k, name, t in threads:
        print(f"| {k} | {name} | {t * 1e6:.3f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
