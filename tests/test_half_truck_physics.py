"""Structural tests of the half-truck (hps_gym.half_truck.physics): decoupling into two
quarter cars, Newton on bounce, pitch and each axle, energy decay, RK4 against
solve_ivp on every road family, the wheelbase delay."""

from __future__ import annotations

import numpy as np
import pytest

from hps_gym import physics
from hps_gym.half_truck import params as hparams
from hps_gym.half_truck import physics as hphys
from hps_gym.half_truck.reference import simulate_reference
from hps_gym.params import G
from hps_gym.reference import rms_error
from hps_gym.roads import BumpRoad, FlatRoad, ISO8608Road, Profile, SineRoad, pack_roads

ROADS = {
    "sine_rig": SineRoad(0.02, 1.5),
    "sine_wavelength": SineRoad.from_wavelength(0.03, 8.0, 10.0),
    "half_sine": BumpRoad(0.065, 0.64, 5.0, 2.0013),  # edges off the 1 ms grid
    "iso8608": ISO8608Road("C", speed=10.0, seed=1),
}


def quarter_car_run(car, road, delay: float, duration: float, dt: float, area: float):
    """physics.simulate's run of one quarter car on ``road`` delayed by ``delay`` [s],
    through its own road packing (the start of a bump series, the phase of a sine, the
    start offset of a profile moved back by speed x delay)."""
    if isinstance(road, BumpRoad):
        road = BumpRoad(road.amplitude, road.length, road.speed, road.start + road.speed * delay,
                        road.count, road.spacing)
        return physics.simulate(car, road, duration, dt=dt, orifice_area=area)
    if isinstance(road, SineRoad):
        road = SineRoad(road.amplitude, road.frequency,
                        road.phase - 2 * np.pi * road.frequency * delay, road.speed)
        return physics.simulate(car, road, duration, dt=dt, orifice_area=area)
    kinds, rps, prof = pack_roads([road], duration + dt, car.contact_length)
    rps[0, Profile.X0] = -road.speed * delay
    n_out = int(round(duration / dt)) + 1
    out = np.empty((1, n_out, physics.N_SIGNALS))
    physics._simulate(car.to_vector()[None], np.zeros((1, 4)), np.full((1, n_out), area),
                      kinds, rps, prof, dt, 1, n_out, out)
    return {k: out[0, :, j] for j, k in enumerate(physics.SIGNALS)}


@pytest.mark.parametrize("plant", ["paper", "field"])
@pytest.mark.parametrize("load", ["full", "empty", 0.4])
@pytest.mark.parametrize("road", ["sine_wavelength", "half_sine", "iso8608"])
def test_dynamic_index_one_decouples_into_two_quarter_cars(plant, load, road):
    """I = M a b: each axle of the half-truck is the quarter car of its strut, the rear on
    the road delayed by L / v; to 1e-9 of each signal's peak."""
    truck = hparams.preset(load, plant=plant).decoupled()
    assert truck.dynamic_index == pytest.approx(1.0, rel=1e-14)
    r = ROADS[road]
    areas = (3.0e-5, 9.0e-5)  # different valves front and rear
    half = hphys.simulate(truck, r, 4.0, dt=1e-3, orifice_area=areas)
    tau = hphys.wheelbase_delay(truck, r)
    assert tau == pytest.approx(truck.wheelbase / r.speed)
    n = truck.struts_per_axle
    for axle, car, delay, area in (("front", truck.front, 0.0, areas[0]),
                                   ("rear", truck.rear, tau, areas[1])):
        qc = quarter_car_run(car, r, delay, 4.0, 1e-3, area)
        assert np.max(np.abs(qc["deflection"])) > 1e-3  # the road moves this strut
        for name, scale in (("deflection", 1), ("deflection_rate", 1), ("axle_acc", 1),
                            ("tire_force", n), ("suspension_force", n), ("body_acc", 1)):
            a = half[f"{name}_{axle}"]
            b = scale * qc[name]
            err = np.max(np.abs(a - b)) / np.max(np.abs(b))
            assert err < 1e-9, (axle, name, err)


def test_pitch_inertia_away_from_m_a_b_couples_the_axles():
    """The decoupling test can fail: with the preset's inertia (index 1.07) the front axle
    no longer moves like its quarter car, and a rear-only bump moves the front."""
    truck = hparams.preset("full")
    assert truck.dynamic_index > 1.03
    road = ROADS["half_sine"]
    qc = physics.simulate(truck.front, road, 4.0, dt=1e-3)
    half = hphys.simulate(truck, road, 4.0, dt=1e-3)
    err = np.max(np.abs(half["deflection_front"] - qc["deflection"])) \
        / np.max(np.abs(qc["deflection"]))
    assert err > 1e-3


