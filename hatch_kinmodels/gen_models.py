"""robotblockset ``gen_models`` compatible API (the code lives in ``hatch_kinmodels.seed``).

Names, parameters and defaults are the seed's, so its users can switch by changing an
import: ``from hatch_kinmodels import gen_models``.
"""

from __future__ import annotations

from .seed import *  # noqa: F403
from .seed import __all__  # noqa: F401
