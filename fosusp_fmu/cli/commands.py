"""The subcommands of ``fosusp`` in the order its help lists them, and the parser assembled from them.

Each subcommand's module holds its one-line help, its options and its body; ``host-env`` and ``host-run``
are those of :mod:`fosusp_fmu.fmi.host_env`, which a non-Python FMI host needs without this package.
Every module imported here imports only what is fast, so the arguments are parsed (and refused) before
any slow import (numpy, fmpy, pymoo), which happens in the bodies.
"""
from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass
from importlib.metadata import PackageNotFoundError, version
from typing import Callable, List

from ..fmi import host_env
from . import build, demo, optimise, params, reproduce, simulate, sweep


@dataclass(frozen=True)
class Command:
    """One subcommand: its name, one-line help, arguments and what runs it (returns the exit status)."""

    name: str
    help: str
    add_arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], int]


COMMANDS: List[Command] = [
    Command("build", build.HELP, build.add_arguments, build.run),
    Command("params", params.HELP, params.add_arguments, params.run),
    Command("demo", demo.HELP, demo.add_arguments, demo.run),
    Command("simulate", simulate.HELP, simulate.add_arguments, simulate.run),
    Command("sweep", sweep.SWEEP_HELP, sweep.arguments("sweep"), sweep.run),
    Command("compare", sweep.COMPARE_HELP, sweep.arguments("compare"), sweep.run_compare),
    Command("optimise", optimise.HELP, optimise.add_arguments, optimise.run),
    Command("reproduce", reproduce.HELP, reproduce.add_arguments, reproduce.run),
    Command("host-env", host_env.ENV_HELP, host_env.add_env_arguments, host_env.host_env_command),
    Command("host-run", host_env.RUN_HELP, host_env.add_run_arguments, host_env.host_run_command),
]
"""The subcommands, in the order ``fosusp --help`` lists them; append a :class:`Command` to add one."""


def _version() -> str:
    try:
        return version("fosusp")
    except PackageNotFoundError:  # running from a checkout that is not installed
        return "unknown (not installed)"


class Parser(argparse.ArgumentParser):
    """argparse's parser, except that help, usage and version text that cannot be written raises OSError
    (argparse drops the error, so ``fosusp --version > /dev/full`` would exit 0 with the text lost)."""

    def _print_message(self, message, file=None):
        if message:
            (file or sys.stderr).write(message)


def parser() -> argparse.ArgumentParser:
    """The argument parser of ``fosusp`` (its subcommands' parsers are of the same class)."""
    p = Parser(prog="fosusp", description="SA-FOIB suspension FMU and its studies",
                                epilog="exit status: 0 done, 2 refused argument, input or output, 130 interrupted "
                                       "(Ctrl-C), 143 terminated (SIGTERM), 1 a bug (see --debug)")
    p.add_argument("--version", action="version", version=f"fosusp {_version()}")
    p.add_argument("--debug", action="store_true", help="show the traceback of an unexpected error (a bug)")
    sub = p.add_subparsers(dest="command", required=True, metavar="command")
    for command in COMMANDS:
        s = sub.add_parser(command.name, help=command.help, description=command.help)
        command.add_arguments(s)
        s.set_defaults(func=command.run)
    return p
