"""Runtime helpers of seed-style files holding several models (pasted below the mark).

A seed file's functions have different joint counts, so they pass the count instead
of reading a module's ``NJ``; ``kinmodel_dh_<n>dof`` reads its DH table at run time.
"""

import numpy as _np

# -- pasted into generated modules below this line --


def _dh_row(DH, key, n):
    """Column ``key`` of a DH table as n floats ('theta' defaults to zeros)."""
    if key == "theta" and DH.get("theta") is None:
        return [0.0] * n
    row = _np.asarray(DH[key], dtype=float).reshape(-1)
    if row.shape != (n,):
        raise ValueError(f"DH[{key!r}] must have {n} values, got {row.shape[0]}")
    return row.tolist()


def _seed_vector(q, n):
    """``q`` as a float array of shape (n,); ValueError naming the expected shape."""
    a = _np.asarray(q, dtype=float)
    if a.shape != (n,):
        raise ValueError(f"q must have shape ({n},), got shape {a.shape}")
    return a
