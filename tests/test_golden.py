"""Generated modules change only on purpose: their bytes against tests/golden_modules.json.

Every robot of ``robot_specs/`` and of the example project is generated again (no
cache) and the sha256 of its module compared with the recorded one. The hashes hold
for the sympy and MuJoCo versions they were made with (MJCF modules are what MuJoCo's
compiler makes of a file); with others, the test is skipped and says so. The test extra
pins both, so CI always runs it (tests/test_suite.py checks the pins).
"""

from __future__ import annotations

import pytest

from hatch_kinmodels.pipeline.cache import sympy_version
from tests.helpers.golden import (
    GOLDEN,
    UPDATE,
    generate_golden,
    golden_robots,
    mujoco_version,
    read_golden,
)

RECORDED = read_golden()


def test_golden_file_lists_every_robot() -> None:
    """A robot added to robot_specs/ or the example project needs its hash recorded."""
    assert sorted(RECORDED["modules"]) == sorted(golden_robots()), (
        f"the robots changed; run `{UPDATE}` and say why in the closing note"
    )


@pytest.fixture(scope="module")
def generated() -> dict[str, str]:
    recorded = {"sympy": RECORDED["sympy"], "mujoco": RECORDED["mujoco"]}
    installed = {"sympy": sympy_version(), "mujoco": mujoco_version()}
    if recorded != installed:
        pytest.skip(
            f"{GOLDEN.name} was made with {recorded}, this is {installed}: module bytes may "
            f"differ; `{UPDATE}` records them for it"
        )
    return generate_golden(jobs=2)


@pytest.mark.xdist_group("golden")  # one worker generates them all, once
@pytest.mark.parametrize("robot", sorted(RECORDED["modules"]))
def test_generated_module_bytes_are_the_recorded_ones(robot: str, generated: dict) -> None:
    assert generated.get(robot) == RECORDED["modules"][robot], (
        f"{robot}: generated module bytes changed; if on purpose, run `{UPDATE}` and say why "
        "in the closing note"
    )
