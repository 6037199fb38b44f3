"""The C backend: compiled modules against the Python modules of the same routines.

For kinematics, gravity and dynamics robots (the Panda, random trees with prismatic and
mimic joints, a DH arm, a tool frame, a tree with every link a frame): every public
function agrees with the Python module to 1e-12 (relative to the value's size, at least
1) on random configurations, a batch equals the one-configuration calls exactly,
whatever the thread count, the public API (names, signatures, docstrings, constants) is
the Python module's, and bad arguments raise the Python module's errors. The C source
compiles without a warning under the fixed flags (-Wall -Wextra; warnings are errors in
this suite).
"""

from __future__ import annotations

import gc
import inspect
import itertools
import re
import tracemalloc
import weakref
from pathlib import Path

import numpy as np
import pytest

from hatch_kinmodels.derive import ModelRequest
from hatch_kinmodels.emit import emit_sources
from hatch_kinmodels.emit.c import CExpressionPrinter, extension_name
from hatch_kinmodels.model.transforms import as_matrix4, make_transform
from tests.helpers.compiled import both
from tests.helpers.robots import CORIOLIS as ALL_KINDS
from tests.helpers.robots import GRAVITY, KINEMATICS, dh_robot, panda_model, random_model

TOL = 1e-12
DYNAMICS = ("mass_matrix", "coriolis_matrix", "bias", "inverse_dynamics", "forward_dynamics")
POSE = ("fk", "jacobian", "fk_jacobian", "jacobian_dot")
FRAMES = ("fk_frames", "frame_positions", "jacobian_frames", "fk_jacobian_frames")

DH_TABLE = {
    "joints": "RRP",
    "a": [0.1, 0.3, 0.0],
    "alpha": [1.5707963267948966, 0.0, -1.5707963267948966],
    "d": [0.2, 0.0, 0.05],
    "masses": [1.0, 0.8, 0.4],
    "coms": [[-0.05, 0.0, 0.0], [-0.15, 0.0, 0.01], [0.0, 0.0, -0.02]],
}


def repository_panda():
    """(model, base, tip) of the repository's Panda (robot_specs/panda.toml), fingers and all."""
    from hatch_kinmodels.describe import get_format

    path = Path(__file__).parents[2] / "robot_specs" / "panda" / "panda.urdf"
    return get_format("urdf").load_file(path, shown=path.name), "panda_link0", "panda_hand"


def _requests() -> dict[str, ModelRequest]:
    panda, base, tip = panda_model()
    tree, tbase, ttip = random_model(3, n=5, branches=2)
    tree2, t2base, t2tip = random_model(11, n=4, branches=1, mimic=False)
    bush, bbase, btip = random_model(7, n=5, branches=3)
    every = tuple(bush.subtree(bbase)[1:])  # every link below the base a frame
    hand, hbase, htip = repository_panda()
    tool = as_matrix4(make_transform((0.01, -0.02, 0.1), (0.3, -0.2, 0.1)))
    return {
        "panda": ModelRequest("panda", panda, base, tip, kinds=ALL_KINDS),
        "tree": ModelRequest("tree", tree, tbase, ttip, kinds=ALL_KINDS, tcp=tool),
        "tree2": ModelRequest("tree2", tree2, t2base, t2tip, armature=(0.1, 0.2, 0.0, 0.3),
                              kinds=ALL_KINDS),
        "frames": ModelRequest("frames", bush, bbase, btip, frames=every),  # (tree: dynamics)
        "dh": ModelRequest("dh", dh_robot(DH_TABLE), "base", "tool", kinds=ALL_KINDS),
        "kin": ModelRequest("kin", panda, base, tip, kinds=KINEMATICS),
        "grav": ModelRequest("grav", tree, tbase, ttip, kinds=GRAVITY),
        "hand": ModelRequest("hand", hand, hbase, htip, frames=tuple(hand.subtree(hbase)[1:]),
                             kinds=GRAVITY),  # the fingers: numbers bound in the wide gravity
    }  # fmt: skip


REQUESTS = _requests()


SLOW_REQUESTS = frozenset({"panda", "tree2", "grav", "hand", "dh"})
"""Compiled only in the full run (the Panda with dynamics alone compiles for ~10 s); the
inner loop keeps a tree with dynamics, the frames tree and kinematics-only."""


@pytest.fixture(
    scope="module",
    params=[
        pytest.param(name, marks=pytest.mark.compiler) if name in SLOW_REQUESTS else name
        for name in sorted(REQUESTS)
    ],
)
def modules(request, tmp_path_factory):
    """(Python module, C module) of one robot."""
    return both(REQUESTS[request.param], tmp_path_factory.mktemp(request.param))


def close(c, p) -> None:
    c, p = np.asarray(c), np.asarray(p)
    assert c.shape == p.shape and c.dtype == p.dtype == np.float64
    assert np.all(np.abs(c - p) <= TOL * np.maximum(1.0, np.abs(p))), np.abs(c - p).max()


