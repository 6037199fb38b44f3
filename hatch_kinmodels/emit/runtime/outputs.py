"""The check of ``out=`` of every generated model function (pasted below the mark).

``out`` is NumPy's convention: one array for a function of one output, a tuple of
arrays (in the order of the returned tuple) for several; each of exactly the output's
shape (with the batch axis N first for a batch), dtype float64 in native byte order,
C-contiguous, aligned and writeable, sharing no memory with another output, nor (a
batch, whose rows are read while others are written, maybe by other threads) with an
input: one configuration reads its inputs before it writes. The function writes the
result into them and returns ``out`` itself. Anything else is one ``ValueError`` naming
the argument and what was expected. The compiled backend accepts exactly these arrays
without calling this function (the same rules in C, ``extension.c``'s ``km_out``) and
calls it for everything else, so its errors are these.
"""

import numpy as _np

_F8 = _np.dtype(_np.float64)  # each generated module defines its own (not pasted)

# -- pasted into generated modules below this line --


def _outs(out, shapes, names, inputs, n=-1):
    """Check ``out`` for outputs ``names`` of ``shapes`` (``(n, *shape)`` when ``n >= 0``,
    a batch, which must not overlap its ``inputs`` either). ValueError otherwise."""
    several = len(shapes) > 1
    if not several:
        arrays = (out,)
    elif type(out) is not tuple or len(out) != len(shapes):
        got = f"a tuple of {len(out)}" if type(out) is tuple else type(out).__name__
        raise ValueError(
            f"out must be a tuple of {len(shapes)} arrays ({', '.join(names)}), got {got}"
        )
    else:
        arrays = out
    for i, (a, shape) in enumerate(zip(arrays, shapes, strict=True)):
        shape = shape if n < 0 else (n, *shape)
        if not isinstance(a, _np.ndarray):
            got = type(a).__name__
            raise ValueError(
                f"{_label(names, i, several)} must be a numpy array of shape {shape}, got {got}"
            )
        if a.shape != shape:
            raise ValueError(
                f"{_label(names, i, several)} must have shape {shape}, got shape {a.shape}"
            )
        if a.dtype != _F8:
            want = "dtype float64 (native byte order)"
            raise ValueError(f"{_label(names, i, several)} must have {want}, got {a.dtype}")
        flags = a.flags
        if not (flags.c_contiguous and flags.aligned):
            raise ValueError(f"{_label(names, i, several)} must be C-contiguous and aligned")
        if not flags.writeable:
            raise ValueError(f"{_label(names, i, several)} must be writeable")
    for i, a in enumerate(arrays):
        for j in range(i + 1, len(arrays)):
            if _np.may_share_memory(a, arrays[j]):
                label = _label(names, j, several)
                raise ValueError(f"{_label(names, i, several)} and {label} must not share memory")
        for x in inputs if n >= 0 else ():
            if _np.may_share_memory(a, x):
                raise ValueError(f"{_label(names, i, several)} must not share memory with an input")


def _fits(out, shapes):
    """Whether one configuration's ``out`` is plainly right (exact ndarrays of the
    shapes, the float64 dtype object itself, C-contiguous, aligned, writeable, no two
    sharing memory): the control loop's case, checked in a fraction of the full check's
    time. Distinct arrays that each own their memory cannot overlap, so only others
    are compared. False sends the caller to the full check, which accepts or names the
    problem."""
    arrays = (out,) if len(shapes) == 1 else out
    if type(arrays) is not tuple or len(arrays) != len(shapes):
        return False
    array, owners = _np.ndarray, 0
    for k, a in enumerate(arrays):  # (zip's strict= alone costs more than this loop)
        if type(a) is not array or a.shape != shapes[k] or a.dtype is not _F8:
            return False
        flags = a.flags
        if not flags.carray:
            return False
        owners += flags.owndata
    for i in range(1, len(arrays)):
        for j in range(i):
            a, b = arrays[i], arrays[j]
            if a is b or (owners < len(arrays) and _np.may_share_memory(a, b)):
                return False
    return True


def _label(names, i, several):
    """How an error names output ``i``: ``out (M)`` alone, ``out[1] (J)`` in a tuple."""
    return f"out[{i}] ({names[i]})" if several else f"out ({names[i]})"
