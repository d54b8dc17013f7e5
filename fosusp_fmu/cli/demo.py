"""``fosusp demo``: a short random-road run of the default SA-FOIB beside the traditional suspension,
printing the three RMS indices and every index of the SA-FOIB run (nothing is written)."""
from __future__ import annotations

import argparse
import time

from ..fmi.fmu_choice import process_fmu
from ..suspension import Suspension
from .index_text import parameter_text, rms_change, rms_lines, rms_of
from .options import add_json
from .progress import run_fmu
from .results import finish
from .roads import ROAD_CLASSES, road_samples
from .run_size import check_run, check_transient
from .values import count, nonnegative, positive

HELP = "class-C random-road run of the default SA-FOIB; prints RMS indices"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--road-class", default="C", choices=ROAD_CLASSES, help="ISO 8608 class (default C)")
    p.add_argument("--speed", default=20.0, type=positive, help="vehicle speed [m/s] (default 20)")
    p.add_argument("--seed", default=0, type=count(0), help="road seed, an integer >= 0 (default 0)")
    p.add_argument("--duration", default=20.0, type=positive, help="simulated time [s] (default 20)")
    p.add_argument("--step", default=1e-3, type=positive, help="communication step [s] (default 1e-3)")
    p.add_argument("--transient", default=2.0, type=nonnegative,
                   help="start-up time left out of the RMS [s], shorter than --duration (default 2)")
    add_json(p)


def run(args) -> int:
    from ..indices import INDICES, run_indices
    from ..indices.valve_duty import VALVE_OUTPUTS
    from ..roads import RandomRoad

    recorded = list(dict.fromkeys([*INDICES, *VALVE_OUTPUTS]))
    check_run("--step/--duration", args.duration, args.step, len(recorded), runs=2)
    check_transient(args.transient, args.duration, args.step)
    road = RandomRoad(road_class=args.road_class, speed=args.speed, seed=args.seed)
    samples = road_samples(road, args.step, args.duration)
    suspension = Suspension()
    process_fmu()   # built on an installed fosusp's first use (minutes): not part of the runs' time
    start = time.perf_counter()
    results = run_fmu({"SA-FOIB": suspension, "traditional": suspension.traditional()}, samples, {},
                      recorded, progress=not args.json)
    wall = time.perf_counter() - start
    rms = rms_of(results, args.transient)
    sa_foib = results["SA-FOIB"]
    every = run_indices({"time": sa_foib.time, **sa_foib.outputs}, suspension, transient=args.transient)
    summary = {"command": "demo", "suspension": suspension.as_dict(),
               "road": {"class": args.road_class, "speed": args.speed, "seed": args.seed,
                        "convention": road.convention},
               "step": args.step, "duration": args.duration, "transient": args.transient,
               "rms": rms["SA-FOIB"], "indices": every.as_dict(),
               "baseline": {"suspension": "traditional", "rms": rms["traditional"],
                            "change_percent": rms_change(rms, "SA-FOIB", "traditional")},
               "wall_time_s": round(wall, 3)}
    text = "\n".join([f"{parameter_text(suspension)} on a class-{args.road_class} road at {args.speed:g} m/s, "
                      f"{args.duration:g} s at {args.step:g} s steps (seed {args.seed}), RMS after "
                      f"{args.transient:g} s:", *rms_lines(rms, "SA-FOIB", "traditional"), *every.lines(),
                      f"  (two FMU runs took {wall:.2f} s)"])
    return finish(args, summary, text)
