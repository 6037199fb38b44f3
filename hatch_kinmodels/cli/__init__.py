"""The command line, ``hatch-kinmodels`` (or ``python -m hatch_kinmodels``).

A second door onto the rooms the build hook uses: ``commands`` parses the command line
and runs ``show``/``tree``/``generate``, ``check`` checks a whole project, ``output``
prints what a user sees.
"""

from .commands import main

__all__ = ["main"]
