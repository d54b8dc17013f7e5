"""Build dist/ISO8608Road.fmu, validate it with fmpy, and write the road + suspension system files.

Usage (in the installed environment):
    python build_scripts/build_road_fmu.py [--dest DIR] [--profile CSV]
--profile packs a measured profile (distance,elevation lines in metres) into the FMU; its parameter
road = "profile" then drives it, and the system files select it.  The system files
(OspSystemStructure.xml, SuspensionOnISO8608Road.ssp) are written when the suspension FMU is in the same
folder: python build_scripts/build_fmu.py builds both FMUs and then calls this.
Exit status 1 when the build fails, the profile is refused or fmpy's validator reports any problem.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Optional

from fosusp_fmu.packaging.pythonfmu_fmu import DIST, FMU_NAME
from fosusp_fmu.packaging.systems import build_system
from fosusp_fmu.packaging.road_fmu import build_road_fmu


def build_road_and_system(dest: Path, profile: Optional[Path] = None) -> int:
    """Build the road FMU into ``dest`` and write the system files beside it; the exit status."""
    try:
        road = build_road_fmu(dest, profile)
        print(f"built and validated {road} (fmpy validator: no problems)")
        if not (Path(dest) / FMU_NAME).is_file():
            print(f"no {FMU_NAME} in {dest}: system files not written (build_scripts/build_fmu.py writes them)")
            return 0
        for path in build_system(dest, {"road": "profile"} if profile is not None else None):
            print(f"wrote {path}")
    except (RuntimeError, ValueError, OSError) as exc:
        print(exc, file=sys.stderr)
        return 1
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dest", type=Path, default=DIST, help="output folder (default: dist/)")
    parser.add_argument("--profile", type=Path, help="measured profile CSV (distance,elevation [m]) to pack")
    args = parser.parse_args(argv)
    return build_road_and_system(args.dest, args.profile)


if __name__ == "__main__":
    sys.exit(main())
