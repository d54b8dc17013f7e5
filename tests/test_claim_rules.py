"""The claims' rules on constructed data: every rule on both sides of its tolerance (decided as claimed,
decided against, not resolved), and every rule about the optimised SA-FOIB reading the paper's design.

No FMU runs: the random-road records are synthetic batch mean squares with a shared road component, the
harmonic peaks synthetic tables; exact values come from the analytical solution (milliseconds).
"""
from __future__ import annotations

import numpy as np
import pytest

from fosusp_fmu.design.problem import PAPER_OPTIMUM
from fosusp_fmu.indices import INDICES, Peak, ResonancePeaks
from fosusp_fmu.reproduce.claims import harmonic_peaks as hp
from fosusp_fmu.reproduce.claims import optimisation as op
from fosusp_fmu.reproduce.claims import printed_numbers as pn
from fosusp_fmu.reproduce.claims import psd_bands as pb
from fosusp_fmu.reproduce.claims import road_comparisons as rc
from fosusp_fmu.reproduce.claims import verdicts as v
from fosusp_fmu.reproduce.claims.judgement import PAPERS_DESIGN_TEXT, Data, Tolerances, comparator, rms_change
from fosusp_fmu.reproduce.claims.printed_numbers import PAPER_PERCENT
from fosusp_fmu.reproduce.claims.table import STATEMENTS
from fosusp_fmu.reproduce.design import OTHER_THREE, OUR_OPTIMUM, PAPER_DESIGN, RETUNED, DesignStudy
from fosusp_fmu.reproduce.models import DEFAULTS
from fosusp_fmu.reproduce.runs import RoadRun
from fosusp_fmu.reproduce.uncertainty import BatchRecord, Interval
from fosusp_fmu.indices.valve_duty import ValveDuty

NO_VALVE = ValveDuty(events_per_second=0.0, fraction_at_b_max=1.0, fraction_at_b_min=0.0, fraction_sliding=0.0,
                     travel=0.0, travel_per_second=0.0, duration=1.0)
RNG = np.random.default_rng(7)
COMMON = 1.0 + 0.3 * RNG.standard_normal(10)
"""The road's batch-to-batch variation, shared by every synthetic run (common random numbers)."""
FREQUENCY = np.linspace(0.0, 25.0, 251)


def _run(levels, noise: float = 1e-4, psd_low: float = 1.0, psd_high: float = 1.0) -> RoadRun:
    """A run whose batch mean squares are COMMON x level (per index) plus small independent noise, and whose
    PSD is flat at psd_low below 1 Hz and psd_high above."""
    levels = levels if isinstance(levels, dict) else {n: levels for n in INDICES}
    ms = {n: COMMON * levels[n] + noise * RNG.standard_normal(COMMON.size) for n in INDICES}
    psd = np.where(FREQUENCY < 1.0, psd_low, psd_high)
    return RoadRun(BatchRecord(ms), FREQUENCY, {n: psd.copy() for n in INDICES}, np.zeros(1), {}, 0.0, NO_VALVE)


# --- the verdict primitives --------------------------------------------------------------------------------
@pytest.mark.parametrize("difference, expected", [(0.011, 1), (-0.011, -1), (0.009, 0), (-0.01, 0)])
def test_decide_has_three_outcomes_at_the_tolerance(difference, expected):
    assert v.decide(difference, 0.01) == expected


def test_decide_refuses_a_negative_tolerance():
    with pytest.raises(ValueError, match="tolerance = -0.1 is not allowed"):
        v.decide(1.0, -0.1)


@pytest.mark.parametrize("signs, expected", [
    ([1, 1, 1], v.AGREES), ([1, 0, 1], v.UNRESOLVED), ([0, 0], v.UNRESOLVED), ([1, -1, 0], v.IN_PART),
    ([-1, 0], v.DIFFERS), ([-1, -1], v.DIFFERS)])
def test_of_signs(signs, expected):
    assert v.of_signs(signs, [1] * len(signs)) == expected
    assert v.of_signs([-s for s in signs], [-1] * len(signs)) == expected  # claimed decreases the same way


