"""The flat module paths the harness had before its regrouping, importable for one more release, with a warning.

The harness was regrouped into subpackages by what a user does (see :mod:`fosusp_fmu`).  Code that still
imports an old path, e.g. ``from fosusp_fmu.fmu_runner import FmuSession``, gets the module at its new path
(the same module object, so patching either name patches both) and a warning naming the new path.
``fosusp_fmu.roads``, ``fosusp_fmu.indices`` and ``fosusp_fmu.analytical`` kept their names: they are
packages now and export what the modules did (``indices._window`` is public as ``indices.window``).
"""
from __future__ import annotations

import importlib
import importlib.abc
import importlib.util
import warnings

#: old module path -> new module path
MOVED = {
    "fosusp_fmu.batch": "fosusp_fmu.studies.batch",
    "fosusp_fmu.comfort": "fosusp_fmu.indices.comfort",
    "fosusp_fmu.design_problem": "fosusp_fmu.design.problem",
    "fosusp_fmu.evaluation": "fosusp_fmu.design.evaluation",
    "fosusp_fmu.fmu_build": "fosusp_fmu.packaging.pythonfmu_fmu",
    "fosusp_fmu.fmu_packages": "fosusp_fmu.packaging.build_packages",
    "fosusp_fmu.fmu_runner": "fosusp_fmu.fmi.session",
    "fosusp_fmu.fmu_system": "fosusp_fmu.packaging.systems",
    "fosusp_fmu.fmu_unpack": "fosusp_fmu.fmi.unpack",
    "fosusp_fmu.fmu_variables": "fosusp_fmu.fmi.variables",
    "fosusp_fmu.harness_fmu": "fosusp_fmu.fmi.fmu_choice",
    "fosusp_fmu.host_env": "fosusp_fmu.fmi.host_env",
    "fosusp_fmu.interruptible_session": "fosusp_fmu.fmi.interruptible",
    "fosusp_fmu.interrupts": "fosusp_fmu.fmi.interrupts",
    "fosusp_fmu.iso8608_ou": "fosusp_fmu.roads.iso8608_ou",
    "fosusp_fmu.native_build": "fosusp_fmu.packaging.native_fmu",
    "fosusp_fmu.optimisation": "fosusp_fmu.design.optimisation",
    "fosusp_fmu.optimisation_report": "fosusp_fmu.design.report",
    "fosusp_fmu.outputs": "fosusp_fmu.reporting.result_folders",
    "fosusp_fmu.plots": "fosusp_fmu.reporting.plots",
    "fosusp_fmu.pythonfmu_exit": "fosusp_fmu.fmi.pythonfmu_exit",
    "fosusp_fmu.road_fmu_build": "fosusp_fmu.packaging.road_fmu",
    "fosusp_fmu.road_holding": "fosusp_fmu.indices.road_holding",
    "fosusp_fmu.road_profile": "fosusp_fmu.roads.road_profile",
    "fosusp_fmu.scheduler_address": "fosusp_fmu.design.scheduler_address",
    "fosusp_fmu.sweeps": "fosusp_fmu.studies.sweeps",
    "fosusp_fmu.valve_duty": "fosusp_fmu.indices.valve_duty",
    "fosusp_fmu.zig_cc": "fosusp_fmu.packaging.zig_cc",
}


class OldPaths(importlib.abc.MetaPathFinder, importlib.abc.Loader):
    """Finds an old module path of :data:`MOVED` and loads it as the module at its new path."""

    def find_spec(self, name, path=None, target=None):
        return importlib.util.spec_from_loader(name, self) if name in MOVED else None

    def create_module(self, spec):
        warnings.warn(f"{spec.name} has moved to {MOVED[spec.name]}; the old path will be removed in the next "
                      f"release", DeprecationWarning, stacklevel=2)
        return importlib.import_module(MOVED[spec.name])

    def exec_module(self, module) -> None:
        """Nothing to run: the module at the new path is already imported."""
