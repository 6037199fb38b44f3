"""Errors and warnings that reach users as one clear line.

Every message names the file (or the config key) first, then the problem, then what
would be right, so the command line and the build hook can print ``str(error)`` as is.
"""

from __future__ import annotations

DEBUG_ENV = "HATCH_KINMODELS_DEBUG"
"""Set (to anything) to get the traceback of an unexpected error instead of its one line,
from the build hook and the command line alike."""


class KinModelsError(Exception):
    """A problem with the user's input; ``str()`` is the one line to show."""


class DescriptionError(KinModelsError):
    """A URDF, MJCF or DH description that cannot be modelled."""


class SpecError(KinModelsError):
    """A spec file or hook configuration that is invalid."""


class KinModelsWarning(UserWarning):
    """Something that does not stop a model, said once (a non-unit axis, a massless link)."""
