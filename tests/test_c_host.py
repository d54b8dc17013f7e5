"""Interoperability with a plain C host: ``tests/c_host/host.c``, compiled here with the system C compiler (zig cc
where there is none).

The host dlopens ``binaries/linux64/SAFOIBSuspension.so`` of an extracted FMU, implements the FMI 2.0
callbacks (a logger that formats the message as FMI 2.0 asks: ``vsnprintf`` over the format string,
then ``##`` read as ``#``), instantiates with the ``file://`` URI of ``resources/``, sets parameters in
initialisation mode, steps a harmonic road and prints every output with ``%.17g`` (so each double
reads back exactly).  Its timing is the harness's: at ``t_k`` it sets ``x0 = x0(t_k)`` and reads the
outputs, then holds ``x0(t_k + h/2)`` over ``doStep(t_k, h)``.

What a C host needs (measured; ``fosusp_fmu.fmi.host_env`` provides it): pythonfmu's library does not link
libpython, so libpython's symbols must be global before the FMU is loaded (``LD_PRELOAD`` of the very
interpreter build whose packages are used, or ``dlopen(..., RTLD_GLOBAL)`` by the host itself), else
dlopen fails with ``undefined symbol: _Py_NoneStruct``; ``PYTHONHOME = sys.base_prefix``, else the
embedded interpreter takes its standard library from whatever ``python3`` is first on ``PATH``
(measured here: Debian's /usr/lib/python3.11 with pyenv's libpython, which fails on
``No module named 'math'``); and ``PYTHONPATH`` = the venv's site-packages, else it silently imports
the base interpreter's numpy and scipy.  The resources URI must be ``file://<unzip dir>/resources``:
pythonfmu 0.7.0 segfaults in fmi2Instantiate on any other (strict xfail below).  Nothing else: no
link against libpython, no Python headers, a plain ``cc host.c -ldl -lm``.

Skipped only when this Python has no shared libpython.
"""
from __future__ import annotations

import os
import platform
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from fosusp_fmu.fmi import host_env
from fosusp_fmu.roads import RoadSamples
from fosusp_fmu.suspension import Suspension

SOURCE = Path(__file__).parent / "c_host" / "host.c"
OUTPUTS = ("body_acceleration", "suspension_deflection", "wheel_dynamic_load", "x1", "x2", "v1", "v2",
           "relative_acceleration", "inerter_force", "inertance")
STEP = 1e-3
N_STEPS = 1000          # 1 s
AMPLITUDE = 0.01        # m
FREQUENCY = 3.0         # Hz
# The C host and fmpy run the same Python model code on bit-identical inputs (the host prints the
# road values it set with %.17g and the fmpy run uses exactly those), so the outputs are expected to
# be bit-identical; 1e-12 of each output's peak leaves room only for last-bit effects of a different
# BLAS kernel choice in the other process.  A real difference (a parameter not applied, the input
# held one step late, a lost valve switch) is orders of magnitude larger: holding x0(t_k) instead
# of the midpoint moves the wheel load by about 1 % of its peak at 3 Hz.
RTOL = 1e-12
TIMEOUT = 120           # s per host run (a run takes about a second)

CASES = {
    "avs": Suspension(),                                 # SA-FOIB: mu 1.7, lambda 0.1 / 0, AVS
    "passive_mu2": Suspension().with_(mu=2.0, control=0),
    "avs_exact_memory": Suspension().with_(mu=1.4, lambda_max=0.3, lambda_min=0.05),
}
NUMERICS = {"avs_exact_memory": {"fractional_memory": 1}}


def _compiler():
    for name in (os.environ.get("CC"), "cc", "gcc", "clang"):
        if name and shutil.which(name):
            return shutil.which(name)
    return None


