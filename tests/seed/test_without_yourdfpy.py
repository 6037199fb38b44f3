"""yourdfpy is an optional extra: what works without it, and what says how to install it.

The seed functions that take a yourdfpy ``URDF`` object raise ImportError naming the
install command when yourdfpy cannot be imported; those that take a path, a RobotModel
and the command line work without it (and without lxml, trimesh and the rest of its
dependencies: a fresh process where importing any of them fails generates a URDF robot).
"""

from __future__ import annotations

import re
import subprocess
import sys
import textwrap

import pytest

from hatch_kinmodels import gen_models
from hatch_kinmodels.describe.urdf import load_urdf
from tests.helpers import REPO
from tests.helpers.random_files import random_urdf

HINT = re.escape('pip install "hatch-kinmodels[yourdfpy]" (or pip install yourdfpy)')
HEAVY = ("yourdfpy", "lxml", "trimesh", "scipy", "shapely", "networkx", "embreex", "manifold3d")


@pytest.fixture
def no_yourdfpy(monkeypatch):
    monkeypatch.setitem(sys.modules, "yourdfpy", None)  # `import yourdfpy` raises ImportError


class FakeURDF:
    """The shape of a yourdfpy ``URDF`` (``.robot.joints``, ``.robot.links``)."""

    def __init__(self) -> None:
        self.robot = type("Robot", (), {"joints": [], "links": []})()


def test_functions_taking_a_yourdfpy_object_name_the_install_command(no_yourdfpy):
    with pytest.raises(
        ImportError, match=rf"^get_joint_chain needs yourdfpy, which is not installed; {HINT}$"
    ):
        gen_models.get_joint_chain(FakeURDF(), "a", "b")
    for function in (gen_models.compute_forward_kinematics, gen_models.compute_gravity_model):
        with pytest.raises(
            ImportError,
            match=rf"^{function.__name__} of a FakeURDF \(a yourdfpy URDF, not a RobotModel\) "
            rf"needs yourdfpy, which is not installed; {HINT}$",
        ):
            function(FakeURDF(), "a", "b")


def test_functions_taking_a_path_or_a_model_work_without_it(no_yourdfpy, tmp_path, capsys):
    text, base, tip = random_urdf(2, 3, mujoco=False)
    path = tmp_path / "r.urdf"
    path.write_text(text)
    gen_models.show_urdf(path)
    gen_models.show_urdf_tree(path)
    out = tmp_path / "models.py"
    gen_models.gen_kinmodel_urdf("r", str(path), "", base, tip, filename=str(out))
    assert "def kinmodel_r(" in out.read_text()
    model = load_urdf(path)
    p, *_ = gen_models.compute_forward_kinematics(model, base, tip)
    grav, *_ = gen_models.compute_gravity_model(model, base, tip)
    assert p.shape == (3, 1) and grav.shape[1] == 1
    assert "written to" in capsys.readouterr().out


def test_generate_in_a_process_that_cannot_import_yourdfpy_or_its_dependencies(tmp_path):
    script = textwrap.dedent(
        f"""
        import sys
        for name in {HEAVY!r}:
            sys.modules[name] = None  # importing any of them raises ImportError
        from hatch_kinmodels.cli import main
        status = main(["generate", sys.argv[1], "--output", sys.argv[2], "--no-cache"])
        assert status == 0, status
        """
    )
    done = subprocess.run(
        [sys.executable, "-c", script, str(REPO / "robot_specs" / "ur5.toml"), str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=600,
        cwd=REPO,
    )
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "ur5.py").is_file()
    assert "wrote" in done.stdout
