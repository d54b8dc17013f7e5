"""Write the FMU's cross-check reference result into fmu_src/reference/, the way the FMI Reference FMUs do.

SAFOIBSuspension_in.csv   the input: columns ``time,x0``, one row per communication point, the value a
                          master sets there and holds over the step (the road at the step midpoint; the
                          last row repeats the last held value, so no cell is empty)
SAFOIBSuspension_ref.csv  exactly what fmpy's ``simulate_fmu`` gives from that input with the options of
                          the .opt file: the input set at t_k, fmi2DoStep, the outputs read at t_{k+1}
                          (before the next input is set), as every standard master does
SAFOIBSuspension_ref.opt  the options (only the cross-check rules' keys)
ReadMe.md                 how the input was made and what the files mean

The run uses the FMU's default parameters (the default SA-FOIB: mu = 1.7, AVS between lambda 0.1 and 0),
so the reference exercises the fractional memory and the valve.  Regenerate (and review the diff) only
when the model's numerics change on purpose; tests/test_reference_result.py replays it in a separate
process through ``simulate_fmu`` and checks the files against fmpy's cross-check rules.

Usage: python build_scripts/make_reference.py [--fmu dist/SAFOIBSuspension.fmu]
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from fmpy import read_model_description, simulate_fmu

from fosusp_fmu.packaging.pythonfmu_fmu import ensure_fmu
from fosusp_fmu.fmi.pythonfmu_exit import finalize_at_exit
from fosusp_fmu.roads import RandomRoad

REFERENCE = Path(__file__).resolve().parents[1] / "fmu_src" / "reference"
MODEL = "SAFOIBSuspension"
STEP, DURATION, SEED, SPEED = 1e-3, 2.0, 2026, 20.0
OPTIONS = {"StartTime": 0.0, "StopTime": DURATION, "StepSize": STEP, "RelTol": 1e-6}

README = f"""# {MODEL} cross-check reference

Files in the layout of the FMI cross-check rules (and of the FMI Reference FMUs):

- `{MODEL}_in.csv`: the input `x0` [m], one row per communication point of {STEP:g} s. It is a class-C
  road of ISO 8608 (Gq(n0) = 256e-6 m^3 at n0 = 0.1 1/m) at {SPEED:g} m/s, generated as filtered white
  noise of unit intensity (`fosusp_fmu.roads.RandomRoad("C", speed={SPEED:g}, seed={SEED})`), sampled at
  the step midpoints: the row at t_k holds the road at t_k + {STEP / 2:g} s, the value a master sets at
  t_k and holds over the step. The last row repeats the last held value.
- `{MODEL}_ref.csv`: every output of the FMU at every communication point, as fmpy's `simulate_fmu`
  gives it from that input with the options below and the FMU's default parameters (the default SA-FOIB:
  mu = 1.7, AVS between lambda_max = 0.1 and lambda_min = 0): the input set at t_k, `fmi2DoStep`, the
  outputs read at t_k+1 with the input still at its t_k value.
- `{MODEL}_ref.opt`: start time, stop time, step size and relative tolerance (unused by a
  co-simulation FMU).

Outputs with direct feedthrough (`wheel_dynamic_load`, `body_acceleration`, `relative_acceleration`,
`inerter_force`) depend on when a master sets the input: a master that sets x0(t_k+1) before it reads
the outputs sees them for the new input, and differs from this file there; the states (`x1`, `x2`, `v1`,
`v2`) and the other outputs do not depend on it.
"""


def reference_input() -> np.ndarray:
    """The input as a structured array (time, x0) for fmpy."""
    road = RandomRoad("C", speed=SPEED, seed=SEED).sample_steps(STEP, DURATION)
    held = np.asarray(road.midpoint, dtype=float)
    values = np.append(held, held[-1])
    return np.array(list(zip(np.asarray(road.time, dtype=float), values)), dtype=[("time", float), ("x0", float)])


def write_csv(path: Path, table: np.ndarray) -> None:
    """A plain cross-check CSV: unquoted header of variable names, values with full precision."""
    lines = [",".join(table.dtype.names)]
    lines += [",".join(repr(v.item()) for v in row) for row in table]
    path.write_text("\n".join(lines) + "\n")


def simulate(fmu: Path, signals: np.ndarray) -> np.ndarray:
    """The reference run: simulate_fmu with the options above, every output recorded."""
    md = read_model_description(str(fmu))
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    return simulate_fmu(str(fmu), start_time=OPTIONS["StartTime"], stop_time=OPTIONS["StopTime"],
                        step_size=OPTIONS["StepSize"], output_interval=OPTIONS["StepSize"],
                        relative_tolerance=OPTIONS["RelTol"], input=signals, output=outputs)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fmu", type=Path, default=None, help="FMU to run (default: dist/, built if stale)")
    args = parser.parse_args(argv)
    fmu = args.fmu or ensure_fmu()
    finalize_at_exit()   # pythonfmu's library would write into freed memory at process exit
    REFERENCE.mkdir(parents=True, exist_ok=True)
    signals = reference_input()
    write_csv(REFERENCE / f"{MODEL}_in.csv", signals)
    result = simulate(fmu, signals)
    write_csv(REFERENCE / f"{MODEL}_ref.csv", result)
    (REFERENCE / f"{MODEL}_ref.opt").write_text("".join(f"{k}, {v!r}\n" for k, v in OPTIONS.items()))
    (REFERENCE / "ReadMe.md").write_text(README)
    print(f"wrote {REFERENCE}: {MODEL}_in.csv, {MODEL}_ref.csv ({result.size} rows), {MODEL}_ref.opt, ReadMe.md")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
