"""Tests of the intact-stability criteria engine (trihydro.stability.criteria).

Reference values are computed independently: closed-form integrals of smooth curves
(with tolerances from the trapezoid / interpolation error bounds of the sampling step),
hand sums over exactly piecewise-linear curves, and the 2008 IS Code tables read by hand.
"""
from __future__ import annotations

import csv
import io
import json
import math

import numpy as np
import pytest

from trihydro.stability.criteria import (
    GZCurve, CriterionResult, WeatherInput, load_criteria, load_weather, evaluate,
    results_to_rows, overall_pass, area_under, gz_max, gz_max_between,
    angle_of_vanishing_stability, crossing_angles, equilibrium_heel, first_peak,
    factor_x1, factor_x2, factor_k, factor_s, factor_r, roll_period,
    roll_period_coefficient, roll_angle, wind_heeling_levers, weather_criterion,
    BUNDLED_CRITERIA,
)
from trihydro.errors import TrihydroError

RAD = math.pi / 180.0
G = 9.81


def sine_curve(amp, step=0.5, end=90.0, **kw):
    """GZ = amp·sin(2φ) sampled every ``step`` degrees; max at 45°, vanishes at 90°."""
    h = np.arange(0.0, end + step / 2, step)
    return GZCurve(h, amp * np.sin(2 * h * RAD), **kw)


def sine_area(amp, a_deg, b_deg):
    """Closed form ∫_a^b amp·sin 2φ dφ = amp/2 (cos 2a − cos 2b)."""
    return 0.5 * amp * (math.cos(2 * a_deg * RAD) - math.cos(2 * b_deg * RAD))


def interp_area_bound(amp, step_deg, a_deg, b_deg):
    """Bound on |∫(f − L)| for the linear interpolant L of f = amp·sin 2φ:
    max|f − L| <= h² max|f''| / 8 with f'' = −4 amp sin 2φ."""
    h = step_deg * RAD
    return h * h * 4 * amp / 8 * abs(b_deg - a_deg) * RAD


def by_id(results):
    return {r.id: r for r in results}


def write(tmp_path, name, text):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


# Piecewise-linear test curve, exact for every primitive.
PL_HEEL = np.array([0.0, 10.0, 20.0, 30.0, 40.0])
PL_GZ = np.array([0.0, 0.1, 0.3, 0.4, 0.2])


# ---------------------------------------------------------------------------------------
# area_under
# ---------------------------------------------------------------------------------------

def test_area_piecewise_linear_is_exact():
    # Hand sum (m·deg): [5,10] ½(0.05+0.1)·5 + [10,20] ½(0.1+0.3)·10
    #                 + [20,30] ½(0.3+0.4)·10 + [30,35] ½(0.4+0.3)·5
    hand = (0.5 * (0.05 + 0.1) * 5 + 0.5 * (0.1 + 0.3) * 10 + 0.5 * (0.3 + 0.4) * 10
            + 0.5 * (0.4 + 0.3) * 5) * RAD
    assert area_under(PL_HEEL, PL_GZ, 5.0, 35.0) == pytest.approx(hand, rel=1e-14)
    # Inside one segment: a trapezoid of interpolated ends.
    assert area_under(PL_HEEL, PL_GZ, 12.0, 18.0) == pytest.approx(
        0.5 * (0.14 + 0.26) * 6 * RAD, rel=1e-14)


def test_area_signs_and_additivity():
    assert area_under(PL_HEEL, PL_GZ, 35.0, 5.0) == pytest.approx(
        -area_under(PL_HEEL, PL_GZ, 5.0, 35.0), rel=1e-15)
    assert area_under(PL_HEEL, PL_GZ, 17.0, 17.0) == 0.0
    rng = np.random.default_rng(1)
    for a, b, c in np.sort(rng.uniform(0, 40, size=(20, 3)), axis=1):
        assert area_under(PL_HEEL, PL_GZ, a, b) + area_under(PL_HEEL, PL_GZ, b, c) == \
            pytest.approx(area_under(PL_HEEL, PL_GZ, a, c), rel=1e-12, abs=1e-15)


def test_area_out_of_range_raises():
    with pytest.raises(TrihydroError, match="outside the GZ curve's range"):
        area_under(PL_HEEL, PL_GZ, 0.0, 45.0)


@pytest.mark.parametrize("a,b", [(0.0, 30.0), (0.0, 40.0), (30.0, 40.0), (7.3, 41.9)])
def test_area_sine_within_trapezoid_bound(a, b):
    amp, step = 0.8, 1.0
    c = sine_curve(amp, step)
    got = area_under(c.heel_deg, c.gz, a, b)
    exact = sine_area(amp, a, b)
    assert abs(got - exact) <= interp_area_bound(amp, step, a, b)


def test_area_sine_error_matches_euler_maclaurin_term():
    # Node-aligned bounds: trapezoid error = −h²/12 (f'(b) − f'(a)) + O(h⁴).
    amp, step, a, b = 0.8, 1.0, 0.0, 30.0
    c = sine_curve(amp, step)
    err = area_under(c.heel_deg, c.gz, a, b) - sine_area(amp, a, b)
    h = step * RAD
    fp = lambda d: 2 * amp * math.cos(2 * d * RAD)  # noqa: E731
    leading = h * h / 12 * (fp(b) - fp(a))
    assert err == pytest.approx(leading, rel=1e-3)
    assert abs(err) <= h * h / 12 * 4 * amp * (b - a) * RAD


# ---------------------------------------------------------------------------------------
# gz_max, angle of vanishing stability, crossings, equilibria, peaks
# ---------------------------------------------------------------------------------------

def test_gz_max_and_between():
    c = GZCurve(PL_HEEL, PL_GZ)
    assert gz_max(c) == (0.4, 30.0)
    assert gz_max_between(PL_HEEL, PL_GZ, 32.0, 40.0) == pytest.approx((0.36, 32.0))
    assert gz_max_between(PL_HEEL, PL_GZ, 12.0, 18.0) == pytest.approx((0.26, 18.0))


def test_angle_of_vanishing_stability():
    h = np.array([0.0, 10.0, 20.0, 30.0, 40.0, 50.0])
    g = np.array([0.0, -0.05, 0.1, 0.3, 0.1, -0.1])  # negative GM: upward zero first
    # Downward crossing on [40, 50]: 40 + 10·0.1/0.2 = 45°.
    assert angle_of_vanishing_stability(GZCurve(h, g)) == pytest.approx(45.0)
    assert angle_of_vanishing_stability(GZCurve(PL_HEEL, PL_GZ)) is None
    g2 = np.array([0.0, 0.1, 0.2, 0.0, -0.1, -0.2])  # GZ = 0 exactly at a sample
    assert angle_of_vanishing_stability(GZCurve(h, g2)) == 30.0


