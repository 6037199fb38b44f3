"""Held-out legged robots on a floating base: example-robot-data's URDFs against Pinocchio.

Descriptions written by others (Solo-12, Unitree Go1), read as they are, built with a
floating base and the feet as frames, and compared with Pinocchio's free-flyer model of
the same file (``pin.buildModelFromUrdf(path, pin.JointModelFreeFlyer())``) at random
states: every function of the module, to 1e-9 of the quantity's scale.
"""

from __future__ import annotations

import importlib.metadata
import os
import warnings
from pathlib import Path

import numpy as np
import pytest

from hatch_kinmodels.derive import ModelRequest
from hatch_kinmodels.describe.urdf import load_urdf
from tests.helpers import require
from tests.helpers.floating import PinocchioFloating, random_state
from tests.helpers.robots import python_module

ROBOTS = {
    "solo12": ("solo_description/robots/solo12.urdf", ("FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT")),
    "go1": ("go1_description/urdf/go1.urdf", ("FR_foot", "FL_foot", "RR_foot", "RL_foot")),
}


def robots_folder() -> Path:
    try:
        dist = importlib.metadata.distribution("example-robot-data")
    except importlib.metadata.PackageNotFoundError:
        if os.environ.get("CI"):
            raise
        pytest.skip("example-robot-data is not installed")
    return Path(str(dist.locate_file("cmeel.prefix/share/example-robot-data/robots")))


@pytest.mark.parametrize("name", ["go1", pytest.param("solo12", marks=pytest.mark.seeds)])
def test_legged_robot_like_pinocchio(name, tmp_path):
    pin = require("pinocchio")
    relative, feet = ROBOTS[name]
    path = robots_folder() / relative
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # what the reader says of these files is not tested here
        model = load_urdf(path, source=path.name)
    req = ModelRequest(
        name=name, model=model, base=model.root, tip=feet[0], frames=feet[1:],
        kinds=frozenset({"kinematics", "dynamics", "coriolis"}), floating=True,
    )  # fmt: skip
    mod = python_module(req, tmp_path, name)
    assert (mod.NQ, mod.NV) == (19, 18)
    ref = PinocchioFloating(model, mod.JOINT_NAMES)
    full = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    assert ref.m.nv == full.nv == 18  # the same joints as Pinocchio's own reading
    rng = np.random.default_rng(12)
    for _ in range(2):
        q, v, a = random_state(rng, mod.NJ, mod.NV)
        r = ref(q, v, a, feet)
        checks = {
            "fk_frames": (np.concatenate([[mod.fk(q)], mod.fk_frames(q)]), r["T"]),
            "jacobian_frames": (
                np.concatenate([[mod.jacobian(q)], mod.jacobian_frames(q)]),
                r["J"],
            ),
            "jacobian_dot": (mod.jacobian_dot(q, v), r["Jdot"][0]),
            "gravity": (mod.gravity(q), r["g"]),
            "mass_matrix": (mod.mass_matrix(q), r["M"]),
            "coriolis_matrix": (mod.coriolis_matrix(q, v), r["C"]),
            "inverse_dynamics": (mod.inverse_dynamics(q, v, a), r["tau"]),
            "forward_dynamics": (mod.forward_dynamics(q, v, r["tau"]), a),
        }
        for what, (got, want) in checks.items():
            scale = max(1.0, float(np.abs(want).max()))
            np.testing.assert_allclose(got, want, rtol=0, atol=1e-9 * scale, err_msg=what)
        tau = rng.normal(size=mod.NV)
        np.testing.assert_allclose(mod.forward_dynamics(q, v, tau), ref.aba(q, v, tau), atol=1e-8)