@pytest.mark.parametrize("plant", ["paper", "field"])
def test_newton_on_bounce_pitch_and_each_axle(plant):
    """M ddz = F_f + F_r, I ddtheta = a F_f - b F_r, n m_a ddz_a = F_t - F_h per axle (the
    kernel's signals), the accelerations are the derivatives of the integrated velocities,
    and the gas force is n (p(x) - p_0) A_b from the strut's own gas law."""
    truck = hparams.preset(0.6, plant=plant)
    dt = 2.5e-4  # central differences of the velocities resolve the 16 Hz wheel hop
    res = hphys.simulate(truck, ROADS["iso8608"], 2.0, dt=dt)
    n, m, inertia = truck.struts_per_axle, truck.body_mass, truck.pitch_inertia
    a, b = truck.cg_behind_front_axle, truck.cg_ahead_of_rear_axle
    ff, fr = res["suspension_force_front"], res["suspension_force_rear"]
    scale = np.max(np.abs(ff)) + np.max(np.abs(fr))
    np.testing.assert_allclose(m * res["bounce_acc"], ff + fr, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(inertia * res["pitch_acc"], a * ff - b * fr, rtol=0,
                               atol=1e-12 * scale * truck.wheelbase)
    for axle, car in (("front", truck.front), ("rear", truck.rear)):
        lhs = n * car.unsprung_mass * res[f"axle_acc_{axle}"]
        rhs = res[f"tire_force_{axle}"] - res[f"suspension_force_{axle}"]
        np.testing.assert_allclose(lhs, rhs, rtol=0, atol=1e-12 * scale)
        x = res[f"deflection_{axle}"]
        gas = n * (np.array([car.strut.gas_pressure(v) for v in x]) - car.strut.p_static) \
            * car.strut.rod_area
        np.testing.assert_allclose(res[f"elastic_force_{axle}"], gas, rtol=1e-9,
                                   atol=1e-9 * np.max(np.abs(gas)))
    for vel, acc in (("bounce_vel", "bounce_acc"), ("pitch_rate", "pitch_acc"),
                     ("axle_vel_front", "axle_acc_front"), ("axle_vel_rear", "axle_acc_rear")):
        fd = (res[vel][2:] - res[vel][:-2]) / (2 * dt)
        assert rms_error(fd, res[acc][1:-1]) < 1e-3, (vel, rms_error(fd, res[acc][1:-1]))
    # the seat point: bounce plus the pitch lever arm
    np.testing.assert_allclose(res["seat_acc"],
                               res["bounce_acc"] + truck.seat_lever * res["pitch_acc"])


def mechanical_energy(truck, res) -> np.ndarray:
    """Kinetic + gas + tire energy [J] about static equilibrium on a flat road (no stop
    touched, tires on the ground)."""
    n = truck.struts_per_axle
    e = 0.5 * truck.body_mass * res["bounce_vel"] ** 2 \
        + 0.5 * truck.pitch_inertia * res["pitch_rate"] ** 2
    for axle, car in (("front", truck.front), ("rear", truck.rear)):
        s = car.strut
        x = res[f"deflection_{axle}"]
        r = s.v_static / (s.v_static + s.rod_area * x)
        k = s.polytropic_index
        gas = s.p_static * s.rod_area * (s.v_static / (s.rod_area * (k - 1))
                                         * (r ** (k - 1) - 1) + x)
        e = e + n * (0.5 * car.unsprung_mass * res[f"axle_vel_{axle}"] ** 2 + gas
                     + 0.5 * car.tire_stiffness * res[f"axle_pos_{axle}"] ** 2)
    return e


@pytest.mark.parametrize("plant", ["paper", "field"])
@pytest.mark.parametrize("load", ["full", "empty"])
def test_energy_decays_from_a_pitched_start(plant, load):
    truck = hparams.preset(load, plant=plant)
    s0 = np.zeros(8)
    s0[0], s0[1] = 0.02, 0.006  # bounce up 2 cm, nose up 6 mrad
    res = hphys.simulate(truck, FlatRoad(), 6.0, dt=1e-3, state0=s0)
    assert np.all(res["stop_force_front"] == 0) and np.all(res["stop_force_rear"] == 0)
    e = mechanical_energy(truck, res)
    assert np.all(np.diff(e) <= 1e-9 * e[0])
    assert e[-1] < 0.25 * e[0]
    assert np.max(np.abs(res["pitch"])) == pytest.approx(0.006, rel=1e-6)


def test_rest_on_a_flat_road_stays_at_rest():
    res = hphys.simulate(hparams.preset("full", plant="field"), FlatRoad(), 1.0)
    for name in ("bounce", "pitch", "axle_pos_front", "axle_pos_rear", "seat_acc"):
        assert np.all(res[name] == 0.0), name


@pytest.mark.parametrize("plant", ["paper", "field"])
@pytest.mark.parametrize("road", list(ROADS))
def test_rk4_matches_solve_ivp(plant, road):
    """The kernel at its default step (1 ms) is within 1e-3 of DOP853 (rtol 1e-10), and
    at 0.25 ms within 1e-4 (1e-7 on the sines, where nothing is non-smooth); the error
    falls by more than 10x between them on the sines (2x where the bump's edges, the
    profile's knots, lift-off or the stops make the right-hand side non-smooth)."""
    truck = hparams.preset("full", plant=plant)
    r = ROADS[road]
    ref = simulate_reference(truck, r, 4.0, dt=0.01)
    errs = {}
    for sub in (10, 40):
        k = hphys.simulate(truck, r, 4.0, dt=0.01, substeps=sub)
        errs[sub] = max(rms_error(k[s], ref[s]) for s in (
            "seat_acc", "pitch_acc", "deflection_front", "deflection_rear",
            "tire_force_front", "tire_force_rear"))
    assert errs[10] < 1e-3, errs
    assert errs[40] < (1e-7 if road.startswith("sine") else 1e-4), errs
    if errs[10] > 1e-7:  # below, the reference's own error (rtol 1e-10) is the floor
        assert errs[40] < errs[10] / (10 if road.startswith("sine") else 2), errs


def test_rear_road_is_the_front_road_delayed_by_the_wheelbase():
    truck = hparams.preset("full", plant="field")
    road = BumpRoad(0.05, 0.64, 8.43, 4.0)  # tau = 0.5 s, a whole number of samples
    res = hphys.simulate(truck, road, 2.0, dt=1e-3)
    tau = truck.wheelbase / road.speed
    k = int(round(tau / 1e-3))
    assert np.max(res["road_height_front"]) == pytest.approx(0.05, abs=1e-4)
    np.testing.assert_allclose(res["road_height_rear"][k:], res["road_height_front"][:-k],
                               atol=1e-6)
    # each tire its own enveloping: the rear patch differs from the front's
    assert truck.rear.contact_length != truck.front.contact_length
    qf, qr = res["tire_road_height_front"], res["tire_road_height_rear"]
    assert np.max(qf) < 0.05 and np.max(qr) < 0.05 and abs(np.max(qf) - np.max(qr)) > 1e-4


def test_a_front_bump_pitches_the_nose_up_first():
    truck = hparams.preset("full")
    road = BumpRoad(0.05, 0.64, 5.0, 2.0)
    res = hphys.simulate(truck, road, 1.2, dt=1e-3)
    t = res["t"]
    on_bump = (t > 0.4) & (t <= 0.528)  # the front tire on the bump (0.64 m at 5 m/s)
    assert np.all(res["pitch"][on_bump] > 0)
    assert np.all(res["bounce"][on_bump] > 0)
    assert np.all(res["road_height_rear"][t < 0.4 + truck.wheelbase / road.speed] == 0)


def test_preset_static_balance_and_published_splits():
    for load, share in (("full", 0.35), ("empty", 0.53)):
        for plant in ("paper", "field"):
            truck = hparams.preset(load, plant=plant)
            assert truck.front_share == pytest.approx(share, abs=1e-12)
            for car in (truck.front, truck.rear):  # each strut's gas carries its load
                assert car.strut.p_static * car.strut.rod_area == pytest.approx(
                    car.sprung_mass * G)
            # moments of the static loads about the centre of gravity balance
            n, a, b = truck.struts_per_axle, truck.cg_behind_front_axle, \
                truck.cg_ahead_of_rear_axle
            assert n * truck.front.sprung_mass * a == pytest.approx(n * truck.rear.sprung_mass
                                                                    * b)
    assert hparams.preset("empty").front.sprung_mass == pytest.approx(8570.0)
    assert hparams.preset("empty").rear.sprung_mass == pytest.approx(5430.0)
    assert 0.9 < hparams.preset("full").dynamic_index < 1.2


def test_validation_names_the_bad_value():
    truck = hparams.preset()
    for field_name, bad in (("pitch_inertia", -1.0), ("wheelbase", 0.0),
                            ("seat_behind_front_axle", float("nan")), ("struts_per_axle", 0)):
        with pytest.raises(ValueError, match=field_name):
            truck.replace(**{field_name: bad})
    with pytest.raises(KeyError, match="pitch_inertia"):
        truck.replace(pitch_inerta=1.0)
    with pytest.raises(ValueError, match="load"):
        hparams.preset(load=1.5)


def test_parameters_doc_states_the_presets_numbers():
    """The half-truck section of docs/parameters.md quotes what the presets compute."""
    from pathlib import Path

    text = Path(__file__).resolve().parents[1].joinpath("docs", "parameters.md").read_text()
    section = text[text.index("## Half-truck"):]
    full, empty = hparams.preset("full"), hparams.preset("empty")
    for truck in (full, empty):
        assert f"{truck.cg_behind_front_axle:.3f} / {truck.cg_ahead_of_rear_axle:.3f} m" \
            in section
        assert f"{truck.pitch_inertia:.2e}".replace("e+0", "e") + " kg m^2" in section
        assert f"{truck.dynamic_index:.2f}" in section
        assert f"{truck.seat_lever:.3f} m" in section
        assert f"{truck.front.strut.p_static / 1e5:.1f} / {truck.rear.strut.p_static / 1e5:.1f}" \
            f" bar" in section
    assert f"{hparams.payload_position():.3f} m behind the" in section