@pytest.mark.parametrize("found, claimed, expected", [
    ([v.DEC, v.DEC], v.DEC, v.AGREES), ([v.DEC, v.FLAT], v.DEC, v.UNRESOLVED), ([v.DEC, v.INC], v.DEC, v.IN_PART),
    ([v.OTHER], v.DEC, v.DIFFERS), ([v.DEC], v.VALLEY, v.UNRESOLVED), ([v.HILL], v.VALLEY, v.DIFFERS),
    ([v.UNDECIDED], v.INC, v.UNRESOLVED)])
def test_of_shapes(found, claimed, expected):
    assert v.of_shapes(found, claimed) == expected


def test_sizes_and_parts_combine():
    assert v.with_size(v.AGREES, [True, False]) == v.IN_DIRECTION
    assert v.with_size(v.AGREES, [True, True]) == v.AGREES
    assert v.with_size(v.IN_PART, [False]) == v.IN_PART
    assert v.combine([v.AGREES, v.DIFFERS]) == v.IN_PART
    assert v.combine([v.AGREES, v.UNRESOLVED]) == v.UNRESOLVED
    assert v.combine([v.AGREES, v.IN_DIRECTION]) == v.IN_DIRECTION
    assert v.combine([v.DIFFERS, v.UNRESOLVED]) == v.DIFFERS
    assert v.robustness(v.AGREES, {"a": v.AGREES}) is None
    assert v.robustness(v.AGREES, {"a": v.AGREES, "b": v.DIFFERS}) == "b: differs"


# --- harmonic rules --------------------------------------------------------------------------------------
def test_shape_counts_changes_within_the_tolerance_as_none():
    assert hp.shape([1.0, 0.995, 0.99], 0.001) == v.DEC
    assert hp.shape([1.0, 0.995, 0.99], 0.02) == v.FLAT  # the same data, below a larger tolerance
    assert hp.shape([1.0, 0.9, 0.905], 0.001) == v.VALLEY
    assert hp.shape([1.0, 0.9, 0.905], 0.01) == v.DEC  # its rise is not resolved: a valley not resolved
    assert hp.shape(np.linspace(1.0, 0.99, 50), 0.001) == v.DEC  # a fine grid: every step tiny, the fall not
    assert hp.shape([3.0, 1.0, 2.0, 1.0], 0.001) == v.OTHER


def _table(value: float) -> dict:
    peaks = ResonancePeaks(Peak(1.0, value), Peak(10.0, value), 3.0)
    return {n: peaks for n in INDICES}


@pytest.mark.parametrize("ratio, expected", [(0.99, v.AGREES), (1.01, v.DIFFERS), (0.999, v.UNRESOLVED),
                                             (1.004, v.UNRESOLVED)])
def test_peak_comparison_decides_beyond_the_tolerance(ratio, expected):
    """Claimed smaller, tolerance 0.5 %: 1 % smaller agrees, 1 % larger differs, 0.1-0.4 % not resolved."""
    judgement = hp._compare([("x", _table(ratio), _table(1.0))], [(INDICES[0], "low")], {(INDICES[0], "low"): -1},
                            0.005, "test")
    assert judgement.verdict == expected and judgement.tolerance.startswith("0.5 %")


@pytest.mark.parametrize("values, expected", [((1.0, 0.97, 0.94), v.AGREES), ((1.0, 0.999, 0.998), v.UNRESOLVED),
                                              ((1.0, 1.03, 1.06), v.DIFFERS)])
def test_harmonic_trend_decides_beyond_the_tolerance(values, expected):
    """Claimed decreasing with a 1 % tolerance: a 6 % fall agrees, a 0.2 % fall is not resolved, a rise differs."""
    judgement = hp._trend([_table(x) for x in values], [(INDICES[0], "low")], v.DEC, 0.01, "test")
    assert judgement.verdict == expected


# --- random-road rules ------------------------------------------------------------------------------------
def test_road_shape_decides_by_paired_intervals():
    runs = [_run(level, noise=1e-3) for level in (1.0, 1.02, 1.04, 1.06)]
    assert rc.road_shape(runs, INDICES[0]) == v.INC  # 2 % steps, decided although each interval is wide
    noisy = [_run(1.0, noise=0.3) for _ in range(3)]
    assert rc.road_shape(noisy, INDICES[0]) == v.UNDECIDED
    assert rc.road_shape([_run(x, noise=1e-3) for x in (1.1, 1.0, 1.1)], INDICES[0]) == v.VALLEY