def test_crossing_angles_constant_arm_exact():
    roots, dirs = crossing_angles(PL_HEEL, PL_GZ, 0.25, return_direction=True)
    # Up on [10, 20]: 10 + 10·0.15/0.2 = 17.5; down on [30, 40]: 30 + 10·0.15/0.2 = 37.5.
    assert roots == pytest.approx([17.5, 37.5])
    assert list(dirs) == [1.0, -1.0]
    assert crossing_angles(PL_HEEL, PL_GZ, 0.25, start_deg=20.0) == pytest.approx([37.5])
    # A touch (GZ = arm at the peak sample only) is not a crossing.
    assert crossing_angles(PL_HEEL, PL_GZ, 0.4).size == 0
    # Passing through the arm exactly at a sample counts once, at that sample.
    assert crossing_angles(PL_HEEL, PL_GZ, 0.3) == pytest.approx([20.0, 35.0])


def test_crossing_angles_cos_arm_residual():
    arm0 = 0.3  # 0.3 cos φ: above GZ at 10° and 40°, below it at 20° and 30°
    arm = lambda d: arm0 * np.cos(d * RAD)  # noqa: E731
    roots, dirs = crossing_angles(PL_HEEL, PL_GZ, arm, return_direction=True)
    assert list(dirs) == [1.0, -1.0]
    resid = np.interp(roots, PL_HEEL, PL_GZ) - arm(roots)
    assert np.all(np.abs(resid) < 1e-12)
    assert 10.0 < roots[0] < 20.0 and 30.0 < roots[1] < 40.0


def test_equilibrium_heel():
    assert equilibrium_heel(PL_HEEL, PL_GZ, 0.25) == pytest.approx(17.5)
    assert equilibrium_heel(PL_HEEL, PL_GZ, 0.0) == 0.0
    assert equilibrium_heel(PL_HEEL, PL_GZ, 0.5) is None  # arm above GZmax: capsize
    # Negative GM: with no arm the ship lolls to the upward zero crossing.
    h = np.array([0.0, 10.0, 20.0, 30.0])
    g = np.array([0.0, -0.05, 0.15, 0.3])
    assert equilibrium_heel(h, g, 0.0) == pytest.approx(10.0 + 10.0 * 0.05 / 0.2)


def test_first_peak():
    h = np.array([0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0])
    g = np.array([0.0, 0.3, 0.5, 0.4, 0.6, 0.3, 0.0])
    assert first_peak(h, g) == (0.5, 20.0)
    # A dip shallower than the prominence is noise: the first peak is then the global one.
    g_noise = np.array([0.0, 0.3, 0.5, 0.4995, 0.6, 0.3, 0.0])
    assert first_peak(h, g_noise, prominence=1e-3) == (0.6, 40.0)
    # Plateau: its first angle.
    g_flat = np.array([0.0, 0.3, 0.5, 0.5, 0.2, 0.1, 0.0])
    assert first_peak(h, g_flat) == (0.5, 20.0)
    # Rising to the end: the last sample.
    assert first_peak(PL_HEEL[:4], PL_GZ[:4]) == (0.4, 30.0)


def test_gzcurve_validation():
    with pytest.raises(TrihydroError, match="strictly increasing"):
        GZCurve([0, 10, 10], [0, 1, 2])
    with pytest.raises(TrihydroError, match="same length"):
        GZCurve([0, 10, 20], [0, 1])
    with pytest.raises(TrihydroError, match="finite"):
        GZCurve([0, 10, 20], [0, float("nan"), 1])
    with pytest.raises(TrihydroError, match="must contain 0"):
        GZCurve([5, 10, 20], [0, 1, 2])
    with pytest.raises(TrihydroError, match="displacement"):
        GZCurve([0, 10], [0, 1], displacement=-1.0)


# ---------------------------------------------------------------------------------------
# IS Code 2.2 with the bundled file
# ---------------------------------------------------------------------------------------

def test_bundled_file_loads():
    rules = load_criteria(None)
    assert rules.source == BUNDLED_CRITERIA.name
    assert [c.id for c in rules] == ["area_0_30", "area_0_40", "area_30_40", "gz_30",
                                     "angle_gz_max", "gm0", "weather_phi0", "weather_areas"]
    assert all(c.reference.startswith("2008 IS Code, Part A, 2.") for c in rules)
    assert rules.gust_factor == 1.5 and rules.phi2_max == 50.0


@pytest.mark.parametrize("cid,required,closed_form", [
    ("area_0_30", 0.055, lambda amp: sine_area(amp, 0, 30)),
    ("area_0_40", 0.09, lambda amp: sine_area(amp, 0, 40)),
    ("area_30_40", 0.03, lambda amp: sine_area(amp, 30, 40)),
])
@pytest.mark.parametrize("factor,passes", [(1.05, True), (0.95, False)])
def test_area_criteria_pass_fail(cid, required, closed_form, factor, passes):
    amp = factor * required / closed_form(1.0)
    res = by_id(evaluate(None, sine_curve(amp, gm0=2 * amp)))[cid]
    assert res.required == required
    assert res.actual == pytest.approx(closed_form(amp), abs=interp_area_bound(amp, 0.5, 0, 40))
    assert res.passed is passes
    assert res.margin == pytest.approx(res.actual - required)
    assert (res.margin >= 0) is passes


@pytest.mark.parametrize("amp,passes", [(0.21, True), (0.19, False)])
def test_gz_30_pass_fail(amp, passes):
    res = by_id(evaluate(None, sine_curve(amp, gm0=2 * amp)))["gz_30"]
    assert res.actual == pytest.approx(amp)  # max of amp·sin 2φ over φ >= 30° at 45°
    assert res.details["at_deg"] == 45.0
    assert res.passed is passes


def test_gz_30_is_at_or_beyond():
    # GZ(30°) = 0.15 < 0.2 but GZ(40°) = 0.25: the Code's "at 30° or greater" passes.
    h = np.array([0.0, 15.0, 30.0, 40.0, 60.0])
    g = np.array([0.0, 0.1, 0.15, 0.25, 0.0])
    res = by_id(evaluate(None, GZCurve(h, g, gm0=0.5)))["gz_30"]
    assert res.passed and res.actual == 0.25 and res.details["at_deg"] == 40.0
    at = load_criteria({"criterion": [{"id": "gz_at_30", "type": "gz_at", "angle": 30,
                                       "mode": "at", "required": 0.2}]})
    r_at = evaluate(at, GZCurve(h, g))[0]
    assert r_at.actual == 0.15 and r_at.passed is False
    # upto limits the search: max over [30°, 35°] is GZ(35°) = 0.2.
    upto = load_criteria({"criterion": [{"id": "g", "type": "gz_at", "angle": 30,
                                         "upto": 35, "required": 0.2}]})
    assert evaluate(upto, GZCurve(h, g))[0].actual == pytest.approx(0.2)


