"""Every bad configuration ends the build hook with one clear line, in process.

The same cases as a user's build meets them (the demo project with one file edited):
the hook aborts with exactly one ``kinmodels:`` line naming the file, the key or the
joint, writes nothing, and names no absolute path. tests/hatch/test_wheels.py runs a
few of them through a real ``pip wheel`` too (exit status, no traceback, no wheel).
"""

from __future__ import annotations

import pytest

from hatch_kinmodels.options import read_toml
from tests.helpers.bad_configurations import BAD, bad_project
from tests.helpers.hooks import Aborted, make_hook, run_initialize


@pytest.mark.parametrize("kind", sorted(BAD))
def test_bad_configuration_aborts_with_one_clear_line(kind, tmp_path, monkeypatch):
    project, expected = bad_project(tmp_path, kind)
    monkeypatch.chdir(project)
    pyproject = read_toml(project / "pyproject.toml", "pyproject.toml")
    config = pyproject["tool"]["hatch"]["build"]["hooks"]["kinmodels"]
    hook, app = make_hook(project, config)
    with pytest.raises(Aborted):
        run_initialize(hook)
    (line,) = app.aborted
    assert line.startswith(expected), line
    assert "\n" not in line and str(project) not in line
    assert not (project / "demo_robots" / "models").exists()