def c_program(source: Path, exe: Path, *flags: str) -> Path:
    """``source`` compiled into the program ``exe`` for this machine with the system C compiler (cc, gcc, clang
    or $CC), or with ``zig cc`` when there is none; warnings refused."""
    cc = _compiler()
    if cc is None:
        return zig_program(source, exe, f"{platform.machine()}-linux-gnu", *flags)
    proc = subprocess.run([cc, "-O2", "-std=c99", "-Wall", "-Wextra", "-o", str(exe), str(source), *flags],
                          capture_output=True, text=True)
    assert proc.returncode == 0, f"compiling {source} failed:\n{proc.stdout}\n{proc.stderr}"
    assert "warning" not in proc.stderr, proc.stderr
    return exe


@pytest.fixture(scope="module")
def host(tmp_path_factory):
    """The compiled C host."""
    return c_program(SOURCE, tmp_path_factory.mktemp("c_host") / "host", "-ldl", "-lm")


@pytest.fixture(scope="module")
def unzip_dir(session) -> Path:
    """The C host loads the very files the fmpy session extracted, so both run the same FMU even if
    dist/ is rebuilt meanwhile."""
    return Path(session.unzip_dir)


@pytest.fixture(scope="module")
def host_environment():
    """The environment a C host needs for a pythonfmu FMU (see the module docstring): this process's,
    without any PYTHON* or LD_PRELOAD variable of its own, plus :func:`host_env.host_environment`."""
    try:
        needed = host_env.host_environment()
    except host_env.HostEnvError as exc:
        pytest.skip(str(exc))
    env = {k: v for k, v in os.environ.items() if not k.startswith("PYTHON") and k != "LD_PRELOAD"}
    env.update(needed)
    return env


def run_host(host, unzip_dir, session, params, env, instance="car", extra=(), n_steps=N_STEPS, prefix=(),
             debug_messages=False):
    """Run the C host (after the command ``prefix``, if any); return (process, data dict or None, logged
    messages, discarded steps).  The FMU's debug messages (status ok, category logAll: logged with loggingOn)
    are among the messages only with ``debug_messages``."""
    vr, types = session.vr, session.types
    args = [str(host), str(unzip_dir), session.model_description.guid, instance, repr(STEP), str(n_steps),
            repr(AMPLITUDE), repr(FREQUENCY), str(vr["x0"]), ",".join(str(vr[o]) for o in OUTPUTS)]
    for name, value in params.items():
        args += ["--int", f"{vr[name]}={int(value)}"] if types[name] == "Integer" else \
                ["--real", f"{vr[name]}={float(value)!r}"]
    args += list(extra)
    proc = subprocess.run(list(prefix) + args, env=env, capture_output=True, text=True, timeout=TIMEOUT)
    data = host_rows(proc.stdout)
    logs = [line.split(": ", 1)[1] for line in proc.stderr.splitlines()
            if line.startswith("LOG ") and (debug_messages or not line.startswith("LOG status=ok "))]
    discards = [int(line.split()[1]) for line in proc.stdout.splitlines() if line.startswith("DISCARD ")]
    return proc, data, logs, discards


def host_rows(stdout, tag="DATA"):
    """The host's lines of one tag (DATA, or REPLAY for --state-at) as {"time", "x0_point", "x0_held", outputs...};
    None when there is none."""
    rows = [line.split()[1:] for line in stdout.splitlines() if line.startswith(tag + " ")]
    if not rows:
        return None
    table = np.array(rows, dtype=float)
    data = {"time": table[:, 0], "x0_point": table[:, 1], "x0_held": table[:, 2][:-1]}
    data.update({o: table[:, 3 + i] for i, o in enumerate(OUTPUTS)})
    return data


def state_size(stdout) -> int:
    """The serialised state's size from the host's STATE line (``--state-at``)."""
    (line,) = [line for line in stdout.splitlines() if line.startswith("STATE ")]
    return int(line.split()[2])


def zig_program(source: Path, exe: Path, target: str, *flags: str) -> Path:
    """``source`` compiled into the program ``exe`` for the zig ``target`` with ``zig cc`` (the ziglang package:
    the cross compiler of the builds), warnings refused."""
    proc = subprocess.run([sys.executable, "-m", "ziglang", "cc", "-target", target, "-O2", "-std=c99", "-Wall",
                           "-Wextra", *flags, "-o", str(exe), str(source)], capture_output=True, text=True)
    assert proc.returncode == 0 and exe.is_file(), proc.stderr
    assert "warning" not in proc.stderr, proc.stderr
    return exe


