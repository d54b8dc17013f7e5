"""``fosusp build``: the suspension FMUs (pythonfmu and native C for FMI 2.0, native C for FMI 3.0), the road FMU
and their OSP/SSP system, built from ``fmu_src/`` and validated with fmpy."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ..packaging.pythonfmu_fmu import DIST, build_fmu
from .options import add_json
from .results import finish, writable

HELP = "build the suspension FMUs (pythonfmu and native C for FMI 2.0, native C for FMI 3.0), the road FMU and " \
       "their OSP/SSP system into dist/, validated with fmpy"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--dest", default=DIST, type=Path, help="output folder (default dist/)")
    add_json(p)


def run(args) -> int:
    from ..packaging.systems import build_system
    from ..packaging.native_fmu import build_native_fmu
    from ..packaging.fmi3_fmu import build_fmi3_fmu
    from ..packaging.road_fmu import build_road_fmu

    writable("--dest", args.dest)
    if not args.json:
        print(f"building the FMUs from fmu_src/ into {args.dest} ...", file=sys.stderr)
    path = build_fmu(args.dest)
    native = build_native_fmu(args.dest)
    fmi3 = build_fmi3_fmu(args.dest)
    road = build_road_fmu(args.dest)
    osp, ssp = build_system(args.dest)
    return finish(args, {"command": "build", "fmu": str(path), "native_fmu": str(native), "fmi3_fmu": str(fmi3), "road_fmu": str(road),
                         "osp_system": str(osp), "ssp": str(ssp), "validation_problems": 0},
                  f"built and validated {path}, {native}, {fmi3} and {road} (fmpy validator: no problems); "
                  f"wrote {osp} and {ssp}")
