"""Session fixtures of the real builds (tests/hatch/test_*wheels.py): the plugin's
wheelhouse, the offline build environment and a runtime venv with numpy only."""

from __future__ import annotations

import os
from importlib import metadata
from pathlib import Path

import pytest

from tests.helpers import REPO
from tests.helpers.wheels import EPOCH, PY, make_venv, run


@pytest.fixture(scope="session")
def wheelhouse(tmp_path_factory) -> Path:
    """The plugin's wheel and every wheel an isolated build of a project needs."""
    house = tmp_path_factory.mktemp("wheelhouse")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    run([PY, "-m", "pip", "wheel", "--no-deps", "-q", "-w", house, REPO], env)
    (plugin,) = house.glob("hatch_kinmodels-*.whl")
    run(
        [
            PY,
            "-m",
            "pip",
            "download",
            "-q",
            "-d",
            house,
            plugin,
            "hatchling",
            "editables",
            "mujoco",
            # the versions of this test environment, so an isolated build and one
            # --no-build-isolation build generate and compile with the same sympy and numpy
            f"sympy=={metadata.version('sympy')}",
            f"numpy=={metadata.version('numpy')}",
        ],
        env,
    )
    return house


@pytest.fixture(scope="session")
def build_env(wheelhouse, tmp_path_factory) -> dict[str, str]:
    """Environment for offline builds: our wheelhouse first, the machine's find-links kept."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    links = " ".join(filter(None, [str(wheelhouse), os.environ.get("PIP_FIND_LINKS", "")]))
    env.update(
        PIP_NO_INDEX="1",
        PIP_FIND_LINKS=links,
        PIP_NO_COMPILE="1",
        PIP_DISABLE_PIP_VERSION_CHECK="1",
        SOURCE_DATE_EPOCH=EPOCH,
        HATCH_KINMODELS_CACHE_DIR=str(tmp_path_factory.mktemp("build-cache")),
    )
    return env


@pytest.fixture(scope="session")
def runtime_python(build_env, tmp_path_factory) -> Path:
    return make_venv(tmp_path_factory.mktemp("runtime") / "venv", build_env)
