"""The model-kind registry: one object per kind, its parts in a fixed order, its routines."""

from __future__ import annotations

from dataclasses import replace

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
            "coriolis",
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
    assert closure({"coriolis"}) == {"coriolis", "dynamics", "gravity"}
    assert [k.name for k in ordered({"dynamics", "kinematics"})] == ["kinematics", "dynamics"]
    model, base, tip = panda_model()
    assert ModelRequest("p", model, base, tip, kinds=frozenset({"dynamics"})).kinds == {
        "dynamics",
        "gravity",
    }
    with pytest.raises(KeyError):
        ModelRequest("p", model, base, tip, kinds=frozenset({"coriolus"}))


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
    assert "coriolis_matrix" not in exports and d.coriolis is None


def test_dynamics_without_coriolis_explains_where_the_coriolis_matrix_went(tmp_path):
    """In its docstring (help()); asking for it is the usual AttributeError."""
    from hatch_kinmodels.emit import emit_module
    from tests.helpers.robots import import_source

    model, base, tip = panda_model()
    request = ModelRequest("p", model, base, tip, kinds=frozenset({"dynamics"}))
    mod = import_source(emit_module(request), tmp_path / "p.py", "p_no_coriolis")
    doc = " ".join(mod.__doc__.split())
    assert "Not in this module" in doc
    assert "coriolis_matrix is in model kind 'coriolis', which 'dynamics' no longer brings" in doc
    assert "build with 'coriolis' among the robot's models." in doc
    with pytest.raises(AttributeError, match="has no attribute 'coriolis_matrix'"):
        mod.coriolis_matrix  # noqa: B018
    assert not hasattr(mod, "coriolis_matrix") and hasattr(mod, "forward_dynamics")
    # no module __getattr__: CPython >= 3.11 would not specialise `mod.name` (every call
    # `mod.gravity(q)` about 25 ns slower)
    assert "__getattr__" not in vars(mod)
    full = import_source(
        emit_module(replace(request, kinds=frozenset({"coriolis"}))),
        tmp_path / "c.py",
        "p_coriolis",
    )
    assert "Not in this module" not in full.__doc__ and hasattr(full, "coriolis_matrix")


def test_the_coriolis_kind_binds_as_dynamics_did_and_changes_no_other_function():
    """A module with ``coriolis`` holds the same bindings as one without, plus C's: the
    Coriolis part runs between inverse and forward dynamics."""
    model, base, tip = panda_model()
    both = derive(ModelRequest("p", model, base, tip, kinds=frozenset({"coriolis"})))
    alone = derive(ModelRequest("p", model, base, tip, kinds=frozenset({"dynamics"})))
    assert both.coriolis is not None and both.coriolis.shape == (7, 7)
    assert alone.mass_matrix == both.mass_matrix and alone.bias == both.bias
    assert len(alone.assignments) < len(both.assignments)
    exports = model_module(ModelRequest("p", model, base, tip, kinds=frozenset({"coriolis"})))
    assert "coriolis_matrix" in exports.exports and not exports.absent


def test_the_module_docstring_holds_every_kinds_bullets_in_their_places():
    doc = module_doc()
    places = [doc.index(text) for kind in KINDS.values() for _, text in kind.docs]
    assert all(p > 0 for p in places)
    assert doc.index("``fk`` returns") < doc.index("``gravity`` returns")
    assert doc.index("``gravity`` returns") < doc.index("``fk_frames``") < doc.index("Dynamics")