@pytest.mark.parametrize("peak_deg,passes", [(26.0, True), (24.0, False)])
def test_angle_of_max_pass_fail(peak_deg, passes):
    h = np.array([0.0, 10.0, peak_deg, 60.0, 80.0])
    g = np.array([0.0, 0.2, 0.5, 0.2, -0.1])
    res = by_id(evaluate(None, GZCurve(h, g, gm0=1.0)))["angle_gz_max"]
    assert res.actual == peak_deg and res.required == 25.0 and res.passed is passes
    assert res.details["gz_max"] == 0.5


def test_angle_of_max_two_peaks_global_and_first():
    # First peak at 20° (deck immersion), global maximum at 40°.
    h = np.array([0.0, 10.0, 20.0, 30.0, 40.0, 60.0, 80.0])
    g = np.array([0.0, 0.3, 0.5, 0.4, 0.6, 0.2, -0.1])
    glob = by_id(evaluate(None, GZCurve(h, g, gm0=1.0)))["angle_gz_max"]
    assert glob.actual == 40.0 and glob.passed
    first = load_criteria({"criterion": [{"id": "m", "type": "angle_of_max",
                                          "peak": "first", "required": 25}]})
    r = evaluate(first, GZCurve(h, g))[0]
    assert r.actual == 20.0 and r.passed is False and r.details["gz_max"] == 0.5


@pytest.mark.parametrize("gm0,passes", [(0.16, True), (0.14, False)])
def test_gm0_pass_fail(gm0, passes):
    res = by_id(evaluate(None, sine_curve(0.5, gm0=gm0)))["gm0"]
    assert res.actual == gm0 and res.passed is passes
    assert res.margin == pytest.approx(gm0 - 0.15)


def test_gm0_missing_is_not_evaluated():
    res = by_id(evaluate(None, sine_curve(0.5)))["gm0"]
    assert res.passed is None and res.actual is None and "gm0" in res.notes[0]


def test_theta_f_cuts_the_30_40_area():
    amp, tf = 0.4, 35.0
    res = by_id(evaluate(None, sine_curve(amp, gm0=0.8, theta_f=tf)))
    tol = interp_area_bound(amp, 0.5, 0, 40)
    assert res["area_30_40"].details == {"from_deg": 30.0, "to_deg": tf}
    assert res["area_30_40"].actual == pytest.approx(sine_area(amp, 30, tf), abs=tol)
    assert res["area_0_40"].actual == pytest.approx(sine_area(amp, 0, tf), abs=tol)
    assert res["area_0_30"].actual == pytest.approx(sine_area(amp, 0, 30), abs=tol)
    # theta_f beyond 40° does not cut.
    far = by_id(evaluate(None, sine_curve(amp, gm0=0.8, theta_f=55.0)))
    assert far["area_30_40"].details["to_deg"] == 40.0


def test_theta_f_below_30_gives_zero_area_and_fails():
    res = by_id(evaluate(None, sine_curve(1.0, gm0=2.0, theta_f=25.0)))["area_30_40"]
    assert res.actual == 0.0 and res.passed is False and "area = 0" in res.notes[0]


def test_all_pass_curve_without_weather_is_incomplete():
    res = evaluate(None, sine_curve(1.0, gm0=2.0))
    assert all(r.passed for r in res[:6])
    assert [r.passed for r in res[6:]] == [None, None]
    assert res.passed is None and res.complete is False and overall_pass(res) is None
    assert "no weather-criterion input" in res[6].notes[0]


def test_overall_fail_dominates():
    res = evaluate(None, sine_curve(0.1, gm0=0.2))
    assert res.passed is False


# ---------------------------------------------------------------------------------------
# Weather criterion: tables and formulas
# ---------------------------------------------------------------------------------------

# The 2008 IS Code tables 2.3.4-1..4, transcribed here by hand.
X1_ROWS = [(2.4, 1.0), (2.5, 0.98), (2.6, 0.96), (2.7, 0.95), (2.8, 0.93), (2.9, 0.91),
           (3.0, 0.90), (3.1, 0.88), (3.2, 0.86), (3.4, 0.82), (3.5, 0.80)]
X2_ROWS = [(0.45, 0.75), (0.50, 0.82), (0.55, 0.89), (0.60, 0.95), (0.65, 0.97),
           (0.70, 1.00)]
K_ROWS = [(0.0, 1.0), (1.0, 0.98), (1.5, 0.95), (2.0, 0.88), (2.5, 0.79), (3.0, 0.74),
          (3.5, 0.72), (4.0, 0.70)]
S_ROWS = [(6, 0.100), (7, 0.098), (8, 0.093), (12, 0.065), (14, 0.053), (16, 0.044),
          (18, 0.038), (20, 0.035)]


@pytest.mark.parametrize("x,y", X1_ROWS)
def test_x1_at_rows(x, y):
    assert factor_x1(x) == pytest.approx(y, abs=1e-12)


@pytest.mark.parametrize("x,y", X2_ROWS)
def test_x2_at_rows(x, y):
    assert factor_x2(x) == pytest.approx(y, abs=1e-12)


@pytest.mark.parametrize("x,y", K_ROWS)
def test_k_at_rows(x, y):
    # Ratio A_k·100/(L·B) = x with L = 100, B = 20: A_k = 20 x.
    assert factor_k("keels", 20.0 * x, 100.0, 20.0) == pytest.approx(y, abs=1e-12)


@pytest.mark.parametrize("x,y", S_ROWS)
def test_s_at_rows(x, y):
    assert factor_s(x) == pytest.approx(y, abs=1e-12)


def test_tables_between_rows_and_clamped():
    assert factor_x1(2.75) == pytest.approx(0.94)
    assert factor_x1(3.3) == pytest.approx(0.84)      # row absent from the Code's table
    assert factor_x1(1.8) == 1.0 and factor_x1(6.0) == 0.80
    assert factor_x2(0.625) == pytest.approx(0.96)
    assert factor_x2(0.30) == 0.75 and factor_x2(0.9) == 1.0
    assert factor_k("keels", 20 * 1.25, 100, 20) == pytest.approx(0.965)
    assert factor_k("keels", 20 * 9.0, 100, 20) == 0.70
    assert factor_s(10.0) == pytest.approx(0.079)
    assert factor_s(13.0) == pytest.approx(0.059)
    assert factor_s(3.0) == 0.100 and factor_s(30.0) == 0.035
    assert factor_k("round") == 1.0 and factor_k("sharp") == 0.7
    with pytest.raises(TrihydroError):
        factor_k("square")


def test_roll_formulas():
    assert factor_r(7.0, 6.0) == pytest.approx(0.73 + 0.6 * 1.0 / 6.0)
    assert roll_period_coefficient(16.5, 6.0, 100.0) == pytest.approx(
        0.373 + 0.023 * 2.75 - 0.043)
    c = 0.373 + 0.023 * 2.75 - 0.043
    assert roll_period(16.5, 6.0, 100.0, 1.5) == pytest.approx(2 * c * 16.5 / math.sqrt(1.5))
    assert roll_angle(0.965, 0.94, 0.96, 0.83, 0.079) == pytest.approx(
        109 * 0.965 * 0.94 * 0.96 * math.sqrt(0.83 * 0.079))
    with pytest.raises(TrihydroError):
        roll_period(16.5, 6.0, 100.0, -0.1)
    with pytest.raises(TrihydroError):
        roll_angle(1, 1, 1, -0.2, 0.05)


