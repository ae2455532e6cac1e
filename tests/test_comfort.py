"""Tests for hps_gym.comfort: ISO 2631-1:1997 weightings, §6 metrics, road holding."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy import signal

from hps_gym import comfort as c
from hps_gym.comfort.weighting import analog_factors

# ISO 2631-1:1997 Table 3 (principal weightings), factors x1000 at the nominal
# one-third-octave band centre frequencies. These were checked against the
# Annex A definition implemented in hps_gym.comfort.weighting (agreement within 0.35 %) and
# against an independent copy of Table 3 (github ISO2631Analyzer listing).
# Note: the Wk values 319 (40 Hz) and 187 (63 Hz) quoted in the task brief are
# not the standard's; Table 3 has 314 and 186, and the definition gives 314.4
# and 186.1. Wd at 10 Hz is 202 (definition 201.7).
WK_TABLE = {
    0.1: 31.2, 0.125: 48.6, 0.16: 79.0, 0.2: 121, 0.25: 182, 0.315: 263, 0.4: 352,
    0.5: 418, 0.63: 459, 0.8: 477, 1.0: 482, 1.25: 484, 1.6: 494, 2.0: 531,
    2.5: 631, 3.15: 804, 4.0: 967, 5.0: 1039, 6.3: 1054, 8.0: 1036, 10.0: 988,
    12.5: 902, 16.0: 768, 20.0: 636, 25.0: 513, 31.5: 405, 40.0: 314, 50.0: 246,
    63.0: 186, 80.0: 132,
}  # fmt: skip
WD_TABLE = {
    0.1: 62.4, 0.125: 97.3, 0.16: 158, 0.2: 243, 0.25: 365, 0.315: 530, 0.4: 713,
    0.5: 853, 0.63: 944, 0.8: 992, 1.0: 1011, 1.25: 1008, 1.6: 968, 2.0: 890,
    2.5: 776, 3.15: 642, 4.0: 512, 5.0: 409, 6.3: 323, 8.0: 253, 10.0: 202,
    12.5: 161, 16.0: 125, 20.0: 100, 25.0: 80.0, 31.5: 63.2, 40.0: 49.4, 50.0: 38.8,
    63.0: 29.5, 80.0: 21.1,
}  # fmt: skip
TABLES = {"Wk": WK_TABLE, "Wd": WD_TABLE}
THIRD_OCTAVES = np.array(sorted(WK_TABLE))

DESIGN_RATES = [50.0, 100.0, 141.0, 200.0, 400.0, 1000.0, 10000.0]


def _analog_complex(weighting: str, f: np.ndarray) -> np.ndarray:
    """Complex analog response straight from the Annex A factor polynomials."""
    s = 2j * np.pi * np.asarray(f, dtype=float)
    h = np.ones_like(s)
    for b, a in analog_factors(weighting):
        h = h * np.polyval(b, s) / np.polyval(a, s)
    return h


# --------------------------------------------------------------------------- analog definition


@pytest.mark.parametrize("weighting", ["Wk", "Wd"])
def test_analog_gain_matches_iso_table_3(weighting):
    table = TABLES[weighting]
    f = np.array(sorted(table))
    expected = np.array([table[x] for x in f]) / 1000.0
    gain = c.weighting_gain(weighting, f)
    rel = np.abs(gain / expected - 1.0)
    # 2 % is the accuracy required of the filters; the table's 3-digit rounding allows ~0.25 %.
    assert np.max(rel[f >= 0.5]) < 0.02
    assert np.max(rel) < 0.005, dict(zip(f[rel >= 0.005], rel[rel >= 0.005]))


def test_analog_gain_shape_and_limits():
    # Wk: upward step gives (f5/f6)^2 ~ 0.50 on the plateau, ~1.05 peak near 6 Hz.
    assert c.weighting_gain("Wk", 1.0) == pytest.approx(0.4825, abs=5e-4)
    assert 1.05 < c.weighting_gain("Wk", 6.3) < 1.06
    # both band limits: f^2 roll-off far below 0.4 Hz, f^-3 (Wk) far above 100 Hz
    assert c.weighting_gain("Wk", 0.0) == 0.0
    lo = c.weighting_gain("Wd", np.array([0.001, 0.002]))
    assert lo[1] / lo[0] == pytest.approx(4.0, rel=1e-3)
    hi = c.weighting_gain("Wk", np.array([5000.0, 10000.0]))
    assert hi[0] / hi[1] == pytest.approx(8.0, rel=1e-2)
    # scalar in -> float out, array in -> array of the same shape
    assert isinstance(c.weighting_gain("Wd", 2.0), float)
    assert c.weighting_gain("Wd", np.ones((2, 3))).shape == (2, 3)


# --------------------------------------------------------------------------- digital design


@pytest.mark.parametrize("weighting", ["Wk", "Wd"])
@pytest.mark.parametrize("fs", DESIGN_RATES)
def test_digital_gain_matches_analog_up_to_fs_over_5(weighting, fs):
    sos = c.weighting_sos(weighting, fs)
    f = np.concatenate([THIRD_OCTAVES[THIRD_OCTAVES <= fs / 5], np.geomspace(0.05, fs / 5, 400)])
    _, h = signal.sosfreqz(sos, worN=f, fs=fs)
    rel = np.abs(np.abs(h) / c.weighting_gain(weighting, f) - 1.0)
    assert np.max(rel) < 0.02, (f[np.argmax(rel)], np.max(rel))
    # measured worst case over 1 Hz..100 kHz is 0.74 %: keep a margin visible
    assert np.max(rel) < 0.01


@pytest.mark.parametrize("weighting", ["Wk", "Wd"])
@pytest.mark.parametrize("fs", DESIGN_RATES)
def test_digital_filter_is_stable_sos(weighting, fs):
    sos = c.weighting_sos(weighting, fs)
    assert sos.ndim == 2 and sos.shape[1] == 6 and sos.dtype == np.float64
    assert np.all(sos[:, 3] == 1.0)
    poles = np.concatenate([np.roots(row[3:]) for row in sos])
    assert np.max(np.abs(poles)) < 1.0
    # no gain bump between fs/5 and Nyquist beyond the analog level there
    f = np.linspace(fs / 5, 0.499 * fs, 300)
    _, h = signal.sosfreqz(sos, worN=f, fs=fs)
    assert np.max(np.abs(h)) < 1.05 * np.max(c.weighting_gain(weighting, f))


@pytest.mark.parametrize(
    ("fs", "f_max", "max_deg"), [(100.0, 10.0, 20.0), (200.0, 16.0, 10.0), (1000.0, 63.0, 3.0)]
)
def test_digital_phase_close_to_analog(fs, f_max, max_deg):
    f = np.geomspace(0.5, f_max, 50)
    _, h = signal.sosfreqz(c.weighting_sos("Wk", fs), worN=f, fs=fs)
    err = np.degrees(np.abs(np.angle(h / _analog_complex("Wk", f))))
    assert np.max(err) < max_deg


@pytest.mark.parametrize(("fs", "f0"), [(100.0, 4.0), (100.0, 16.0), (1000.0, 63.0)])
def test_sine_steady_state_through_sosfilt(fs, f0):
    t = np.arange(int(40 * fs)) / fs
    y = c.apply_weighting(np.sin(2 * np.pi * f0 * t), fs, "Wk")
    tail = y[-int(10 * fs) :]
    amplitude = math.sqrt(2.0) * np.sqrt(np.mean(tail**2))
    assert amplitude == pytest.approx(c.weighting_gain("Wk", f0), rel=0.02)


def test_dc_is_rejected():
    y = c.apply_weighting(np.ones(6000), 100.0, "Wd")
    assert abs(y[-1]) < 1e-4


def test_weighting_sos_cache_cannot_be_mutated():
    first = c.weighting_sos("Wk", 100.0)
    first[:] = 0.0
    again = c.weighting_sos("Wk", 100.0)
    assert np.all(again[:, 3] == 1.0) and np.any(again[:, :3] != 0.0)
    assert again is not c.weighting_sos("Wk", 100.0)
    # numpy scalars and ints hit the same design
    np.testing.assert_array_equal(again, c.weighting_sos("Wk", np.float64(100)))
    np.testing.assert_array_equal(again, c.weighting_sos("Wk", 100))


def test_low_pass_band_limit_rule():
    # Realised above sqrt(2) * 100 Hz: one more pole pair near the 100 Hz corner.
    def n_poles(fs):  # poles away from z = 0 (pure-delay rows have poles at 0)
        return sum(np.count_nonzero(np.roots(row[3:])) for row in c.weighting_sos("Wd", fs))

    assert n_poles(142.0) == n_poles(141.0) + 2 == 6
    # with the section, the gain beyond the corner follows the definition
    f = np.array([100.0, 150.0, 200.0])
    _, h = signal.sosfreqz(c.weighting_sos("Wk", 1000.0), worN=f, fs=1000.0)
    np.testing.assert_allclose(np.abs(h), c.weighting_gain("Wk", f), rtol=0.02)


def test_apply_weighting_axis_and_none():
    rng = np.random.default_rng(0)
    x = rng.normal(size=(3, 500))
    y = c.apply_weighting(x.T, 200.0, "Wk", axis=0)
    np.testing.assert_allclose(y.T[1], c.apply_weighting(x[1], 200.0, "Wk"), rtol=1e-12)
    y0 = c.apply_weighting(x, 200.0, None)
    np.testing.assert_array_equal(y0, x)
    assert y0 is not x


# --------------------------------------------------------------------------- ISO 2631-1 §6 metrics


@pytest.mark.parametrize("weighting", ["Wk", "Wd"])
@pytest.mark.parametrize("f0", [1.0, 4.0, 8.0, 16.0])
def test_weighted_rms_of_sine(weighting, f0):
    fs, amp = 200.0, 1.5
    t = np.arange(int(120 * fs)) / fs
    acc = amp * np.sin(2 * np.pi * f0 * t)
    expected = amp / math.sqrt(2.0) * c.weighting_gain(weighting, f0)
    assert c.weighted_rms(acc, fs, weighting) == pytest.approx(expected, rel=0.02)


def test_vdv_of_sine():
    fs, amp, f0, duration = 200.0, 2.0, 5.0, 60.0
    t = np.arange(int(duration * fs)) / fs
    acc = amp * np.sin(2 * np.pi * f0 * t)
    # unweighted: the sampled sum of sin^4 over whole periods is exactly 3N/8
    assert c.vdv(acc, fs, None) == pytest.approx((3 * duration / 8) ** 0.25 * amp, rel=1e-12)
    a_w = amp * c.weighting_gain("Wk", f0)
    assert c.vdv(acc, fs, "Wk") == pytest.approx((3 * duration / 8) ** 0.25 * a_w, rel=0.02)


def test_crest_factor_of_sine():
    fs = 100.0
    t = np.arange(int(200 * fs)) / fs
    acc = np.sin(2 * np.pi * 2.5 * t)  # 40 samples a period: the peaks are sampled
    assert c.crest_factor(acc, fs, None) == pytest.approx(math.sqrt(2.0), rel=1e-12)
    # An abrupt start overshoots in the filter's start-up transient (crest ~1.6);
    # fade the sine in over 4 s so the weighted record is a steady sine.
    fade = np.minimum(t / 4.0, 1.0)
    ramped = acc * 0.5 * (1.0 - np.cos(np.pi * fade))
    assert c.crest_factor(ramped, fs, "Wk") == pytest.approx(math.sqrt(2.0), rel=0.02)
    assert c.crest_factor(acc, fs, "Wk") > c.crest_factor(ramped, fs, "Wk")


def test_unweighted_impulse_metrics_exact():
    fs, n, height = 100.0, 1000, 3.0
    acc = np.zeros(n)
    acc[500] = height
    assert c.weighted_rms(acc, fs, None) == pytest.approx(height / math.sqrt(n), rel=1e-14)
    assert c.vdv(acc, fs, None) == pytest.approx(height / fs**0.25, rel=1e-14)
    assert c.crest_factor(acc, fs, None) == pytest.approx(math.sqrt(n), rel=1e-14)
    # 1 s window: the impulse is seen by exactly 100 consecutive outputs
    rr = c.running_rms(acc, fs, None, tau=1.0)
    assert rr.shape == acc.shape
    assert np.count_nonzero(rr) == 100
    np.testing.assert_allclose(rr[500:600], height / 10.0, rtol=1e-12)
    assert c.mtvv(acc, fs, None) == pytest.approx(height / 10.0, rel=1e-12)


def test_running_rms_window_and_start():
    fs, tau, level = 100.0, 0.5, 0.7
    acc = np.full(300, level)
    rr = c.running_rms(acc, fs, None, tau=tau)
    n = 50
    np.testing.assert_allclose(rr[: n - 1], level * np.sqrt(np.arange(1, n) / n), rtol=1e-12)
    np.testing.assert_allclose(rr[n - 1 :], level, rtol=1e-12)
    # window rounds to whole samples
    assert np.count_nonzero(c.running_rms(np.eye(1, 40, 5)[0], 10.0, None, tau=0.74)) == 7


def test_mtvv_of_one_second_burst_equals_burst_rms():
    fs = 100.0
    rng = np.random.default_rng(1)
    burst = rng.normal(scale=0.8, size=100)
    acc = np.concatenate([np.zeros(250), burst, np.zeros(300)])
    expected = float(np.sqrt(np.mean(burst**2)))
    assert c.mtvv(acc, fs, None, tau=1.0) == pytest.approx(expected, rel=1e-12)
    # a longer window dilutes the same burst
    assert c.mtvv(acc, fs, None, tau=2.0) == pytest.approx(expected / math.sqrt(2.0), rel=1e-12)


def test_weighted_metrics_use_the_weighting():
    fs = 200.0
    t = np.arange(int(60 * fs)) / fs
    acc = np.sin(2 * np.pi * 40.0 * t)  # Wk gain 0.314 at 40 Hz
    raw = c.weighted_rms(acc, fs, None)
    assert c.weighted_rms(acc, fs, "Wk") == pytest.approx(0.314 * raw, rel=0.02)
    assert c.mtvv(acc, fs, "Wk") == pytest.approx(0.314 * raw, rel=0.02)


@pytest.mark.parametrize(
    ("value", "reaction"),
    [
        (0.0, "not uncomfortable"),
        (0.3149, "not uncomfortable"),
        (0.315, "a little uncomfortable"),
        (0.4999, "a little uncomfortable"),
        (0.5, "fairly uncomfortable"),
        (0.63, "fairly uncomfortable"),  # overlap: the more severe band wins
        (0.7999, "fairly uncomfortable"),
        (0.8, "uncomfortable"),
        (1.0, "uncomfortable"),
        (1.2499, "uncomfortable"),
        (1.25, "very uncomfortable"),
        (1.6, "very uncomfortable"),
        (1.9999, "very uncomfortable"),
        (2.0, "extremely uncomfortable"),
        (2.5, "extremely uncomfortable"),
        (30.0, "extremely uncomfortable"),
    ],
)
def test_comfort_reaction_bands(value, reaction):
    assert c.comfort_reaction(value) == reaction


@given(st.floats(0.0, 10.0), st.floats(0.0, 10.0))
def test_comfort_reaction_is_monotone(a, b):
    order = [label for _, label in c.COMFORT_REACTIONS]
    lo, hi = sorted((a, b))
    assert order.index(c.comfort_reaction(lo)) <= order.index(c.comfort_reaction(hi))


# ------------------------------------------------------------------ road holding, packaging


def test_dynamic_load_ratio_of_sine():
    static = 80e3
    t = np.arange(1000) / 100.0
    dyn = 0.3 * static * np.sin(2 * np.pi * 2.0 * t)
    assert c.dynamic_load_ratio(dyn, static) == pytest.approx(0.3 / math.sqrt(2.0), rel=1e-12)


def test_lift_off_time():
    assert c.lift_off_time(np.array([10.0, 0.0, -1.0, 5.0, 0.0, 3.0]), 2.0) == 1.5
    # total load W (1 + 1.5 sin): off the ground while sin <= -2/3
    fs, static = 1000.0, 50e3
    t = np.arange(int(10 * fs)) / fs
    total = np.maximum(static * (1.0 + 1.5 * np.sin(2 * np.pi * 1.0 * t)), 0.0)
    fraction = (math.pi - 2.0 * math.asin(2.0 / 3.0)) / (2.0 * math.pi)
    assert c.lift_off_time(total, fs) == pytest.approx(10.0 * fraction, abs=2e-3 * 10)


def test_travel_stats():
    x = np.array([-0.1, 0.05, 0.02, -0.03])
    stats = c.travel_stats(x)
    assert stats["peak"] == pytest.approx(0.1)
    assert stats["rms"] == pytest.approx(math.sqrt((0.01 + 0.0025 + 0.0004 + 0.0009) / 4))
    assert stats["min"] == pytest.approx(-0.1) and stats["max"] == pytest.approx(0.05)


def test_time_on_stops():
    x = np.array([0.0, -0.09, -0.1, -0.12, 0.05, 0.08, 0.081, 0.2, -0.3, 0.0])
    # strictly beyond: -0.1 and 0.08 (exactly at the stops) do not count
    assert c.time_on_stops(x, 10.0, bump_limit=-0.1, rebound_limit=0.08) == pytest.approx(0.4)
    assert c.time_on_stops(np.zeros(5), 10.0, -0.1, 0.1) == 0.0


def test_valve_activity():
    fs = 100.0
    # triangle 0 -> 1 -> 0 once per second: |du/dt| = 2 1/s everywhere
    up = np.linspace(0.0, 1.0, 51)
    tri = np.append(np.tile(np.concatenate([up[:-1], up[:0:-1]]), 3), 0.0)
    area_max = 4e-4
    assert c.valve_activity(tri * area_max, fs, max_area=area_max) == pytest.approx(2.0)
    assert c.valve_activity(tri * 7.0, fs) == pytest.approx(2.0)  # normalised by the record max
    assert c.valve_activity(np.full(10, 3e-4), fs) == 0.0
    assert c.valve_activity(np.zeros(10), fs) == 0.0
    # half the stroke at the same rate of the full-open scale
    assert c.valve_activity(tri * area_max / 2, fs, max_area=area_max) == pytest.approx(1.0)


# --------------------------------------------------------------------------- validation

_OK = np.ones(20)


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: c.weighting_sos("wk", 100.0), "weighting"),
        (lambda: c.weighting_sos("Wk", 0.0), "fs"),
        (lambda: c.weighting_sos("Wk", -5.0), "fs"),
        (lambda: c.weighting_sos("Wk", math.nan), "fs"),
        (lambda: c.weighting_sos("Wk", math.inf), "fs"),
        (lambda: c.weighting_sos("Wk", "100"), "fs"),
        (lambda: c.weighting_sos(None, 100.0), "weighting"),
        (lambda: c.weighting_gain("Wx", 1.0), "weighting"),
        (lambda: c.weighting_gain("Wk", -1.0), "f"),
        (lambda: c.weighting_gain("Wk", [1.0, math.nan]), "f"),
        (lambda: c.apply_weighting([], 100.0), "acc"),
        (lambda: c.apply_weighting(_OK, 100.0, axis=1), "axis"),
        (lambda: c.apply_weighting(_OK, 100.0, "Wz"), "weighting"),
        (lambda: c.weighted_rms(np.ones((2, 10)), 100.0), "acc"),
        (lambda: c.weighted_rms([1.0, math.nan], 100.0), "acc"),
        (lambda: c.weighted_rms([1.0, math.inf], 100.0, None), "acc"),
        (lambda: c.weighted_rms(_OK, 0.0, None), "fs"),
        (lambda: c.vdv([], 100.0), "acc"),
        (lambda: c.crest_factor(np.zeros(10), 100.0, None), "acc"),
        (lambda: c.running_rms(_OK, 100.0, None, tau=0.0), "tau"),
        (lambda: c.running_rms(_OK, 100.0, None, tau=0.001), "tau"),
        (lambda: c.mtvv(_OK, 100.0, None, tau=math.nan), "tau"),
        (lambda: c.comfort_reaction(-0.1), "a_w_rms"),
        (lambda: c.comfort_reaction(math.nan), "a_w_rms"),
        (lambda: c.dynamic_load_ratio(_OK, 0.0), "static_load"),
        (lambda: c.dynamic_load_ratio([], 1.0), "tire_force_dynamic"),
        (lambda: c.lift_off_time(_OK, -1.0), "fs"),
        (lambda: c.lift_off_time([[1.0]], 1.0), "tire_force_total"),
        (lambda: c.travel_stats([]), "deflection"),
        (lambda: c.time_on_stops(_OK, 10.0, 0.1, 0.1), "bump_limit"),
        (lambda: c.time_on_stops(_OK, 10.0, -0.1, -0.05), "rebound_limit"),
        (lambda: c.time_on_stops(_OK, 10.0, -0.1, math.inf), "rebound_limit"),
        (lambda: c.valve_activity([1.0], 10.0), "orifice_area"),
        (lambda: c.valve_activity([1.0, -1.0], 10.0), "orifice_area"),
        (lambda: c.valve_activity(_OK, 10.0, max_area=0.0), "max_area"),
    ],
)
def test_validation_errors_name_the_argument(call, name):
    with pytest.raises(ValueError, match=rf"\b{name}\b"):
        call()


def test_unknown_weighting_message_lists_valid_names():
    with pytest.raises(ValueError) as info:
        c.weighting_sos("WK", 100.0)
    msg = str(info.value)
    assert "'WK'" in msg and "'Wk'" in msg and "'Wd'" in msg
