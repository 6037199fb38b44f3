"""xacro test material: real vendor descriptions, an independent expansion, a UR-style package.

- ``VENDORS``: published arm descriptions, their xacro files vendored under ``VENDOR_DATA``
  (tests/data/xacro: only the files xacro reads, no meshes; origins and licenses in its
  README.md): ROS-Industrial KUKA (``$(find kuka_resources)`` includes across packages),
  Trossen Robotics / Interbotix (arguments), UFactory xArm (macro parameters with
  defaults), ABB.
- :func:`xacro_command`: the same file expanded by the ``xacro`` command-line tool in a
  subprocess, ``$(find NAME)`` answered by a stand-in ``ament_index_python`` put on its
  ``PYTHONPATH`` (PyPI's xacro asks ament, which PyPI lacks), independently of the
  plugin's own package lookup.
- :func:`assert_matches_pinocchio`: a generated module against Pinocchio on that expansion.
- :func:`copy_ur_package`: ``robot_specs/ur_style_description`` (our own UR-style package:
  YAML loaded with ``xacro.load_yaml``, include paths computed from ``$(arg ur_type)``).
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from hatch_kinmodels.describe.urdf import load_urdf
from tests.helpers import REPO
from tests.helpers.robots import PinocchioRef

UR_PACKAGE = REPO / "robot_specs" / "ur_style_description"
VENDOR_DATA = REPO / "tests" / "data" / "xacro"
"""The vendored descriptions (copied from rtb-data 2.0.0, see its README.md)."""
TOL = 1e-9


@dataclass(frozen=True)
class Vendor:
    """A vendored description: its main file, ROS packages (folders relative to
    ``VENDOR_DATA``), arguments and chain."""

    name: str
    main: str
    base: str
    tip: str
    packages: Mapping[str, str] = field(default_factory=dict)
    args: Mapping[str, str] = field(default_factory=dict)
    gravity: bool = True


KUKA = "kuka_description"
VENDORS: tuple[Vendor, ...] = (
    Vendor(
        "kr6r700sixx",
        f"{KUKA}/kuka_kr6/urdf/kr6r700sixx.xacro",
        "base_link",
        "tool0",
        packages={
            "kuka_kr6_support": f"{KUKA}/kuka_kr6",
            "kuka_resources": f"{KUKA}/kuka_resources",
        },
        gravity=False,  # the published KR6 files carry no inertials
    ),
    Vendor(
        "kr16_2",
        f"{KUKA}/kuka_kr16/urdf/kr16_2.xacro",
        "base_link",
        "tool0",
        packages={"kuka_kr16_support": f"{KUKA}/kuka_kr16"},
    ),
    Vendor(
        "wx250s",
        "trossen_descriptions/urdf/wx250s.urdf.xacro",
        "wx250s/base_link",
        "wx250s/ee_gripper_link",
        args={"robot_name": "wx250s"},
    ),
    Vendor("xarm6", "armer_xarm/data/xacro/robots/xarm6/xarm6.xacro", "link_base", "link_eef"),
    # rtb-data's "irb140" is ROS-Industrial's IRB 2400 description renamed (the README)
    Vendor(
        "irb140",
        "abb_irb140_description/urdf/irb140.xacro",
        "base_link",
        "tool0",
        packages={"abb_irb140": "abb_irb140_description"},
        gravity=False,
    ),
)


def vendor_packages(vendor: Vendor, data: Path = VENDOR_DATA) -> dict[str, Path]:
    return {name: data / folder for name, folder in vendor.packages.items()}


SHIM = '''"""A stand-in for ament_index_python (tests only)."""
'''
SHIM_PACKAGES = """import json
import os


class PackageNotFoundError(KeyError):
    pass


def get_package_share_directory(name):
    packages = json.loads(os.environ.get("KINMODELS_TEST_PACKAGES", "{}"))
    if name not in packages:
        raise PackageNotFoundError(name)
    return packages[name]
