"""Build dist/SAFOIBSuspension.fmu from fmu_src/ with pythonfmu and validate it with fmpy.

Usage (in the installed environment):  python build_scripts/build_fmu.py [--dest DIR]
Exit status 1 when the build fails or fmpy's validator reports any problem.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from fosusp_fmu.fmu_build import DIST, build_fmu


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dest", type=Path, default=DIST, help="output folder (default: dist/)")
    args = parser.parse_args(argv)
    try:
        path = build_fmu(args.dest)
    except RuntimeError as exc:
        print(exc, file=sys.stderr)
        return 1
    print(f"built and validated {path} (fmpy validator: no problems)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