def test_wind_levers():
    lw1, lw2 = wind_heeling_levers(504.0, 900.0, 6.0, 1400.0)
    assert lw1 == pytest.approx(504.0 * 900.0 * 6.0 / (1000.0 * 9.81 * 1400.0), rel=1e-15)
    assert lw2 == pytest.approx(1.5 * lw1, rel=1e-15)
    assert wind_heeling_levers(300.0, 900.0, 6.0, 1400.0)[0] == pytest.approx(lw1 * 300 / 504)


# ---------------------------------------------------------------------------------------
# Weather criterion on curves
# ---------------------------------------------------------------------------------------

# Exactly piecewise-linear curve for the weather criterion (mirrored to negative heel).
W_HEEL = np.array([0.0, 10.0, 30.0, 60.0, 80.0, 90.0])
W_GZ = np.array([0.0, 0.5, 1.0, 1.0, 0.0, -0.25])


def pl_weather_input(lw1=0.2, phi1=14.0, displacement=1000.0):
    p, z = 504.0, 5.0
    area = lw1 * 1000.0 * G * displacement / (p * z)  # so that P A Z/(1000 g Δ) = lw1
    return {"wind": {"area": area, "lever": z, "pressure": p},
            "ship": {"length_wl": 100.0, "breadth": 16.0, "draft": 6.0,
                     "block_coefficient": 0.6, "displacement": displacement,
                     "gm": 2.865, "kg": 7.0},
            "roll": {"angle": phi1}}


def test_weather_piecewise_linear_exact():
    curve = GZCurve(W_HEEL, W_GZ, gm0=2.865, theta_d=15.0, displacement=1000.0)
    res = by_id(evaluate(None, curve, weather=pl_weather_input()))
    wr = res["weather_areas"].details
    # GZ = 0.05 φ on [−10°, 10°]: φ0 = 0.2/0.05 = 4°, φa = 0.3/0.05 = 6°;
    # on [60, 80] GZ = 1 − (φ − 60)/20 = 0.3 at φc = 74°; φ2 = min(50, 74) = 50°.
    assert wr["lw1"] == pytest.approx(0.2, rel=1e-14)
    assert wr["phi0"] == pytest.approx(4.0, rel=1e-12)
    assert wr["phi_a"] == pytest.approx(6.0, rel=1e-12)
    assert wr["phi_c"] == pytest.approx(74.0, rel=1e-12)
    assert wr["phi2"] == 50.0 and wr["phi_start"] == pytest.approx(-10.0)
    # a = ∫_{−10}^{6} (0.3 − 0.05φ) dφ = 0.3·16 − 0.025 (36 − 100) = 6.4 m·deg.
    area_a = 6.4 * RAD
    # b = ∫_6^10 (0.05φ − 0.3) + ∫_10^30 (GZ − 0.3) + ∫_30^50 0.7 = 0.4 + 9 + 14 m·deg.
    area_b = (0.4 + (0.5 * (0.5 + 1.0) * 20 - 0.3 * 20) + 0.7 * 20) * RAD
    r = res["weather_areas"]
    assert r.required == pytest.approx(area_a, rel=1e-12)
    assert r.actual == pytest.approx(area_b, rel=1e-12)
    assert r.margin == pytest.approx(area_b - area_a, rel=1e-12) and r.passed
    phi0 = res["weather_phi0"]
    assert phi0.required == pytest.approx(12.0)  # min(16°, 0.8 · 15°)
    assert phi0.actual == pytest.approx(4.0) and phi0.margin == pytest.approx(8.0)
    assert any("not from the 2.3.4 formula" in n for n in r.notes)


def test_weather_criterion_direct_call_matches_evaluate():
    curve = GZCurve(W_HEEL, W_GZ, gm0=2.865, displacement=1000.0)
    direct = weather_criterion(curve, pl_weather_input())
    assert direct.as_dict() == evaluate(None, curve, weather=pl_weather_input()).weather.as_dict()


def test_weather_theta_f_and_phi_c_limit_phi2():
    curve = GZCurve(W_HEEL, W_GZ, theta_f=40.0, displacement=1000.0)
    wr = evaluate(None, curve, weather=pl_weather_input()).weather
    assert wr.phi2 == 40.0
    assert wr.area_b == pytest.approx((0.4 + 9.0 + 0.7 * 10) * RAD, rel=1e-12)
    # Raise the 50° cap: φ2 = φc = 74°;
    # b += ∫_30^60 0.7 + ∫_60^74 (0.7 − (φ − 60)/20) = 21 + 9.8 − 4.9.
    rules = load_criteria({"weather": {"phi2_max": 85.0},
                           "criterion": [{"id": "w", "type": "weather", "check": "areas"}]})
    wr2 = evaluate(rules, GZCurve(W_HEEL, W_GZ), weather=pl_weather_input()).weather
    assert wr2.phi2 == pytest.approx(74.0)
    assert wr2.area_b == pytest.approx((0.4 + 9.0 + 21.0 + 9.8 - 4.9) * RAD, rel=1e-12)


def test_weather_uses_given_negative_branch():
    # An asymmetric curve given down to −30°: no mirroring, its own values are used.
    h = np.concatenate(([-30.0, -10.0], W_HEEL))
    g = np.concatenate(([-0.9, -0.6], W_GZ))
    wr = evaluate(None, GZCurve(h, g), weather=pl_weather_input()).weather
    # a = ∫_{−10}^{0} (0.3 − GZ) + ∫_0^6 (0.3 − 0.05φ) with GZ(−10..0) linear −0.6..0.
    hand = (0.3 * 10 + 0.5 * 0.6 * 10) + (0.3 * 6 - 0.025 * 36)
    assert wr.area_a == pytest.approx(hand * RAD, rel=1e-12)


