"""Refusing options that do not apply: a refused argument is a :class:`~.errors.UsageError` naming the
options given and why they do not apply (exit status 2, one line).

The rules of one subcommand's options call :func:`refuse_options` with their reason (a road kind's options
given for another kind, the engine options of ``optimise``); the rules of the suspension parameters are
here: a parameter the command chooses itself, and a valve parameter with passive control.
"""
from __future__ import annotations

from dataclasses import fields
from typing import Any, Dict, Sequence

from ..suspension import Suspension
from .errors import UsageError
from .values import flag

PASSIVE_UNUSED = ("lambda_min", "valve_time_constant")
"""Parameters of the valve, which a passive suspension (inertance fixed at b_max) does not have."""


def do_not_apply(given: Sequence[str]) -> str:
    """The verb for the options ``given``: one "does not apply", several "do not apply"."""
    return "does not apply" if len(given) == 1 else "do not apply"


def refuse_options(args, names: Sequence[str], reason: str) -> None:
    """Exit 2 if any option in ``names`` was given (its value is not None): it does not apply."""
    given = [flag(name) for name in names if getattr(args, name, None) is not None]
    if given:
        raise UsageError(f"{', '.join(given)} {do_not_apply(given)} {reason}")


def refuse_chosen(args, values: Dict[str, Any], chosen: Sequence[str]) -> None:
    """Exit 2 if a parameter the command chooses itself is given, by flag or in --params (``values``)."""
    given = [f"{flag(name)} (or {name} in --params)" for name in chosen
             if name in values or getattr(args, name, None) is not None]
    if given:
        raise UsageError(f"{', '.join(given)} {do_not_apply(given)} to {args.command}: it chooses "
                         f"{', '.join(chosen)} itself")


def refuse_valve_options(args, values: Dict[str, Any]) -> None:
    """Exit 2 if a valve parameter is given with passive control: by flag, or in --params at another
    value than its default (a full template at the defaults stays usable)."""
    defaults = {f.name: f.default for f in fields(Suspension)}
    given = [flag(name) for name in PASSIVE_UNUSED if getattr(args, name, None) is not None]
    given += [f"{name} = {values[name]!r} in --params" for name in PASSIVE_UNUSED
              if getattr(args, name, None) is None and name in values and values[name] != defaults[name]]
    if given:
        raise UsageError(f"{', '.join(given)} {do_not_apply(given)} to --control passive (the inertance is fixed at "
                         f"b_max = lambda_max m1: there is no valve)")
