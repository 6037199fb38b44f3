"""The model-kind registry: one object per kind, its parts in a fixed order, its routines."""

from __future__ import annotations

import pytest

from hatch_kinmodels.derive import ModelRequest, derive
from hatch_kinmodels.derive.kinds import KINDS, closure, kind_names, ordered
from hatch_kinmodels.routines.model import KIND_FUNCTIONS, model_module, module_doc
from hatch_kinmodels.spec import MODEL_KINDS
from tests.helpers.robots import panda_model


def test_every_kind_has_its_routines_and_the_spec_accepts_it():
    assert (
        kind_names()
        == (
            "kinematics",
            "gravity",
            "dynamics",
            "derivatives",
            "ik",
            "centroidal",
        )
        == MODEL_KINDS
    )
    assert set(KIND_FUNCTIONS) == set(KINDS)


def test_dynamics_brings_gravity_and_unknown_kinds_are_refused():
    assert closure({"dynamics"}) == {"dynamics", "gravity"}
    assert closure({"kinematics"}) == {"kinematics"}
    assert closure({"centroidal"}) == {"centroidal"}
    assert closure({"derivatives"}) == {"derivatives", "dynamics", "gravity"}
    assert [k.name for k in ordered({"dynamics", "kinematics"})] == ["kinematics", "dynamics"]
    model, base, tip = panda_model()
    assert ModelRequest("p", model, base, tip, kinds=frozenset({"dynamics"})).kinds == {
        "dynamics",
        "gravity",
    }
    with pytest.raises(KeyError):
        ModelRequest("p", model, base, tip, kinds=frozenset({"coriolis"}))


@pytest.mark.parametrize(
    "kinds", [{"kinematics"}, {"gravity"}, {"kinematics", "gravity"}, {"gravity", "dynamics"}]
)
def test_a_module_holds_exactly_its_kinds_functions(kinds):
    model, base, tip = panda_model()
    request = ModelRequest("p", model, base, tip, kinds=frozenset(kinds))
    d = derive(request)
    assert (d.pose is not None) == ("kinematics" in kinds)
    assert (d.gravity is not None) == ("gravity" in request.kinds)
    assert (d.mass_matrix is not None) == ("dynamics" in kinds)
    assert d.output("mass_matrix") is d.mass_matrix and d.output("ik") is None  # by name too
    exports = set(model_module(request, d).exports)
    assert ("fk" in exports) == ("kinematics" in kinds)
    assert ("gravity" in exports) == ("gravity" in request.kinds)
    assert ("mass_matrix" in exports) == ("dynamics" in kinds)


def test_the_module_docstring_holds_every_kinds_bullets_in_their_places():
    doc = module_doc()
    places = [doc.index(text) for kind in KINDS.values() for _, text in kind.docs]
    assert all(p > 0 for p in places)
    assert doc.index("``fk`` returns") < doc.index("``gravity`` returns")
    assert doc.index("``gravity`` returns") < doc.index("``fk_frames``") < doc.index("Dynamics")