def test_weather_full_chain_on_sine_curve():
    # Inside the 2.3.5 range: B/d = 2.75, KG/d − 1 = 1/6, T = 10 s.
    B, d, L, KG, cb, Ak = 16.5, 6.0, 100.0, 7.0, 0.625, 1.25 * 100 * 16.5 / 100
    c_roll = 0.373 + 0.023 * (B / d) - 0.043 * (L / 100)
    gm = (2 * c_roll * B / 10.0) ** 2
    amp = gm / 2  # GZ = amp sin 2φ has initial slope 2 amp = GM
    step = 0.1
    curve = sine_curve(amp, step, gm0=gm, displacement=3000.0)
    A, Z = 1200.0, 7.0
    wi = {"wind": {"area": A, "lever": Z},
          "ship": {"length_wl": L, "breadth": B, "draft": d, "block_coefficient": cb,
                   "kg": KG, "bilge_keel_area": Ak}}
    res = by_id(evaluate(None, curve, weather=wi))
    wr = res["weather_areas"].details
    # Tables read by hand: X1(2.75) = 0.94, X2(0.625) = 0.96, k(1.25) = 0.965,
    # s(10 s) = 0.079; r = 0.73 + 0.6·1/6.
    assert wr["X1"] == pytest.approx(0.94) and wr["X2"] == pytest.approx(0.96)
    assert wr["k"] == pytest.approx(0.965) and wr["s"] == pytest.approx(0.079)
    assert wr["T"] == pytest.approx(10.0) and wr["r"] == pytest.approx(0.83)
    phi1 = 109 * 0.965 * 0.94 * 0.96 * math.sqrt(0.83 * 0.079)
    assert wr["phi1"] == pytest.approx(phi1, rel=1e-12)
    lw1 = 504.0 * A * Z / (1000 * G * 3000.0)
    lw2 = 1.5 * lw1
    assert wr["lw1"] == pytest.approx(lw1, rel=1e-14)
    # Closed forms for the smooth curve.
    phi0 = 0.5 * math.degrees(math.asin(lw1 / amp))
    phia = 0.5 * math.degrees(math.asin(lw2 / amp))
    phic = 90.0 - phia
    phi2 = min(50.0, phic)
    phis = phi0 - phi1
    area_a = lw2 * (phia - phis) * RAD - sine_area(amp, phis, phia)
    area_b = sine_area(amp, phia, phi2) - lw2 * (phi2 - phia) * RAD
    # Error bounds of the 0.1° sampling: interpolation error e <= h² 4 amp / 8 moves a
    # crossing by at most e / slope; the areas change by the trapezoid bound plus the
    # moved lower end times the integrand there (the other ends sit where it is 0).
    h = step * RAD
    e = h * h * 4 * amp / 8
    dphi0 = e / (2 * amp * math.cos(2 * phi0 * RAD)) / RAD
    dphia = e / (2 * amp * math.cos(2 * phia * RAD)) / RAD
    assert wr["phi0"] == pytest.approx(phi0, abs=dphi0)
    assert wr["phi_a"] == pytest.approx(phia, abs=dphia)
    assert wr["phi_c"] == pytest.approx(phic, abs=dphia)
    tol_a = interp_area_bound(amp, step, phis, phia) + (lw2 + amp) * dphi0 * RAD
    tol_b = interp_area_bound(amp, step, phia, phi2) + e * dphia * RAD
    assert wr["area_a"] == pytest.approx(area_a, abs=tol_a)
    assert wr["area_b"] == pytest.approx(area_b, abs=tol_b)
    assert res["weather_areas"].passed is (wr["area_b"] >= wr["area_a"])
    assert not any("outside the data range" in n for n in wr["notes"])


def test_weather_capsize_under_steady_wind():
    curve = GZCurve(W_HEEL, W_GZ, displacement=1000.0)
    res = by_id(evaluate(None, curve, weather=pl_weather_input(lw1=1.2)))
    assert res["weather_phi0"].passed is False and res["weather_phi0"].actual is None
    assert res["weather_areas"].passed is False
    assert any("no steady-wind equilibrium" in n for n in res["weather_areas"].notes)


def test_weather_condition_gm_not_positive_fails_the_criterion():
    """A condition's GM <= 0 (a trial of a KG search above the metacentre) is no error
    naming the weather file, which did not give it: no roll period, no φ1, so both checks
    are not met with the reason in their notes; the file's own gm <= 0 stays an error."""
    data = pl_weather_input()
    data["ship"].pop("gm")
    data.pop("roll")
    curve = GZCurve(W_HEEL, W_GZ - 0.1 * np.sin(np.radians(W_HEEL)), gm0=-0.2,
                    displacement=1000.0)
    res = by_id(evaluate(None, curve, weather=data, weather_defaults={"gm": -0.2}))
    for cid in ("weather_phi0", "weather_areas"):
        assert res[cid].passed is False and res[cid].actual is None
        assert any(n.startswith("GM = -0.2 m is not positive: no roll period")
                   and n.endswith("the weather criterion is not met")
                   for n in res[cid].notes), res[cid].notes
    wr = res["weather_areas"].details
    assert wr["phi0"] is None and wr["phi1"] is None and wr["T"] is None
    assert wr["inputs"]["gm"] == {"value": -0.2, "source": "condition"}
    data["ship"]["gm"] = -0.2
    with pytest.raises(TrihydroError, match=r'^w\.toml: \[ship\] key "gm" must be positive, '
                                            r'got -0\.2$'):
        load_weather(data, {"gm": 1.0}, name="w.toml")
    # The condition's other values are the engine's: not blamed on the file.
    data["ship"].pop("gm")
    with pytest.raises(TrihydroError, match=r"^weather criterion: the condition's draft is "
                                            r"0, not positive$"):
        load_weather({"wind": data["wind"]}, dict(data["ship"], gm=1.0, draft=0.0),
                     name="w.toml")
    with pytest.raises(TrihydroError, match=r"^weather criterion: block_coefficient \(from "
                                            r"the condition\) must lie in \(0, 1\], "
                                            r"got 1\.2$"):
        load_weather({"wind": data["wind"]}, dict(data["ship"], gm=1.0,
                                                  block_coefficient=1.2), name="w.toml")


def test_weather_lw2_above_gz():
    # lw1 = 0.8 holds at φ0 = 22°, lw2 = 1.2 never reached: area b = 0.
    curve = GZCurve(W_HEEL, W_GZ, displacement=1000.0)
    wr = evaluate(None, curve, weather=pl_weather_input(lw1=0.8)).weather
    assert wr.phi0 == pytest.approx(10 + 20 * 0.3 / 0.5) and wr.area_b == 0.0
    assert wr.phi_a is None and wr.area_a > 0


def test_weather_symbols_in_area_bounds():
    rules = load_criteria({"criterion": [
        {"id": "residual", "type": "area", "from": "phi0", "to": "phi2", "required": 0.1}]})
    curve = GZCurve(W_HEEL, W_GZ, displacement=1000.0)
    r = evaluate(rules, curve, weather=pl_weather_input())[0]
    assert r.details == {"from_deg": pytest.approx(4.0), "to_deg": 50.0}
    assert r.actual == pytest.approx(area_under(W_HEEL, W_GZ, 4.0, 50.0))
    r_none = evaluate(rules, curve)[0]
    assert r_none.passed is None and "weather" in r_none.notes[0]


def test_weather_curve_errors():
    with pytest.raises(TrihydroError, match="mirrored"):
        evaluate(None, GZCurve([-2.0, 10, 30, 60, 90], [-0.1, 0.5, 1, 1, -0.2]),
                 weather=pl_weather_input())
    only_weather = load_criteria({"criterion": [
        {"id": "w", "type": "weather", "check": "areas"}]})
    with pytest.raises(TrihydroError, match='criterion "w": .*ends at 30°.*extend it'):
        evaluate(only_weather, GZCurve(W_HEEL[:3], W_GZ[:3]), weather=pl_weather_input())


