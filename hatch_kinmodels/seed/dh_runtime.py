"""The derivation of ``kinmodel_dh_<n>dof``: an n-joint revolute arm whose DH table is given
at run time (the seed's ``gen_kinmodel_dh_all``)."""

from __future__ import annotations

from ..derive import Derivation
from ..derive.symbols import Bindings, symbols

__all__ = ["derive_dh_runtime"]


def derive_dh_runtime(n: int) -> Derivation:
    """Pose and Jacobian of an n-joint revolute standard-DH arm with the table as symbols.

    Symbols ``a<i>``, ``al<i>`` (alpha), ``d<i>``, ``th<i>`` (theta) are run-time inputs;
    ``T_i = Rz(q_i + th_i) Tz(d_i) Tx(a_i) Rx(al_i)``; the tip is frame n.
    """
    import sympy as sp

    q, load, com = symbols(n)
    sym = lambda name: sp.Symbol(name)  # noqa: E731
    b = Bindings()
    T = sp.eye(4)
    axes = []
    for i in range(n):
        a, d, th, al = sym(f"a{i}"), sym(f"d{i}"), sym(f"th{i}"), sym(f"al{i}")
        c = b.bind(f"c{i}", sp.cos(q[i] + th))
        s = b.bind(f"s{i}", sp.sin(q[i] + th))
        ca = b.bind(f"ca{i}", sp.cos(al))
        sa = b.bind(f"sa{i}", sp.sin(al))
        A = sp.Matrix(
            [[c, -s * ca, s * sa, a * c], [s, c * ca, -c * sa, a * s], [0, sa, ca, d], [0, 0, 0, 1]]
        )
        axes.append((T[:3, 2], T[:3, 3]))
        T = T * A
        T = sp.Matrix(4, 4, [b.let(e) if k < 12 else e for k, e in enumerate(T)])
    p_tip = T[:3, 3]
    columns = []
    for z, o in axes:
        r = [b.let(p_tip[k] - o[k]) for k in range(3)]
        columns.append(
            [z[1] * r[2] - z[2] * r[1], z[2] * r[0] - z[0] * r[2], z[0] * r[1] - z[1] * r[0], *z]
        )
    J = sp.Matrix(6, n, lambda i, j: columns[j][i])
    return Derivation(
        variables=tuple(f"joint{i + 1}" for i in range(n)),
        q=q,
        load=load,
        com=com,
        assignments=tuple(b.assignments),
        pose=T,
        jacobian=J,
        gravity=None,
    )
