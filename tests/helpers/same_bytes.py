"""Generate modules in a process of their own and report their hashes (tests/test_same_bytes.py).

``python -m tests.helpers.same_bytes FOLDER [--folder-only]``, from the repository root,
generates without a cache every golden robot (``tests.helpers.golden``; not with
``--folder-only``) and every spec file of FOLDER, and prints one JSON object: ``modules``
(key -> sha256 of the module text, and of a C backend robot's extension bytes as
``<key>:extension``) and ``canary``, the sha256 of NumPy results that do depend on the
CPU kernels (BLAS products, SIMD ``sin``), so the caller can tell that an environment
variable such as ``OPENBLAS_CORETYPE`` really changed how NumPy computes.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
import warnings
from pathlib import Path


def canary() -> str:
    """sha256 of results that differ between BLAS kernels and SIMD feature sets."""
    import numpy as np

    rng = np.random.default_rng(0)
    digest = hashlib.sha256()
    for _ in range(200):
        a, b = rng.standard_normal((4, 4)), rng.standard_normal((4, 4))
        digest.update((a @ b).tobytes())
    x = rng.uniform(-10, 10, 4096)
    digest.update(np.sin(x).tobytes() + np.cos(x).tobytes() + np.exp(x / 10).tobytes())
    return digest.hexdigest()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("folder", type=Path)
    parser.add_argument("--folder-only", action="store_true", help="not the golden robots")
    args = parser.parse_args(argv)
    warnings.simplefilter("ignore")  # non-unit axes and massless links of random robots

    from hatch_kinmodels.pipeline.generate import generate_all
    from hatch_kinmodels.spec import load_spec_file
    from tests.helpers.golden import golden_robots

    robots = {} if args.folder_only else golden_robots()
    for path in sorted(args.folder.glob("*.toml")):
        robots[path.name] = load_spec_file(path, root=args.folder)
    results = generate_all(list(robots.values()), cache=None, jobs=2)
    modules: dict[str, str] = {}
    for key, result in zip(robots, results, strict=True):
        modules[key] = result.sha256
        if result.extension is not None:
            modules[f"{key}:extension"] = hashlib.sha256(result.extension).hexdigest()
    json.dump({"canary": canary(), "modules": modules}, sys.stdout, sort_keys=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