def tuples(x) -> tuple:
    return x if isinstance(x, tuple) else (x,)


def arrays_of(fn) -> list[str]:
    """The per-configuration parameters (no default) of a public function."""
    return [p.name for p in inspect.signature(fn).parameters.values() if p.default is p.empty]


def model_functions(mod) -> list[str]:
    return [n for n in (*POSE, *FRAMES, "gravity", *DYNAMICS) if hasattr(mod, n)]


def random_inputs(mod, n: int | None, seed: int = 0) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    shape = (mod.NJ,) if n is None else (n, mod.NJ)
    return {name: rng.uniform(-2, 2, shape) for name in ("q", "qd", "qdd", "tau")}


PAYLOADS = ({}, {"load": 1.3, "com": (0.01, -0.02, 0.05)}, {"load": 0.0, "com": [1.0, 2.0, 3.0]})


# -- the same numbers ----------------------------------------------------------------------


def test_one_configuration_agrees_with_python(modules):
    py, c = modules
    for name in model_functions(py):
        fp, fc = getattr(py, name), getattr(c, name)
        payloads = PAYLOADS if "load" in inspect.signature(fp).parameters else ({},)
        for seed in range(6):
            inputs = random_inputs(py, None, seed)
            args = [inputs[a] for a in arrays_of(fp)]
            for payload in payloads:
                for x, y in zip(
                    tuples(fc(*args, **payload)), tuples(fp(*args, **payload)), strict=True
                ):
                    close(x, y)


def test_batch_equals_one_configuration_and_agrees_with_python(modules):
    py, c = modules
    for name in model_functions(py):
        fp, fc = getattr(py, name), getattr(c, name)
        payloads = PAYLOADS[:2] if "load" in inspect.signature(fp).parameters else ({},)
        inputs = random_inputs(py, 7, seed=5)
        args = [inputs[a] for a in arrays_of(fp)]
        for payload in payloads:
            batch = tuples(fc(*args, **payload))
            for x, y in zip(batch, tuples(fp(*args, **payload)), strict=True):
                close(x, y)
                assert x.flags.c_contiguous and x.flags.writeable
            for i in range(7):
                one = tuples(fc(*[a[i] for a in args], **payload))
                for x, y in zip(batch, one, strict=True):
                    assert np.array_equal(x[i], y)


def test_seed_functions_agree_with_python(modules):
    py, c = modules
    kin = [n for n in py.__all__ if n.startswith("kinmodel_")]
    grav = [n for n in py.__all__ if n.startswith("gravmodel_")]
    q = random_inputs(py, None, 3)["q"]
    for name in kin:
        for tcp in (None, (0.0, 0.0, 0.1), (0.1, 0.0, 0.0, 0.0, 0.2, 0.3)):
            for out in ("x", "pR", "T", "p", "R"):
                got = getattr(c, name)(q, tcp=tcp, out=out)
                for x, y in zip(got, getattr(py, name)(q, tcp=tcp, out=out), strict=True):
                    close(x, y)
    for name in grav:
        for load, com in ((None, None), (2.0, None), (2.0, [0.0, 0.1, 0.2]), (0, [9, 9, 9])):
            close(getattr(c, name)(q, load, com), getattr(py, name)(q, load, com))


def test_seed_pose_without_a_tool_is_one_c_call_equal_to_the_wrappers_python(modules):
    """kinmodel_<name>(q, None, out) in C gives what the wrapper's _select gives for the same
    p, R, J, to the bit (the quaternion's four branches, NaN too); the strict function
    (the wrapper's, after its conversions) refuses anything else, which the public one
    hands to the wrapper."""
    py, c = modules
    kin = [n for n in py.__all__ if n.startswith("kinmodel_")]
    rng = np.random.default_rng(21)
    qs = [*rng.uniform(-np.pi, np.pi, (300, py.NJ)), np.full(py.NJ, np.nan)]
    for name in kin:
        fc, ext = getattr(c, name), getattr(c._c, f"_{name}")
        assert fc is getattr(c._c, name)  # the public function is the C function
        branches = set()
        for q in qs:
            p, R, J = ext(q, None, "pR")
            tr = np.trace(R)
            d = np.diag(R)
            branches.add(0 if tr > 0 else 1 if d[0] > d[1] and d[0] > d[2] else 2 + (d[1] <= d[2]))
            for out in ("x", "pR", "T", "p", "R"):
                got = ext(q, None, out)
                assert got is not None and fc(q, out=out) is not None
                want = c._select(p, R, J, out)
                for x, y in zip(got, want, strict=True):
                    assert x.dtype == np.float64 and x.flags.c_contiguous and x.flags.writeable
                    assert np.array_equal(x, y, equal_nan=True), (name, out, q)
        assert branches == {0, 1, 2, 3} or py.NAME != "panda"  # (others may turn less)
        q = qs[0]
        assert np.array_equal(ext(q)[0], ext(q, None, "x")[0])  # the defaults
        assert np.array_equal(ext(q, out="T", tcp=None)[0], ext(q, None, "T")[0])
        for args in ((q, (0.0, 0.0, 0.1), "pR"), (q, None, "bad"), (q, None, np.str_("pR")),
                     (q, None, 3), (q.tolist(), None, "pR"), (q, None, "x", 1)):  # fmt: skip
            with pytest.raises(TypeError, match="not in the compiled function's form"):
                ext(*args)
        with pytest.raises(TypeError, match="not in the compiled function's form"):
            ext(q, tcp=None, nothing=1)
        tool = (0.0, 0.0, 0.1)
        for x, y in zip(fc(q, tool, "pR"), py.__dict__[name](q, tool, "pR"), strict=True):
            close(x, y)


