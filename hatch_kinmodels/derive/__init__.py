"""Derivation: a ModelRequest becomes sympy expressions bound to locals.

``chain`` folds the chain into steps, ``kinematics`` and ``gravity`` derive the
quantities, ``passes`` prune, specialise and inline bindings; ``derive`` runs them
for one request. Nothing here knows a target language or a file format.
"""

from .derivation import Derivation, derive, derive_gravity, derive_kinematics
from .request import ModelRequest

__all__ = ["Derivation", "ModelRequest", "derive", "derive_gravity", "derive_kinematics"]
