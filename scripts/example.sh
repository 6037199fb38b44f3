#!/usr/bin/env bash
# Build the example project on a fresh machine the way a user's `pip install .` does: make .venv,
# build the plugin's wheel, install example_project/ from an isolated build environment that takes
# the plugin from that wheel (--find-links: hatch-kinmodels is not on a package index yet; its
# dependencies and MuJoCo, for the MJCF robot, come from the index), and run its example.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/_venv.sh"
wheels="$(mktemp -d)"
trap 'rm -rf "$wheels"' EXIT
python -m pip wheel --quiet --no-deps --wheel-dir "$wheels" .   # the plugin's wheel
python -m pip uninstall --quiet --yes kinmodels-example >/dev/null 2>&1 || true
start="$(python -c 'import time; print(time.time())')"
python -m pip install --quiet --find-links "$wheels" ./example_project  # isolated build
python - "$start" <<'PY'
import sys, time

seconds = time.time() - float(sys.argv[1])
print(f"example_project: isolated build (models generated) and install took {seconds:.1f} s")
PY
python -m kinmodels_example
