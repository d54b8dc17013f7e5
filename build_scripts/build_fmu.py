"""Build dist/SAFOIBSuspension.fmu, dist/SAFOIBSuspensionNative.fmu, dist/SAFOIBSuspensionFMI3.fmu and dist/ISO8608Road.fmu, validated with fmpy.

Usage (in the installed environment):  python build_scripts/build_fmu.py [--dest DIR]
SAFOIBSuspension.fmu is the pythonfmu FMU, SAFOIBSuspensionNative.fmu the same model core in C with no
Python inside (binaries for Linux, Windows and macOS built by zig cc), SAFOIBSuspensionFMI3.fmu the same
core in C behind the FMI 3.0 co-simulation interface.  After the FMUs, the system of the road driving the suspension is written beside them:
OspSystemStructure.xml (Open Simulation Platform) and SuspensionOnISO8608Road.ssp (SSP 1.0).
Exit status 1 when a build fails or fmpy's validator reports any problem.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from fosusp_fmu.packaging.pythonfmu_fmu import DIST, build_fmu
from fosusp_fmu.packaging.native_fmu import build_native_fmu
from fosusp_fmu.packaging.fmi3_fmu import build_fmi3_fmu

from build_road_fmu import build_road_and_system


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dest", type=Path, default=DIST, help="output folder (default: dist/)")
    args = parser.parse_args(argv)
    try:
        paths = [build_fmu(args.dest), build_native_fmu(args.dest), build_fmi3_fmu(args.dest)]
    except RuntimeError as exc:
        print(exc, file=sys.stderr)
        return 1
    for path in paths:
        print(f"built and validated {path} (fmpy validator: no problems)")
    return build_road_and_system(args.dest)


if __name__ == "__main__":
    sys.exit(main())
