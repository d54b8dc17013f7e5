"""The FMU's shipped cross-check reference (fmu_src/reference/, written by build_scripts/make_reference.py).

1. A standard importer reproduces it: fmpy's ``simulate_fmu``, in a process of its own (it loads and
   unloads the FMU's library, which this test process keeps loaded), given the shipped input and the
   options of the .opt file, gives the shipped result.  Tolerance: 1e-9 of each output's largest
   magnitude (the same code and inputs give identical numbers; the margin covers another BLAS kernel),
   the integer outputs exactly.
2. The files pass fmpy's check of the FMI cross-check rules (file sizes, the .opt keys, every CSV column
   a variable of the FMU, monotonic time) in the cross-check folder layout.
"""
from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
from fmpy.cross_check.validate_vendor_repo import validate_test_fmu

REFERENCE = Path(__file__).resolve().parents[1] / "fmu_src" / "reference"
MODEL = "SAFOIBSuspension"

REPLAY = """
import sys
import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.util import read_ref_opt_file
from fosusp_fmu.fmi.pythonfmu_exit import finalize_at_exit
finalize_at_exit()
fmu, folder, out = sys.argv[1:]
options = read_ref_opt_file(f"{folder}/SAFOIBSuspension_ref.opt")
signals = np.genfromtxt(f"{folder}/SAFOIBSuspension_in.csv", delimiter=",", names=True)
outputs = [v.name for v in read_model_description(fmu).modelVariables if v.causality == "output"]
result = simulate_fmu(fmu, start_time=options["StartTime"], stop_time=options["StopTime"],
                      step_size=options["StepSize"], output_interval=options["StepSize"],
                      relative_tolerance=options["RelTol"], input=signals, output=outputs)
np.save(out, result)
"""


def test_simulate_fmu_reproduces_the_reference_result(fmu_path, tmp_path):
    out = tmp_path / "replay.npy"
    subprocess.run([sys.executable, "-c", REPLAY, str(fmu_path), str(REFERENCE), str(out)], check=True,
                   timeout=300)
    result = np.load(out)
    reference = np.genfromtxt(REFERENCE / f"{MODEL}_ref.csv", delimiter=",", names=True)
    assert result.dtype.names == reference.dtype.names
    assert np.array_equal(result["time"], reference["time"])
    for name in reference.dtype.names[1:]:
        if name in ("inertance_state", "valve_sliding", "switch_count"):
            assert np.array_equal(result[name], reference[name]), name
        else:
            scale = max(np.max(np.abs(reference[name])), 1e-300)
            assert np.max(np.abs(result[name] - reference[name])) <= 1e-9 * scale, name


def test_one_version_names_the_package_the_fmus_and_their_states(fmu_path):
    """The model core's version (its states carry it) is the package's and both FMUs' version."""
    from importlib.metadata import version

    from fmpy import read_model_description
    from fosusp_fmu.packaging.road_fmu import ensure_road_fmu
    from safoib_core.kernel import VERSION

    assert version("fosusp") == VERSION
    for fmu in (fmu_path, ensure_road_fmu()):
        assert read_model_description(str(fmu)).version == VERSION, fmu


def test_reference_files_pass_the_cross_check_rules(fmu_path, tmp_path):
    from safoib_core.kernel import VERSION

    folder = tmp_path / "fmus" / "2.0" / "cs" / "linux64" / "fosusp" / VERSION / MODEL
    folder.mkdir(parents=True)
    shutil.copy(fmu_path, folder / f"{MODEL}.fmu")
    for name in (f"{MODEL}_in.csv", f"{MODEL}_ref.csv", f"{MODEL}_ref.opt", "ReadMe.md"):
        shutil.copy(REFERENCE / name, folder / name)
    assert validate_test_fmu(str(folder)) == []
    # the input is what any importer reads as it is: time and the FMU's one input, no empty cell
    lines = (REFERENCE / f"{MODEL}_in.csv").read_text().splitlines()
    assert lines[0] == "time,x0"
    assert all(len(line.split(",")) == 2 and "" not in line.split(",") for line in lines[1:])
    assert set((REFERENCE / f"{MODEL}_ref.opt").read_text().split()[::2]) == {
        "StartTime,", "StopTime,", "StepSize,", "RelTol,"}