def wine_command() -> str:
    """The wine program (skip when Wine is not installed)."""
    wine = shutil.which("wine") or shutil.which("wine64")
    if wine is None:
        pytest.skip("Wine is not installed (apt-get install wine64)")
    return wine


def wine_environment(folder: Path) -> dict:
    """An environment for one Wine run: its own prefix under ``folder``, no Python variable, Wine's debug
    output off, and ``folder`` as ``TMPDIR`` (the wineserver makes its socket folder ``TMPDIR/wine-XXXXXX``
    and leaves it behind)."""
    return {"PATH": "/usr/bin:/bin", "WINEPREFIX": str(folder / "wine"), "WINEDEBUG": "-all", "HOME": str(folder),
            "TMPDIR": str(folder)}


def windows_path(path: Path) -> str:
    """``path`` as Wine's Z: drive shows it."""
    return "Z:" + str(path).replace("/", "\\")


def describe(proc):
    return f"exit status {proc.returncode}\n--- stdout (tail) ---\n{proc.stdout[-2000:]}\n--- stderr ---\n{proc.stderr[-4000:]}"


def fmpy_run(session, suspension, data, numerics=None):
    """The same run through fmpy (FmuSession.run), fed the very road values the C host used."""
    road = RoadSamples(time=data["time"], value=data["x0_point"], midpoint=data["x0_held"])
    return session.run(suspension, road, numerics=numerics, outputs=OUTPUTS).outputs


def assert_agree(host_data, fmpy_data):
    for name in OUTPUTS:
        a, b = host_data[name], fmpy_data[name]
        assert a.shape == b.shape, name
        scale = max(np.max(np.abs(b)), 1e-300)
        worst = np.max(np.abs(a - b)) / scale
        assert worst <= RTOL, f"{name}: C host and fmpy differ by {worst:.3g} of the peak"


@pytest.mark.parametrize("case", sorted(CASES))
def test_c_host_runs_the_fmu_and_agrees_with_fmpy(host, unzip_dir, session, host_environment, case):
    suspension, numerics = CASES[case], NUMERICS.get(case, {})
    proc, data, logs, _ = run_host(host, unzip_dir, session, {**suspension.as_dict(), **numerics},
                                   host_environment)
    assert proc.returncode == 0 and "DONE" in proc.stdout, describe(proc)
    assert logs == [], logs  # a clean run logs nothing
    assert data["time"].size == N_STEPS + 1
    np.testing.assert_array_equal(data["time"], STEP * np.arange(N_STEPS + 1))
    # the road the host computed is the harmonic road (libm's sin vs numpy's: last-bit differences only)
    np.testing.assert_allclose(data["x0_held"], AMPLITUDE * np.sin(2 * np.pi * FREQUENCY * (data["time"][:-1] + STEP / 2)),
                               rtol=0, atol=1e-15)
    # the run is not trivial: the body moves and, under AVS, the valve switches
    assert np.max(np.abs(data["x1"])) > 1e-3
    if suspension.control == 1:
        assert len(set(data["inertance"])) >= 2
    assert_agree(data, fmpy_run(session, suspension, data, numerics))


def test_c_host_logger_gets_escaped_messages_and_the_instance_survives_a_discard(host, unzip_dir, session,
                                                                                 host_environment):
    """A road input beyond 1000 m is refused with fmi2Discard; the message, formatted by the host's vsnprintf,
    shows the instance name (which holds printf directives and '#') literally; the run then carries
    on exactly as an undisturbed run (the refused step left the state unchanged)."""
    instance = "car%d%x%s%%#7"
    params = Suspension().as_dict()
    proc, data, logs, discards = run_host(host, unzip_dir, session, params, host_environment, instance=instance,
                                          extra=["--refuse-at", "3", "--refuse-at", "250"], n_steps=300)
    assert proc.returncode == 0 and "DONE" in proc.stdout, describe(proc)
    assert discards == [3, 250]
    assert len(logs) == 2, logs
    for message in logs:
        assert message.startswith(f"[{instance}] fmi2DoStep refused (the state is kept): road input x0 = 10000.0 "
                                  f"is not allowed"), message
    _, undisturbed, _, _ = run_host(host, unzip_dir, session, params, host_environment, n_steps=300)
    for name in OUTPUTS:
        np.testing.assert_array_equal(data[name], undisturbed[name], err_msg=name)