def test_paired_change_interval_brackets_the_change_of_the_rms():
    a, b = _run(1.21, noise=1e-3), _run(1.0, noise=1e-3)  # mean squares 21 % up: RMS 10 % up
    change = a.record.change(b.record, INDICES[0])
    assert change.low < 0.1 < change.high and change.value == pytest.approx(0.1, abs=2e-3)
    alone = b.record.rms(INDICES[0])  # the interval of one run's RMS: the road's spread, not cancelled
    assert change.half_width < 0.25 * alone.half_width / alone.value


def _study(runs: dict) -> DesignStudy:
    """A design study of the default column on synthetic runs (the real suspensions, for exact values)."""
    c = DEFAULTS
    suspensions = {"traditional": c.traditional, "P-FOIB": c.p_foib, "SA-FOIB": c.sa_foib,
                   OUR_OPTIMUM: c.baseline.with_(lambda_max=0.3, lambda_min=0.05, control=1),
                   PAPER_DESIGN: c.baseline.with_(**PAPER_OPTIMUM, control=1), RETUNED: c.traditional.with_(c=1400.0)}
    none = {n: Interval(0.0, 0.0, 0.0) for n in runs}
    return DesignStudy(c, None, {n: suspensions[n] for n in runs}, runs, none, none, None, c.road)


def _data(study: DesignStudy, psd_tolerance: float = 0.1) -> Data:
    return Data(None, None, {}, {"defaults": study}, Tolerances(1e-6, 0.003, psd_tolerance))


PAPER_CHANGE = pn.TABLE4_OPT_VS_SA


@pytest.mark.parametrize("levels, expected", [
    # mean-square factors giving RMS changes at the paper's percentages: agrees
    ({n: (1 + PAPER_CHANGE[n] / 100) ** 2 for n in INDICES}, v.AGREES),
    # the right signs at a third of the size: in direction, not in size
    ({n: (1 + PAPER_CHANGE[n] / 300) ** 2 for n in INDICES}, v.IN_DIRECTION),
    # no change at all (within the paired noise): not resolved
    ({n: 1.0 for n in INDICES}, v.UNRESOLVED),
    # BA down instead of up: decided against in one part
    ({**{n: (1 + PAPER_CHANGE[n] / 100) ** 2 for n in INDICES}, INDICES[0]: 0.9}, v.IN_PART)])
def test_table4_changes_are_compared_as_numbers(levels, expected):
    rule = pn._changes(PAPER_DESIGN, "SA-FOIB", pn.SIGNS, PAPER_CHANGE)
    study = _study({"SA-FOIB": _run(1.0, noise=1e-6), PAPER_DESIGN: _run(levels, noise=1e-6)})
    judgement = rule(_data(study), DEFAULTS)
    assert judgement.verdict == expected, judgement.text


def test_linear_pairs_are_compared_exactly():
    """The P-FOIB against the traditional suspension: exact values, the tolerance the paper's rounding only."""
    noisy = _study({"traditional": _run(1.0, noise=0.5), "P-FOIB": _run(1.0, noise=0.5)})
    judgement = pn._changes("P-FOIB", "traditional", {n: 1 for n in INDICES}, {n: 0.0 for n in INDICES})(
        _data(noisy), DEFAULTS)
    assert "(exact)" in judgement.text and judgement.verdict != v.UNRESOLVED  # the noisy runs are not read
    change, source = rms_change(noisy, "P-FOIB", "traditional", INDICES[0])
    assert source == "exact" and change.half_width == 0.0 and PAPER_PERCENT == 0.005


@pytest.mark.parametrize("factor, expected", [(0.9, v.AGREES), (1.1, v.DIFFERS), (1.0, v.UNRESOLVED)])
def test_extreme_rule_is_paired(factor, expected):
    """The design below each of the three others by 10 %: agrees; above: differs; equal: not resolved."""
    runs = {o: _run(1.0, noise=1e-3) for o in OTHER_THREE}
    runs[PAPER_DESIGN] = _run(factor, noise=1e-3)
    judgement = rc._extreme(PAPER_DESIGN, INDICES[1:], -1)(_data(_study(runs)), DEFAULTS)
    assert judgement.verdict == expected


