"""The pythonfmu FMU's model core for Windows (``_kernel.dll``) runs under Wine and gives the Linux numbers.

``tests/c_host/core_host.c`` loads the core's own shared library and runs it through ``model.h`` (no FMI, no
Python).  It is built twice with ``zig cc``, for Linux, where it loads the FMU's ``_kernel.so``, and for
Windows, where it loads the FMU's ``_kernel.dll`` under Wine.  Both read the same class-C road and write
every double as its bit pattern, so the only difference left is the core's: the same sources, compiler
and flags, but Windows' C runtime has its own ``exp``, ``pow`` and ``lgamma``, which may differ in the
last bit.  The outputs must agree to WINE_RTOL of each output's peak and the Integer outputs (valve state,
sliding regime, switch count) exactly.  Measured here (1000 steps of 1 ms, Wine 8.0; the test prints them):
at most 4.1e-15 of the peak for the inertance, 2.9e-15 for the inerter force, below 9e-16 for the other
outputs; 39-73 % of the continuous outputs' values and 99.8 % of the inertance's are equal bit for bit, the
Integer outputs all (128 valve switches, 24 points in the sliding regime).

Skipped only when Wine is not installed.
"""
from __future__ import annotations

import struct
import subprocess
from pathlib import Path

import numpy as np
import pytest

from fosusp_fmu.roads import RandomRoad
from fosusp_fmu.suspension import Suspension
from fosusp_fmu.packaging.zig_cc import PLATFORMS

from test_c_host import describe, wine_command, wine_environment, windows_path, zig_program

SOURCE = Path(__file__).parent / "c_host" / "core_host.c"
CORE = Path(__file__).resolve().parents[1] / "fmu_src" / "safoib_core"   # model.h
STEP = 1e-3
DURATION = 1.0          # s: 1000 steps
WINE_RTOL = 1e-12       # of each Real output's peak
# AVS with the ideal valve, which switches and slides (between b_min and b_max), at a fractional order other
# than the default one
CASE = Suspension().with_(mu=1.35, lambda_max=0.3, lambda_min=0.05)
TIMEOUT = 600           # s: a first Wine run sets up its prefix


def hex_of(value: float) -> str:
    """The 16 hex digits of a double's bit pattern (what core_host reads and writes)."""
    return struct.pack(">d", value).hex()


def double_of(text: str) -> float:
    return struct.unpack(">d", bytes.fromhex(text))[0]


@pytest.fixture(scope="module")
def wine() -> str:
    return wine_command()   # (skips: before anything is built)


@pytest.fixture(scope="module")
def libraries(session) -> dict:
    """The core's libraries the extracted pythonfmu FMU carries: {"linux": _kernel.so, "windows": _kernel.dll}."""
    (folder,) = Path(session.unzip_dir, "resources").glob("*/safoib_core")
    return {"linux": folder / "_kernel.so", "windows": folder / "_kernel.dll"}


@pytest.fixture(scope="module")
def programs(tmp_path_factory) -> dict:
    folder = tmp_path_factory.mktemp("core_host")
    include = f"-I{CORE}"
    return {"linux": zig_program(SOURCE, folder / "core_host", PLATFORMS["linux64"].target, include, "-ldl"),
            "windows": zig_program(SOURCE, folder / "core_host.exe", PLATFORMS["win64"].target, include)}


def road_lines() -> str:
    """The class-C road (20 m/s, the default seed) as core_host's input: x0(t_k) and the value held over the step."""
    road = RandomRoad().sample_steps(STEP, DURATION)
    lines = [f"{hex_of(p)} {hex_of(h)}" for p, h in zip(road.value[:-1], road.midpoint)]
    return "\n".join(lines + [hex_of(road.value[-1])]) + "\n"


def arguments(library: str) -> list:
    return [library, hex_of(STEP), *(f"{name}={hex_of(float(value))}" for name, value in CASE.as_dict().items())]


def outputs(proc) -> dict:
    """core_host's outputs by name (Real ones as float arrays, Integer ones as int arrays)."""
    assert proc.returncode == 0 and proc.stdout.rstrip().endswith("DONE"), describe(proc)
    lines = proc.stdout.splitlines()
    (names,) = [line.split()[1:] for line in lines if line.startswith("NAMES ")]
    rows = [line.split()[2:] for line in lines if line.startswith("DATA ")]
    assert len(rows) == round(DURATION / STEP) + 1
    columns = list(zip(*rows))
    return {name: np.array([double_of(v) if len(v) == 16 else int(v) for v in column])
            for name, column in zip(names, columns)}


def test_windows_core_library_under_wine_gives_the_linux_numbers(wine, libraries, programs, tmp_path):
    road = road_lines()
    linux = outputs(subprocess.run([str(programs["linux"]), *arguments(str(libraries["linux"]))], input=road,
                                   capture_output=True, text=True, timeout=TIMEOUT))
    windows = outputs(subprocess.run([wine, str(programs["windows"]), *arguments(windows_path(libraries["windows"]))],
                                     input=road, capture_output=True, text=True, timeout=TIMEOUT,
                                     env=wine_environment(tmp_path)))
    assert set(windows) == set(linux)
    # the case is the one meant: the valve switches and slides, the body moves
    assert linux["switch_count"][-1] >= 4 and linux["valve_sliding"].max() == 1
    assert np.max(np.abs(linux["x1"])) > 1e-3
    worst, identical = {}, {}
    for name, values in linux.items():
        if values.dtype.kind == "i":
            np.testing.assert_array_equal(windows[name], values, err_msg=name)
            continue
        worst[name] = np.max(np.abs(windows[name] - values)) / np.max(np.abs(values))
        identical[name] = float(np.mean(windows[name] == values))
    print("core library, Windows (Wine) vs Linux, largest difference relative to the peak:",
          {k: f"{v:.1e}" for k, v in worst.items()})
    print("share of the values equal bit for bit:", {k: f"{v:.3f}" for k, v in identical.items()})
    assert max(worst.values()) <= WINE_RTOL, worst
