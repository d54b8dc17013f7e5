"""Write the FMU's cross-check reference result into fmu_src/reference/, Reference-FMUs style.

SAFOIBSuspension_in.csv  the input: x0 at each communication point and the value held over the step
                         that starts there (the road at the step midpoint; empty at the last point)
SAFOIBSuspension_ref.csv the outputs at every communication point, read after setting x0 to the
                         value at that point (the harness's timing, see fosusp_fmu/fmu_runner.py)
SAFOIBSuspension_ref.opt the options and parameters that produced them

The road is a class-C random road (seed 2026, 5 s at 1 ms, unit-intensity convention) and the
suspension the default SA-FOIB, so the result exercises the fractional memory and the valve switching.
Any FMI importer can replay the input and compare; tests/test_reference_result.py does it through fmpy.
Regenerate (and review the diff) only when the model's numerics change on purpose.
"""
from __future__ import annotations

import csv
from pathlib import Path

from fosusp_fmu.fmu_runner import FmuSession
from fosusp_fmu.roads import RandomRoad
from fosusp_fmu.suspension import Suspension

REFERENCE = Path(__file__).resolve().parents[1] / "fmu_src" / "reference"
STEP, DURATION, SEED = 1e-3, 5.0, 2026


def reference_road():
    """The reference input (grid values and held midpoint values)."""
    return RandomRoad("C", speed=20.0, seed=SEED).sample_steps(STEP, DURATION)


def main() -> int:
    REFERENCE.mkdir(parents=True, exist_ok=True)
    road = reference_road()
    suspension = Suspension()
    with FmuSession() as session:
        result = session.run(suspension, road)
    with (REFERENCE / "SAFOIBSuspension_in.csv").open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["time", "x0_at_time", "x0_held"])
        n = road.midpoint.size
        for k in range(n + 1):  # the last point has no step after it
            held = repr(float(road.midpoint[k])) if k < n else ""
            writer.writerow([repr(float(road.time[k])), repr(float(road.value[k])), held])
    names = list(result.outputs)
    with (REFERENCE / "SAFOIBSuspension_ref.csv").open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(["time", *names])
        for k, t in enumerate(result.time):
            writer.writerow([repr(float(t)), *(repr(result.outputs[n][k].item()) for n in names)])
    options = {"StartTime": 0.0, "StopTime": DURATION, "StepSize": STEP, "RoadClass": "C", "RoadSeed": SEED,
               **suspension.as_dict()}
    (REFERENCE / "SAFOIBSuspension_ref.opt").write_text("".join(f"{k}, {v}\n" for k, v in options.items()))
    print(f"wrote {REFERENCE}/SAFOIBSuspension_{{in.csv,ref.csv,ref.opt}} ({result.time.size} points)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
