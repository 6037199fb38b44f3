"""The payload argument of gravity functions (pasted below the mark)."""

import numpy as _np

# -- pasted into generated modules below this line --


def _com3(com):
    """A payload centre of mass as 3 numbers; ValueError otherwise."""
    if type(com) is tuple and len(com) == 3:
        return com
    c = _np.asarray(com, dtype=float)
    if c.shape != (3,):
        raise ValueError(f"com must have shape (3,), got shape {c.shape}")
    return c.tolist()
