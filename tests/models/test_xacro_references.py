"""Real vendor xacro descriptions: generated models against Pinocchio on xacro's own expansion.

Each description (KUKA, Trossen/Interbotix, UFactory, ABB, vendored under tests/data/xacro;
and the UR-style package of robot_specs/ with two sets of arguments) is generated through
the pipeline as a build does, and expanded independently by the ``xacro`` command line;
Pinocchio reads that expansion. Pose, Jacobian and gravity agree to 1e-9 (measured: about
1e-15).
"""

from __future__ import annotations

import pytest

from hatch_kinmodels.pipeline.generate import generate_one, input_files
from hatch_kinmodels.spec import parse_robot
from tests.helpers import REPO
from tests.helpers.robots import import_source
from tests.helpers.xacro_files import (
    UR_PACKAGE,
    VENDOR_DATA,
    VENDORS,
    Vendor,
    assert_matches_pinocchio,
    vendor_packages,
    xacro_command,
)


def vendor_spec(vendor: Vendor):
    data = VENDOR_DATA
    table = {"name": vendor.name, "urdf": vendor.main, "base": vendor.base, "tip": vendor.tip}
    if vendor.args:
        table["xacro"] = {"args": dict(vendor.args)}
    if vendor.packages:
        table["packages"] = dict(vendor.packages)
    return parse_robot(table, root=data, base_dir=data, origin="test.toml")


@pytest.mark.parametrize("vendor", VENDORS, ids=lambda v: v.name)
def test_vendor_model_matches_pinocchio_on_xacro_expansion(vendor: Vendor, tmp_path) -> None:
    spec = vendor_spec(vendor)
    result = generate_one(spec)
    module = import_source(result.text, tmp_path / f"{vendor.name}.py", name=f"xv_{vendor.name}")
    assert hasattr(module, "gravity") == vendor.gravity
    expanded = xacro_command(
        VENDOR_DATA / vendor.main, tmp_path, args=vendor.args, packages=vendor_packages(vendor)
    )
    assert assert_matches_pinocchio(module, expanded, tmp_path) < 1e-12
    # every file xacro read is a source, the main file first
    assert [name for name, _ in module.SOURCES] == list(input_files(spec))
    assert module.SOURCES[0][0] == vendor.main


def test_kuka_inputs_cross_packages() -> None:
    """The KR6 reads its macro and kuka_resources' constants, materials and colours."""
    spec = vendor_spec(VENDORS[0])
    assert input_files(spec) == (
        "kuka_description/kuka_kr6/urdf/kr6r700sixx.xacro",
        "kuka_description/kuka_kr6/urdf/kr6r700sixx_macro.xacro",
        "kuka_description/kuka_resources/urdf/common_constants.xacro",
        "kuka_description/kuka_resources/urdf/common_materials.xacro",
        "kuka_description/kuka_resources/urdf/common_colours.xacro",
    )
    canonical = spec.canonical()
    assert canonical["packages"] == {
        "kuka_kr6_support": "kuka_description/kuka_kr6",
        "kuka_resources": "kuka_description/kuka_resources",
    }


@pytest.mark.parametrize("ur_type", ["ur5e", "ur10e"])
def test_ur_style_package_matches_pinocchio(ur_type: str, tmp_path) -> None:
    root = REPO / "robot_specs"
    from hatch_kinmodels.spec import load_spec_file

    spec = load_spec_file(root / f"{ur_type}.toml", root=REPO)
    result = generate_one(spec)
    module = import_source(result.text, tmp_path / f"{ur_type}.py", name=f"xu_{ur_type}")
    expanded = xacro_command(
        UR_PACKAGE / "urdf" / "ur.urdf.xacro",
        tmp_path,
        args={"name": ur_type, "ur_type": ur_type},
        packages={"ur_style_description": UR_PACKAGE},
    )
    assert assert_matches_pinocchio(module, expanded, tmp_path) < 1e-12
    config = f"robot_specs/ur_style_description/config/{ur_type}"
    names = [name for name, _ in module.SOURCES]
    assert names[0] == "robot_specs/ur_style_description/urdf/ur.urdf.xacro"
    assert sorted(names[1:]) == sorted(
        [
            "robot_specs/ur_style_description/urdf/ur_macro.xacro",
            "robot_specs/ur_style_description/urdf/inc/ur_common.xacro",
            f"{config}/default_kinematics.yaml",
            f"{config}/physical_parameters.yaml",
            f"{config}/joint_limits.yaml",
        ]
    )