def test_weather_example_file_and_defaults():
    path = BUNDLED_CRITERIA.parent / "weather_example.toml"
    wi = load_weather(path, {"gm": 10.0, "displacement": 1400.0, "breadth": 99.0})
    assert wi.windage_area == 900.0 and wi.windage_lever == 6.0
    assert wi.breadth == 27.5  # the file overrides the hydrostatics
    assert wi.gm == 10.0       # not in the file: from the defaults
    assert wi.bilge == "keels" and wi.bilge_keel_area == 20.0
    assert wi.block_coefficient == pytest.approx(1400.0 / (1.025 * 98.7 * 27.5 * 3.3))
    assert any("overrides 99" in n for n in wi.notes)
    curve = sine_curve(5.0, 0.5, gm0=10.0, displacement=1400.0, theta_d=12.0)
    res = by_id(evaluate(None, curve, weather=path))
    assert res["weather_areas"].passed is not None
    assert any("outside the data range" in n for n in res["weather_areas"].notes)
    assert res["weather_phi0"].required == pytest.approx(0.8 * 12.0)


def test_weather_centroid_height_and_weather_input_object():
    data = pl_weather_input()
    data["wind"] = {"area": 500.0, "centroid_height": 4.0}
    wi = load_weather(data)
    assert wi.windage_lever == pytest.approx(4.0 + 0.5 * 6.0)
    assert wi.wind_pressure == 504.0
    curve = GZCurve(W_HEEL, W_GZ, displacement=1000.0)
    assert evaluate(None, curve, weather=wi).weather.lw1 == pytest.approx(
        504.0 * 500.0 * 7.0 / (1000 * G * 1000.0))
    assert isinstance(wi, WeatherInput)


@pytest.mark.parametrize("mutate,message", [
    (lambda d: d["wind"].pop("area"), r'\[wind\] missing key "area"'),
    (lambda d: d["wind"].update(centroid_height=3.0), 'exactly one of "lever"'),
    (lambda d: d["ship"].update(colour="red"), r'\[ship\] unknown key "colour"'),
    (lambda d: d["ship"].update(kg="7"), r'\[ship\] key "kg" must be a number, got string'),
    (lambda d: d["ship"].update(bilge="flat"), 'key "bilge" must be'),
    (lambda d: d["ship"].pop("kg"), r'\[ship\] missing key "kg"'),
    (lambda d: d["ship"].update(draft=0.0), 'key "draft" must be positive'),
    (lambda d: d.update(sea={}), 'unknown table "sea"'),
    (lambda d: d.update(roll=[1]), '"roll" must be a table'),
    # Values out of their physical range: refused where they are read, naming the key.
    (lambda d: d["wind"].update(pressure=0), r'\[wind\] key "pressure" must be positive'),
    (lambda d: d["wind"].update(lever=-6.0), r'\[wind\] key "lever" must be positive'),
    (lambda d: d["ship"].update(kg=-5), r'\[ship\] key "kg" \(KG above the keel\) must be'),
    (lambda d: d["ship"].update(block_coefficient=7),
     r'\[ship\] key "block_coefficient" must lie in \(0, 1\], got 7'),
    (lambda d: d["ship"].update(bilge_keel_area=-3),
     r'\[ship\] key "bilge_keel_area" must not be negative'),
    (lambda d: d["ship"].update(bilge="flat"),
     r'key "bilge" must be "round", "sharp" or "keels", got \'flat\''),
    (lambda d: d.update(roll={"k": -1}), r'\[roll\] key "k" must be the bilge factor'),
    (lambda d: d.update(roll={"angle": -15}), r'\[roll\] key "angle" must be φ1'),
    (lambda d: d.update(roll={"angle": 400}), r'\[roll\] key "angle" must be φ1'),
    # Contradictory or incomplete bilge data (k of 2.3.4).
    (lambda d: d["ship"].update(bilge="sharp", bilge_keel_area=20.0),
     r'^<weather>: \[ship\] bilge = "sharp" contradicts bilge_keel_area = 20 m² \(A_k > 0 '
     r'means bilge keels: k from Table 2.3.4-3\)$'),
    (lambda d: d["ship"].update(bilge="keels"),
     r'^<weather>: \[ship\] bilge = "keels" needs "bilge_keel_area" \(A_k > 0 m², for k '
     r'of Table 2.3.4-3\), or \[roll\] k$'),
    (lambda d: d["ship"].update(bilge="keels", bilge_keel_area=0.0), r'"keels" needs'),
])
def test_weather_input_validation(mutate, message):
    data = pl_weather_input()
    mutate(data)
    with pytest.raises(TrihydroError, match=message):
        load_weather(data)


def test_weather_bilge_keels_with_k_given_and_override_notes_only_for_a_change(capsys):
    """[roll] k stands for the bilge data; a typed-in value equal to the condition's is
    listed in the overrides but gets no note (docs/criteria.md: a note for each override
    that changes a value)."""
    data = pl_weather_input()
    data["ship"].update(bilge="keels")
    data["roll"] = {"k": 0.9}
    assert load_weather(data).k == 0.9
    data = pl_weather_input()
    capsys.readouterr()
    wi = load_weather(data, {"kg": data["ship"]["kg"], "draft": data["ship"]["draft"] * 1.001})
    assert [o["key"] for o in wi.overrides] == ["draft", "kg"]
    assert [n for n in wi.notes if "overrides" in n] == [
        "<weather>: [ship] draft = %g overrides %g from the condition"
        % (data["ship"]["draft"], data["ship"]["draft"] * 1.001)]
    assert "kg = " not in capsys.readouterr().err


def test_heels_short_of_a_criterion_blame_the_heels():
    with pytest.raises(TrihydroError, match=r'^the GZ curve stops at 20° \(--heel\): '
                                            r'criterion "area_0_30" of is2008.toml needs 30°'):
        evaluate(None, GZCurve(PL_HEEL[:3], PL_GZ[:3]), heels_from="--heel")


def test_weather_file_validation_names_file(tmp_path):
    p = write(tmp_path, "ship.toml", "[wind]\narea = 100.0\nlever = 'x'\n")
    with pytest.raises(TrihydroError, match=r'^ship\.toml: \[wind\] key "lever" must be a number'):
        load_weather(p)


# ---------------------------------------------------------------------------------------
# heel_from_arm
# ---------------------------------------------------------------------------------------

