"""``fosusp params``: the FMU's parameters (unit, default, allowed range, meaning), the limits that tie
several together, and its outputs; ``--toml`` also writes a template of every parameter at its default."""
from __future__ import annotations

import argparse
import math
from pathlib import Path
from typing import Dict, List

from ..files.writing import write_atomic
from ..fmi.fmu_choice import process_fmu
from ..suspension import Suspension
from .errors import UsageError
from .options import add_json
from .results import finish

HELP = "list the FMU's parameters (unit, default, allowed range, meaning) and outputs"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--toml", type=Path, help="also write a TOML template of every parameter at its default")
    add_json(p)


def run(args) -> int:
    from ..fmi.variables import outputs, parameters

    fmu = process_fmu()
    table = parameters(fmu)
    if args.toml is not None:
        lines = ["# FMU parameters of SAFOIBSuspension (every value is the FMU's default); delete what you",
                 "# do not change and pass the file with --params. Units are SI.", ""]
        for v in table:
            lines += [f"# {v.meaning} [{v.unit or '-'}]; allowed: {v.allowed}", f"{v.name} = {_toml_value(v)}", ""]
        try:
            write_atomic(args.toml, "\n".join(lines))
        except OSError as exc:
            raise UsageError(f"argument --toml: cannot write {args.toml}: {exc.strerror}") from None
    rows = [{"name": v.name, "unit": v.unit, "default": v.start, "allowed": v.allowed, "meaning": v.meaning}
            for v in table]
    series = [{"name": v.name, "unit": v.unit, "meaning": v.meaning} for v in outputs(fmu)]
    width, allowed = max(len(v["name"]) for v in rows + series), max(len(r["allowed"]) for r in rows)
    text = ["parameters (set with flags or --params):",
            f"  {'name':{width}s}  {'unit':6s}  {'default':>8s}  {'allowed':{allowed}s}  meaning"]
    text += [f"  {r['name']:{width}s}  {r['unit'] or '-':6s}  {r['default']:>8s}  {r['allowed']:{allowed}s}  "
             f"{r['meaning']}" for r in rows]
    limits = cross_limits()
    text += ["limits across parameters (the FMU refuses a run that breaks one):"]
    text += [f"  {c['rule']}  ({c['meaning']})" for c in limits]
    text += ["outputs (time-series columns; choose with simulate --outputs):"]
    text += [f"  {r['name']:{width}s}  {r['unit'] or '-':6s}  {r['meaning']}" for r in series]
    if args.toml is not None:
        text.append(f"wrote the template {args.toml}")
    return finish(args, {"command": "params", "parameters": rows, "limits": limits, "outputs": series},
                  "\n".join(text))


def cross_limits() -> List[Dict[str, str]]:
    """The FMU's limits that tie several parameters together (each parameter's own range is in its row)."""
    d = Suspension()
    fastest = math.sqrt(d.k1 / d.m1 + (d.k1 + d.kt) / d.m2)
    return [{"rule": "lambda_min <= lambda_max", "meaning": "the small inertance cannot exceed the large one"},
            {"rule": "internal_step <= 1/sqrt(k1/m1 + (k1 + kt)/m2) with control = 1",
             "meaning": f"AVS runs must resolve the fastest mode; {1.0 / fastest:.4g} s at the default masses "
                        f"and stiffnesses"}]


def _toml_value(v) -> str:
    if v.type == "Integer":
        return str(int(float(v.start)))
    return repr(float(v.start))
