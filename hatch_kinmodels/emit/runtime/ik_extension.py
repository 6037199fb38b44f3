"""``ik`` of a ``backend = "c"`` module: the compiled solver, called as the wrapper calls
every compiled function (pasted below the mark).

The extension's ``_ik`` takes T and q_near in the fast form (C-contiguous native float64
arrays) and returns None for anything else; they are then converted and passed again,
strictly, so that a wrong shape or value raises the same ValueError as the Python solver.
"""

import numpy as _np

_c = None  # the loaded extension, defined by the generated module

# -- pasted into generated modules below this line --


def _ik_c(T, q_near, limits):
    out = _c._ik(T, q_near, limits, False)
    if out is None:
        T = _np.ascontiguousarray(T, dtype=float)
        near = None if q_near is None else _np.ascontiguousarray(q_near, dtype=float)
        out = _c._ik(T, near, limits, True)
    return out
