"""The ``optgesture`` command line: each verb's module registers it on the typer app.

Exit codes: 0 success; 1 the solve failed or the trajectory failed verification; 2 bad input
(the message names the file and the YAML key).

Starting the command line loads typer and rich only: each verb imports the modules it runs on
(CasADi, Pinocchio, Coal, trimesh, matplotlib) when it runs, so ``--help``, ``schema`` and
``info`` start in a fraction of the time a solve's imports take
(``benchmarks/cli_startup.py``).
"""

from __future__ import annotations

import signal
from typing import Annotated

import typer

from optgesture.cli import common
from optgesture.cli.common import EXIT_BAD_INPUT, app
from optgesture.errors import SpecError
from optgesture.version import __version__

__all__ = ["app", "main"]


def version_callback(value: bool) -> None:
    """Print the version and exit."""
    if value:
        common.out.print(f"optgesture {__version__}")
        raise typer.Exit()


@app.callback()
def _main(
    version: Annotated[
        bool, typer.Option("--version", callback=version_callback, is_eager=True)
    ] = False,
) -> None:
    """Object-based gestures for robots."""


class Terminated(BaseException):
    """SIGTERM, raised where the program is so that a write in progress removes its temp file.

    Not an ``Exception``: nothing on the way handles it.
    """


def _terminated(signum: int, frame: object) -> None:
    raise Terminated


def main() -> None:
    """Entry point of the ``optgesture`` script.

    SIGTERM ends a command with one line and exit 143 once the writes in progress removed
    their temporary files (``batch`` handles it as Ctrl-C: it stops its workers first).
    """
    signal.signal(signal.SIGTERM, _terminated)
    try:
        app()
    except Terminated:
        common.err.print("interrupted (SIGTERM): nothing half-written is left", highlight=False)
        raise SystemExit(128 + signal.SIGTERM) from None
    except SpecError as exc:  # pragma: no cover - commands catch their own
        common.err.print(f"error: {exc}")
        raise SystemExit(EXIT_BAD_INPUT) from None


# the verbs register themselves on ``app``, in the order --help lists them
from optgesture.cli import solve as _solve  # noqa: E402, F401, I001
from optgesture.cli import validate as _validate  # noqa: E402, F401
from optgesture.cli import info as _info  # noqa: E402, F401
from optgesture.cli import batch as _batch  # noqa: E402, F401
from optgesture.cli import outputs as _outputs  # noqa: E402, F401
from optgesture.cli import robot as _robot  # noqa: E402, F401
from optgesture.cli import say as _say  # noqa: E402, F401
from optgesture.cli import tune as _tune  # noqa: E402, F401
