"""Run a system description (OSP ``OspSystemStructure.xml`` or an SSP ``.ssp``) under libcosim; save the outputs.

For ``tests/test_road_system.py``: libcosim builds the whole system from the file (its simulators,
parameter values, connections and, for SSP, the fixed-step algorithm of the default experiment),
so the FMUs are connected by libcosim itself, not by this script.  It only adds a time-series
observer, steps the execution and reads the series back (the reading is ``libcosim_run``'s, which
also says why this runs in a subprocess).

Usage::

    python libcosim_system_run.py SYSTEM --steps 1000 --out result.npz \
        --record roadProfile:x0 --record roadProfile:x0_point --record suspension:x1 ...

``SYSTEM`` ending in ``.ssp`` is loaded with ``CosimExecution.from_ssp_file``, anything else with
``from_osp_config_file``.  Each ``--record SIMULATOR:VARIABLE`` is saved in the ``.npz`` under
``SIMULATOR:VARIABLE``, with the sample times ``time_ns`` (steps 0..n; step 0 is read right after
initialisation).  Exit status 0 on success, 2 when libcosim refused something (message on stderr).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from libcosim_run import LOG_LEVELS, LibcosimError, read_time_series, run_and_save


def run(system: Path, steps: int, records: list[str], log_level: str = "WARNING") -> dict:
    """Simulate ``steps`` base steps of ``system``; return each record's samples and ``time_ns``."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy._internal import get_last_error_message

    log_output_level(CosimLogLevel[log_level])
    try:
        execution = (CosimExecution.from_ssp_file(str(system)) if system.suffix == ".ssp"
                     else CosimExecution.from_osp_config_file(str(system)))
    except AssertionError as exc:  # libcosimpy 0.0.6 reports a failed load by an assertion
        raise LibcosimError(f"loading {system} failed: {exc} ({get_last_error_message()})") from None
    observer = CosimObserver.create_time_series()
    if not execution.add_observer(observer):
        raise LibcosimError(f"adding the time-series observer failed: {get_last_error_message()}")

    by_simulator: dict[str, dict[str, tuple]] = {}
    for record in records:
        simulator, _, variable = record.partition(":")
        index = execution.slave_index_from_instance_name(simulator)
        if index is None:
            raise LibcosimError(f"{system} has no simulator {simulator!r}")
        variables = {v.name.decode(): (v.reference, CosimVariableType(v.type))
                     for v in execution.slave_variables(index)}
        if variable not in variables:
            raise LibcosimError(f"simulator {simulator!r} has no variable {variable!r}")
        ref, kind = variables[variable]
        if not observer.start_time_series(index, ref, kind):
            raise LibcosimError(f"observing {record} failed: {get_last_error_message()}")
        by_simulator.setdefault(simulator, {})[variable] = (index, ref, kind)

    for k in range(steps):
        if not execution.step(1):
            raise LibcosimError(f"step {k} failed: {get_last_error_message()}")

    data = {}
    for simulator, variables in by_simulator.items():
        index = next(iter(variables.values()))[0]
        series = read_time_series(observer, index, {v: (ref, kind) for v, (_, ref, kind) in variables.items()}, steps)
        data["time_ns"] = series.pop("time_ns")
        data.update({f"{simulator}:{name}": values for name, values in series.items()})
    return data


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("system", type=Path)
    parser.add_argument("--steps", type=int, required=True, help="number of base steps")
    parser.add_argument("--record", action="append", required=True, help="SIMULATOR:VARIABLE to save (repeatable)")
    parser.add_argument("--out", required=True, help="output .npz")
    parser.add_argument("--log-level", default="WARNING", choices=LOG_LEVELS)
    args = parser.parse_args(argv)
    return run_and_save("libcosim_system_run", lambda: run(args.system, args.steps, args.record, args.log_level),
                        args.out)


if __name__ == "__main__":
    sys.exit(main())