def test_c_host_sees_a_refused_parameter_with_its_message(host, unzip_dir, session, host_environment):
    """mu = 2.5 is refused when it is set (fmi2SetReal; fmi2Fatal, pythonfmu's only route there); the host gets
    the FMU's message, abandons the instance (FMI allows no further call) and exits normally."""
    instance = "bad%s%d#car"
    proc, data, logs, _ = run_host(host, unzip_dir, session, {**Suspension().as_dict(), "mu": 2.5},
                                   host_environment, instance=instance)
    assert proc.returncode == 3, describe(proc)  # 3: the host's exit status for an fmi2Error/fmi2Fatal
    assert "STATUS fmi2SetReal fatal" in proc.stdout, describe(proc)
    assert data is None
    ours = [m for m in logs if m.startswith(f"[{instance}] parameter refused")]
    assert ours and "mu = 2.5 is not allowed; allowed: " in ours[0] and "mu <= 2" in ours[0], logs


def test_c_host_without_logging_gets_no_messages(host, unzip_dir, session, host_environment):
    proc, _, logs, discards = run_host(host, unzip_dir, session, Suspension().as_dict(), host_environment,
                                       extra=["--refuse-at", "2", "--no-logging"], n_steps=5)
    assert proc.returncode == 0, describe(proc)
    assert discards == [2] and logs == []


def test_c_host_can_load_libpython_itself_instead_of_ld_preload(host, unzip_dir, session, host_environment):
    """dlopen(libpython, RTLD_NOW | RTLD_GLOBAL) in the host before the FMU does what LD_PRELOAD does."""
    env = dict(host_environment)
    libpython = env.pop("LD_PRELOAD")
    proc, data, _, _ = run_host(host, unzip_dir, session, Suspension().as_dict(), env, n_steps=200,
                                extra=["--libpython", libpython])
    assert proc.returncode == 0, describe(proc)
    assert_agree(data, fmpy_run(session, Suspension(), data))


def test_c_host_without_libpython_cannot_load_the_fmu(host, unzip_dir, session, host_environment):
    """pythonfmu's library does not link libpython: without it the dynamic loader refuses the FMU."""
    env = dict(host_environment)
    env.pop("LD_PRELOAD")
    proc, _, _, _ = run_host(host, unzip_dir, session, Suspension().as_dict(), env, n_steps=5)
    assert proc.returncode == 2, describe(proc)
    assert "undefined symbol: _Py" in proc.stderr, describe(proc)


@pytest.mark.xfail(strict=True, reason=(
    "pythonfmu 0.7.0 problem (its C++ fmi2Instantiate, not fixable in fmu_src): a resources URI that does not "
    "point at the FMU's resources/ folder (a missing folder, the unzip root, an http:// URI) crashes the host "
    "with SIGSEGV instead of returning NULL with a message (measured in this C host and under fmpy). "
    "A host must pass file://<unzip dir>/resources."))
def test_c_host_survives_a_wrong_resources_uri(host, unzip_dir, session, host_environment):
    proc, _, _, _ = run_host(host, unzip_dir, session, Suspension().as_dict(), host_environment, n_steps=5,
                             extra=["--resources-uri", f"file://{unzip_dir}"])
    assert proc.returncode == 3 and "STATUS fmi2Instantiate null" in proc.stdout, describe(proc)