@pytest.mark.parametrize("low, high, expected", [(2.0, 0.5, v.AGREES), (0.5, 2.0, v.DIFFERS),
                                                 (1.05, 0.95, v.UNRESOLVED), (2.0, 2.0, v.IN_PART)])
def test_psd_bands_decide_beyond_the_tolerance(low, high, expected):
    """Claimed higher below 1 Hz and lower above, tolerance 10 %: a 5 % difference is not resolved."""
    runs = {o: _run(1.0) for o in OTHER_THREE}
    runs[PAPER_DESIGN] = _run(1.0, psd_low=low, psd_high=high)
    assert pb._psd_bands(PAPER_DESIGN)(_data(_study(runs)), DEFAULTS).verdict == expected


def test_the_papers_own_numbers_contradict_its_text():
    judgement = pn._paper_consistency(None, DEFAULTS)
    assert judgement.verdict == v.DIFFERS and "follow from its RMS values" in judgement.text


# --- every optimised-design rule reads the paper's design -----------------------------------------------------
OPTIMISED = [s for s in STATEMENTS if comparator(s.rule) == PAPERS_DESIGN_TEXT]


def test_the_optimised_design_claims_are_the_expected_ones():
    # the absolute values, the Table 4 changes, the two extremes, the GA's goal, the PSD bands
    assert [s.id for s in OPTIMISED] == ["C38", "C42", "C43", "C44", "C45", "C48"]


def test_the_claims_table_refuses_ids_with_a_gap():
    """Each kind numbers its own statements; the table takes them in id order only when the ids run on."""
    from fosusp_fmu.reproduce.claims.table import _in_table_order

    assert _in_table_order(STATEMENTS[::-1]) == STATEMENTS
    with pytest.raises(ValueError, match=r"claim ids \['C01', 'C02', 'C03', 'C05'.* are not allowed"):
        _in_table_order(STATEMENTS[:3] + STATEMENTS[4:])


@pytest.mark.parametrize("statement", OPTIMISED, ids=[s.id for s in OPTIMISED])
def test_each_optimised_design_rule_reads_the_papers_design(statement):
    """With our GA optimum's run made very different, the judgement is unchanged; with the paper's design's
    run changed, it changes: the rule reads the paper's design, not ours."""
    rule = statement.rule
    base = {o: _run(1.0, psd_low=1.0, psd_high=1.0) for o in OTHER_THREE}
    paper = _run(0.8, psd_low=2.0, psd_high=0.5)
    first = rule(_data(_study({**base, PAPER_DESIGN: paper, OUR_OPTIMUM: _run(1.0)})), DEFAULTS)
    other_ours = rule(_data(_study({**base, PAPER_DESIGN: paper, OUR_OPTIMUM: _run(3.0, psd_low=9.0)})), DEFAULTS)
    other_paper = rule(_data(_study({**base, PAPER_DESIGN: _run(1.3, psd_low=0.3, psd_high=3.0),
                                     OUR_OPTIMUM: _run(1.0)})), DEFAULTS)
    assert first == other_ours
    assert other_paper.text != first.text
    assert PAPERS_DESIGN_TEXT.startswith("the paper's design (c 1408.8, lambda_max 0.0407")


# --- measured tolerances and the paper's points -------------------------------------------------------------
def test_exact_peak_tolerance_is_the_refinement_error_of_the_peaks():
    """On the P-FOIB curves of Figures 2-3 the refined peaks move by less than 1e-4 relative when the grid is
    made four times finer (resonance_peaks documents 5e-6 at 100 points per decade; ours has about 210)."""
    from fosusp_fmu.reproduce.harmonic import passive_figures
    from fosusp_fmu.reproduce.settings import QUICK
    from fosusp_fmu.reproduce.claims.harmonic_peaks import exact_peak_tolerance

    assert 0.0 <= exact_peak_tolerance(passive_figures(QUICK)) < 1e-4


