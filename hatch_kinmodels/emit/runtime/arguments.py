"""Argument checks of every generated module (pasted below the mark).

The fast path of a model function (``type(q) is _np.ndarray and q.shape == (NJ,)``)
is written into the function itself; these run for everything else: lists, integers,
batches and wrong shapes, which get one ``ValueError`` naming the expected shape.
"""

import numpy as _np

NJ = 1  # each generated module defines its own NJ (not pasted)

# -- pasted into generated modules below this line --


def _vector(q):
    """``q`` as a float array of shape (NJ,); ValueError naming the expected shape."""
    a = _np.asarray(q, dtype=float)
    if a.shape != (NJ,):
        raise ValueError(f"q must have shape ({NJ},), got shape {a.shape}")
    return a


def _array(q):
    """``q`` as a float array of shape (NJ,) or (N, NJ); ValueError otherwise."""
    a = _np.asarray(q, dtype=float)
    if a.shape != (NJ,) and (a.ndim != 2 or a.shape[1] != NJ):
        raise ValueError(f"q must have shape ({NJ},) or (N, {NJ}), got shape {a.shape}")
    return a
