"""How the subcommands name suspensions and indices in their text, legends and summaries: units, short
names and the RMS lines."""
from __future__ import annotations

from typing import Dict, List, Optional

from ..suspension import Suspension

INDEX_UNITS = {"body_acceleration": "m/s2", "suspension_deflection": "m", "wheel_dynamic_load": "N"}
INDEX_SHORT = {"body_acceleration": "BA", "suspension_deflection": "SDD", "wheel_dynamic_load": "WDL"}
GAIN_UNITS = {"body_acceleration": "1/s2", "suspension_deflection": "m/m", "wheel_dynamic_load": "N/m"}
"""Units of the gains per unit road amplitude (index amplitude / road amplitude)."""


def describe(s: Suspension) -> str:
    """The kind of suspension, as the legends name it."""
    if s.lambda_max == 0.0 and s.lambda_min == 0.0:
        return "traditional"
    return "P-FOIB" if s.control == 0 else "SA-FOIB"


def parameter_text(s: Suspension) -> str:
    """The suspension's kind and the parameters that matter for it, as the text summaries start."""
    text = f"{describe(s)}: c = {s.c:g} N s/m"
    if describe(s) != "traditional":
        text += f", mu = {s.mu:g}, lambda_max = {s.lambda_max:g}"
        if s.control == 1:
            text += f", lambda_min = {s.lambda_min:g}"
    return text


def rms_of(results, transient: float) -> Dict[str, Dict[str, float]]:
    """Each run's RMS indices (run label -> index -> RMS) after ``transient`` [s]."""
    from ..indices import index_rms

    return {label: index_rms({"time": r.time, **r.outputs}, transient=transient).as_dict()
            for label, r in results.items()}


def rms_lines(rms: Dict[str, Dict[str, float]], main: str, base: Optional[str]) -> List[str]:
    """Text lines: each index's RMS and, with a baseline, the per-cent change against it."""
    from ..indices import INDICES

    lines = []
    for n in INDICES:
        line = f"  {n:22s} {rms[main][n]:10.5g} {INDEX_UNITS[n]:5s}"
        if base is not None:
            line += f"  ({base} {rms[base][n]:.5g}, {100.0 * (rms[main][n] / rms[base][n] - 1.0):+.1f} %)"
        lines.append(line)
    return lines


def rms_change(rms: Dict[str, Dict[str, float]], main: str, base: str) -> Dict[str, float]:
    """Per-cent change of each index of run ``main`` against run ``base``."""
    return {n: 100.0 * (rms[main][n] / rms[base][n] - 1.0) for n in rms[main]}
