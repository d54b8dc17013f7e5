"""The road a subcommand runs on: ``simulate``'s choice of road kind and the options each kind takes
(options of another kind are refused), the random-road choices ``demo`` and ``optimise`` share, and the
road sampled on a run's steps.

The road classes are spelled out here, not read from :mod:`fosusp_fmu.roads` (which needs numpy), so the
parser is built before any slow import.
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from ..files.reading import read_text
from .errors import UsageError
from .refusals import refuse_options
from .values import count, flag, positive

ROAD_CLASSES = list("ABCDEFGH")
"""The ISO 8608 classes an option may name."""
CONVENTIONS = ["unit", "iso"]
"""The white-noise intensities of the random road (see :mod:`fosusp_fmu.roads`)."""
ROAD_OPTIONS = {"harmonic": ("amplitude", "frequency"), "random": ("road_class", "speed", "seed", "convention"),
                "profile": ("profile", "speed")}
"""The options of each road kind of ``simulate``."""
ROAD_DEFAULTS = {"amplitude": 0.01, "frequency": 1.5, "road_class": "C", "speed": 20.0, "seed": 0,
                 "convention": "unit"}
MILLIMETRE_HINT = 1.0
"""A measured profile whose elevations span more than this [m] is probably in millimetres: warned."""
PROFILE_LIMIT = 64 << 20
"""Largest ``--profile`` file read [bytes] (a point every centimetre of 2000 km of road, about)."""
PROFILE_FORMAT = "a CSV of distance,elevation lines in m"


def add_road_arguments(p: argparse.ArgumentParser) -> None:
    """``--road`` and the options of every road kind, each help naming the kinds it applies to."""
    g = p.add_argument_group("road (each option applies to the road kinds named)")
    g.add_argument("--road", choices=list(ROAD_OPTIONS), default="random", help="road input (default random)")
    g.add_argument("--amplitude", type=positive, help="harmonic: amplitude [m] (default 0.01)")
    g.add_argument("--frequency", type=positive, help="harmonic: frequency [Hz] (default 1.5)")
    g.add_argument("--road-class", choices=ROAD_CLASSES, help="random: ISO 8608 class (default C)")
    g.add_argument("--speed", type=positive, help="random, profile: vehicle speed [m/s] (default 20)")
    g.add_argument("--seed", type=count(0), help="random: road seed, an integer >= 0 (default 0)")
    g.add_argument("--convention", choices=CONVENTIONS,
                   help="random: white-noise intensity, unit (literature, PSD twice ISO) or iso (default unit)")
    g.add_argument("--profile", type=Path, help="profile: measured profile CSV (distance,elevation in m)")


def road_from(args):
    """The road of ``simulate`` and its duration; options of another road kind are refused."""
    import numpy as np

    from ..roads import HarmonicRoad, MeasuredRoad, RandomRoad
    from ..roads.road_profile import parse_profile_csv

    others = sorted({o for opts in ROAD_OPTIONS.values() for o in opts} - set(ROAD_OPTIONS[args.road]))
    refuse_options(args, others, f"to --road {args.road} (it takes "
                                 f"{', '.join(flag(o) for o in ROAD_OPTIONS[args.road])})")
    value = {o: (getattr(args, o) if getattr(args, o) is not None else ROAD_DEFAULTS.get(o))
             for o in ROAD_OPTIONS[args.road]}
    if args.road == "harmonic":
        return HarmonicRoad(value["amplitude"], value["frequency"]), args.duration or 20.0
    if args.road == "random":
        return RandomRoad(value["road_class"], value["speed"], value["convention"], value["seed"]), \
            args.duration or 20.0
    if args.profile is None:
        raise UsageError(f"argument --profile: required with --road profile ({PROFILE_FORMAT})")
    try:
        distance, elevation = parse_profile_csv(read_text(args.profile, PROFILE_LIMIT, PROFILE_FORMAT), args.profile)
    except OSError as exc:
        raise UsageError(f"argument --profile: cannot read {args.profile}: {exc.strerror}") from None
    except ValueError as exc:  # InputFileError among them
        raise UsageError(f"argument --profile: {exc}") from None
    road = MeasuredRoad(distance, elevation, value["speed"])
    if not math.isfinite(road.duration):
        raise UsageError(f"argument --speed: {value['speed']:g} m/s takes longer than a number can hold to drive "
                         f"{args.profile}; give a larger speed")
    span = float(np.ptp(road.elevation))
    if span > MILLIMETRE_HINT:
        print(f"fosusp: warning: the elevations of {args.profile} span {span:g} m; the profile must be in "
              f"metres (divide millimetres by 1000)", file=sys.stderr)
    steps = road.duration / args.step
    if steps < 1.0:
        raise UsageError(f"argument --profile: {args.profile} takes {road.duration:g} s to drive at {value['speed']:g} "
                         f"m/s, less than one step of {args.step:g} s")
    duration = args.duration if args.duration is not None else \
        args.step * math.floor(steps) if math.isfinite(steps) else road.duration  # too many steps: refused later
    if duration > road.duration * (1 + 1e-12):
        raise UsageError(f"argument --duration: {duration} s is longer than the profile ({road.duration:.6g} s "
                         f"at {value['speed']} m/s)")
    return road, duration


def road_text(args, road) -> str:
    """The road of ``simulate`` in words, e.g. ``(class C at 20 m/s, seed 0)``."""
    if args.road == "harmonic":
        return f"({road.amplitude:g} m at {road.frequency:g} Hz)"
    if args.road == "random":
        return f"(class {road.road_class} at {road.speed:g} m/s, seed {road.seed})"
    return f"({Path(args.profile).name} at {road.speed:g} m/s)"


def road_samples(road, step: float, duration: float):
    """The road sampled on the communication steps of a run; a step or duration it refuses exits 2."""
    try:
        return road.sample_steps(step, duration, caller="argument --step/--duration")   # named as the options
    except ValueError as exc:
        raise UsageError(str(exc)) from None
