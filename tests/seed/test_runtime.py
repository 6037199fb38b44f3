"""``seed/runtime.py``, pasted into seed-style files holding several models, as code."""

from __future__ import annotations

import numpy as np
import pytest

from hatch_kinmodels.emit.runtime import helper
from hatch_kinmodels.seed import runtime


@pytest.mark.parametrize(
    "values", [[0.1, 0.2, 0.3], (1, 2, 3), np.array([0.1, 0.2, 0.3]), np.array([[1.0], [2], [3]])]
)
def test_dh_row_gives_n_floats(values: object) -> None:
    row = runtime._dh_row({"a": values}, "a", 3)
    assert isinstance(row, list) and all(isinstance(v, float) for v in row)
    assert row == np.asarray(values, dtype=float).reshape(-1).tolist()


@pytest.mark.parametrize("DH", [{}, {"theta": None}])
def test_dh_row_theta_defaults_to_zeros(DH: dict) -> None:
    assert runtime._dh_row(DH, "theta", 4) == [0.0, 0.0, 0.0, 0.0]


def test_dh_row_other_columns_have_no_default() -> None:
    with pytest.raises(KeyError):
        runtime._dh_row({}, "alpha", 2)


@pytest.mark.parametrize(("values", "count"), [([0.1, 0.2], 2), ([0.0] * 4, 4), (0.5, 1)])
def test_dh_row_names_the_column_and_the_count(values: object, count: int) -> None:
    with pytest.raises(ValueError) as info:
        runtime._dh_row({"d": values}, "d", 3)
    assert str(info.value) == f"DH['d'] must have 3 values, got {count}"


def test_seed_vector_checks_the_count_it_is_given() -> None:
    a = runtime._seed_vector([1, 2], 2)
    assert a.dtype == np.float64
    np.testing.assert_array_equal(a, [1.0, 2.0])
    for q, shape in (([1, 2, 3], "(3,)"), (np.zeros((1, 2)), "(1, 2)"), (1.0, "()")):
        with pytest.raises(ValueError) as info:
            runtime._seed_vector(q, 2)
        assert str(info.value) == f"q must have shape (2,), got shape {shape}"


def test_helper_pastes_both_functions_and_imports_numpy() -> None:
    h = helper("runtime", "hatch_kinmodels.seed")
    assert h.imports == (("numpy", "_np"),)
    assert h.text.startswith("def _dh_row(DH, key, n):\n")
    assert "\ndef _seed_vector(q, n):\n" in h.text
    namespace: dict = {"_np": np}
    exec(h.text, namespace)  # what a seed file runs
    assert namespace["_dh_row"]({"a": [1, 2]}, "a", 2) == [1.0, 2.0]