def test_psd_tolerance_is_the_welch_error_of_a_band_power_ratio():
    """Two linear suspensions on one record whose PSDs are the exact ones: no error.  One scaled by 1.2 in one
    band: the ratio is 20 % off.  Both scaled alike (the realisation's own departure from the road's spectrum,
    which a ratio on one record cancels): no error again."""
    from fosusp_fmu.analytical import linear_gains
    from fosusp_fmu.reproduce.claims.psd_bands import psd_band_tolerance

    road = DEFAULTS.road
    f = np.linspace(0.0, 25.0, 501)

    def triple(s, scale):
        exact = {n: scale * np.abs(getattr(linear_gains(s, f), n)) ** 2 * road.psd(f) for n in INDICES}
        return s, road, RoadRun(BatchRecord({n: COMMON for n in INDICES}), f, exact, np.zeros(1), {}, 0.0, NO_VALVE)

    a, b, high = DEFAULTS.traditional, DEFAULTS.p_foib, np.where(f >= 1.0, 1.2, 1.0)
    assert psd_band_tolerance([[triple(a, 1.0), triple(b, 1.0)]], pb.PSD_BANDS) == pytest.approx(0.0, abs=1e-12)
    assert psd_band_tolerance([[triple(a, high), triple(b, 1.0)]], pb.PSD_BANDS) == pytest.approx(0.2, rel=1e-9)
    assert psd_band_tolerance([[triple(a, high), triple(b, high)]], pb.PSD_BANDS) == pytest.approx(0.0, abs=1e-12)
    assert psd_band_tolerance([[triple(a, high)], [triple(b, 1.0)]], pb.PSD_BANDS) == 0.0  # two records: no pair


def test_each_figure_uses_its_own_averaging_tolerance(monkeypatch):
    """Figure 9's measured 0.01 % decides the 0.1 % fall that the largest tolerance (0.3 %) leaves open."""
    tol = Tolerances(1e-6, 0.003, 0.1, {"Figure 9": 1e-4})
    assert tol.averaging("Figure 9") == 1e-4 and tol.averaging("Figure 8") == 0.003 and tol.averaging() == 0.003
    assert tol.peak(False, True, figure="Figure 9") == pytest.approx(1e-4 + 1e-6, rel=1e-12)
    sa = (1.05, 1.02, 1.0, 0.999)
    monkeypatch.setattr(hp, "_grid", lambda figure: np.linspace(0.01, 0.1, len(sa)))
    monkeypatch.setattr(hp, "_sa_over", lambda column, figure, values: _tables(sa))
    monkeypatch.setattr(hp, "_passive_at", lambda column, figure, lam: _table(1.0))
    judged = hp._fig9_ba_high(Data(None, None, {}, {}, tol), DEFAULTS)
    assert judged.verdict == v.AGREES and judged.tolerance.startswith("0.0101 %"), judged
    assert hp._fig9_ba_high(_data(_study({})), DEFAULTS).verdict == v.UNRESOLVED


def test_points_the_paper_does_not_use_are_ours():
    from fosusp_fmu.reproduce.settings import LARGEST_PAPER_RATIO, paper_uses

    assert paper_uses({"lambda_max": LARGEST_PAPER_RATIO}) and not paper_uses({"lambda_max": 0.3})
    assert paper_uses({"lambda_max": 0.1, "lambda_min": 0.08, "control": 1})
    assert not paper_uses({"lambda_max": 0.1, "lambda_min": 0.1, "control": 1})  # the valve no longer switches
    assert paper_uses({"lambda_max": 0.1, "lambda_min": 0.1, "control": 0})  # a P-FOIB is a P-FOIB


# --- the random-road sweep rules (Figures 13-15) ------------------------------------------------------------
def _sweep(figure: str, parameter: str, values, levels, passive_levels=None, noise: float = 1e-3):
    """A synthetic sweep of the default SA-FOIB: one run per value at the given mean-square levels (per
    index or one for all), and its P-FOIB counterparts' runs on the same road."""
    from fosusp_fmu.reproduce.random_road import RoadSweep

    base = DEFAULTS.sa_foib
    cases = [base.with_(**{parameter: float(x)}) for x in values]
    passive = [_run(p, noise=noise) for p in passive_levels] if passive_levels else []
    return RoadSweep(figure, "defaults", parameter, tuple(values), cases, [_run(x, noise=noise) for x in levels],
                     [], passive)


