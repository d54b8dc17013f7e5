"""The harmonic section: Figures 2-3 and 7-10 (gains against frequency) and 11-12 (peaks against a
parameter), the analytical curves with the FMU sweeps (Figures 11-12: the FMU's fitted peaks) as markers."""
from __future__ import annotations

from functools import partial
from typing import List

import numpy as np

from ...indices import INDICES
from ...reporting import plots
from ...reporting.plots import Curve, Row
from ..harmonic import CurveSet, HarmonicFigure, HarmonicStudies, PeakFigure
from ..report import Report
from ..settings import CAPTIONS, HARMONIC_FREQUENCIES, Settings
from .common import SHORT, SYMBOL, fixed_parameters

GAIN_LABELS = {"body_acceleration": "|J_BA| [1/s^2]", "suspension_deflection": "|J_SDD| [-]",
               "wheel_dynamic_load": "|J_WDL| [N/m]"}
SWEEP_HEADER = ("curve", "source", "frequency_hz", *(f"{n}_gain" for n in INDICES))


def _curves(cs: CurveSet, color: str, style: str = "line") -> List[Curve]:
    """The analytical curve of a suspension, labelled as exact or averaging, and, for a switching one, its FMU
    sweep as markers."""
    method = "exact" if cs.suspension.is_linear else "averaging"
    out = [Curve(f"{cs.label} ({method})", HARMONIC_FREQUENCIES, cs.analytical, style=style, color=color)]
    if cs.fmu is not None:
        out.append(Curve(f"{cs.label} FMU", cs.fmu.frequency, {n: np.abs(cs.fmu.first_harmonic[n]) for n in INDICES},
                         style="markers", color=color))
    return out


def _rows(cs: CurveSet) -> List[tuple]:
    rows = [(cs.label, "exact" if cs.suspension.is_linear else "averaging", f, *(cs.analytical[n][k] for n in INDICES))
            for k, f in enumerate(HARMONIC_FREQUENCIES)]
    if cs.fmu is not None:
        rows += [(cs.label, "fmu_first_harmonic", f, *(abs(cs.fmu.first_harmonic[n][k]) for n in INDICES))
                 for k, f in enumerate(cs.fmu.frequency)]
    return rows


def _harmonic_figure(r: Report, fig: HarmonicFigure, name: str) -> None:
    caption = CAPTIONS[fig.figure]
    curves = [c for i, cs in enumerate(fig.curves) for c in _curves(cs, f"C{i}")]
    curves += [c for i, cs in enumerate(fig.references) for c in _curves(cs, f"C{i + len(fig.curves)}", style="dashed")]
    fixed = fixed_parameters(r, caption)
    swept = f"{SYMBOL[fig.parameter]} = {r.ns(fig.values)} " if fig.values else ""
    methods = "; lines: the averaging solution, markers: the FMU's first harmonic" if any(
        cs.fmu is not None for cs in fig.curves) else "; lines: the exact response"
    text = (f"{fig.figure}: {caption.text.split(' (')[0]}; {swept}at {fixed}"
            + (f"; dashed: P-FOIB λ = {r.ns(caption.passive_references)} (exact)" if fig.references else "")
            + methods + ".")
    row = Row(curves, "frequency [Hz]", GAIN_LABELS, logx=True, logy=True)
    r.figure(name, partial(plots.index_figure, rows=[row], title=text), text, SWEEP_HEADER,
             [row for cs in fig.curves + fig.references for row in _rows(cs)])


def _peak_value(p, band: str) -> float:
    return np.nan if p is None else (p.low.value if band == "low" else p.high.value)


