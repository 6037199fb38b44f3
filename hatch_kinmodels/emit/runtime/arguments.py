"""Argument checks of every generated module (pasted below the mark).

The fast path of a model function (``type(q) is _np.ndarray and q.shape == (NJ,)``)
is written into the function itself; these run for everything else: lists, integers,
batches and wrong shapes, which get one ``ValueError`` naming the argument and the
expected shape. Several per-configuration arguments (``q``, ``qd``, ``qdd``) must
all be one configuration or all a batch of the same N.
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


def _array(q, name="q"):
    """``q`` as a float array of shape (NJ,) or (N, NJ); ValueError otherwise."""
    a = _np.asarray(q, dtype=float)
    if a.shape != (NJ,) and (a.ndim != 2 or a.shape[1] != NJ):
        raise ValueError(f"{name} must have shape ({NJ},) or (N, {NJ}), got shape {a.shape}")
    return a


def _arrays(names, *values):
    """The arguments ``names`` as float arrays of one shape, (NJ,) or (N, NJ)."""
    arrays = [_array(value, name) for name, value in zip(names, values, strict=True)]
    for name, a in zip(names[1:], arrays[1:], strict=True):
        if a.shape != arrays[0].shape:
            raise ValueError(
                f"{names[0]} and {name} must have the same shape, got {arrays[0].shape} "
                f"and {a.shape}"
            )
    return arrays
