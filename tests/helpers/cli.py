"""The command line run in this process: ``hatch_kinmodels.cli.main(argv)``.

The ``run_cli`` fixture (``tests/conftest.py``) calls ``main`` with a working folder and
environment of the test's choosing and returns a :class:`CliResult`: the exit status and
what was printed on stdout and stderr, as a subprocess would see them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True)
class CliResult:
    """The exit status and the output of one command."""

    status: int
    stdout: str
    stderr: str

    @property
    def lines(self) -> list[str]:
        """stdout then stderr, line by line."""
        return (self.stdout + self.stderr).splitlines()

    def error_line(self, status: int = 1) -> str:
        """The one ``error:`` line of a failed run, after checking the status and that
        no traceback was printed."""
        assert self.status == status, (self.status, self.stdout, self.stderr)
        assert "Traceback" not in self.stderr
        errors = [line for line in self.stderr.splitlines() if line.startswith("error:")]
        assert len(errors) == 1, self.stderr
        return errors[0]


RunCli = Callable[..., CliResult]
"""The type of the ``run_cli`` fixture: ``run_cli(*argv, cwd=None, env=None)``."""