def test_heel_from_arm_constant_cos_and_moment():
    rules = load_criteria({"criterion": [
        {"id": "const", "type": "heel_from_arm", "arm": 0.25, "required": 20},
        {"id": "cos", "type": "heel_from_arm", "arm": 0.25, "law": "cos", "required": 20},
        {"id": "moment", "type": "heel_from_arm", "moment": 250.0, "required": 15},
        {"id": "deck", "type": "heel_from_arm", "arm": 0.25, "required": "theta_d"},
        {"id": "capsize", "type": "heel_from_arm", "arm": 0.5, "required": 20},
    ]})
    curve = GZCurve(PL_HEEL, PL_GZ, displacement=1000.0, theta_d=16.0)
    res = by_id(evaluate(rules, curve))
    assert res["const"].actual == pytest.approx(17.5) and res["const"].passed
    assert res["const"].margin == pytest.approx(2.5) and res["const"].unit == "deg"
    phi = res["cos"].actual
    assert np.interp(phi, PL_HEEL, PL_GZ) == pytest.approx(0.25 * math.cos(phi * RAD), abs=1e-12)
    assert res["moment"].details["arm"] == 0.25
    assert res["moment"].actual == pytest.approx(17.5) and res["moment"].passed is False
    assert res["deck"].required == 16.0 and res["deck"].passed is False
    no_deck = evaluate(rules, GZCurve(PL_HEEL, PL_GZ, displacement=1000.0))
    assert by_id(no_deck)["deck"].required == math.inf and by_id(no_deck)["deck"].passed
    row = [r for r in results_to_rows(no_deck) if r["id"] == "deck"][0]
    assert row["required"] is None and row["margin"] is None and row["passed"] is True
    json.dumps(results_to_rows(no_deck), allow_nan=False)
    assert res["capsize"].passed is False and res["capsize"].actual is None
    no_disp = by_id(evaluate(rules, GZCurve(PL_HEEL, PL_GZ)))["moment"]
    assert no_disp.passed is None


def test_compare_override():
    rules = load_criteria({"criterion": [
        {"id": "gm_comfort", "type": "gm0", "required": 1.5, "compare": "<="}]})
    r = evaluate(rules, GZCurve(PL_HEEL, PL_GZ, gm0=1.2))[0]
    assert r.margin == pytest.approx(0.3) and r.passed


# ---------------------------------------------------------------------------------------
# A user rule set in JSON (HSC-like), outside the engine
# ---------------------------------------------------------------------------------------

HSC_LIKE = {
    "meta": {"name": "Owner's HSC-like multihull rules"},
    "criterion": [
        {"id": "area_to_theta", "type": "area", "from": 0,
         "to": [30, "theta_max", "theta_f"], "required": 0.075,
         "description": "Area up to the least of 30°, GZmax angle and flooding",
         "reference": "owner rule 1"},
        {"id": "max_gz_angle", "type": "angle_of_max", "required": 10,
         "reference": "owner rule 2"},
        {"id": "gz_at_theta_max", "type": "gz_at", "angle": "theta_max", "mode": "at",
         "required": 0.5},
        {"id": "crowding", "type": "heel_from_arm", "moment": 140.0, "law": "cos",
         "required": [10, "0.5*theta_d"], "reference": "owner rule 3"},
        {"id": "range", "type": "area", "from": "theta_max", "to": "theta_v",
         "required": 0.05},
    ],
}


def test_user_json_rule_set(tmp_path):
    p = write(tmp_path, "hsc_like.json", json.dumps(HSC_LIKE, indent=2))
    rules = load_criteria(p)
    assert rules.name == "Owner's HSC-like multihull rules" and len(rules) == 5
    h = np.array([0.0, 5.0, 15.0, 25.0, 40.0, 50.0])
    g = np.array([0.0, 0.6, 1.2, 0.9, 0.3, -0.3])
    curve = GZCurve(h, g, gm0=6.9, theta_f=22.0, theta_d=18.0, displacement=1400.0)
    res = by_id(evaluate(rules, curve))
    # to = min(30, 15, 22) = 15°: ½·0.6·5 + ½(0.6 + 1.2)·10 = 10.5 m·deg.
    assert res["area_to_theta"].details["to_deg"] == 15.0
    assert res["area_to_theta"].actual == pytest.approx(10.5 * RAD, rel=1e-14)
    assert res["max_gz_angle"].actual == 15.0 and res["max_gz_angle"].passed
    assert res["gz_at_theta_max"].actual == 1.2
    # arm0 = 0.1 m cos-law; GZ = 0.12 φ on [0, 5]: 0.12 φ = 0.1 cos φ.
    phi = res["crowding"].actual
    assert 0.0 < phi < 5.0
    assert 0.12 * phi == pytest.approx(0.1 * math.cos(phi * RAD), abs=1e-12)
    assert res["crowding"].required == 9.0  # min(10, 0.5·18)
    # θv on [40, 50]: 45°; area 15 → 45: ½(1.2+0.9)·10 + ½(0.9+0.3)·15 + ½·0.3·5.
    assert res["range"].actual == pytest.approx((10.5 + 9.0 + 0.75) * RAD, rel=1e-14)
    rows = results_to_rows(evaluate(rules, curve))
    assert rows[0]["reference"] == "owner rule 1"


def test_results_to_rows_json_and_csv():
    curve = GZCurve(W_HEEL, W_GZ, gm0=2.865, displacement=1000.0)
    res = evaluate(None, curve, weather=pl_weather_input())
    rows = results_to_rows(res)
    keys = ["id", "description", "reference", "required", "actual", "unit", "margin",
            "passed"]
    assert all(list(r) == keys for r in rows)
    json.dumps(rows, allow_nan=False)
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=keys)
    w.writeheader()
    w.writerows(rows)
    assert buf.getvalue().count("\n") == len(rows) + 1
    assert isinstance(res[0], CriterionResult) and res.passed is True and res.complete
    skipped = results_to_rows(evaluate(None, curve))
    assert skipped[-1]["passed"] is None and skipped[-1]["actual"] is None
    json.dumps(skipped, allow_nan=False)


# ---------------------------------------------------------------------------------------
# Validation of criteria files
# ---------------------------------------------------------------------------------------

GOOD = """
[[criterion]]
id = "area_0_30"
type = "area"
from = 0
to = 30
required = 0.055

[[criterion]]
id = "gz_30"
type = "gz_at"
angle = 30
required = 0.2
"""


def toml_with(third):
    return GOOD + "\n[[criterion]]\n" + third


