"""The ``fosusp`` command line: one entry point, one subcommand per study.

``build``     build dist/SAFOIBSuspension.fmu (pythonfmu) and dist/SAFOIBSuspensionNative.fmu (C), validated with fmpy
``params``    the FMU's parameters with unit, default, allowed range and meaning (``--toml`` template)
``demo``      a short class-C run of the default SA-FOIB, printing the three RMS indices
``simulate``  one run on a harmonic, random (ISO 8608) or measured-profile road: CSV, plots, summary
``sweep``     steady-state gains over a frequency range through the FMU, with resonance peaks
``compare``   the averaging solution beside the FMU's steady state over a frequency range
``optimise``  the GA on J (or an NSGA-II Pareto front) over c, lambda_max, lambda_min, mu; local or Dask
``reproduce`` the report folder of our versions of the paper's figures and tables (``--quick`` for CI)

Every study takes the parameters by flag (``--mu 1.8``) or from a TOML/JSON file of FMU parameter
names (``--params design.toml``, flags win), prints a machine-readable summary with ``--json`` and shows
progress on stderr.  Results are written atomically (:mod:`fosusp_fmu.reporting.result_folders`): an ``--out`` folder is either a
complete result with a ``summary.json`` naming every file, or absent.

Exit status: 0 on success; 2 for a refused argument, option, input file, checkpoint or parameter, or
an output that cannot be written, the standard output among them (one line naming it and what is
allowed, no traceback); 130 after
Ctrl-C and 143 after SIGTERM (one line saying what was kept; the FMU never sees the signal, see
:mod:`fosusp_fmu.fmi.interrupts`); 1 for an unexpected error, a bug (one line; ``fosusp --debug`` shows the traceback).

Where things live:

* one module per subcommand, its options beside its body: :mod:`.build`, :mod:`.params`, :mod:`.demo`,
  :mod:`.simulate`, :mod:`.sweep` (``sweep`` and ``compare``), :mod:`.optimise`, :mod:`.reproduce`
  (``host-env`` and ``host-run`` are :mod:`fosusp_fmu.fmi.host_env`'s);
* :mod:`.commands`: the list of subcommands and the parser built from it (add a subcommand there);
* shared by the subcommands, each in one place: :mod:`.options` (the suspension and numerics options and
  the suspension they describe, ``--json``, ``--out``, ``--workers``), :mod:`.roads` (the road choice and
  its options), :mod:`.refusals` (options that do not apply, the suspension's rules among them),
  :mod:`.values` (value checks of the options), :mod:`.run_size` (the steps and memory of a run, checked
  before it starts), :mod:`.results` (result folders and the printed summary),
  :mod:`.progress` (in-process runs with a progress bar), :mod:`.index_text` (units and the text of
  indices and suspensions) and :mod:`.errors` (:class:`~.errors.UsageError` and the exit status of every
  failure).

The subcommand modules never import each other; nothing outside this package imports it.
"""
from __future__ import annotations

from .commands import parser
from .errors import exit_status

__all__ = ["main", "parser"]


def main(argv=None) -> int:
    """Run the command line; returns the exit status.

    0 done; 2 for a refused argument, option, file, parameter, or a file that cannot be written, each in
    one line; 130 after Ctrl-C and 143 after SIGTERM (one line); 1 for an unexpected error, which is a
    bug: one line, and the traceback with ``fosusp --debug``.
    """
    return exit_status(lambda: parser().parse_args(argv))  # this package's ``parser``, looked up at call time