def test_seed_gravity_without_a_payload_is_one_c_call(modules):
    py, c = modules
    for name in (n for n in py.__all__ if n.startswith("gravmodel_")):
        ext = getattr(c._c, f"_{name}")
        q = random_inputs(py, None, 2)["q"]
        for load, com in ((None, None), (0.0, None), (0, "not read"), (2.0, None)):
            assert np.array_equal(ext(q, load, com), getattr(c, name)(q, load, com))
        assert np.array_equal(ext(q), ext(q, None, None))
        with pytest.raises(TypeError, match="not in the compiled function's form"):
            ext(q, "x", None)


def test_outputs_of_one_call_are_views_into_one_block(modules):
    """As the Python module's are into one bytearray; the block (unlike a bytearray) can
    neither be resized nor made from Python, and lives as long as one of its arrays."""
    py, c = modules
    name = "fk_jacobian" if hasattr(c, "fk_jacobian") else "gravity"
    q = random_inputs(py, None, 6)["q"]
    outputs = tuples(getattr(c, name)(q))
    block = outputs[0].base
    assert all(x.base is block for x in outputs)
    for x in outputs:
        assert x.flags.c_contiguous and x.flags.aligned and x.flags.writeable
        assert not x.flags.owndata
    assert type(block).__name__ == "block" and not hasattr(block, "clear")
    with pytest.raises(TypeError):
        type(block)()
    del x
    first = outputs[0].copy()
    outputs = outputs[0]  # the other arrays go: the block stays with this one
    for _ in range(2 * POOL):  # (and it is not written over while this one holds it)
        getattr(c, name)(random_inputs(py, None, 7)["q"])
    assert outputs.base is block and np.array_equal(outputs, first)


POOL = 4
"""Results of one function the C runtime keeps to write over (KM_POOL)."""


def test_a_result_is_written_over_only_once_nothing_else_holds_it(modules):
    """A dropped result (no reference, view, buffer or weak reference left, its arrays as
    they were made) is reused by a later call of the same function; one still held in any
    way, or changed in place, is never written over."""
    py, c = modules
    name = "fk_jacobian" if hasattr(c, "fk_jacobian") else "gravity"
    fn = getattr(c, name)
    qs = random_inputs(py, 40, 9)["q"]
    results = [tuples(fn(q)) for q in qs]  # all held: all new
    assert len({id(x) for r in results for x in r}) == sum(len(r) for r in results)
    for q, r in zip(qs, results, strict=True):
        for x, y in zip(r, tuples(fn(q)), strict=True):
            assert np.array_equal(x, y)
    del results, r, x, y
    seen = set()
    for q in qs:  # each result dropped: written over by a later call
        r = tuples(fn(q))
        seen.add(tuple(id(x) for x in r))
        for x, y in zip(r, tuples(fn(q).copy() if len(r) == 1 else fn(q)), strict=True):
            assert np.array_equal(x, y)
    assert len(seen) <= POOL
    del r, x, y
    holds = {  # how a caller keeps the last array of a result: what it must still read
        "view": (lambda x: x[..., :1], lambda x: x[..., :1]),
        "memoryview": (memoryview, np.asarray),
        "weakref": (weakref.ref, lambda x: x),
        "array": (lambda x: x, lambda x: x),
        "reshaped": (lambda x: x.reshape(-1), lambda x: x.reshape(-1)),
    }
    for kind, (hold, read) in holds.items():
        r = tuples(fn(qs[1]))
        want = read(r[-1].copy())
        kept = hold(r[-1])
        del r
        for q in qs[2:12]:
            fn(q)
        got = kept() if kind == "weakref" else kept
        assert got is not None and np.array_equal(np.asarray(got), want), kind
        del kept, got
    r = tuples(fn(qs[1]))
    r[0].shape = (r[0].size,)  # changed in place, then dropped: not reused as it is
    flat = r[0]
    del r
    for q in qs[2:12]:
        for x in tuples(fn(q)):
            assert x.ndim > 1 or x.shape != flat.shape or x is not flat
    del flat
    for q in qs[:5]:
        T = tuples(fn(q))
        writeable = T[0]
        writeable.flags.writeable = False
        del T, writeable
    for q in qs[5:20]:
        assert all(x.flags.writeable for x in tuples(fn(q)))


