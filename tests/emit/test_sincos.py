"""The C runtime's cosines and sines (``km_sincos``, ``kmv_sincos``): a one-joint arm whose
pose is Rz(q), so ``fk`` returns cos(q) and sin(q) as computed, against libm (``math``)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hatch_kinmodels.derive import ModelRequest
from hatch_kinmodels.emit.c import CExtensionPrinter
from hatch_kinmodels.routines.model import model_module
from tests.helpers.compiled import import_file, write_c_module
from tests.helpers.robots import GRAVITY, KINEMATICS, dh_robot

ONE_JOINT = {"a": [0.0], "alpha": [0.0], "d": [0.0], "masses": [1.0], "coms": [[0.1, 0.0, 0.0]]}
LIBM_FROM = 823549.6653813595
"""|x| from which the runtime hands a lane to libm: 2^19 pi/2."""


@pytest.fixture(scope="module")
def rz(tmp_path_factory):
    request = ModelRequest("rz", dh_robot(ONE_JOINT), "base", "tool", kinds=KINEMATICS)
    path, source = write_c_module(request, tmp_path_factory.mktemp("rz"))
    return import_file(path, "rz_sincos"), source


def _angles() -> np.ndarray:
    rng = np.random.default_rng(2026)
    special = [0.0, -0.0, 5e-324, 1e-300, 1e-9, math.pi / 4, math.pi / 2, math.pi, 1.5 * math.pi]
    special += [2 * math.pi, 100.0, 1e5, LIBM_FROM * 0.999, LIBM_FROM, 1e6, 1e22, 1.7e308]
    grid = [k * math.pi / 2 for k in range(-400, 401)]  # the reduction's hardest inputs
    return np.concatenate(
        [
            np.array(special + [-x for x in special] + grid),
            np.nextafter(np.array(grid), np.inf),
            rng.uniform(-4, 4, 100_000),
            rng.uniform(-300, 300, 50_000),
            rng.uniform(-2e6, 2e6, 20_000),
        ]
    )


def _ulps(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Units in the last place between a and b (both finite)."""
    return np.abs(a - b) / np.spacing(np.maximum(np.abs(a), np.abs(b)))


def test_cosines_and_sines_are_within_one_ulp_of_libm(rz):
    mod, _ = rz
    x = _angles()
    T = mod.fk(x[:, None])
    c, s = T[:, 0, 0], T[:, 1, 0]
    want_c = np.array([math.cos(v) for v in x])
    want_s = np.array([math.sin(v) for v in x])
    assert _ulps(c, want_c).max() <= 1.0 and _ulps(s, want_s).max() <= 1.0
    differ = np.mean((c != want_c) | (s != want_s))
    assert 0.0 < differ < 0.1  # (its own algorithm, not libm's: some last bits differ)
    libm = np.abs(x) >= LIBM_FROM  # where the reduction would not be exact: libm's own
    assert libm.sum() > 1000
    assert np.array_equal(c[libm], want_c[libm]) and np.array_equal(s[libm], want_s[libm])
    assert np.array_equal(T[:, 0, 1], -s) and np.array_equal(T[:, 1, 1], c)
    for i in range(0, len(x), 997):  # one configuration equals its batch row
        assert np.array_equal(mod.fk(x[i : i + 1]), T[i])


def test_a_kernel_takes_its_angles_together():
    """The Panda-like chain's kernel: one km_sincos call for its angles, no libm sin/cos."""
    table = {
        "a": [0.0, 0.1, 0.2, 0.0, 0.0],
        "alpha": [1.5707963267948966, 0.0, 0.0, -1.5707963267948966, 0.0],
        "d": [0.3, 0.0, 0.0, 0.2, 0.1],
        "masses": [1.0] * 5,
        "coms": [[0.0, 0.0, 0.05]] * 5,
    }
    request = ModelRequest("five", dh_robot(table), "base", "tool", kinds=KINEMATICS)
    source = CExtensionPrinter().doprint(model_module(request))
    kernel = source[source.index("static void k_fk(") :]
    kernel = kernel[: kernel.index("\n}\n")]
    assert "km_sincos(8, km_x, km_c, km_s);" in kernel
    assert "cos(" not in kernel.replace("km_sincos(", "") and "sin(" not in kernel.replace(
        "km_sincos(", ""
    )


SIX_JOINTS = {
    "a": [0.0, 0.3, 0.25, 0.0, 0.0, 0.0],
    "alpha": [1.5707963267948966, 0.0, 0.0, -1.5707963267948966, 1.5707963267948966, 0.0],
    "d": [0.3, 0.0, 0.0, 0.2, 0.0, 0.1],
    "masses": [1.0, 2.0, 1.5, 1.0, 0.5, 0.3],
    "coms": [
        [0.0, 0.0, 0.05],
        [0.1, 0.0, 0.0],
        [0.1, 0.0, 0.02],
        [0.0, 0.02, 0.0],
        [0.0, 0.0, 0.03],
        [0.01, 0.0, 0.02],
    ],
}


@pytest.fixture(scope="module")
def six(tmp_path_factory):
    request = ModelRequest("six", dh_robot(SIX_JOINTS), "base", "tool", kinds=KINEMATICS | GRAVITY)
    path, source = write_c_module(request, tmp_path_factory.mktemp("six"))
    return import_file(path, "six_sincos"), source


def test_a_fast_kernel_takes_its_angles_in_pairs_of_vectors_as_the_wide_kernel_does(six):
    """Five or more angles: the AVX copy of a kernel runs km_sincos2_x (two vectors at once,
    inlined); its cosines and sines are the wide kernel's (kmv_sincos), bit for bit, also
    for the reduction's hardest inputs and the lanes libm takes (gravity: one configuration
    runs the AVX copy, a batch the wide kernel)."""
    mod, source = six
    kernel = source[source.index("KM_WIDE static void x_gravity_zero(") :]
    kernel = kernel[: kernel.index("\n}\n")]
    assert "km_sincos2_x(km_x0, km_x1, &km_c0, &km_s0, &km_c1, &km_s1);" in kernel
    assert "km_sincos(" not in kernel and "cos(" not in kernel.replace("sincos", "")
    rng = np.random.default_rng(23)
    x = _angles()
    x = x[rng.permutation(len(x))][: 6 * 20_000].reshape(-1, 6)
    x[::50, 5] = LIBM_FROM * 1.01  # a lane libm takes in the second vector
    x[::70, 1] = 1e22  # and in the first
    for load in ({}, {"load": 1.5, "com": (0.01, 0.02, 0.03)}):
        batch = mod.gravity(x, **load)
        for i in range(0, len(x), 13):
            assert np.array_equal(mod.gravity(x[i], **load), batch[i]), (i, x[i])
