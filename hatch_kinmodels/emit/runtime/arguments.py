"""Argument checks of every generated module (pasted below the mark).

The fast path of a model function (``type(q) is _np.ndarray and q.shape == (NQ,)``)
is written into the function itself; these run for everything else: lists, integers,
batches and wrong shapes, which get one ``ValueError`` naming the argument and the
expected shape. Several per-configuration arguments (``q``, ``qd``, ``qdd``) must
all be one configuration or all a batch of the same N.
"""

import numpy as _np

NQ = NV = 1  # each generated module defines its own NQ and NV (not pasted)

# -- pasted into generated modules below this line --


def _vector(q):
    """``q`` as a float array of shape (NQ,); ValueError naming the expected shape."""
    a = _np.asarray(q, dtype=float)
    if a.shape != (NQ,):
        raise ValueError(f"q must have shape ({NQ},), got shape {a.shape}")
    return a


def _array(q, name="q", size=None):
    """``q`` as a float array of shape (size,) or (N, size) (default NQ); ValueError
    otherwise."""
    size = NQ if size is None else size
    a = _np.asarray(q, dtype=float)
    if a.shape != (size,) and (a.ndim != 2 or a.shape[1] != size):
        raise ValueError(f"{name} must have shape ({size},) or (N, {size}), got shape {a.shape}")
    return a


def _arrays(names, *values):
    """The arguments ``names`` as float arrays, all one configuration or all a batch of one
    N: the configuration (NQ numbers) first, then velocities, accelerations or torques
    (NV numbers each)."""
    arrays = [
        _array(value, name, NQ if k == 0 else NV)
        for k, (name, value) in enumerate(zip(names, values, strict=True))
    ]
    for name, a in zip(names[1:], arrays[1:], strict=True):
        if a.shape[:-1] != arrays[0].shape[:-1]:
            same = "the same shape" if NQ == NV else "the same number of configurations"
            raise ValueError(
                f"{names[0]} and {name} must have {same}, got {arrays[0].shape} and {a.shape}"
            )
    return arrays