def test_calls_that_drop_their_results_allocate_nothing(modules):
    """Without out=, a loop that keeps each result until the next call (or drops it) has the
    C backend allocate nothing once warm: its results are written over (the seed's pose
    function too)."""
    py, c = modules
    nothing = _allocations(lambda: None)
    name = "fk_jacobian" if hasattr(c, "fk_jacobian") else "gravity"
    fn, q = getattr(c, name), random_inputs(py, None, 3)["q"]
    state = {}

    def keep() -> None:
        state["r"] = fn(q)

    calls = [lambda: fn(q), keep]
    kin = [n for n in c.__all__ if n.startswith("kinmodel_")]
    if kin:
        pose = getattr(c, kin[0])
        calls.append(lambda: pose(q, out="pR"))
    for call in calls:
        assert _allocates_nothing(call, nothing), _allocations(call)


def test_any_array_like_is_accepted(modules):
    py, c = modules
    name = model_functions(py)[0]
    fp, fc = getattr(py, name), getattr(c, name)
    q = random_inputs(py, 4, 8)["q"]
    others = [random_inputs(py, 4, 9)[a] for a in arrays_of(fp)[1:]]
    strided = np.zeros((4, 2 * py.NJ))
    strided[:, ::2] = q

    class Sub(np.ndarray):
        pass

    unaligned = np.zeros(8 * q.size + 1, np.uint8)[1:].view(np.float64).reshape(q.shape)
    unaligned[...] = q
    assert not unaligned.flags.aligned and unaligned.flags.c_contiguous
    variants = [
        q[0].tolist(),
        np.round(q[0] * 3).astype(int),
        q[0].astype(np.float32),
        strided[0, ::2],
        q[0].astype(">f8"),
        q[0].view(Sub),
        unaligned[0],
        q.tolist(),
        np.asfortranarray(q),
        strided[:, ::2],
        q[::-1],
        q.view(Sub),
        unaligned,
        q.astype(">f8"),
    ]
    for v in variants:
        rows = len(v) if np.ndim(v) == 2 else None
        rest = [o if rows else o[0] for o in others]
        if rows == 4 and np.ndim(v) == 2 and v is q[::-1]:
            rest = [o[::-1] for o in others]
        for x, y in zip(tuples(fc(v, *rest)), tuples(fp(v, *rest)), strict=True):
            close(x, y)
    readonly = q[0].copy()
    readonly.flags.writeable = False
    for x, y in zip(tuples(fc(readonly, *[o[0] for o in others])),
                    tuples(fp(readonly, *[o[0] for o in others])), strict=True):  # fmt: skip
        close(x, y)


def test_nan_propagates_as_in_python(modules):
    py, c = modules
    for name in model_functions(py):
        fp, fc = getattr(py, name), getattr(c, name)
        inputs = random_inputs(py, None, 4)
        args = [inputs[a].copy() for a in arrays_of(fp)]
        args[0][0] = np.nan
        for x, y in zip(tuples(fc(*args)), tuples(fp(*args)), strict=True):
            assert np.array_equal(np.isnan(x), np.isnan(y))
            close(np.nan_to_num(x), np.nan_to_num(y))


def test_empty_batch(modules):
    py, c = modules
    for name in model_functions(py):
        fp, fc = getattr(py, name), getattr(c, name)
        args = [np.zeros((0, py.NJ)) for _ in arrays_of(fp)]
        for x, y in zip(tuples(fc(*args)), tuples(fp(*args)), strict=True):
            assert x.shape == y.shape


@pytest.mark.parametrize("threads", [None, "2", "3", "auto", "64"])
def test_threads_do_not_change_results(modules, threads, monkeypatch):
    """Unset (the default: every CPU), 2, 3, auto or 64 threads give the bytes one thread
    gives (the batch above the size from which helper threads start), out= too."""
    py, c = modules
    name = "fk_jacobian" if hasattr(c, "fk_jacobian") else "gravity"
    fn = getattr(c, name)
    q = random_inputs(py, 5000, 12)["q"]
    monkeypatch.setenv("HATCH_KINMODELS_THREADS", "1")
    one = tuples(fn(q))
    if threads is None:
        monkeypatch.delenv("HATCH_KINMODELS_THREADS")
    else:
        monkeypatch.setenv("HATCH_KINMODELS_THREADS", threads)
    out = tuple(np.full_like(x, np.nan) for x in one)
    given = tuples(fn(q, out=out if len(out) > 1 else out[0]))
    for x, y, z in zip(tuples(fn(q)), one, given, strict=True):
        assert np.array_equal(x, y) and np.array_equal(z, y)


def test_bad_thread_setting_is_one_clear_error(modules, monkeypatch):
    py, c = modules
    name = model_functions(py)[0]
    monkeypatch.setenv("HATCH_KINMODELS_THREADS", "many")
    args = [np.zeros((3, py.NJ)) for _ in arrays_of(getattr(py, name))]
    with pytest.raises(ValueError, match="HATCH_KINMODELS_THREADS must be a positive integer"):
        getattr(c, name)(*args)


