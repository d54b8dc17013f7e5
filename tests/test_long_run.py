"""Long runs: a million steps of the fast memory without drift, and bounded memory of the FMU over long runs.

1. The model core's FastMemory (no FMI), fed the relative acceleration g = (2 pi)^2 cos(2 pi t) at
   h = 1 ms for 1e6 steps (1000 s), one interval at a time as the FMU steps it, gives
   I^(2-mu) g = D^mu (1 - cos 2 pi t).  Its error against the analytic derivative is the same in the last
   period as in the tenth second (the scheme's periodic discretisation error, no drift), and it stays
   equal to the exact method's (full history, evaluated at checkpoints from a synthesised history)
   to far below that error.
2. The FMU through fmpy over 2e5 steps: resident memory does not grow, traced Python allocations do
   not grow per step, and the serialised FMU state keeps its size; the exact memory, as a positive
   control, is seen to grow by each of these measures.  The full 1e6-step FMU run is in
   benchmarks/bench_fmu_step.py.

Reference for the derivative.  With beta = 2 - mu, D^mu(1 - cos wt) = w^2/Gamma(beta) int_0^t cos(w(t-u))
u^(beta-1) du; splitting int_0^t = int_0^inf - int_t^inf and expanding the upper incomplete gamma
function Gamma(beta, i w t) asymptotically,

    D^mu x(t) = w^mu cos(w t - pi beta / 2) - w t^(beta-1)/Gamma(beta) Im S(t),
    S(t) = sum_k (beta-1)(beta-2)...(beta-k) / (i w t)^k,

whose terms fall like k!/(w t)^k: at w t >= 2 pi 10 forty terms are exact to rounding (checked against
QUADPACK's algebraic-weight rule, as in tests/test_fractional_memory.py).
"""
from __future__ import annotations

import gc
import math
import tracemalloc

import numpy as np
import pytest
from scipy import integrate, special

from fosusp_fmu.suspension import Suspension
from safoib_core.fractional_memory import ExactMemory, FastMemory, SoeKernel

OMEGA = 2.0 * math.pi
STEP = 1e-3
N_STEPS = 1_000_000
WINDOWS = (10, 100, 999)          # start [s] of the one-second windows where every step is checked
CHECKPOINTS = (10_000, 100_000, 1_000_000)   # steps where the exact method is evaluated too


def analytic(mu: float, t) -> np.ndarray:
    """D^mu (1 - cos 2 pi t) for t >= 10 s by the asymptotic expansion (see the module docstring)."""
    beta = 2.0 - mu
    t = np.asarray(t, dtype=float)
    z = 1j * OMEGA * t
    total = np.zeros_like(z)
    term = np.ones_like(z)
    for k in range(40):
        total += term
        term = term * (beta - (k + 1)) / z
    return OMEGA ** mu * np.cos(OMEGA * t - math.pi * beta / 2) - OMEGA * t ** (beta - 1) / special.gamma(beta) * total.imag


def quadrature(mu: float, t: float) -> float:
    alpha = mu - 1.0
    value, _ = integrate.quad(lambda s: OMEGA ** 2 * math.cos(OMEGA * s), 0.0, t, weight="alg",
                              wvar=(0.0, -alpha), limit=1000)
    return value / math.gamma(1.0 - alpha)


def exact_method(alpha: float, g: np.ndarray, step: int) -> float:
    """The exact (full-history) method's I^beta g at ``step``, from a synthesised history of g[0..step-1].

    ExactMemory stores per interval its length, mean and slope of g, all functions of the sampled g
    only; filling them in at once costs O(n) instead of the O(n^2) of stepping it there.
    """
    n = step - 1
    memory = ExactMemory(alpha)
    memory.append(np.full(n, STEP), 0.5 * (g[:n] + g[1:n + 1]), np.diff(g[:n + 1]) / STEP)
    w_start, w_end = memory.weights(STEP)
    return w_end * g[step] + w_start * g[step - 1] + memory.history(STEP)


@pytest.mark.parametrize("mu", [1.5, 1.99])
def test_fast_memory_does_not_drift_over_a_million_steps(mu):
    alpha = mu - 1.0
    amplitude = OMEGA ** mu
    assert abs(analytic(mu, 10.25) - quadrature(mu, 10.25)) < 1e-12 * amplitude  # the reference itself

    # the FMU's configuration at internal_step = 1 ms: kernel on [h/64, 3600 s] to 1e-10
    memory = FastMemory(SoeKernel.build(alpha, STEP / 64, 3600.0, 1e-10))
    wanted = set(CHECKPOINTS)
    for start in WINDOWS:
        wanted.update(range(start * 1000 + 1, start * 1000 + 1001))
    g = OMEGA ** 2 * np.cos(OMEGA * STEP * np.arange(N_STEPS + 1))
    values = {}
    w_start, w_end = memory.weights(STEP)
    history, push = memory.history, memory.push
    for i in range(1, N_STEPS + 1):
        start, end = g[i - 1], g[i]
        if i in wanted:
            values[i] = w_end * end + w_start * start + history(STEP)
        push(STEP, start, end)

    worst = {}
    for start in WINDOWS:
        steps = np.arange(start * 1000 + 1, start * 1000 + 1001)
        got = np.array([values[i] for i in steps])
        worst[start] = float(np.max(np.abs(got - analytic(mu, steps * STEP))) / amplitude)
    # Second order: (w h)^2 / 12 = 3.3e-6 relative at 1 ms; measured 3.25e-6 (mu 1.5), 2.42e-7 (mu 1.99).
    assert max(worst.values()) < 1e-5, worst
    # No drift: the error in the last second is the error in the tenth (measured equal to 5e-4 of itself;
    # 1e-3 allows for the start-up transient that is still decaying like t^-mu at 10 s).
    assert abs(worst[999] - worst[10]) <= 1e-3 * worst[10], worst
    assert abs(worst[100] - worst[10]) <= 1e-3 * worst[10], worst
    # Fast against exact on the same input: the kernel's 1e-10 relative accuracy shows as 2e-11 of
    # the amplitude (measured at mu 1.5; 3e-13 at 1.99), 1e-9 is far below the scheme error above and would catch any drift.
    for step in CHECKPOINTS:
        gap = abs(values[step] - exact_method(alpha, g, step)) / amplitude
        assert gap < 1e-9, (step, gap)