@pytest.mark.parametrize("entry,message", [
    ('id = "area_30_40"\ntype = "area"\nto = [40, "theta_f"]\nrequired = 0.03\n',
     r'^rules\.toml: \[\[criterion\]\] #3 \("area_30_40"\): missing key "from"$'),
    ('id = "x"\ntype = "volume"\n',
     r'#3 \("x"\): unknown primitive \'volume\''),
    ('id = "x"\ntype = "area"\nfrom = true\nto = 30\nrequired = 0.1\n',
     r'#3 \("x"\): key "from" must be a number \(deg\), a symbol or a list of them, got boolean'),
    ('id = "x"\ntype = "area"\nfrom = 0\nto = 30\nrequired = "0.1"\n',
     r'#3 \("x"\): key "required" must be a number, got string'),
    ('id = "x"\ntype = "area"\nfrom = 0\nto = "theta_q"\nrequired = 0.1\n',
     r"unknown symbol 'theta_q'"),
    ('id = "x"\ntype = "area"\nfrom = 0\nto = "-0.5*theta_f"\nrequired = 0.1\n',
     r"unknown symbol '-0.5\*theta_f'"),
    ('id = "x"\ntype = "area"\nfrom = 0\nto = []\nrequired = 0.1\n',
     r'key "to" must not be an empty list'),
    ('id = "x"\ntype = "area"\nfrom = 0\nto = 30\nrequired = 0.1\nform = 3\n',
     r'#3 \("x"\): unknown key "form" for type "area"'),
    ('id = "gz_30"\ntype = "gm0"\nrequired = 0.15\n', r'#3 \("gz_30"\): duplicate id'),
    ('type = "gm0"\nrequired = 0.15\n', r'#3: missing key "id"$'),
    ('id = "x"\nrequired = 0.15\n', r'#3 \("x"\): missing key "type"'),
    ('id = "x"\ntype = "gz_at"\nangle = 30\nmode = "beyond"\nrequired = 0.2\n',
     r"key \"mode\" must be one of 'at_or_beyond', 'at', got 'beyond'"),
    ('id = "x"\ntype = "angle_of_max"\npeak = 1\nrequired = 25\n', r'key "peak" must be one of'),
    ('id = "x"\ntype = "heel_from_arm"\narm = 0.1\nmoment = 10.0\nrequired = 10\n',
     'exactly one of "arm"'),
    ('id = "x"\ntype = "heel_from_arm"\nrequired = 10\n', 'exactly one of "arm"'),
    ('id = "x"\ntype = "weather"\ncheck = "phi0"\n', r'missing key "required" \(for check'),
    ('id = "x"\ntype = "weather"\ncheck = "areas"\nrequired = 1\n', 'does not apply'),
    ('id = "x"\ntype = "weather"\ncheck = "phi0"\nrequired = 16\nratio = 1\n',
     'applies to check = "areas" only'),
    ('id = "x"\ntype = "gm0"\nrequired = 0.15\ncompare = ">"\n', 'key "compare" must be'),
    ('id = "x"\ntype = "gm0"\nrequired = 0.15\ndescription = 3\n',
     'key "description" must be a string'),
    ('id = 3\ntype = "gm0"\nrequired = 0.15\n', 'key "id" must be a non-empty string'),
    # Signs and orders without meaning.
    ('id = "x"\ntype = "heel_from_arm"\narm = -0.5\nrequired = 10\n',
     r'#3 \("x"\): key "arm" must be positive, got -0.5$'),
    ('id = "x"\ntype = "heel_from_arm"\nmoment = 0\nrequired = 10\n',
     r'key "moment" must be positive, got 0$'),
    ('id = "x"\ntype = "area"\nfrom = 0\nto = 30\nrequired = -1\n',
     r'key "required" must not be negative, got -1$'),
    ('id = "x"\ntype = "heel_from_arm"\narm = 0.1\nrequired = [-5, "theta_d"]\n',
     r'key "required" must not be negative, got -5$'),
    ('id = "x"\ntype = "area"\nfrom = 40\nto = 30\nrequired = 0.05\n',
     r'key "to" = 30° is below "from" = 40°$'),
    ('id = "x"\ntype = "area"\nfrom = 30\nto = 30\nrequired = 0.05\n',
     r'key "to" = 30° is not above "from" = 30°$'),
    ('id = "x"\ntype = "gz_at"\nangle = 30\nupto = 20\nrequired = 0.2\n',
     r'key "upto" = 20° is below "angle" = 30°$'),
    ('id = "x"\ntype = "gz_at"\nangle = 400\nrequired = 0.2\n',
     r'key "angle" = 400° is outside \[-180°, 180°\]$'),
    ('id = "x"\ntype = "weather"\ncheck = "areas"\nratio = -1\n',
     r'key "ratio" must be positive'),
])
def test_criteria_validation_errors(tmp_path, entry, message):
    p = write(tmp_path, "rules.toml", toml_with(entry))
    with pytest.raises(TrihydroError, match=message):
        load_criteria(p)


@pytest.mark.parametrize("text,message", [
    ("[[criterion]]\nid = 'a'\ntype = = 'gm0'\n", r"^bad\.toml: TOML syntax error: .*line 3"),
    ("[meta]\nname = 'x'\n", r"^bad\.toml: no \[\[criterion\]\] entries"),
    ("rules = 1\n[[criterion]]\nid='a'\ntype='gm0'\nrequired=0.1\n",
     r'unknown top-level key "rules"'),
    ("criterion = 3\n", '"criterion" must be a non-empty array'),
    ("[weather]\ngust = 1.5\n[[criterion]]\nid='a'\ntype='gm0'\nrequired=0.1\n",
     r'\[weather\]: unknown key "gust"'),
    ("[weather]\nphi2_max = -5\n[[criterion]]\nid='a'\ntype='gm0'\nrequired=0.1\n",
     'must be a positive number'),
])
def test_criteria_file_level_errors(tmp_path, text, message):
    with pytest.raises(TrihydroError, match=message):
        load_criteria(write(tmp_path, "bad.toml", text))


def test_json_syntax_error_has_line(tmp_path):
    p = write(tmp_path, "bad.json", '{"criterion": [\n  {"id": "a",,}\n]}')
    with pytest.raises(TrihydroError, match=r"^bad\.json: JSON syntax error at line 2"):
        load_criteria(p)


def test_missing_file_and_unknown_extension(tmp_path):
    with pytest.raises(TrihydroError, match=r"^nope\.toml: cannot read"):
        load_criteria(tmp_path / "nope.toml")
    with pytest.raises(TrihydroError, match="unknown file type '.yaml'"):
        load_criteria(write(tmp_path, "rules.yaml", "x: 1"))


def test_bound_beyond_curve_names_criterion():
    rules = load_criteria({"criterion": [
        {"id": "area_0_60", "type": "area", "from": 0, "to": 60, "required": 0.1}]})
    with pytest.raises(TrihydroError, match=r'^the GZ curve stops at 40°: criterion '
                                            r'"area_0_60" of .* needs 60°'):
        evaluate(rules, GZCurve(PL_HEEL, PL_GZ))


def test_infinite_upper_bound_clips_to_theta_v():
    rules = load_criteria({"criterion": [
        {"id": "to_flood", "type": "area", "from": 0, "to": "theta_f", "required": 0.01}]})
    h = np.array([0.0, 10.0, 20.0, 30.0, 40.0])
    g = np.array([0.0, 0.2, 0.2, 0.0, -0.2])
    r = evaluate(rules, GZCurve(h, g))[0]
    assert r.details["to_deg"] == 30.0 and "theta_v" in r.notes[0]
    assert r.actual == pytest.approx((0.5 * 0.2 * 10 + 0.2 * 10 + 0.5 * 0.2 * 10) * RAD)
