"""How the command line is laid out: one module per subcommand, none importing another, and a parser built
(and an argument refused) before any slow import.  (That nothing outside ``fosusp_fmu.cli`` imports it
follows from its top floor in :data:`fosusp_fmu.FLOORS`, checked by test_package_floors.)
"""
from __future__ import annotations

import subprocess
import sys

from fosusp_fmu.cli.commands import COMMANDS

from test_package_floors import imports

SLOW = ("numpy", "scipy", "fmpy", "pymoo", "matplotlib", "pandas", "distributed", "tqdm")
"""Libraries that take a noticeable time to import: only a subcommand's body may import them."""


def _subcommand_modules() -> set:
    """The modules of this package that hold a subcommand's body (host-env and host-run are fmi.host_env's)."""
    return {c.run.__module__.rsplit(".", 1)[1] for c in COMMANDS if c.run.__module__.startswith("fosusp_fmu.cli.")}


def test_every_subcommand_has_its_module_and_none_imports_another():
    modules = _subcommand_modules()
    assert modules == {"build", "params", "demo", "simulate", "sweep", "optimise", "reproduce"}
    for name in modules:
        others = {f"fosusp_fmu.cli.{other}" for other in modules - {name}}
        assert not {target for target, _, _ in imports(f"fosusp_fmu.cli.{name}")} & others, name


def test_the_parser_is_built_and_a_refusal_made_before_any_slow_import():
    """``fosusp sweep --points 1`` is refused by argparse in a process that never imported a slow library."""
    probe = ("import sys\nfrom fosusp_fmu.cli import main, parser\nparser().format_help()\n"
             "try:\n    main(['sweep', '--points', '1'])\nexcept SystemExit as exc:\n    code = exc.code\n"
             f"print(code, sorted(m for m in sys.modules if m.split('.')[0] in {SLOW!r}))")
    proc = subprocess.run([sys.executable, "-c", probe], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "2 []"
    assert "argument --points: '1' is not allowed; it must be an integer >= 2" in proc.stderr