# -- out= ----------------------------------------------------------------------------------------


def as_out(arrays):
    """``out=`` for these arrays: the array alone for one output, else the tuple."""
    arrays = tuple(arrays)
    return arrays if len(arrays) > 1 else arrays[0]


def test_out_is_written_and_returned_bit_for_bit(modules):
    """Both backends, every function, one configuration and a batch, with and without a
    payload: ``out`` is returned itself and holds exactly what the call without it returns;
    the C functions take their parameters by keyword too."""
    for mod in modules:
        for name in model_functions(mod):
            fn = getattr(mod, name)
            payloads = PAYLOADS if "load" in inspect.signature(fn).parameters else ({},)
            for n in (None, 6):
                inputs = random_inputs(mod, n, 7)
                names = arrays_of(fn)
                args = [inputs[a] for a in names]
                for payload in payloads:
                    want = tuples(fn(*args, **payload))
                    arrays = [np.full_like(x, np.nan) for x in want]
                    given = as_out(arrays)
                    assert fn(*args, **payload, out=given) is given
                    for x, y in zip(arrays, want, strict=True):
                        assert np.array_equal(x, y), (mod.BACKEND, name, n)
                    keywords = dict(zip(names, args, strict=True))
                    again = tuples(fn(**keywords, **payload, out=None))
                    for x, y in zip(again, want, strict=True):
                        assert np.array_equal(x, y)


def _bad_outs(shapes, nj):
    """(out, words of the error) for outputs of ``shapes``: each wrong in one way."""
    good = [np.empty(shape) for shape in shapes]
    readonly = [np.empty(shape) for shape in shapes]
    for a in readonly:
        a.flags.writeable = False
    cases = []
    for i, shape in enumerate(shapes):
        wide = np.empty((*shape[:-1], 2 * shape[-1]))
        for bad, words in (
            (np.empty((*shape, 1)), "must have shape"),
            (np.empty(shape[1:] or (shape[0] + 1,)), "must have shape"),
            (np.empty(shape, np.float32), "must have dtype float64"),
            (np.empty(shape, ">f8"), "must have dtype float64"),
            (wide[..., ::2], "must be C-contiguous"),
            (readonly[i], "must be writeable"),
            (np.empty(shape).tolist(), "must be a numpy array"),
        ):
            arrays = list(good)
            arrays[i] = bad
            cases.append((as_out(arrays), words))
    if len(shapes) > 1:
        cases += [(tuple(good[:-1]), "must be a tuple of"), (list(good), "must be a tuple of")]
        cases.append((good[0], "must be a tuple of"))
        memory = np.empty(max(int(np.prod(shape)) for shape in shapes))
        views = [memory[: int(np.prod(shape))].reshape(shape) for shape in shapes]
        cases.append((tuple(views), "must not share memory"))
    return cases


def test_out_refuses_what_it_cannot_write_into(modules):
    """A wrong shape, dtype, byte order, layout, a read-only array, a list, a tuple of the
    wrong length, two outputs in one memory, a batch's output over an input: one ValueError
    naming out and what was expected, the same from both backends (one configuration and
    batch)."""
    py, c = modules
    nj = py.NJ
    for name in model_functions(py):
        fp, fc = getattr(py, name), getattr(c, name)
        for n in (None, 3):
            inputs = random_inputs(py, n, 2)
            args = [inputs[a] for a in arrays_of(fp)]
            shapes = [x.shape for x in tuples(fp(*args))]
            for out, words in _bad_outs(shapes, nj):
                kind, message = _error(fp, *args, out=out)
                assert kind is ValueError and message.startswith("out") and words in message
                assert _error(fc, *args, out=out) == (kind, message), (name, n, message)
            if n is None:
                continue  # one configuration reads its inputs before it writes
            # a batch's output in the memory of an input
            size = int(np.prod(shapes[0]))
            memory = np.empty(size + args[0].size)
            q = memory[: args[0].size].reshape(args[0].shape)
            q[...] = args[0]
            out = as_out([memory[:size].reshape(shapes[0]), *map(np.empty, shapes[1:])])
            kind, message = _error(fp, q, *args[1:], out=out)
            assert kind is ValueError and "must not share memory with an input" in message
            assert _error(fc, q, *args[1:], out=out) == (kind, message)


def _allocates_nothing(call, nothing: tuple[int, int]) -> bool:
    """Whether 10,000 calls of ``call`` trace no more than calling nothing does (bytes kept
    and peak), in one of three tries: the xdist worker's own thread (execnet) allocates and
    frees now and then while a test runs (a window can end below its start), and
    tracemalloc sees every thread; an allocation of the calls shows in every try."""
    held, peak = nothing
    return any(kept <= held and top <= peak for kept, top in (_allocations(call) for _ in range(3)))