# --- the FMU's memory over long runs ----------------------------------------------------------------------

def _rss() -> int:
    """Resident set size of this process [bytes] (Linux /proc)."""
    with open("/proc/self/status") as status:
        for line in status:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) * 1024
    raise RuntimeError("no VmRSS in /proc/self/status")


class Stepper:
    """An FMU instance stepped at 1 ms with internal_step 1 ms (one substep per call), road 1 cm at 1.5 Hz."""

    def __init__(self, session, fractional_memory):
        self.fmu = session.instantiate({**Suspension().as_dict(), "internal_step": STEP,
                                        "fractional_memory": fractional_memory})
        self.x0 = session.vr["x0"]
        self.session = session
        self.k = 0

    def steps(self, n):
        fmu, x0 = self.fmu, self.x0
        for k in range(self.k, self.k + n):
            fmu.setReal([x0], [0.01 * math.sin(2 * math.pi * 1.5 * (k + 0.5) * STEP)])
            fmu.doStep(k * STEP, STEP)
        self.k += n

    def state_size(self):
        state = self.fmu.getFMUstate()
        size = len(bytes(self.fmu.serializeFMUstate(state)))
        self.fmu.freeFMUstate(state)
        return size

    def close(self):
        self.fmu.terminate()
        self.session.free(self.fmu)


LONG = 200_000


def test_fmu_resident_memory_and_state_stay_bounded_over_a_long_run(session):
    """2e5 steps: resident memory and the serialised state do not grow after the first 2e4 steps.

    An unbounded history would show: the exact memory holds 32 B per step (and doubles its arrays), 5.8 MB
    over these 1.8e5 steps, and its serialised state grows by 24 B per step (measured in the control
    test below).  Measured with the fast memory: RSS growth 0 B, state size 1036 B at every step count.
    """
    run = Stepper(session, fractional_memory=0)
    try:
        run.steps(LONG // 10)
        gc.collect()
        rss_start, sizes = _rss(), [run.state_size()]
        for _ in range(9):
            run.steps(LONG // 10)
            sizes.append(run.state_size())
        gc.collect()
        growth = _rss() - rss_start
    finally:
        run.close()
    assert growth < 1_000_000, f"RSS grew by {growth} B over {LONG - LONG // 10} steps"
    assert max(sizes) - min(sizes) <= 0.02 * min(sizes), sizes
    assert max(sizes) < 10_000, sizes  # the fast memory's state: 84 exponentials, 1036 B serialised


def traced_growth(run, steps: int) -> int:
    """Bytes of Python allocations still alive after ``steps`` more steps (tracemalloc, after a collection)."""
    gc.collect()
    tracemalloc.start()
    try:
        base = tracemalloc.get_traced_memory()[0]
        run.steps(steps)
        gc.collect()
        return tracemalloc.get_traced_memory()[0] - base
    finally:
        tracemalloc.stop()


def test_fmu_python_allocations_do_not_grow_per_step(session):
    """tracemalloc over 2e4 steps (after 1e3 of warm-up): under 2 B per step net.

    Measured: fast memory 0.16 B/step (3 kB, one-off cache entries).
    """
    run = Stepper(session, fractional_memory=0)
    try:
        run.steps(1000)
        growth = traced_growth(run, 20_000)
    finally:
        run.close()
    assert growth < 2 * 20_000, f"traced allocations grew by {growth} B over 2e4 steps"


def test_the_measures_see_a_growing_history(session):
    """Positive controls of the measures above.  The exact memory (in the C core) keeps 24 B per interval:
    the serialised state grows linearly with the step count (measured 24.0 B per step: 10x the steps, 10.9x
    the bytes, the header and record being fixed).  tracemalloc sees a Python object kept per step (a float appended to a list:
    more than 8 B per step).  (RSS is not used as a control: over runs this short the allocator reuses
    freed blocks, measured 82 kB, 37 kB and 0 B of growth in three identical runs.)"""
    run = Stepper(session, fractional_memory=1)
    kept = []
    try:
        run.steps(1000)
        size_1000 = run.state_size()
        run.steps(10_000)
        size_11000 = run.state_size()
    finally:
        run.close()
    gc.collect()
    tracemalloc.start()
    try:
        base = tracemalloc.get_traced_memory()[0]
        for k in range(2000):
            kept.append(float(k) + 0.5)
        traced = tracemalloc.get_traced_memory()[0] - base
    finally:
        tracemalloc.stop()
    assert 10 < size_11000 / size_1000 < 11.5, (size_1000, size_11000)   # linear in the step count
    assert traced > 8 * 2000, traced
