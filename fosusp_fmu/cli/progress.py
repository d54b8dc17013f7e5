"""FMU runs in this process with a progress bar over simulated time on stderr (``simulate``, ``demo``)."""
from __future__ import annotations

from typing import Any, Dict, Sequence

from ..fmi.fmu_choice import process_fmu
from ..fmi.interrupts import Interrupted
from ..suspension import Suspension


class TimeBar:
    """A progress bar over simulated time, fed by :class:`~fosusp_fmu.fmi.interruptible.InterruptibleSession`.

    It appears at the first step, so a run the FMU refuses when it starts shows only its one error line.
    """

    def __init__(self, total: float, description: str, enabled: bool):
        self.total, self.description, self.enabled = total, description, enabled
        self.bar = None
        self.chunk, self.shown = total / 200.0, 0.0

    def __call__(self, t: float) -> None:
        if self.bar is None:
            from tqdm import tqdm

            self.bar = tqdm(total=self.total, desc=self.description, unit="s", disable=not self.enabled, leave=False,
                            bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.1f}/{total:.1f} s simulated "
                                       "[{elapsed}<{remaining}]")
        if t - self.shown >= self.chunk:
            self.bar.update(t - self.shown)
            self.shown = t

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def run_fmu(runs: Dict[str, Suspension], samples, numerics: Dict[str, float], outputs: Sequence[str],
            progress: bool) -> Dict[str, Any]:
    """One FMU run per named suspension on the same road, in this process, with a progress bar each."""
    from ..fmi.interruptible import InterruptibleSession

    results = {}
    duration = float(samples.time[-1])
    with InterruptibleSession(process_fmu()) as session:
        for label, suspension in runs.items():
            session.on_step = bar = TimeBar(duration, label, progress)
            try:
                results[label] = session.run(suspension, samples, numerics=numerics, outputs=outputs)
            except Interrupted as exc:
                exc.run = label  # the message says which of the runs stopped
                raise
            finally:
                bar.close()
    return results
