"""What goes wrong on the command line, and its exit status.

0 on success; 2 for a refused argument, option, input file, checkpoint or parameter (:class:`UsageError`,
raised anywhere in a subcommand), an FMU's refusal of the run or ``FOSUSP_FMU`` naming something else than
the suspension FMU, or an output that cannot be written (a file, a folder, the standard output): one line
``fosusp: error: ...``, no traceback; 130 after Ctrl-C and 143 after SIGTERM (one line saying what was
kept); 1 for an unexpected error, a bug (one line; ``fosusp --debug`` shows the traceback).
"""
from __future__ import annotations

import argparse
import os
import signal
import sys
import traceback
from pathlib import Path
from typing import Callable, Optional

from ..files.reading import load_json, read_text
from ..fmi.fmu_choice import FmuChoiceError
from ..fmi.interrupts import GUARD, Interrupted


class UsageError(Exception):
    """A bad argument or input file; reported as ``fosusp: error: ...`` with exit status 2."""


class StdoutError(Exception):
    """The standard output could not be written (a full disk, ``/dev/full``); exit status 2."""

    def __init__(self, error: OSError):
        super().__init__(error.strerror or str(error))


def exit_status(parse: Callable[[], argparse.Namespace]) -> int:
    """Parse the arguments with ``parse``, run the subcommand they name (``args.func``) and return the exit
    status, every failure reported in one line as the module docstring says.

    The signal guard is installed first, so a Ctrl-C during the parse or the slow imports is handled too.
    """
    GUARD.install()
    args = None
    try:
        try:
            try:
                args = parse()
            except SystemExit:  # --help, --version or a refused argument: printed, and it must have reached stdout
                failed = _flush_stdout()
                if failed is not None:
                    return failed
                raise
            except BrokenPipeError:  # --help or --version into a closed pipe
                return _closed_stdout()
            except OSError as exc:  # --help or --version into a full disk
                return _stdout_failed(exc.strerror or str(exc))
            try:
                status = args.func(args)
            except (UsageError, FmuChoiceError) as exc:
                return _error(str(exc))
            except _fmu_errors() as exc:
                return _error(f"the FMU refused the run: {exc.reason}")   # the run named in the command's words
            except BrokenPipeError:
                return _closed_stdout()
            except StdoutError as exc:
                return _stdout_failed(str(exc))
            except OSError as exc:  # a file or folder the command could not write or read
                where = f" {exc.filename}" if exc.filename is not None else ""
                return _error(f"cannot use{where}: {exc.strerror or exc}")
            GUARD.check()  # an interrupt Python swallowed (raised inside a finaliser, say) still counts
            failed = _flush_stdout()
            return status if failed is None else failed
        except Exception as exc:
            if not GUARD.requested:
                raise
            raise Interrupted(GUARD.time, GUARD.signum) from exc  # a failure the signal itself caused
    except KeyboardInterrupt as exc:
        sys.stderr.write("\n" + _interrupted_message(args, exc) + "\n")
        return 128 + getattr(exc, "signum", signal.SIGINT)
    except Exception as exc:  # a bug: one line, the traceback on request
        debug = getattr(args, "debug", False)
        if debug:
            traceback.print_exc()
        sys.stderr.write(f"fosusp: internal error (a bug, please report it): {type(exc).__name__}: {exc}"
                         + ("" if debug else "; run with 'fosusp --debug ...' for the traceback") + "\n")
        return 1
    finally:
        GUARD.uninstall()


def _interrupted_message(args, exc: KeyboardInterrupt) -> str:
    """The one line printed after Ctrl-C or SIGTERM: which run stopped, where, and what was kept."""
    signum = getattr(exc, "signum", signal.SIGINT)
    how = "interrupted" if signum == signal.SIGINT else f"terminated ({signal.Signals(signum).name})"
    run = f" in the {exc.run} run" if getattr(exc, "run", None) else ""
    where = f" at t = {exc.time:.4g} s" if getattr(exc, "time", None) is not None else ""
    kept = "nothing written"
    checkpoint = getattr(args, "checkpoint", None)
    if checkpoint is not None and Path(checkpoint).is_file():
        from ..design.optimisation import CHECKPOINT_LIMIT  # imported already by a run that has a checkpoint

        try:
            state = load_json(read_text(checkpoint, CHECKPOINT_LIMIT, "a checkpoint"), checkpoint)
            finished = f"{int(state['generations'])} finished generation(s)"
        except (OSError, ValueError, KeyError, TypeError):
            finished = "what it held before"
        kept = f"no results written; the checkpoint {checkpoint} keeps {finished} (run again to resume)"
    return f"fosusp: {how}{run}{where}; {kept}"


def _error(message: str) -> int:
    sys.stderr.write(f"fosusp: error: {message}\n")
    return 2


def _flush_stdout() -> Optional[int]:
    """None when everything printed reached the standard output, else the exit status of the failure."""
    try:
        sys.stdout.flush()
    except BrokenPipeError:
        return _closed_stdout()
    except OSError as exc:
        return _stdout_failed(exc.strerror or str(exc))
    return None


def _silence_stdout() -> None:
    """Point the standard output at /dev/null: later writes (and the flush at exit) go nowhere instead of
    failing again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass


def _closed_stdout() -> int:
    """A reader that stopped reading (``fosusp params --json | head -1``): say so once, exit 2."""
    _silence_stdout()
    return _error("the output pipe was closed before everything was written (the reader stopped early)")


def _stdout_failed(reason: str) -> int:
    """The standard output refused the text (``fosusp --version > /dev/full``): say so once, exit 2."""
    _silence_stdout()
    return _error(f"cannot write to the standard output: {reason}")


def _fmu_errors() -> tuple:
    """The exception classes of an FMU's refusal, for an ``except`` clause (evaluated when an exception is
    matched): :class:`fosusp_fmu.fmi.session.FmuError` once that slow module (numpy, scipy, fmpy) is imported, none
    before, when no FmuError can have been raised.  So a refused argument is reported at once."""
    runner = sys.modules.get("fosusp_fmu.fmi.session")
    return (runner.FmuError,) if runner is not None else ()
