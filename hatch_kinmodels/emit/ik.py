"""The printers of an ``ik`` solver (``routines.ik.IkProgram``) for both backends.

:func:`python_solver` prints ``_ik_solve(T, hint, limits)`` (the rows of a checked pose,
the hints, the flag; the list of solutions) and :func:`c_solver` its C twin
``km_ik_solve`` (``emit/runtime/ik.c``), statement for statement, so that both compute
the same operations in the same order (no fused multiply-add in C, the same libm
functions, the same helpers: their numbers agree to the last bit). Python's keeps each
candidate inline, with each joint's limits folded in (a joint whose limits hold all of
(-pi, pi] is not tested); C's the same steps in C and the runtime's ``km_ik_put``.
"""

from __future__ import annotations

import itertools
import math
import re

from ..derive.ik import IkGeometry
from ..routines.ik import EPS, Angle, Guard, IkProgram, Keep, Let, Name, Num, Roots, Store, When

__all__ = ["c_solver", "py_wrap", "python_solver"]

_TOL = 1e-9
_DUPLICATE = 1e-9
_SLACK = 1e-12
_FAMILY = EPS**4
"""An angle of (x, y) is a family's (the free joint's value) where x^2 + y^2 <= this."""

_PY_CALLS = {"sqrt": "_sqrt", "atan2": "_atan2", "acos": "_acos"}
_PY_LOCALS = (
    "_atan2",
    "_sqrt",
    "_acos",
    "_cos",
    "_sin",
    "_ik_arc",
    "_ik_trig",
    "_ik_halfarc",
    "_ik_halftrig",
    "_ik_cone",
    "_ik_slide",
)
"""The runtime's functions a printed solver may call (``emit/runtime/ik.py``)."""
_ROOT_SIZES = {
    "trig": 3,
    "arc": 3,
    "halftrig": 4,
    "halfarc": 4,
    "cone": 1,
    "halfcone": 2,
    "slide": 1,
}


def _used(body, into: set[str]) -> set[str]:
    """Every name some statement of ``body`` reads."""
    for s in body:
        if isinstance(s, (Let, Store)):
            atoms = s.args
        elif isinstance(s, Angle):
            atoms = (s.y, s.x, s.free)
        elif isinstance(s, Roots):
            _used(s.body, into)
            atoms = s.args
        elif isinstance(s, Guard):
            _used(s.body, into)
            atoms = s.residuals
        elif isinstance(s, When):
            _used(s.body, into)
            atoms = (s.cond,)
        else:
            atoms = s.reads()
        into.update(a.name for a in atoms if isinstance(a, Name))
    return into


def _atom(a) -> str:
    return a.name if isinstance(a, Name) else repr(a.value)


def _py_atom(inline: dict[str, str]):
    """The text of an atom, an operation read once written where it is read."""

    def text(a) -> str:
        return inline.get(a.name, a.name) if isinstance(a, Name) else repr(a.value)

    return text


def _expr(s: Let, calls: dict[str, str], text=None) -> str:
    args = [(text or _atom)(a) for a in s.args]
    if s.op == "neg":
        return f"-{args[0]}"
    if s.op in calls:
        return f"{calls[s.op]}({', '.join(args)})"
    return f" {s.op} ".join(args)


# -- Python ----------------------------------------------------------------------------------


def _single_uses(body) -> set[str]:
    """The names of operations read exactly once, by a statement of their own block that
    prints each name once (the Python printer writes them into that statement)."""
    uses: dict[str, int] = {}
    home: dict[str, int] = {}
    where: dict[str, int] = {}
    blocks = itertools.count()

    def read(atoms, block: int, times: int = 1) -> None:
        for a in atoms:
            if isinstance(a, Name):
                uses[a.name] = uses.get(a.name, 0) + times
                where[a.name] = block

    def walk(statements, block: int) -> None:
        for s in statements:
            if isinstance(s, Let):
                home[s.name] = block
                read(s.args, block)
            elif isinstance(s, Store):
                read(s.args, block)
            elif isinstance(s, Angle):
                read((s.y, s.x, s.free), block, 2)
            elif isinstance(s, Roots):
                read(s.args, block)
                walk(s.body, next(blocks))
            elif isinstance(s, Guard):
                read(s.residuals, block)
                walk(s.body, next(blocks))
            elif isinstance(s, When):
                read((s.cond,), block)
                walk(s.body, next(blocks))
            else:
                read(s.reads(), block)

    walk(body, next(blocks))
    return {n for n, b in home.items() if uses.get(n) == 1 and where[n] == b}


