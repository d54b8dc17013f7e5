"""Build dist/ISO8608Road.fmu and dist/ISO8608RoadNative.fmu, validate them with fmpy, and write the road +
suspension system files.

Usage (in the installed environment):
    python build_scripts/build_road_fmu.py [--dest DIR] [--profile CSV] [--packaging native|pythonfmu]
ISO8608Road.fmu is the pythonfmu road FMU, ISO8608RoadNative.fmu the same road in C with no Python inside.
--profile packs a measured profile (distance,elevation lines in metres) into both; their parameter road
(= "profile", or the code 1 in the native FMU) then drives it, and the system files select it.  The system
files (OspSystemStructure.xml, SuspensionOnISO8608Road.ssp) are written when the suspension FMU of the
chosen packaging is in the same folder, from the native FMUs by default (--packaging pythonfmu: from the
pythonfmu ones): python build_scripts/build_fmu.py builds all FMUs and then calls this.
Exit status 1 when a build fails, the profile is refused or fmpy's validator reports any problem.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Optional

from fosusp_fmu.packaging.native_road_fmu import build_native_road_fmu
from fosusp_fmu.packaging.pythonfmu_fmu import DIST
from fosusp_fmu.packaging.road_fmu import build_road_fmu
from fosusp_fmu.packaging.systems import PACKAGINGS, build_system


def build_road_and_system(dest: Path, profile: Optional[Path] = None, packaging: str = "native") -> int:
    """Build both road FMUs into ``dest`` and write the system files of ``packaging`` beside them; the exit status."""
    try:
        for road in (build_road_fmu(dest, profile), build_native_road_fmu(dest, profile)):
            print(f"built and validated {road} (fmpy validator: no problems)")
        suspension = PACKAGINGS[packaging][1]
        if not (Path(dest) / suspension).is_file():
            print(f"no {suspension} in {dest}: system files not written (build_scripts/build_fmu.py writes them)")
            return 0
        for path in build_system(dest, {"road": "profile"} if profile is not None else None, packaging):
            print(f"wrote {path} ({packaging} FMUs)")
    except (RuntimeError, ValueError, OSError) as exc:
        print(exc, file=sys.stderr)
        return 1
    return 0


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dest", type=Path, default=DIST, help="output folder (default: dist/)")
    parser.add_argument("--profile", type=Path, help="measured profile CSV (distance,elevation [m]) to pack")
    parser.add_argument("--packaging", choices=sorted(PACKAGINGS), default="native",
                        help="FMUs the system files use (default: native)")
    args = parser.parse_args(argv)
    return build_road_and_system(args.dest, args.profile, args.packaging)


if __name__ == "__main__":
    sys.exit(main())