def _road_data(*sweeps) -> Data:
    from fosusp_fmu.reproduce.random_road import RandomRoadStudy

    return Data(None, None, {"defaults": RandomRoadStudy(DEFAULTS, {s.figure: s for s in sweeps}, {})}, {},
                Tolerances(1e-6, 0.003, 0.1))


SA_VS_P = {"body_acceleration": 1.02 ** 2, "suspension_deflection": 0.98 ** 2, "wheel_dynamic_load": 0.98 ** 2}
"""Mean-square levels of an SA-FOIB 2 % above its P-FOIB in BA and 2 % below in SDD and WDL (as claimed)."""


@pytest.mark.parametrize("levels, expected", [
    (SA_VS_P, v.AGREES), ({n: 1.0 for n in INDICES}, v.UNRESOLVED),
    ({**SA_VS_P, INDICES[0]: 0.98 ** 2}, v.IN_PART), ({n: 1.0 / x for n, x in SA_VS_P.items()}, v.DIFFERS)])
def test_sa_foib_against_p_foib_is_paired(levels, expected):
    """2 % apart on a road whose batch-to-batch spread is 30 %: no single run's interval separates them,
    the paired one does.  λmax = 0.3 is ours (beyond the paper's captions) and is left out even when it
    points the other way; λmin = λmax (Figure 15's last point) is the P-FOIB itself and is skipped."""
    fig14 = _sweep("Figure 14", "lambda_max", (0.05, 0.1, 0.2, 0.3), [levels] * 3 + [{n: 1.0 / x for n, x in
                                                                                      SA_VS_P.items()}],
                   passive_levels=[1.0] * 4)
    fig15 = _sweep("Figure 15", "lambda_min", (0.0, 0.05, 0.1), [levels] * 3, passive_levels=[1.0] * 3)
    judgement = rc._versus_passive(_road_data(fig14, fig15), DEFAULTS)
    assert judgement.verdict == expected, judgement.text
    assert "without our points λmax 0.3" in judgement.text
    assert "of 4 SA-FOIB" in judgement.text  # 3 of Figure 14 + 2 switching of Figure 15, one shared (λmax 0.1, λmin 0)
    single, passive = fig14.runs[0].record.rms(INDICES[0]), fig14.passive_runs[0].record.rms(INDICES[0])
    assert single.low < passive.value < single.high  # unpaired, nothing would be decided


def test_road_trend_rests_on_the_papers_points_only():
    """BA rising over the paper's λmax and falling at our 0.3: the verdict is the paper's points' (increasing),
    and the text says what our point would make of it."""
    sweep = _sweep("Figure 14", "lambda_max", (0.05, 0.1, 0.2, 0.3), [1.0, 1.05, 1.1, 0.9])
    judgement = rc._road_trend("Figure 14", INDICES[:1], v.INC)(_road_data(sweep), DEFAULTS)
    assert judgement.verdict == v.AGREES, judgement.text
    assert "without our points lambda_max 0.3; with them: differs" in judgement.text
    flat = _sweep("Figure 14", "lambda_max", (0.05, 0.1, 0.2), [1.0, 1.0, 1.0], noise=0.05)
    assert rc._road_trend("Figure 14", INDICES[:1], v.INC)(_road_data(flat), DEFAULTS).verdict == v.UNRESOLVED
    falling = _sweep("Figure 14", "lambda_max", (0.05, 0.1, 0.2), [1.1, 1.05, 1.0])
    assert rc._road_trend("Figure 14", INDICES[:1], v.INC)(_road_data(falling), DEFAULTS).verdict == v.DIFFERS


@pytest.mark.parametrize("levels, expected", [
    ([1.2, 1.0, 1.1, 1.2], v.AGREES),  # minimum at μ 1.2, interior
    ([1.0, 1.1, 1.2, 1.3], v.DIFFERS),  # minimum at the sweep's end
    ([1.2, 1.1, 1.0, 1.2], v.DIFFERS)])  # interior, but at μ 1.3 and 1.2 decidedly above it
def test_road_minimum_is_near_the_papers_order(levels, expected):
    """The BA minimum claimed near μ = 1.2 (± 0.1): decided by the paired intervals."""
    sweep = _sweep("Figure 13", "mu", (1.1, 1.2, 1.4, 1.5), levels)
    judgement = rc._road_minimum(INDICES[:1])(_road_data(sweep), DEFAULTS)
    assert judgement.verdict == expected, judgement.text