def python_solver(program: IkProgram, g: IkGeometry) -> str:
    """``def _ik_solve(T, hint, limits):`` of ``program``."""
    used = _used(program.body, set())
    inline: dict[str, str] = {}
    once = _single_uses(program.body)
    rows = ", ".join("(" + ", ".join(row) + ")" for row in program.rows)
    body = _py_block(program.body, used, g, 1, once, inline)
    text = "\n".join(body)
    # the runtime's functions the body calls, bound as locals (a load cheaper than a global's)
    local = [f"{f}={f}" for f in _PY_LOCALS if re.search(rf"\b{f}\(", text)]
    lines = [
        f"def _ik_solve({', '.join(['T', 'hint', 'limits', *local])}):",
        '    """Every solution of the checked pose T (rows) with hints q_near - reference."""',
        f"    {rows}, {_py_last(program)} = T",
        f"    {', '.join(program.hints)}{',' * (len(program.hints) == 1)} = hint",
        "    found = []",
    ]
    lines += body
    lines.append("    return found")
    return "\n".join(lines)


def _py_last(program: IkProgram) -> str:
    """The target of the pose's last row: the held middle joint's cosine and sine, or _."""
    if not program.pivot:
        return "_"
    return "(" + ", ".join([*program.pivot, "_", "_"]) + ")"


def _py_block(body, used, g: IkGeometry, depth: int, once, inline) -> list[str]:
    pad = "    " * depth
    out: list[str] = []
    _atom = _py_atom(inline)
    for s in body:
        if isinstance(s, Let):
            text = _expr(s, _PY_CALLS, _atom)
            if s.name in once:
                inline[s.name] = f"({text})"
            else:
                out.append(f"{pad}{s.name} = {text}")
        elif isinstance(s, Store):
            out.append(f"{pad}{s.name} = _ik_{s.helper}({', '.join(_atom(a) for a in s.args)})")
        elif isinstance(s, Roots) and s.helper == "stored":
            names = ", ".join(n if n in used else "_" for n in s.names)
            out.append(f"{pad}for {names} in {_atom(s.args[0])}:")
            out += _py_block(s.body, used, g, depth + 1, once, inline) or [f"{pad}    pass"]
        elif isinstance(s, Roots) and s.helper == "halfcone":
            out += _py_halfcone(s, used, pad, _atom)
            out += _py_block(s.body, used, g, depth + 1, once, inline) or [f"{pad}    pass"]
        elif isinstance(s, Roots):
            names = ", ".join(n if n in used else "_" for n in s.names)
            args = ", ".join(_atom(a) for a in s.args)
            out.append(f"{pad}for {names} in _ik_{s.helper}({args}):")
            out += _py_block(s.body, used, g, depth + 1, once, inline) or [f"{pad}    pass"]
        elif isinstance(s, Angle):
            out += _py_angle(s, used, pad)
        elif isinstance(s, Guard):
            out.append(f"{pad}if {_py_within(s.residuals, _atom)}:")
            out += _py_block(s.body, used, g, depth + 1, once, inline) or [f"{pad}    pass"]
        elif isinstance(s, When):
            out.append(f"{pad}if {_atom(s.cond)}:")
            out += _py_block(s.body, used, g, depth + 1, once, inline) or [f"{pad}    pass"]
        else:
            out += _py_keep(s, g, pad, _atom)
    return out


def _py_halfcone(s: Roots, used: set[str], pad: str, _atom) -> list[str]:
    """``_ik_halfcone`` (``emit/runtime/ik.py``) written out, operation for operation:
    its one root, the body under the ``if`` (a call and a loop fewer)."""
    gap, size, nn = s.args
    z, pair = (n if n in used else "_" for n in s.names)
    g = f"{s.names[0]}g"
    if isinstance(size, Num):
        low, tangent = repr(-EPS * (1.0 + size.value)), repr(1e-14 * size.value)
    else:
        low, tangent = f"{-EPS!r} * (1.0 + {_atom(size)})", f"1e-14 * {_atom(size)}"
    return [
        f"{pad}{g} = {_atom(gap)}",
        f"{pad}if not {g} < {low}:",
        f"{pad}    if {g} <= {tangent}:",
        f"{pad}        {z}, {pair} = 0.0, 0.0",
        f"{pad}    else:",
        f"{pad}        {z}, {pair} = _sqrt({_over(g, nn, _atom)}), 1.0",
    ]


def _over(g: str, nn, _atom) -> str:
    """g / nn, or g where nn is the number 1 (the same number)."""
    return g if isinstance(nn, Num) and nn.value == 1.0 else f"{g} / {_atom(nn)}"


