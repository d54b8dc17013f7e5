"""``fosusp reproduce``: the report folder of our versions of the reference paper's figures and tables
(:func:`fosusp_fmu.reproduce.reproduce`; ``--quick`` for CI), moved into ``--out`` when complete."""
from __future__ import annotations

import argparse

from .options import add_json, add_out, add_workers
from .results import finish, result_folder

HELP = "our versions of the paper's figures and tables, in one report folder"


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--quick", action="store_true", help="a reduced version fast enough for CI")
    add_workers(p)
    add_out(p, "results/report")
    add_json(p)


def run(args) -> int:
    from .. import reproduce as report  # looked up now, so the study can be replaced (a test's fake)

    with result_folder(args) as folder:
        summary = report.reproduce(folder.work, quick=args.quick, workers=args.workers, progress=not args.json)
        for path in sorted(folder.work.rglob("*")):
            if path.is_file() and path.name != "summary.json":
                folder.path(str(path.relative_to(folder.work)))
        summary = folder.commit({"command": "reproduce", **summary, "out_dir": str(folder.final.resolve())})
    return finish(args, summary, f"wrote the report {folder.final / 'report.md'} "
                                 f"({len(summary['figures'])} figures, {len(summary['tables'])} tables) "
                                 f"in {summary['wall_time_s']:.0f} s")