@pytest.mark.parametrize("form", ["trailing slash", "bare path"])
def test_c_host_accepts_the_resources_uri_forms_readme_names(host, unzip_dir, session, host_environment, form):
    """file://<dir>/resources/ and the bare absolute path work like file://<dir>/resources."""
    uri = {"trailing slash": f"file://{unzip_dir}/resources/", "bare path": f"{unzip_dir}/resources"}[form]
    proc, data, _, _ = run_host(host, unzip_dir, session, Suspension().as_dict(), host_environment, n_steps=200,
                                extra=["--resources-uri", uri])
    assert proc.returncode == 0, describe(proc)
    assert_agree(data, fmpy_run(session, Suspension(), data))


@pytest.mark.xfail(strict=True, reason=(
    "pythonfmu 0.7.0 problem (its C++ fmi2Instantiate, not fixable in fmu_src): the URI forms file:/<path> and "
    "file://localhost/<path>, both valid RFC 8089 file URIs, crash the host with SIGSEGV."))
@pytest.mark.parametrize("form", ["file:/", "file://localhost/"])
def test_c_host_survives_other_file_uri_forms(host, unzip_dir, session, host_environment, form):
    uri = {"file:/": f"file:{unzip_dir}/resources", "file://localhost/": f"file://localhost{unzip_dir}/resources"}[form]
    proc, _, _, _ = run_host(host, unzip_dir, session, Suspension().as_dict(), host_environment, n_steps=5,
                             extra=["--resources-uri", uri])
    assert proc.returncode == 0, describe(proc)


def test_host_run_gives_the_c_host_what_it_needs(host, unzip_dir, session, host_environment):
    """``host-run -- HOST ...`` started without LD_PRELOAD, PYTHONHOME or PYTHONPATH: the C host gets them
    from it, loads the FMU and gives fmpy's result (to the RTOL above)."""
    bare = {k: v for k, v in host_environment.items() if k not in host_env.VARIABLES}
    prefix = [sys.executable, "-m", "fosusp_fmu.fmi.host_env", "host-run", "--"]
    proc, data, logs, _ = run_host(host, unzip_dir, session, Suspension().as_dict(), bare, n_steps=300,
                                   prefix=prefix)
    assert proc.returncode == 0 and "DONE" in proc.stdout, describe(proc)
    assert logs == [], logs
    assert_agree(data, fmpy_run(session, Suspension(), data))


def test_c_host_state_rewinds_bit_for_bit_and_an_altered_state_is_refused(host, unzip_dir, session, host_environment):
    """``--state-at 437``: fmi2GetFMUstate, its size, serialisation and deserialisation mid-run leave the run
    equal to fmpy's (RTOL) and to an undisturbed host run (bit for bit); fmi2SetFMUstate of the deserialised
    state rewinds, and steps 437..N run again give the same outputs bit for bit.  The state with a byte flipped
    is taken by pythonfmu's fmi2DeSerializeFMUstate (it keeps the bytes as they are) and refused by
    fmi2SetFMUstate with the model's message, as fmi2Fatal: pythonfmu 0.7.0 turns the exception its
    ``_set_fmu_state`` must raise into fmi2Fatal (its only route, as for a refused parameter), so the host
    abandons the instance (exit 3)."""
    at = 437
    params = Suspension().as_dict()
    proc, data, logs, _ = run_host(host, unzip_dir, session, params, host_environment, extra=["--state-at", str(at)])
    assert proc.returncode == 3 and "DONE" not in proc.stdout, describe(proc)
    size = state_size(proc.stdout)
    assert f"CORRUPT {size // 2} fmi2SetFMUstate fatal" in proc.stdout, describe(proc)
    assert f"[car] FMU state refused: the serialised state of {size} bytes fails its checksum (truncated or altered)" \
        in logs, logs
    _, undisturbed, _, _ = run_host(host, unzip_dir, session, params, host_environment)
    replay = host_rows(proc.stdout, "REPLAY")
    np.testing.assert_array_equal(replay["time"], data["time"][at:])
    for name in OUTPUTS:
        np.testing.assert_array_equal(data[name], undisturbed[name], err_msg=name)
        np.testing.assert_array_equal(replay[name], data[name][at:], err_msg=name)
    assert len(set(replay["inertance"])) >= 2   # the valve switches in the steps run again
    assert_agree(data, fmpy_run(session, Suspension(), data))