def _py_angle(s: Angle, used: set[str], pad: str) -> list[str]:
    t, c, sn = s.names
    y, x, free = _atom(s.y), _atom(s.x), _atom(s.free)
    found = [f"{t} = _atan2({y}, {x})"] if t in used else []
    family = [f"{t} = {free}"] if t in used else []
    if c in used or sn in used:
        if c in used and sn in used:  # one division for both (as in C)
            found += [f"{t}n = 1.0 / _sqrt({t}q)", f"{c} = {x} * {t}n", f"{sn} = {y} * {t}n"]
        else:
            found.append(f"{t}n = _sqrt({t}q)")
            found += [f"{n} = {v} / {t}n" for n, v in ((c, x), (sn, y)) if n in used]
        if isinstance(s.free, Num):
            cs = ((c, math.cos(s.free.value)), (sn, math.sin(s.free.value)))
            family += [f"{n} = {v!r}" for n, v in cs if n in used]
        else:
            family += [f"{n} = {f}({free})" for n, f in ((c, "_cos"), (sn, "_sin")) if n in used]
    return [
        f"{pad}{t}q = {x} * {x} + {y} * {y}",
        f"{pad}if {t}q > {_FAMILY!r}:",
        *(f"{pad}    {line}" for line in found),
        f"{pad}else:",
        *(f"{pad}    {line}" for line in family),
    ]


def _py_keep(s: Keep, g: IkGeometry, pad: str, _atom) -> list[str]:
    """The candidate's residual test and its acceptance (``_py_accept``), with its
    flipped twin's when it has one (the same pose: not tested again)."""
    inner = _py_accept(s.values, g, _atom, s.distinct)
    if s.twin:
        twin = _py_accept(s.twin, g, _atom, s.distinct)
        inner += [f"if {_atom(s.pair)}:", *(f"    {a}" for a in twin)]
    return [f"{pad}if {_py_within(s.residuals, _atom)}:", *(f"{pad}    {line}" for line in inner)]


def _py_accept(values, g: IkGeometry, _atom, distinct: bool) -> list[str]:
    """A checked candidate's joint values (one line) wrapped where one is outside
    (-pi, pi] (one test for all) and placed in the limits (this chain's, folded in), and
    its append unless it is a duplicate (not tested when it is ``distinct``)."""
    n = len(values)
    names = [f"q{k}" for k in range(n)]
    texts = [
        f"{_atom(v)} + {ref!r}" if ref else _atom(v)
        for v, ref in zip(values, g.reference, strict=True)
    ]
    inner = [f"{', '.join(names)}, = {', '.join(texts)}{',' * (n == 1)}"]
    turning = [k for k in range(n) if not g.slide[k]]
    if turning:
        inside = " and ".join(f"{-math.pi!r} < q{k} <= {math.pi!r}" for k in turning)
        inner.append(f"if not ({inside}):")
        for k in turning:
            inner += [f"    {line}" for line in py_wrap(f"q{k}")]
    shifts, bounds = [], []
    for k in range(n):
        q, lo, hi = f"q{k}", g.lower[k], g.upper[k]
        if g.slide[k]:
            if math.isfinite(lo):
                bounds.append(f"{q} >= {lo - _SLACK!r}")
            if math.isfinite(hi):
                bounds.append(f"{q} <= {hi + _SLACK!r}")
            continue
        if lo - _SLACK <= -math.pi and hi + _SLACK >= math.pi:
            continue  # every wrapped angle is inside
        if math.isfinite(hi):
            shifts += [
                f"if {q} > {hi + _SLACK!r}:",
                f"    {q} -= _TWO_PI * _ceil(({q} - {hi!r} - {_SLACK!r}) / _TWO_PI)",
            ]
        if math.isfinite(lo):
            shifts += [
                f"if {q} < {lo - _SLACK!r}:",
                f"    {q} += _TWO_PI * _ceil(({lo!r} - {_SLACK!r} - {q}) / _TWO_PI)",
            ]
        if math.isfinite(hi):
            bounds.append(f"{q} <= {hi + _SLACK!r}")
    if shifts:
        inner += ["if limits:", *(f"    {line}" for line in shifts)]
    gap = (-_DUPLICATE, _DUPLICATE)
    same = " and ".join(f"{gap[0]!r} <= q{k} - o[{k}] <= {gap[1]!r}" for k in range(n))
    append = [
        "for o in found:",
        f"    if {same}:",
        "        break",
        "else:",
        f"    found.append(({', '.join(names)},))",
    ]
    if distinct:
        append = [f"found.append(({', '.join(names)},))"]
    if bounds:
        inner += [f"if not limits or ({' and '.join(bounds)}):", *(f"    {a}" for a in append)]
    else:
        inner += append
    return inner


