"""``models = ["derivatives"]`` in a spec: it brings dynamics, so ``[dynamics] armature`` is
accepted with it as with ``"dynamics"``, and refused without either."""

from __future__ import annotations

import pytest

from hatch_kinmodels.errors import SpecError
from hatch_kinmodels.spec import load_hook_config

DH = {"a": [0.3, 0.2], "alpha": [0.0, 0.0], "d": [0.1, 0.0], "masses": [1.0, 2.0]}


def robot(tmp_path, models):
    table = {"name": "two", "dh": DH, "models": models, "dynamics": {"armature": [0.1, 0.2]}}
    return load_hook_config({"output": "pkg/models", "robots": [table]}, tmp_path).robots[0]


def test_derivatives_take_the_armature_of_the_dynamics_they_bring(tmp_path):
    spec = robot(tmp_path, ["kinematics", "derivatives"])
    assert spec.models == ("kinematics", "derivatives")
    assert tuple(spec.armature) == (0.1, 0.2)


def test_armature_without_dynamics_or_derivatives_is_refused(tmp_path):
    with pytest.raises(SpecError, match='does not ask for "dynamics"'):
        robot(tmp_path, ["kinematics", "gravity"])
