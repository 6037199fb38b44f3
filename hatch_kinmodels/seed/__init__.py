"""Seed compatibility: robotblockset's ``gen_models`` API over this package.

``inspect`` holds the inspection and sympy helpers, ``generate`` the generators that
write seed-style files, ``printer`` how those files are printed (marked sections),
``dh_runtime`` the derivation of ``kinmodel_dh_<n>dof``, ``runtime`` the helpers
pasted into the files. The public import path is ``hatch_kinmodels.gen_models``.
Names, parameters and defaults are the seed's, so its users switch by changing an
import.
"""

from .generate import *  # noqa: F403
from .generate import __all__ as _generate_all
from .inspect import *  # noqa: F403
from .inspect import __all__ as _inspect_all

__all__ = sorted([*_inspect_all, *_generate_all])