def py_wrap(q: str) -> list[str]:
    """``q`` put into (-pi, pi] as km_wrap (``emit/runtime/ik.c``) puts it: as
    remainder(q, 2 pi) would, -pi as pi (x of (-pi, pi] is kept, x -+ 2 pi is exact for
    pi < |x| < 9)."""
    return [
        f"if not -_PI < {q} <= _PI:",
        f"    if _PI < {q} < 9.0:",
        f"        {q} -= _TWO_PI",
        f"    elif -9.0 < {q} <= -_PI:",
        f"        {q} += _TWO_PI",
        "    else:",
        f"        {q} = _remainder({q}, _TWO_PI)",
        f"    if {q} <= -_PI:",
        f"        {q} = _PI",
    ]


def _py_within(residuals, _atom) -> str:
    return " and ".join(f"{-_TOL!r} <= {_atom(r)} <= {_TOL!r}" for r in residuals)


def _c_within(residuals) -> str:
    return " && ".join(f"fabs({_atom(r)}) <= KM_IK_TOL" for r in residuals)


# -- C -----------------------------------------------------------------------------------------


def c_solver(program: IkProgram) -> str:
    """``static int km_ik_solve(...)`` of ``program`` (after the runtime's text)."""
    used = _used(program.body, set())
    inputs = [
        f"{name} = T[{4 * i + j}]"
        for i, row in enumerate(program.rows)
        for j, name in enumerate(row)
        if name in used
    ]
    inputs += [f"{name} = T[{12 + k}]" for k, name in enumerate(program.pivot) if name in used]
    inputs += [f"{name} = hint[{k}]" for k, name in enumerate(program.hints) if name in used]
    # (hint has KM_IK_N entries: a program reads only its solved joints' hints)
    lines = [
        "static int km_ik_solve(const double *T, const double *hint, int limits, "
        "double (*out)[KM_IK_N]) {",
        *(f"    const double {item};" for item in inputs),
        "    (void)hint;",
        "    (void)limits;",
        "    (void)KM_IK_LO, (void)KM_IK_HI, (void)KM_IK_SLIDE; /* folded into each candidate */",
        "    int count = 0;",
    ]
    lines += _c_block(program.body, used, 1, program.geometry)
    lines += ["    return count;", "}"]
    return "\n".join(lines)


def _c_block(body, used: set[str], depth: int, g: IkGeometry) -> list[str]:
    pad = "    " * depth
    out: list[str] = []
    for s in body:
        if isinstance(s, Let):
            out.append(f"{pad}const double {s.name} = {_expr(s, {})};")
        elif isinstance(s, Store):
            args = ", ".join([*(_atom(a) for a in s.args), f"{s.name}r"])
            out += [
                f"{pad}double {s.name}r[2][{s.size}];",
                f"{pad}const int {s.name}n = km_{s.helper}({args});",
            ]
        elif isinstance(s, Roots) and s.helper == "stored":
            store, first = _atom(s.args[0]), s.names[0]
            out.append(f"{pad}for (int {first}i = 0; {first}i < {store}n; {first}i++) {{")
            take = [f"{n} = {store}r[{first}i][{j}]" for j, n in enumerate(s.names) if n in used]
            if take:
                out.append(f"{pad}    const double {', '.join(take)};")
            out += _c_block(s.body, used, depth + 1, g)
            out.append(f"{pad}}}")
        elif isinstance(s, Roots):
            size = _ROOT_SIZES[s.helper]
            first = s.names[0]
            args = ", ".join([*(_atom(a) for a in s.args), f"{first}r"])
            out += [
                f"{pad}{{",
                f"{pad}    double {first}r[2][{size}];",
                f"{pad}    const int {first}n = km_{s.helper}({args});",
                f"{pad}    for (int {first}i = 0; {first}i < {first}n; {first}i++) {{",
            ]
            take = [f"{n} = {first}r[{first}i][{j}]" for j, n in enumerate(s.names) if n in used]
            if take:
                out.append(f"{pad}        const double {', '.join(take)};")
            out += _c_block(s.body, used, depth + 2, g)
            out += [f"{pad}    }}", f"{pad}}}"]
        elif isinstance(s, Angle):
            out += _c_angle(s, used, pad)
        elif isinstance(s, Guard):
            out.append(f"{pad}if ({_c_within(s.residuals)}) {{")
            out += _c_block(s.body, used, depth + 1, g)
            out.append(f"{pad}}}")
        elif isinstance(s, When):
            out.append(f"{pad}if ({_atom(s.cond)} != 0.0) {{")
            out += _c_block(s.body, used, depth + 1, g)
            out.append(f"{pad}}}")
        else:
            out.append(f"{pad}if ({_c_within(s.residuals)}) {{")
            out += [f"{pad}    {line}" for line in _c_accept(s.values, g, s.distinct)]
            if s.twin:
                out.append(f"{pad}    if ({_atom(s.pair)} != 0.0) {{")
                out += [f"{pad}        {line}" for line in _c_accept(s.twin, g, s.distinct)]
                out.append(f"{pad}    }}")
            out.append(f"{pad}}}")
    return out