# --- absolute values, the GA's goal, convergence ----------------------------------------------------------
def test_absolute_values_within_the_papers_rounding_and_the_fit_target():
    from fosusp_fmu.design.report import PAPER_TABLE_4

    def steady(factor: float, spread: float) -> RoadRun:
        """A run at factor x the paper's RMS whose batches differ by ``spread`` (relative, alternating)."""
        wobble = 1.0 + spread * np.resize([1.0, -1.0], 10)
        ms = {n: (factor * getattr(PAPER_TABLE_4["SA-FOIB"], n)) ** 2 * wobble for n in INDICES}
        return RoadRun(BatchRecord(ms), FREQUENCY, {}, np.zeros(1), {}, 0.0, NO_VALVE)

    rule = pn._absolute("SA-FOIB", "SA-FOIB")
    assert rule(_data(_study({"SA-FOIB": steady(1.0, 1e-6)})), DEFAULTS).verdict == v.AGREES
    # 1 % above: beyond a narrow interval and the paper's rounding, within a wide one (batches 10 % apart)
    assert rule(_data(_study({"SA-FOIB": steady(1.01, 1e-6)})), DEFAULTS).verdict == v.DIFFERS
    assert rule(_data(_study({"SA-FOIB": steady(1.01, 0.1)})), DEFAULTS).verdict == v.AGREES
    # the traditional suspension is linear: its exact RMS is read, and in a matched column it is the fit target
    trad = pn._absolute("traditional", "traditional")
    study = _study({"traditional": _run(1.0)})
    assert "(exact)" in trad(_data(study), DEFAULTS).text
    matched = DEFAULTS.__class__("matched", DEFAULTS.baseline, DEFAULTS.road)
    assert trad(Data(None, None, {}, {"matched": study}, Tolerances(1e-6, 0.003, 0.1)), matched).verdict \
        == v.FIT_TARGET


@pytest.mark.parametrize("factor, expected", [(0.95, v.AGREES), (1.05, v.DIFFERS), (1.0, v.UNRESOLVED)])
def test_the_gas_goal_is_judged_on_the_papers_design(factor, expected):
    """BA and WDL of the paper's design against the unoptimised SA-FOIB and the traditional, paired."""
    runs = {o: _run(1.0) for o in ("traditional", "SA-FOIB")}
    runs[PAPER_DESIGN] = _run(factor ** 2, noise=1e-4 if factor != 1.0 else 1e-2)
    runs[OUR_OPTIMUM] = _run(0.5)  # very different, never read
    assert rc._goal(_data(_study(runs)), DEFAULTS).verdict == expected


def _ga_study(bests, noise: float):
    from types import SimpleNamespace

    history = [SimpleNamespace(best=(b,)) for b in bests]
    c = DEFAULTS
    return DesignStudy(c, SimpleNamespace(history=history), {}, {}, {}, {}, Interval(0.0, -noise, noise), c.road)


def test_convergence_at_the_papers_generation_within_the_noise():
    """Converged at the paper's 18th generation: what the GA still gains after it is within J's noise."""
    gen = op.PAPER_GA_GENERATIONS
    settles = [2.0 - 0.01 * min(k, gen - 1) for k in range(gen + 5)]  # best from the 18th (index 17) on
    assert op._convergence(_data(_ga_study(settles, 1e-3)), DEFAULTS).verdict == v.AGREES
    keeps_going = [2.0 - 0.01 * k for k in range(gen + 5)]  # 0.04 gained after it, noise 0.001
    assert op._convergence(_data(_ga_study(keeps_going, 1e-3)), DEFAULTS).verdict == v.DIFFERS
    short = op._convergence(_data(_ga_study(settles[:8], 1e-3)), DEFAULTS)
    assert short.verdict == v.NOT_REPRODUCIBLE and "fewer generations" in short.text


# --- harmonic rules built from several sequences -------------------------------------------------------------
def _tables(values):
    return [_table(x) for x in values]