def _allocations(call, calls: int = 10_000) -> tuple[int, int]:
    """(bytes still held once garbage is collected, peak bytes above the start) that
    tracemalloc (which sees NumPy's allocations) traces over ``calls`` calls, after warm-up,
    the cyclic collector held off inside the window."""
    for _ in itertools.repeat(None, 1000):
        call()
    gc.collect()
    gc.disable()  # no collection of earlier garbage inside the window
    tracemalloc.start()
    try:
        for _ in itertools.repeat(None, min(calls, 300)):
            call()
        before, _ = tracemalloc.get_traced_memory()
        tracemalloc.reset_peak()
        for _ in itertools.repeat(None, calls):
            call()
        _, peak = tracemalloc.get_traced_memory()
        gc.collect()  # what is left is what the calls keep
        after, _ = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
        gc.enable()
    return after - before, peak - before


def test_out_allocates_nothing(modules):
    """With out=, 10,000 calls of the C backend allocate nothing at all (the same traces as
    calling nothing: no new array, no Python object), one configuration and a batch, with
    a payload too; the Python backend's one-configuration calls keep nothing (its floats
    come and go: under 1000 bytes held after 200 calls, where one object a call would hold
    3200; 200 because tracing makes its calls ~100x slower)."""
    py, c = modules
    nothing = _allocations(lambda: None)
    name = "fk_jacobian" if hasattr(c, "fk_jacobian") else "gravity"
    com = (0.01, 0.02, 0.03)
    for mod, sizes in ((c, (None, 50)), (py, (None,))):
        fn = getattr(mod, name)
        calls = []
        for n in sizes:
            q = random_inputs(mod, n, 3)["q"]
            out = as_out(np.empty_like(x) for x in tuples(fn(q)))
            calls.append(lambda fn=fn, q=q, out=out: fn(q, out=out))
        if hasattr(mod, "gravity"):
            g, q, out = mod.gravity, random_inputs(mod, None, 4)["q"], np.empty(mod.NJ)
            calls.append(lambda g=g, q=q, out=out: g(q, 1.5, com, out=out))
        for call in calls:
            if mod is c:
                assert _allocates_nothing(call, nothing), _allocations(call)
            else:
                held, _ = _allocations(call, 200)
                assert held < 1000, held


def test_one_configuration_may_write_over_its_input(modules):
    """gravity(q, out=q) and the like: the inputs are read before anything is written."""
    for mod in modules:
        for name in model_functions(mod):
            fn = getattr(mod, name)
            inputs = random_inputs(mod, None, 8)
            args = [inputs[a] for a in arrays_of(fn)]
            want = tuples(fn(*args))
            if len(want) > 1 or want[0].shape != (mod.NJ,):
                continue
            q = args[0].copy()
            assert fn(q, *args[1:], out=q) is q and np.array_equal(q, want[0]), name


def test_frame_positions_are_the_origins_of_fk_frames(modules):
    py, c = modules
    if not hasattr(py, "frame_positions"):
        return
    for mod in (py, c):
        for n in (None, 9):
            q = random_inputs(mod, n, 5)["q"]
            p = mod.frame_positions(q)
            assert p.shape == (*q.shape[:-1], len(mod.FRAMES), 3)
            assert np.array_equal(p, mod.fk_frames(q)[..., :3, 3])


# -- the same API and errors --------------------------------------------------------------------


def test_same_public_api(modules):
    py, c = modules
    assert py.BACKEND == "python" and c.BACKEND == "c"
    assert py.__all__ == c.__all__ and "BACKEND" in c.__all__
    assert py.__doc__ == c.__doc__
    for name in py.__all__:
        a, b = getattr(py, name), getattr(c, name)
        if callable(a):
            assert inspect.getdoc(a) == inspect.getdoc(b), name
            assert inspect.signature(a) == inspect.signature(b), name
            if name != "ik":  # (a Python function over the compiled solver)
                assert type(b).__name__ == "builtin_function_or_method", name
        elif name != "BACKEND":
            assert a == b


def _error(fn, *args, **kwargs) -> tuple[type, str]:
    with pytest.raises(Exception) as info:
        fn(*args, **kwargs)
    return info.type, str(info.value)


def test_bad_arguments_raise_the_python_errors(modules):
    py, c = modules
    nj = py.NJ
    for name in model_functions(py):
        fp, fc = getattr(py, name), getattr(c, name)
        arrays = arrays_of(fp)
        good = [np.zeros(nj) for _ in arrays]
        cases = [
            ([np.zeros(nj + 1), *good[1:]], {}),
            ([np.zeros((2, nj + 1)), *good[1:]], {}),
            ([np.zeros((2, 2, nj)), *good[1:]], {}),
            ([[1.0] * (nj - 1), *good[1:]], {}),
            (["abc", *good[1:]], {}),
        ]
        if len(arrays) > 1:
            cases.append(([np.zeros((3, nj)), np.zeros((2, nj)), *good[2:]], {}))
            cases.append(([np.zeros(nj), np.zeros((2, nj)), *good[2:]], {}))
        if "load" in inspect.signature(fp).parameters:
            cases += [(good, {"load": 1.0, "com": (1.0, 2.0)}), (good, {"load": "x"})]
            cases += [([np.zeros((2, nj)), *good[1:]], {"com": [[1, 2, 3]]})]
        for args, kwargs in cases:
            assert _error(fc, *args, **kwargs) == _error(fp, *args, **kwargs), (name, args)
    for name in (n for n in py.__all__ if n.startswith(("kinmodel_", "gravmodel_"))):
        fp, fc = getattr(py, name), getattr(c, name)
        for args in ((np.zeros(nj + 1),), (np.zeros((2, nj)),), ([0.0] * (nj - 1),)):
            assert _error(fc, *args) == _error(fp, *args)
        if name.startswith("kinmodel_"):
            assert _error(fc, np.zeros(nj), out="bad") == _error(fp, np.zeros(nj), out="bad")
            assert _error(fc, np.zeros(nj), tcp=[1, 2]) == _error(fp, np.zeros(nj), tcp=[1, 2])
        else:
            assert _error(fc, np.zeros(nj), 1.0, [1, 2]) == _error(fp, np.zeros(nj), 1.0, [1, 2])