def _c_accept(values, g: IkGeometry, distinct: bool) -> list[str]:
    """``_py_accept`` in C, operation for operation (``km_wrap`` for the printed wrap, the
    limits folded in), and ``km_ik_put`` (the duplicate test unless ``distinct``)."""
    n = len(values)
    q = [
        f"{_atom(v)} + {ref!r}" if ref else _atom(v)
        for v, ref in zip(values, g.reference, strict=True)
    ]
    q = [v if g.slide[k] else f"km_wrap({v})" for k, v in enumerate(q)]
    lines = [f"double kq[KM_IK_N] = {{{', '.join(q)}}};"]
    shifts, bounds = [], []
    for k in range(n):
        v, lo, hi = f"kq[{k}]", g.lower[k], g.upper[k]
        if g.slide[k]:
            if math.isfinite(lo):
                bounds.append(f"{v} >= {lo - _SLACK!r}")
            if math.isfinite(hi):
                bounds.append(f"{v} <= {hi + _SLACK!r}")
            continue
        if lo - _SLACK <= -math.pi and hi + _SLACK >= math.pi:
            continue  # every wrapped angle is inside
        if math.isfinite(hi):
            shifts.append(
                f"if ({v} > {hi + _SLACK!r}) {v} -= KM_IK_TWO_PI * ceil(({v} - {hi!r} - "
                f"{_SLACK!r}) / KM_IK_TWO_PI);"
            )
        if math.isfinite(lo):
            shifts.append(
                f"if ({v} < {lo - _SLACK!r}) {v} += KM_IK_TWO_PI * ceil(({lo!r} - {_SLACK!r} - "
                f"{v}) / KM_IK_TWO_PI);"
            )
        if math.isfinite(hi):
            bounds.append(f"{v} <= {hi + _SLACK!r}")
    if shifts:
        lines += ["if (limits) {", *(f"    {line}" for line in shifts), "}"]
    put = f"count = km_ik_put(kq, out, count, {int(distinct)});"
    if bounds:
        return [*lines, f"if (!limits || ({' && '.join(bounds)})) {put}"]
    return [*lines, put]


def _c_angle(s: Angle, used: set[str], pad: str) -> list[str]:
    t, c, sn = s.names
    y, x, free = _atom(s.y), _atom(s.x), _atom(s.free)
    names = [n for n in s.names if n in used]
    found = [f"{t} = atan2({y}, {x});"] if t in used else []
    family = [f"{t} = {free};"] if t in used else []
    if c in used or sn in used:
        if c in used and sn in used:  # one division for both (as in Python)
            found.append(f"const double {t}n = 1.0 / sqrt({t}q);")
            found += [f"{c} = {x} * {t}n;", f"{sn} = {y} * {t}n;"]
        else:
            found.append(f"const double {t}n = sqrt({t}q);")
            found += [f"{n} = {v} / {t}n;" for n, v in ((c, x), (sn, y)) if n in used]
        if isinstance(s.free, Num):
            cs = ((c, math.cos(s.free.value)), (sn, math.sin(s.free.value)))
            family += [f"{n} = {v!r};" for n, v in cs if n in used]
        else:
            family += [f"{n} = {f}({free});" for n, f in ((c, "cos"), (sn, "sin")) if n in used]
    return [
        f"{pad}double {', '.join(names)};",
        f"{pad}const double {t}q = {x} * {x} + {y} * {y};",
        f"{pad}if ({t}q > {_FAMILY!r}) {{",
        *(f"{pad}    {line}" for line in found),
        f"{pad}}} else {{",
        *(f"{pad}    {line}" for line in family),
        f"{pad}}}",
    ]
