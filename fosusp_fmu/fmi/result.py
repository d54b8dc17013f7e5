"""One run's time series as the whole harness speaks it: a mapping of ``time`` and every recorded output.

A :class:`Result` is what :meth:`~fosusp_fmu.fmi.session.FmuSession.run` returns and what every index
function of :mod:`fosusp_fmu.indices` takes: ``result["time"]`` and ``result[name]`` are numpy arrays on
the run's grid, ``list(result)`` names them (``time`` first), ``result.units[name]`` gives each unit as
the FMU declares it, and ``result.settings`` the run's suspension parameters, communication step and
numerics.  It exports to a pandas DataFrame (pandas is optional: ``pip install pandas``) and to a CSV
file whose header carries the units.
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Dict, Iterator, Optional, Union

import numpy as np

from ..files.writing import write_atomic
from ..roads import RoadSamples
from ..suspension import Suspension

__all__ = ["Result"]

TIME = "time"
"""The key of the times [s] in every result."""


@dataclass(eq=False)
class Result(Mapping):
    """Time series of one run: ``time`` [s] and every recorded output by name, with units and settings.

    ``outputs`` maps output names to arrays of one value per grid point; ``units`` maps each name (and
    ``time``) to its unit ("" when dimensionless); ``suspension``, ``step`` [s], ``numerics`` and ``road``
    (the road record that drove the run) are the run's settings.
    """

    time: np.ndarray
    outputs: Dict[str, np.ndarray]
    suspension: Suspension
    step: float
    numerics: Dict[str, float] = field(default_factory=dict)
    road: Optional[RoadSamples] = None
    units: Dict[str, str] = field(default_factory=dict)

    def __getitem__(self, name: str) -> np.ndarray:
        if name == TIME:
            return self.time
        if name not in self.outputs:
            raise KeyError(f"Result: this run recorded no output {name!r}; it holds: {', '.join(self)}")
        return self.outputs[name]

    def __iter__(self) -> Iterator[str]:
        yield TIME
        yield from self.outputs

    def __len__(self) -> int:
        return 1 + len(self.outputs)

    def __repr__(self) -> str:
        return (f"Result({len(self.time)} points of step {self.step!r} s over {self.duration!r} s; "
                f"{', '.join(self.outputs)})")

    @property
    def duration(self) -> float:
        """The time the run spans [s]."""
        return float(self.time[-1] - self.time[0])

    @property
    def settings(self) -> dict:
        """The run's settings: suspension parameters (FMU names), communication ``step`` [s] and numerics."""
        return {**self.suspension.as_dict(), "step": self.step, **self.numerics}

    def unit(self, name: str) -> str:
        """The unit of ``time`` or of output ``name`` ("" when dimensionless or not declared)."""
        self[name]   # refuses an unknown name, listing the known ones
        return "s" if name == TIME else self.units.get(name, "")

    def column_names(self) -> list:
        """``name [unit]`` of every series (``name`` alone when dimensionless), ``time`` first."""
        return [f"{name} [{self.unit(name)}]" if self.unit(name) else name for name in self]

    def to_dataframe(self):
        """A pandas DataFrame with one column per output, indexed by ``time``; units in ``df.attrs["units"]``.

        pandas is an optional dependency: raises ImportError naming ``pip install pandas`` if it is missing.
        """
        try:
            import pandas
        except ImportError:
            raise ImportError("Result.to_dataframe needs pandas, which is not installed: pip install pandas "
                              "(or pip install 'fosusp[dataframe]')") from None
        frame = pandas.DataFrame({name: self.outputs[name] for name in self.outputs},
                                 index=pandas.Index(self.time, name=TIME))
        frame.attrs["units"] = {name: self.unit(name) for name in self}
        frame.attrs["settings"] = self.settings
        return frame

    def to_csv(self, path: Union[str, Path]) -> None:
        """Write the series to ``path`` as CSV: a header ``time [s],body_acceleration [m/s2],...``, then one
        row per grid point (numbers written with repr, so they read back to the same bits)."""
        columns = [np.asarray(self[name]) for name in self]
        lines = [",".join(self.column_names())]
        lines += [",".join(map(repr, row)) for row in zip(*(c.tolist() for c in columns))]
        write_atomic(path, "\n".join(lines) + "\n")
