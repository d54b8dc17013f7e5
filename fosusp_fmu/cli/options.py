"""The options several subcommands share: the suspension and FMU numerics (and the suspension they
describe), ``--json``, ``--out``/``--force`` and ``--workers``.

Parameters come from their defaults, then a ``--params`` TOML/JSON file of FMU parameter names, then flags
(flags win); every key and value is checked before anything runs.  A command that chooses some parameters
itself (``optimise``) hides them from its help and refuses them when given.
"""
from __future__ import annotations

import argparse
import json
import math
import tomllib
from dataclasses import fields
from pathlib import Path
from typing import Any, Dict, Sequence, Tuple

from ..files.reading import InputFileError, load_json, read_text, too_long_integer
from ..fmi.fmu_choice import process_fmu
from ..suspension import Suspension
from .errors import UsageError
from .refusals import refuse_chosen, refuse_valve_options
from .values import WORKERS_PER_CPU, finite, flag, positive, workers

PARAMS_LIMIT = 1 << 20
"""Largest ``--params`` file read [bytes] (a template of every parameter is about 3 KiB)."""


def add_suspension_arguments(p: argparse.ArgumentParser, chosen: Sequence[str] = ()) -> None:
    """The suspension and numerics options; those in ``chosen`` (the command sets them) are not listed
    in the help, and refused with a message naming them when given (see :func:`parameters_from`)."""
    g = p.add_argument_group("suspension parameters (list them with 'fosusp params'; the FMU checks the ranges)")
    g.add_argument("--params", type=Path,
                   help="TOML or JSON file of FMU parameters, physical or numerics ('fosusp params --toml' "
                        "writes a template)")
    for f in fields(Suspension):
        if f.name == "control":
            g.add_argument("--control", choices=["avs", "passive"], help="valve control (default avs)")
        else:
            g.add_argument(flag(f.name), dest=f.name, type=finite,
                           help=argparse.SUPPRESS if f.name in chosen else f"default {f.default}")
    n = p.add_argument_group("FMU numerics")
    n.add_argument("--internal-step", type=positive, help="largest internal step [s] (FMU default 5e-4)")
    n.add_argument("--memory", choices=["fast", "exact"], help="fractional memory method (default fast)")


def add_json(p: argparse.ArgumentParser) -> None:
    p.add_argument("--json", action="store_true", help="print a JSON summary on stdout instead of text")


def add_out(p, default: str) -> None:
    """``--out`` (the result folder, see :mod:`.results`) and ``--force``."""
    p.add_argument("--out", default=default, help=f"output folder (default {default}); a previous result of "
                                                  f"the same command there is replaced")
    p.add_argument("--force", action="store_true", help="replace a --out folder holding another command's result")


def add_workers(p: argparse.ArgumentParser) -> None:
    p.add_argument("--workers", type=workers, help=f"worker processes for the FMU runs, 1 to {WORKERS_PER_CPU} per CPU "
                                                  f"(default: CPUs)")


def parameters_from(args, refuse: Sequence[str] = ()) -> Tuple[Suspension, Dict[str, float]]:
    """The suspension and the FMU numerics the arguments describe (defaults, the --params file, flags).

    Parameters named in ``refuse`` may not be given at all (the command sets them itself).
    """
    values: Dict[str, Any] = _load_parameter_file(args.params) if args.params is not None else {}
    refuse_chosen(args, values, refuse)
    for f in fields(Suspension):
        value = getattr(args, f.name, None)
        if value is not None:
            values[f.name] = value
    if args.internal_step is not None:
        values["internal_step"] = args.internal_step
    if args.memory is not None:
        values["fractional_memory"] = {"fast": 0, "exact": 1}[args.memory]
    if "control" in values:
        values["control"] = {"avs": 1, "passive": 0}.get(values["control"], values["control"])
    if values.get("control") == 0:
        refuse_valve_options(args, values)
    physical = {f.name for f in fields(Suspension)}
    suspension = Suspension(**{k: (int(v) if k == "control" else float(v)) for k, v in values.items() if k in physical})
    numerics = {k: v for k, v in values.items() if k not in physical}
    if "internal_step" in numerics and not numerics["internal_step"] > 0:  # the steps of a run are sized with it
        raise UsageError(f"argument --params: internal_step = {numerics['internal_step']!r} is not allowed; it must be "
                         f"a number > 0 [s] (its range: 'fosusp params')")
    return suspension, numerics


def _load_parameter_file(path: Path) -> Dict[str, Any]:
    """The ``--params`` file as FMU parameter name -> value, every key and value checked."""
    from ..fmi.variables import parameters

    kind = "TOML" if path.suffix.lower() == ".toml" else "JSON"
    try:
        text = read_text(path, PARAMS_LIMIT, "a TOML or JSON file of parameter = value")
        data = tomllib.loads(text) if kind == "TOML" else load_json(text, path)
    except OSError as exc:
        raise UsageError(f"argument --params: cannot read {path}: {exc.strerror}") from None
    except InputFileError as exc:
        raise UsageError(f"argument --params: {exc}") from None
    except (tomllib.TOMLDecodeError, json.JSONDecodeError) as exc:
        raise UsageError(f"argument --params: {path} is not valid {kind}: {exc}") from None
    except RecursionError:  # TOML arrays nested thousands deep
        raise UsageError(f"argument --params: {path} nests arrays or tables too deep for a parameter file") from None
    except ValueError:  # a TOML integer longer than Python converts
        raise UsageError(f"argument --params: {too_long_integer(path)}") from None
    if not isinstance(data, dict):
        raise UsageError(f"argument --params: {path} must hold a table/object of parameter = value")
    declared = {v.name: v for v in parameters(process_fmu())}
    unknown = sorted(set(data) - set(declared))
    if unknown:
        raise UsageError(f"argument --params: unknown parameter(s) {unknown} in {path}; allowed: {list(declared)}")
    for key, value in data.items():
        number = isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)
        if key == "control":
            ok, allowed = value in ("avs", "passive") or (number and value in (0, 1)), "avs, passive, 0 or 1"
        elif declared[key].type == "Integer":
            ok, allowed = number and float(value).is_integer(), f"an integer ({declared[key].allowed})"
        else:
            ok, allowed = number, "a finite number"
        if not ok:
            raise UsageError(f"argument --params: {key} = {value!r} in {path} is not allowed; it must be {allowed}")
    return data