# -- the printers ---------------------------------------------------------------------------------


def test_c_source_is_deterministic_ascii_and_names_no_path():
    request = REQUESTS["dh"]
    _, first = emit_sources(request, "c")
    _, second = emit_sources(request, "c")
    assert first == second and first.isascii()
    assert f"PyInit_{extension_name('dh')}(void)" in first
    assert "/tmp" not in first and "/work" not in first


def test_only_small_kernels_get_a_fast_avx_copy():
    """A kernel of at most FAST_LINES lines (bindings and outputs) gets ``x_<name>``, compiled
    for AVX, that its descriptor names; a larger one (compiling twice would cost more than
    the copy saves) does not, unless it is wide."""
    import sympy as sp

    from hatch_kinmodels.emit.c import FAST_LINES, CExtensionPrinter, fast_kernel
    from hatch_kinmodels.routines.routine import Argument, Doc, Output, Routine

    q = sp.Symbol("q0")
    xs = sp.symbols(f"x0:{FAST_LINES + 1}")

    def routine(lines: int) -> Routine:
        bindings = tuple((xs[k], (xs[k - 1] if k else q) * 2 + 1) for k in range(lines - 1))
        output = Output("y", (1,), (xs[lines - 2],))
        return Routine("f", (Argument("q", (q,)),), (output,), bindings)

    small, large = routine(FAST_LINES), routine(FAST_LINES + 1)
    assert fast_kernel(small) and not fast_kernel(large)
    printer = CExtensionPrinter()
    for r, fast in ((small, True), (large, False)):
        text = printer._function(r, "q", Doc(("f",)), out=True)
        assert ("KM_WIDE static void x_f(" in text) is fast
        assert ("KM_X86_ONLY(x_f)" in text) is fast
        printer.slots = 0


def test_a_wide_kernel_binds_numbers_as_vectors():
    """A binding without a symbol (the Panda's fingers give its gravity constant composite
    terms) is splatted in a wide kernel: GCC does not initialise a vector from a double."""
    _, source = emit_sources(REQUESTS["hand"], "c")
    wide = re.findall(r"const km_v \w+ = ([^;]*);", source)
    assert any(value.startswith("(km_v)KM_SPLAT(") for value in wide)
    assert not [v for v in wide if re.fullmatch(r"-?[0-9.e+-]+", v)]


def test_a_wide_kernels_large_outputs_also_have_aligned_non_temporal_stores():
    """An output of at least STREAM_ENTRIES entries, a multiple of four (a floating
    humanoid's mass matrix), has three copies of its stores in the wide kernel: non-temporal
    groups of four from entry 2 after a pair when its rows are 16 bytes off a multiple of 32
    (bit k + 1 of stream), from entry 0 when they are not, and the ordinary ones; every
    entry once in each, in order. A smaller output, or one of another size, has only the
    ordinary stores."""
    import sympy as sp

    from hatch_kinmodels.emit.c import STREAM_ENTRIES, CExtensionPrinter
    from hatch_kinmodels.routines.routine import Argument, Output, Routine

    q = sp.symbols("q0")
    n = STREAM_ENTRIES
    small = Output("g", (6,), tuple(q * k for k in range(1, 7)))
    big = Output("M", (n,), tuple(q + k for k in range(n)))
    odd = Output("h", (n + 2,), tuple(q - k for k in range(n + 2)))
    routine = Routine("w", (Argument("q", (q,)),), (small, big, odd), ())
    printer = CExtensionPrinter()
    text = printer.wide_kernel("w", routine)
    assert text.count("if (stream &") == 1
    shifted, rest = text.split("if (stream & 4) {")[1].split("} else if (stream) {")
    aligned, ordinary = rest.split("} else {")
    ordinary = ordinary.split("}\n", 1)[0]

    def stored(section: str, call: str) -> list[int]:
        return [int(i) for i in re.findall(rf"{call}\(o, 1, (\d+),", section)]

    assert stored(shifted, "km_stream2") == [0, n - 2]
    assert stored(shifted, "km_stream4") == list(range(2, n - 2, 4))
    assert stored(aligned, "km_stream4") == list(range(0, n, 4))
    assert stored(ordinary, "km_store4") == list(range(0, n, 4))
    pairs = re.findall(r"km_stream2\(o, 1, \d+, ([^;]*)\);", shifted)
    printed = [printer.wide.doprint(e) for e in big.entries]
    assert pairs == [", ".join(printed[i : i + 2]) for i in (0, n - 2)]
    for k in (0, 2):
        assert not re.search(rf"km_stream[24]\(o, {k},", text)
        assert re.search(rf"km_store4\(o, {k}, 0,", text)


