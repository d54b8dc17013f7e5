"""The ``fosusp`` command line.

Subcommands so far: ``build`` (build and validate the FMU) and ``demo`` (a short class-C random-road
run of the default SA-FOIB suspension through the FMU, printing the three RMS indices).
Bad arguments exit with status 2 and a message naming the argument (argparse's behaviour).
"""
from __future__ import annotations

import argparse
import json
import sys
import time

from .fmu_build import DIST, build_fmu


def _positive(text: str) -> float:
    value = float(text)
    if not value > 0.0:
        raise argparse.ArgumentTypeError(f"{text!r} is not allowed; it must be > 0")
    return value


def _build(args) -> int:
    path = build_fmu(args.dest)
    print(f"built and validated {path} (fmpy validator: no problems)")
    return 0


def _demo(args) -> int:
    from .fmu_runner import FmuSession
    from .indices import index_rms
    from .roads import RandomRoad
    from .suspension import Suspension

    road = RandomRoad(road_class=args.road_class, speed=args.speed, seed=args.seed)
    samples = road.sample_steps(args.step, args.duration)
    suspension = Suspension()
    start = time.perf_counter()
    with FmuSession() as session:
        result = session.run(suspension, samples)
    wall = time.perf_counter() - start
    rms = index_rms({"time": result.time, **result.outputs}, transient=args.transient)
    summary = {"suspension": suspension.as_dict(), "road": {"class": args.road_class, "speed": args.speed,
               "seed": args.seed, "convention": road.convention}, "step": args.step, "duration": args.duration,
               "transient": args.transient, "rms": rms.as_dict(), "wall_time_s": round(wall, 3)}
    if args.json:
        print(json.dumps(summary, indent=2))
    else:
        print(f"SA-FOIB (mu = {suspension.mu}, lambda_max = {suspension.lambda_max}, "
              f"lambda_min = {suspension.lambda_min}) on a class-{args.road_class} road at {args.speed} m/s, "
              f"{args.duration} s at {args.step} s steps (seed {args.seed}), RMS after {args.transient} s:")
        print(f"  body acceleration     {rms.body_acceleration:10.4f} m/s^2")
        print(f"  suspension deflection {rms.suspension_deflection:10.6f} m")
        print(f"  wheel dynamic load    {rms.wheel_dynamic_load:10.2f} N")
        print(f"  (FMU run took {wall:.2f} s)")
    return 0


def parser() -> argparse.ArgumentParser:
    """The argument parser of ``fosusp``."""
    p = argparse.ArgumentParser(prog="fosusp", description="SA-FOIB suspension FMU and its studies")
    sub = p.add_subparsers(dest="command", required=True)
    b = sub.add_parser("build", help="build dist/SAFOIBSuspension.fmu and validate it with fmpy")
    b.add_argument("--dest", default=DIST, type=__import__("pathlib").Path, help="output folder")
    b.set_defaults(func=_build)
    d = sub.add_parser("demo", help="class-C random-road run of the default SA-FOIB; prints RMS indices")
    d.add_argument("--road-class", default="C", choices=list("ABCDEFGH"), help="ISO 8608 class (default C)")
    d.add_argument("--speed", default=20.0, type=_positive, help="vehicle speed [m/s] (default 20)")
    d.add_argument("--seed", default=0, type=int, help="road seed (default 0)")
    d.add_argument("--duration", default=20.0, type=_positive, help="simulated time [s] (default 20)")
    d.add_argument("--step", default=1e-3, type=_positive, help="communication step [s] (default 1e-3)")
    d.add_argument("--transient", default=2.0, type=float, help="start-up time left out of the RMS [s]")
    d.add_argument("--json", action="store_true", help="print a JSON summary instead of text")
    d.set_defaults(func=_demo)
    return p


def main(argv=None) -> int:
    args = parser().parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