@pytest.mark.parametrize("sa, expected", [
    ((1.05, 1.02, 0.97, 0.95), v.AGREES),  # first larger, last smaller, no rise after the largest
    ((1.05, 1.02, 1.0, 0.999), v.UNRESOLVED),  # the last not decidedly smaller (tolerance 0.3 %)
    ((0.95, 1.02, 0.97, 0.99), v.IN_PART),  # first smaller and a rise after the largest; the last smaller
    ((0.95, 0.97, 1.02, 1.05), v.DIFFERS)])  # first smaller, last larger
def test_fig9_ba_high_peak_first_larger_then_smaller(monkeypatch, sa, expected):
    """SA-FOIB over the P-FOIB of the same λmax (here all 1): ratios against the claimed larger-then-smaller."""
    monkeypatch.setattr(hp, "_grid", lambda figure: np.linspace(0.01, 0.1, len(sa)))
    monkeypatch.setattr(hp, "_sa_over", lambda column, figure, values: _tables(sa))
    monkeypatch.setattr(hp, "_passive_at", lambda column, figure, lam: _table(1.0))
    judgement = hp._fig9_ba_high(_data(_study({}), 0.1), DEFAULTS)
    assert judgement.verdict == expected, judgement.text


@pytest.mark.parametrize("sa, expected, crossing", [
    ((0.95, 0.99, 1.03, 1.06), v.AGREES, "it exceeds 1 from λmin 0.0333"),  # rising, larger at the end
    ((0.95, 0.97, 0.98, 0.99), v.IN_PART, ""),  # rising, but smaller than the traditional at the end
    ((1.06, 1.03, 0.99, 0.95), v.DIFFERS, "")])
def test_fig10_ba_high_peak_against_the_traditional(monkeypatch, sa, expected, crossing):
    grid = np.linspace(0.0, 0.08, len(sa))
    monkeypatch.setattr(hp, "_grid", lambda figure: grid)
    monkeypatch.setattr(hp, "_sa_over", lambda column, figure, values: _tables(sa))
    monkeypatch.setattr(hp, "_passive_at", lambda column, figure, lam: _table(1.0))
    judgement = hp._fig10_ba_high_vs_traditional(_data(_study({})), DEFAULTS)
    assert judgement.verdict == expected, judgement.text
    assert crossing in judgement.text


def test_fig8_like_the_passive_compares_shapes(monkeypatch):
    """The same shapes agree; one flat within its tolerance is not resolved; opposite shapes differ."""
    tol = Tolerances(1e-4, 0.003, 0.1)
    data = Data(None, None, {}, {}, tol)

    def judged(sa, pf):
        monkeypatch.setattr(hp, "_fig8", lambda d, c: _tables(sa))
        monkeypatch.setattr(hp, "_fig3", lambda d, c: _tables(pf))
        return hp._fig8_like_passive(data, DEFAULTS).verdict

    assert judged((1.0, 0.9, 0.8), (1.0, 0.95, 0.9)) == v.AGREES
    assert judged((1.0, 0.999, 0.998), (1.0, 0.95, 0.9)) == v.UNRESOLVED  # 0.2 % within the 0.3 % tolerance
    assert judged((0.8, 0.9, 1.0), (1.0, 0.95, 0.9)) == v.DIFFERS


def test_averaging_tolerance_is_the_largest_error_at_the_peaks():
    """An FMU sweep 1 % above the averaging solution everywhere: |averaging / FMU - 1| = 1 - 1/1.01."""
    from fosusp_fmu.reproduce.harmonic import CurveSet, gains, peaks_of
    from fosusp_fmu.reproduce.settings import HARMONIC_FREQUENCIES
    from fosusp_fmu.reproduce.claims.harmonic_peaks import averaging_peak_tolerance
    from fosusp_fmu.studies.sweeps import FrequencyResponse

    s = DEFAULTS.sa_foib
    f = np.geomspace(0.5, 20.0, 36)
    fmu = FrequencyResponse(s, f, {n: 1.01 * g for n, g in gains(s, f).items()}, {})
    analytical = gains(s)
    curve = CurveSet("x", s, analytical, peaks_of(HARMONIC_FREQUENCIES, analytical), fmu)
    assert averaging_peak_tolerance([curve]) == pytest.approx(1.0 - 1.0 / 1.01, rel=1e-9)