def _peak_figure(r: Report, fig: PeakFigure, name: str) -> None:
    """One row of panels per band (low-frequency, high-frequency peaks), the P-FOIB references dashed."""
    panels, rows = [], []
    for b in ("low", "high"):
        y = {n: np.array([_peak_value(t[n], b) for t in fig.switching]) for n in INDICES}
        curves = [Curve("SA-FOIB (averaging)", fig.grid, y, color="C0")]
        rows += [("SA-FOIB averaging", b, v, *(y[n][k] for n in INDICES)) for k, v in enumerate(fig.grid)]
        yf = {n: np.array([np.nan if t[(n, b)] is None else t[(n, b)].value for t in fig.fmu]) for n in INDICES}
        curves.append(Curve("SA-FOIB (FMU, fitted peaks)", np.array(fig.fmu_values), yf, style="markers",
                            color="C0"))
        rows += [("SA-FOIB FMU", b, v, *(yf[n][k] for n in INDICES)) for k, v in enumerate(fig.fmu_values)]
        for i, (label, tables) in enumerate(fig.passive.items()):
            yp = {n: np.array([_peak_value(t[n], b) for t in tables]) for n in INDICES}
            curves.append(Curve(label, fig.grid, yp, style="dashed", color=f"C{i + 1}"))
            rows += [(label, b, v, *(yp[n][k] for n in INDICES)) for k, v in enumerate(fig.grid)]
        panels.append(Row(curves, SYMBOL[fig.parameter], {n: f"peak {GAIN_LABELS[n]}" for n in INDICES},
                          title=f"{b}-frequency peak"))
    caption = CAPTIONS[fig.figure]
    fixed = fixed_parameters(r, caption)
    text = (f"{fig.figure}: {caption.text.split(' (')[0]} ({fixed}); lines: averaging over "
            f"{r.n(fig.grid[0], 'g')}-{r.n(fig.grid[-1], 'g')}, markers: the FMU's fitted peaks (the claims' "
            "evidence), dashed: P-FOIB.")
    r.figure(name, partial(plots.index_figure, rows=panels, title=text), text,
             ("curve", "band", fig.parameter, *(f"{n}_peak" for n in INDICES)), rows)


def harmonic_section(r: Report, h: HarmonicStudies, settings: Settings) -> None:
    r.heading("Harmonic road: Figures 2-3 and 7-12")
    r.paragraph(
        "Like the paper's, our curves are the exact response of the linear P-FOIB and the averaging solution of",
        f"the switching SA-FOIB, on {r.n(len(HARMONIC_FREQUENCIES), 'd')} frequencies over",
        f"{r.n(HARMONIC_FREQUENCIES[0], 'g')}-{r.n(HARMONIC_FREQUENCIES[-1], 'g')} Hz. Markers: the FMU's",
        f"first-harmonic steady state at {r.n(len(settings.harmonic_frequencies), 'd')} frequencies (one run from",
        "rest each; in Figures 11-12 the FMU's fitted peaks, from its runs around each averaging peak, which decide",
        "the claims). Gains are per metre of road amplitude. The captions of Figures 2, 3 and 8 list no values;",
        "ours are stated in each caption.")
    for fig, name in zip(h.passive, ("fig02_pfoib_lambda", "fig03_pfoib_mu")):
        _harmonic_figure(r, fig, name)
    a = h.averaging
    _harmonic_figure(r, HarmonicFigure("Figure 7", "frequency", (), [a.curve], []), "fig07_averaging_vs_fmu")
    r.paragraph(
        "Largest difference of the averaging first harmonic from the FMU's over the sweep: " + ", ".join(
            f"{SHORT[n]} {r.n(100 * a.max_difference[n], '.2f')} % at {r.n(a.at_frequency[n], '.3g')} Hz"
            for n in INDICES) + ".")
    for fig, name in zip(h.switching, ("fig08_safoib_mu", "fig09_safoib_lambda_max", "fig10_safoib_lambda_min")):
        _harmonic_figure(r, fig, name)
    for fig, name in zip(h.peaks, ("fig11_peaks_lambda_max", "fig12_peaks_lambda_min")):
        _peak_figure(r, fig, name)
