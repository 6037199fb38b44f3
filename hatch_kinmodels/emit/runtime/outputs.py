"""The check of ``out=`` of every generated model function (pasted below the mark).

``out`` is NumPy's convention: one array for a function of one output, a tuple of
arrays (in the order of the returned tuple) for several; each of exactly the output's
shape (with the batch axis N first for a batch), dtype float64 in native byte order,
C-contiguous, aligned and writeable, sharing no memory with another output or with an
input. The function writes the result into them and returns ``out`` itself. Anything
else is one ``ValueError`` naming the argument and what was expected. The compiled
backend accepts exactly these arrays without calling this function (the same rules in
C, ``extension.c``'s ``km_out``) and calls it for everything else, so its errors are
these.
"""

import numpy as _np

_F8 = _np.dtype(_np.float64)  # each generated module defines its own (not pasted)

# -- pasted into generated modules below this line --


def _outs(out, shapes, names, inputs, n=-1):
    """Check ``out`` for outputs ``names`` of ``shapes`` (``(n, *shape)`` when ``n >= 0``,
    a batch); ``inputs`` are the arrays it must not overlap. ValueError otherwise."""
    if len(shapes) == 1:
        arrays, labels = (out,), (f"out ({names[0]})",)
    elif type(out) is not tuple or len(out) != len(shapes):
        got = f"a tuple of {len(out)}" if type(out) is tuple else type(out).__name__
        raise ValueError(
            f"out must be a tuple of {len(shapes)} arrays ({', '.join(names)}), got {got}"
        )
    else:
        arrays = out
        labels = tuple(f"out[{i}] ({name})" for i, name in enumerate(names))
    for a, label, shape in zip(arrays, labels, shapes, strict=True):
        shape = shape if n < 0 else (n, *shape)
        if not isinstance(a, _np.ndarray):
            raise ValueError(
                f"{label} must be a numpy array of shape {shape}, got {type(a).__name__}"
            )
        if a.shape != shape:
            raise ValueError(f"{label} must have shape {shape}, got shape {a.shape}")
        if a.dtype != _F8:
            raise ValueError(f"{label} must have dtype float64 (native byte order), got {a.dtype}")
        flags = a.flags
        if not (flags.c_contiguous and flags.aligned):
            raise ValueError(f"{label} must be C-contiguous and aligned")
        if not flags.writeable:
            raise ValueError(f"{label} must be writeable")
    spans = [_span(a) for a in arrays]
    for i, (low, high) in enumerate(spans):
        for (b_low, b_high), label in zip(spans[i + 1 :], labels[i + 1 :], strict=True):
            if low < b_high and b_low < high:
                raise ValueError(f"{labels[i]} and {label} must not share memory")
        for x in inputs:
            x_low, x_high = _span(x)
            if low < x_high and x_low < high:
                raise ValueError(f"{labels[i]} must not share memory with an input")


def _span(a):
    """The bytes [low, high) an array's elements lie in (none: an empty span)."""
    low = high = a.__array_interface__["data"][0]
    for n, stride in zip(a.shape, a.strides, strict=True):
        if n == 0:
            return low, low
        if stride < 0:
            low += (n - 1) * stride
        else:
            high += (n - 1) * stride
    return low, high + a.itemsize
