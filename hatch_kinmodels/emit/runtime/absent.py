"""A module's ``__getattr__`` (PEP 562) for the functions a kind it holds no longer gives.

The module defines ``_ABSENT`` (function name -> message) above the pasted text; asking
for one of those names raises AttributeError with its message (how to build the module
with it), any other unknown name the usual AttributeError.
"""

_ABSENT: dict[str, str] = {}  # defined by the generated module

# -- pasted into generated modules below this line --


def __getattr__(name):
    """Explain a function this module was built without (``_ABSENT``)."""
    message = _ABSENT.get(name)
    if message is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    raise AttributeError(f"module {__name__!r} has no {name!r}: {message}")
