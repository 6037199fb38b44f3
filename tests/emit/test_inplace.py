"""The batch's in-place statements (emit/inplace.py) compute exactly what the line computes.

Random expressions over arrays and numbers are evaluated both ways on random arrays and
the results compared bit for bit; the statements must also really reuse their arrays
and write an output's last operation into the output.
"""

from __future__ import annotations

import random

import numpy as np
import pytest

from hatch_kinmodels.emit.inplace import binding, output

ARRAYS = ("a0", "a1", "a2", "x3")
NUMBERS = ("load", "com0")


def _expression(rng: random.Random, depth: int) -> str:
    """A random expression as the batch printer writes them (``_np.`` functions, signed
    constants, parenthesised sums)."""
    if depth == 0 or rng.random() < 0.2:
        pick = rng.random()
        if pick < 0.6:
            return rng.choice(ARRAYS)
        if pick < 0.8:
            return rng.choice(NUMBERS)
        return repr(rng.choice([0.384, -0.316, 2, 1.5e-3]))
    kind = rng.random()
    a, b = _expression(rng, depth - 1), _expression(rng, depth - 1)
    if kind < 0.6:
        return f"({a} {rng.choice('+-*/')} {b})"
    if kind < 0.75:
        return f"-({a})"
    if kind < 0.9:
        return f"_np.{rng.choice(['cos', 'sin'])}({a})"
    return f"_np.arctan2({a}, {b})"


def _bits(value) -> np.ndarray:
    return np.asarray(value, dtype=float).view(np.int64)


@pytest.mark.parametrize("seed", range(4))
@np.errstate(all="ignore")  # a random quotient may divide by zero: inf and nan compare too
def test_statements_compute_the_lines_bits(seed):
    rng = random.Random(seed)
    values = np.random.default_rng(seed)
    scope = {"_np": np, **{n: values.normal(size=64) for n in ARRAYS}}
    scope.update(load=1.25, com0=-0.0625)
    for _ in range(150):
        text = _expression(rng, rng.randint(1, 5))
        expected = eval(text, dict(scope))
        lines = binding("y", text, NUMBERS)
        if np.ndim(expected) == 0:  # numbers only: one assignment
            assert len(lines) == 1 and lines[0].startswith("y = "), lines
        names = dict(scope)
        exec("\n".join(lines), names)
        assert np.array_equal(_bits(names["y"]), _bits(expected)), text
        assert set(names) - set(scope) == {"y", "__builtins__"}, "no other name is bound"
        out = np.full((64, 3), 7.0)
        names = {**scope, "out": out}
        exec(output("out[:, 1]", text, NUMBERS), names)
        assert np.array_equal(_bits(out[:, 1]), _bits(np.broadcast_to(expected, 64))), text
        assert (out[:, [0, 2]] == 7.0).all()
        for name in ARRAYS:  # the arguments are read, never written
            assert np.array_equal(scope[name], names[name])


def test_arrays_are_reused_and_outputs_written_into():
    assert binding("x7", "c2*x0 - s0*s2") == ["x7 = c2*x0", "x7 -= s0*s2"]
    assert binding("x17", "-c3*x1 - s3*x7") == ["x17 = -c3", "x17 *= x1", "x17 -= s3*x7"]
    # + and * take their computed operand first (exact); - and / keep their order
    assert binding("x6", "0.333 + 0.316*c1") == ["x6 = 0.316*c1", "x6 += 0.333"]
    assert binding("v", "x1 - x2*x3") == ["v = x2*x3", "_np.subtract(x1, v, v)"]
    written = "_np.subtract(x19*x58, x21*x57, J[i:j, 0, 4])"
    assert output("J[i:j, 0, 4]", "x19*x58 - x21*x57") == written
    assert output("T[i:j, 0, 2]", "-x32") == "_np.negative(x32, T[i:j, 0, 2])"
    assert binding("w", "_np.sqrt(x1*x1)") == ["w = x1*x1", "_np.sqrt(w, w)"]
    assert binding("z", "x1**3 + x2") == ["z = x1**3", "z += x2"]  # a power: assigned
    # numbers alone are one operand
    assert binding("y", "(load + com0)*x3", NUMBERS) == ["y = (load + com0)*x3"]


@pytest.mark.parametrize(
    "text",
    ["x1", "x1**3", "load*com0", "abs(x1)"],
)
def test_what_needs_no_rewriting_keeps_its_line(text):
    assert binding("y", text, NUMBERS) == [f"y = {text}"]
    assert output("T[i:j, 0]", text, NUMBERS) == f"T[i:j, 0] = {text}"