"""


def xacro_command(
    main: Path, tmp: Path, *, args: Mapping[str, str] = {}, packages: Mapping[str, Path] = {}
) -> str:
    """``main`` expanded by the ``xacro`` command line (``name:=value`` arguments), its text."""
    shim = tmp / "ament-shim" / "ament_index_python"
    shim.mkdir(parents=True, exist_ok=True)
    (shim / "__init__.py").write_text(SHIM)
    (shim / "packages.py").write_text(SHIM_PACKAGES)
    ros = ("ROS_PACKAGE_PATH", "AMENT_PREFIX_PATH")
    env = {k: v for k, v in os.environ.items() if k not in ros}
    env["PYTHONPATH"] = str(shim.parent)
    env["KINMODELS_TEST_PACKAGES"] = json.dumps({k: str(v) for k, v in packages.items()})
    script = Path(sys.executable).with_name("xacro")
    command = [str(script)]
    if not script.is_file():
        command = [sys.executable, "-c", "import xacro; xacro.main()"]
    done = subprocess.run(
        [*command, str(main), *(f"{k}:={v}" for k, v in args.items())],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def assert_matches_pinocchio(module, urdf_text: str, tmp: Path, *, samples: int = 6, seed: int = 0):
    """The module's pose, Jacobian and gravity equal Pinocchio's on ``urdf_text`` to ``TOL``."""
    path = tmp / f"{module.NAME}-reference.urdf"
    path.write_text(urdf_text)
    structure = load_urdf(path)  # which joints the chain crosses; the numbers are Pinocchio's
    ref = PinocchioRef(structure, module.BASE, module.TIP, module.JOINT_NAMES, xml=urdf_text)
    rng = np.random.default_rng(seed)
    lo = np.where(np.isfinite(module.Q_MIN), module.Q_MIN, -np.pi)
    hi = np.where(np.isfinite(module.Q_MAX), module.Q_MAX, np.pi)
    worst = 0.0
    for q in rng.uniform(lo, hi, size=(samples, module.NJ)):
        T_ref, J_ref = ref.fk_jacobian(q)
        T, J = module.fk_jacobian(q)
        np.testing.assert_allclose(T, T_ref, rtol=0, atol=TOL)
        np.testing.assert_allclose(J, J_ref, rtol=0, atol=TOL)
        worst = max(worst, float(np.abs(T - T_ref).max()), float(np.abs(J - J_ref).max()))
        if hasattr(module, "gravity"):
            g, g_ref = module.gravity(q), ref.gravity_torques(q)
            np.testing.assert_allclose(g, g_ref, rtol=0, atol=TOL)
            worst = max(worst, float(np.abs(g - g_ref).max()))
    return worst


def copy_ur_package(dest: Path) -> Path:
    """A copy of the UR-style package at ``dest`` (created); returns ``dest``."""
    shutil.copytree(UR_PACKAGE, dest)
    return dest


XACRO_PYPROJECT = """[build-system]
requires = ["hatchling", "hatch-kinmodels"]
build-backend = "hatchling.build"

[project]
name = "xacro-robots"
version = "1.0.0"
requires-python = ">=3.10"
dependencies = ["numpy"]

[tool.hatch.build.targets.wheel]
packages = ["xacro_robots"]

[tool.hatch.build.targets.sdist]
include = ["xacro_robots"]

[tool.hatch.build.hooks.kinmodels]
output = "xacro_robots/models"

[tool.hatch.build.hooks.kinmodels.packages]
ur_style_description = "vendor/ur_style_description"
{packages}
"""

UR5E_SPEC = """name = "ur5e"
urdf = "../vendor/ur_style_description/urdf/ur.urdf.xacro"
tip = "tool0"

[xacro]
args = { ur_type = "ur5e", name = "ur5e" }
"""

KR6_SPEC = """name = "kr6"
urdf = "../vendor/kuka_description/kuka_kr6/urdf/kr6r700sixx.xacro"
tip = "tool0"

[packages]
kuka_kr6_support = "../vendor/kuka_description/kuka_kr6"
"""


def write_xacro_project(root: Path, *, kuka: bool = False) -> Path:
    """A downstream project with a xacro robot (``ur5e``, the UR-style package mapped in the
    hook table's ``packages``); with ``kuka``, also the published KUKA KR6 R700 copied from
    ``VENDOR_DATA`` (``kuka_kr6_support`` mapped in its spec, ``kuka_resources`` in the
    hook table). Returns ``root``."""
    copy_ur_package(root / "vendor" / "ur_style_description")
    files = {
        "xacro_robots/__init__.py": '"""Robots from xacro descriptions."""\n',
        "robot_specs/ur5e.toml": UR5E_SPEC,
    }
    extra = ""
    if kuka:
        for package in ("kuka_kr6", "kuka_resources"):
            shutil.copytree(
                VENDOR_DATA / KUKA / package, root / "vendor" / "kuka_description" / package
            )
        files["robot_specs/kr6.toml"] = KR6_SPEC
        extra = 'kuka_resources = "vendor/kuka_description/kuka_resources"\n'
    files["pyproject.toml"] = XACRO_PYPROJECT.format(packages=extra)
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    return root