def test_structural_zeros_are_one_memset_not_one_store_each():
    """The frames Jacobian of a tree is mostly the zero columns of joints off each frame's
    path: its kernel zero-fills the output and stores only the rest (the numbers are the
    Python module's: the tests above run the same robot)."""
    from hatch_kinmodels.emit.c import ZERO_FILL, ZERO_SHARE

    _, source = emit_sources(REQUESTS["frames"], "c")
    kernel = source.split("static void k_jacobian_frames(", 1)[1].split("\n}\n", 1)[0]
    assert "memset(o[0], 0, " in kernel
    assert "] = 0.0;" not in kernel
    stores = len(re.findall(r"o\[0\]\[\d+\] = ", kernel))
    size = int(re.search(r"memset\(o\[0\], 0, (\d+) \* sizeof", kernel).group(1))
    assert size - stores >= max(ZERO_FILL, ZERO_SHARE * size)
    small = source.split("static void k_gravity(", 1)[1].split("\n}\n", 1)[0]
    assert "memset" not in small  # a few zeros: stored one by one
    poses = source.split("static void k_fk_frames(", 1)[1].split("\n}\n", 1)[0]
    assert "memset" not in poses and "] = 0.0;" in poses  # a quarter zeros: stored too


def test_wrapper_has_no_arithmetic_in_python():
    text, _ = emit_sources(REQUESTS["panda"], "c")
    assert "_math." not in text.split("def fk(", 1)[1]
    assert not re.search(r"\bx\d+ = ", text)
    assert "_c = _load_extension(" in text and "BACKEND = 'c'" in text


def test_expression_printer_is_exact_and_strict():
    import sympy as sp

    x, y = sp.symbols("x y")
    p = CExpressionPrinter()
    assert p.doprint(sp.Rational(1, 3) * x) == "(1.0/3.0)*x"
    assert p.doprint(x**2) == "x*x" and p.doprint(1 / x) == "1.0/x"
    assert p.doprint(sp.Float(0.1) * x + 2) in ("2.0 + 0.1*x", "0.1*x + 2.0")
    assert p.doprint(1 / sp.sqrt(x)) == "1.0/sqrt(x)"
    assert p.doprint(sp.atan2(x, y)) == "atan2(x, y)"
    with pytest.raises(Exception, match=r"[Uu]nsupported"):
        p.doprint(sp.exp(x))
    with pytest.raises(Exception, match=r"[Uu]nsupported"):
        p.doprint(sp.Float(float("inf")) * x)
    with pytest.raises(Exception, match=r"[Uu]nsupported"):
        p.doprint(sp.pi * x)


def test_a_routine_beyond_the_runtimes_stack_arrays_is_refused_in_one_line():
    """The runtime keeps a call's arrays and outputs in fixed stack arrays (KM_MAX_*): the
    printer refuses a routine that needs more, naming the function and the limit."""
    import sympy as sp

    from hatch_kinmodels.emit.c import CExtensionPrinter
    from hatch_kinmodels.emit.runtime import c_helper
    from hatch_kinmodels.errors import KinModelsError
    from hatch_kinmodels.routines.routine import Argument, Output, Routine

    limit = c_helper("extension").limit("OUTPUTS")
    assert f"#define KM_MAX_OUTPUTS {limit}\n" in c_helper("extension").text
    q = sp.symbols("q0")
    outputs = tuple(Output(f"o{k}", (1,), (q + k,)) for k in range(limit + 1))
    routine = Routine("wide", (Argument("q", (q,)),), outputs, ())
    printer = CExtensionPrinter()
    assert "f_fits" in printer.descriptor("fits", routine, outputs[:limit])
    with pytest.raises(
        KinModelsError,
        match=rf"^function wide needs {limit + 1} outputs, more "
        rf"than the C runtime holds \(KM_MAX_OUTPUTS = {limit}\); use backend",
    ):
        printer.descriptor("wide", routine, outputs)
    arrays = c_helper("extension").limit("ARRAYS")
    args = tuple(Argument(f"a{k}", (sp.Symbol(f"a{k}"),)) for k in range(arrays + 1))
    with pytest.raises(KinModelsError, match=rf"needs {arrays + 1} arrays.*KM_MAX_ARRAYS"):
        printer.descriptor("many", Routine("many", args, outputs[:1], ()), outputs[:1])
