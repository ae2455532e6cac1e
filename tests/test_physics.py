"""Physical properties of the force laws and the RK4 kernel (no snapshots)."""

from __future__ import annotations

import inspect
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from hps_gym import params, physics, roads
from hps_gym.reference import rms_error, simulate_reference

CARS = [params.preset(a, ld, plant=pl) for pl in params.PLANTS for a in params.AXLES
        for ld in params.LOADS]
IDS = [c.name for c in CARS]


def _p(car):
    return car.to_vector()[None]


def gas_energy(car, x):
    """Potential of the gas spring U(x) = -int_0^x F_k (analytic)."""
    s = car.strut
    v0, ab, n, p0 = s.v_static, s.rod_area, s.polytropic_index, s.p_static
    integral = v0**n * ((v0 + ab * x) ** (1 - n) - v0 ** (1 - n)) / (ab * (1 - n)) - x
    return -p0 * ab * integral


@pytest.mark.parametrize("car", CARS, ids=IDS)
def test_static_equilibrium_on_flat_road(car):
    r = physics.simulate(car, roads.FlatRoad(), 5.0, dt=0.01, substeps=10)
    for name in ("deflection", "body_acc", "axle_acc", "suspension_force", "tire_force"):
        assert np.all(r[name] == 0.0), name


@pytest.mark.parametrize("car", CARS, ids=IDS)
def test_energy_decays_with_fixed_valve(car):
    r = physics.simulate(car, roads.FlatRoad(), 10.0, dt=0.002, substeps=2,
                         state0=[0.04, 0.0, 0.0, 0.3])
    assert np.all(r["tire_force"] > -car.static_tire_load)  # no lift-off: smooth energy
    assert np.all(r["stop_force"] == 0.0)
    e = (0.5 * car.sprung_mass * r["body_vel"] ** 2 + 0.5 * car.unsprung_mass * r["axle_vel"] ** 2
         + gas_energy(car, r["deflection"]) + 0.5 * car.tire_stiffness * r["axle_pos"] ** 2)
    assert np.all(np.diff(e) <= 1e-9 * e[0])
    assert e[-1] < 0.05 * e[0]


@pytest.mark.parametrize("car", CARS, ids=IDS)
def test_linearised_gas_stiffness(car):
    p = _p(car)
    dx = 1e-7
    k_fd = -(physics.elastic_force(p, 0, dx) - physics.elastic_force(p, 0, -dx)) / (2 * dx)
    assert k_fd == pytest.approx(car.strut.gas_stiffness, rel=1e-6)


@pytest.mark.parametrize("car", CARS, ids=IDS)
def test_small_amplitude_natural_frequencies(car):
    """Undamped 2-DOF modes: each mode shape oscillates at sqrt(eig(M^-1 K))."""
    car = car.replace(oil_viscosity=0.0, orifice_area=1.0, check_valve_area=0.0, tire_damping=0.0)
    k, kt = car.strut.gas_stiffness, car.tire_stiffness
    m = np.diag([car.sprung_mass, car.unsprung_mass])
    kk = np.array([[k, -k], [-k, k + kt]])
    w2, modes = np.linalg.eig(np.linalg.solve(m, kk))
    for w2_i, mode in zip(w2, modes.T):
        f = math.sqrt(w2_i) / (2 * math.pi)
        amp = 1e-5 * mode / np.max(np.abs(mode))
        n_cycles = 20
        dt = 1.0 / (f * 400)
        r = physics.simulate(car, roads.FlatRoad(), n_cycles / f, dt=dt, substeps=1,
                             state0=[amp[0], amp[1], 0.0, 0.0])
        z = r["body_pos"] if abs(amp[0]) >= abs(amp[1]) else r["axle_pos"]
        sign = np.signbit(z)
        crossings = np.flatnonzero(sign[1:] != sign[:-1])
        t_cross = r["t"][crossings] - z[crossings] * dt / (z[crossings + 1] - z[crossings])
        f_meas = (len(t_cross) - 1) / (2 * (t_cross[-1] - t_cross[0]))
        assert f_meas == pytest.approx(f, rel=2e-3)


@pytest.mark.parametrize("car", CARS, ids=IDS)
def test_check_valve_makes_rebound_stiffer_by_area_ratio(car):
    car = car.replace(oil_viscosity=0.0, min_chamber_pressure=-math.inf)
    p = _p(car)
    a1, a2 = car.strut.orifice_area, car.strut.check_valve_area
    ir, ic = physics.orifice_factors(p, 0, a1)
    for v in (0.05, 0.3, 1.0):
        reb = physics.damping_force(p, 0, 0.0, v, ir, ic)
        comp = physics.damping_force(p, 0, 0.0, -v, ir, ic)
        assert reb < 0 < comp  # opposes motion both ways
        assert -reb / comp == pytest.approx(((a1 + a2) / a1) ** 2, rel=1e-12)


@settings(max_examples=300, deadline=None)
@given(x=st.floats(-0.15, 0.1), v=st.floats(-20, 20), area=st.floats(1e-7, 1e-2),
       which=st.integers(0, len(CARS) - 1))
def test_damper_only_dissipates(x, v, area, which):
    p = _p(CARS[which])
    ir, ic = physics.orifice_factors(p, 0, area)
    assert physics.damping_force(p, 0, x, v, ir, ic) * v <= 0.0


def test_rk4_error_falls_16x_when_step_halves():
    car = params.preset("front")
    road = roads.SineRoad(0.02, 1.5)
    ref = physics.simulate(car, road, 4.0, dt=0.004, substeps=32)
    errs = []
    for sub in (1, 2, 4):
        r = physics.simulate(car, road, 4.0, dt=0.004, substeps=sub)
        errs.append(np.max(np.abs(r["body_pos"] - ref["body_pos"]))
                    + np.max(np.abs(r["axle_pos"] - ref["axle_pos"])))
    for coarse, fine in zip(errs[:-1], errs[1:]):
        assert 12.0 < coarse / fine < 22.0


@settings(max_examples=200, deadline=None)
@given(x=st.floats(-3.0, 3.0), v=st.floats(-100, 100), za=st.floats(-2, 2),
       area=st.floats(1e-8, 1.0), q=st.floats(-2, 2), dq=st.floats(-100, 100),
       which=st.integers(0, len(CARS) - 1))
def test_forces_finite_and_internal_everywhere(x, v, za, area, q, dq, which):
    """Finite, and the strut force is internal: m_b a_b + m_a a_a = the dynamic tire force."""
    car = CARS[which]
    p = _p(car)
    ir, ic = physics.orifice_factors(p, 0, area)
    ab, aa = physics.accelerations(p, 0, za + x, za, v, 0.0, ir, ic, q, dq)
    assert math.isfinite(ab) and math.isfinite(aa)
    ft = physics.tire_force(p, 0, za, 0.0, q, dq)
    assert ft >= -car.static_tire_load
    momentum = car.sprung_mass * ab + car.unsprung_mass * aa
    scale = car.sprung_mass * abs(ab) + car.unsprung_mass * abs(aa) + abs(ft) + 1.0
    assert momentum == pytest.approx(ft, abs=1e-9 * scale)


@settings(max_examples=15, deadline=None)
@given(amp=st.floats(0.0, 0.5), freq=st.floats(0.2, 15.0),
       log_area=st.floats(math.log(1.1e-5), math.log(1e-3)),
       which=st.integers(0, len(CARS) - 1))
def test_far_out_roads_stay_finite_and_keep_gas(amp, freq, log_area, which):
    """Down to the valve's smallest opening (3.75 mm) at the default step."""
    car = CARS[which]
    r = physics.simulate(car, roads.SineRoad(amp, freq), 3.0, dt=0.01, substeps=10,
                         orifice_area=math.exp(log_area))
    for name in physics.SIGNALS:
        assert np.all(np.isfinite(r[name])), name
    gas = car.strut.v_static + car.strut.rod_area * r["deflection"]
    assert np.all(gas > 0.0)


def test_tire_cannot_pull():
    car = params.preset("front")
    r = physics.simulate(car, roads.BumpRoad(amplitude=0.3, length=0.5, speed=15.0, start=1.0),
                         3.0, dt=0.001, substeps=1)
    total = r["tire_force"] + car.static_tire_load
    assert total.min() == pytest.approx(0.0, abs=1e-6)  # it does lift off...
    assert np.all(total >= -1e-9)                         # ...and never pulls


def test_stops_bound_the_travel():
    car = params.preset("rear", gas="paper")
    r = physics.simulate(car, roads.SineRoad(0.05, 4.0), 10.0, dt=0.01, substeps=10)
    assert r["stop_force"].max() > 0  # the soft literal spring packs down onto the bump stop
    assert r["deflection"].min() > -car.strut.bump_travel - 0.08


def test_batch_equals_single_bit_for_bit():
    cars = CARS
    rs = [roads.SineRoad(0.05, 2.0), roads.BumpRoad(speed=4.0, start=2.0),
          roads.ISO8608Road("D", 10.0, seed=3), roads.SineRoad(0.03, 3.3)] * 2
    batch = physics.simulate(cars, rs, 4.0, dt=0.01, substeps=10)
    for i, (car, road) in enumerate(zip(cars, rs)):
        one = physics.simulate(car, road, 4.0, dt=0.01, substeps=10)
        for name in physics.SIGNALS:
            assert np.array_equal(batch[name][i], one[name]), name


CASES = [roads.SineRoad(0.05, f) for f in (1.0, 2.0, 3.0, 4.0)] + [
    roads.SineRoad.from_wavelength(0.05, 2.5, 10.0)] + [
    roads.BumpRoad(speed=v, start=v) for v in (2.0, 3.0, 5.0, 7.0)] + [
    roads.ISO8608Road(c, 10.0, seed=11) for c in "CE"]


@pytest.mark.parametrize("plant", params.PLANTS)
@pytest.mark.parametrize("axle", params.AXLES)
@pytest.mark.parametrize("road", CASES, ids=lambda r: f"{r.type_name}")
def test_kernel_matches_solve_ivp_within_0p1_percent(plant, axle, road):
    """Default env step (dt 10 ms, 10 substeps) vs DOP853 at rtol 1e-9, every road family.

    Bumps up to 7 m/s; at 10-12 m/s the paper plant's rear axle error is 0.13-0.16 %
    at this step (0.006 % with 20 substeps): see docs/integrator.md.
    """
    car = params.preset(axle, plant=plant)
    ref = simulate_reference(car, road, 8.0, dt=0.01, rtol=1e-9)
    sim = physics.simulate(car, road, 8.0, dt=0.01, substeps=10)
    assert rms_error(sim["body_acc"], ref["body_acc"]) < 1e-3
    assert rms_error(sim["axle_acc"], ref["axle_acc"]) < 1e-3


def test_orifice_schedule_changes_damping():
    car = params.preset("front")
    road = roads.SineRoad(0.03, 2.0)
    soft = physics.simulate(car, road, 3.0, dt=0.01, substeps=10, orifice_area=1e-4)
    hard = physics.simulate(car, road, 3.0, dt=0.01, substeps=10, orifice_area=2e-5)
    assert np.abs(hard["damping_force"]).max() > 3 * np.abs(soft["damping_force"]).max()


def test_unstable_step_is_refused():
    car = params.preset("front")
    with pytest.raises(ValueError, match="unstable"):
        physics.simulate(car, roads.FlatRoad(), 1.0, dt=0.01, substeps=10, orifice_area=1e-6)


def test_relief_valve_caps_the_orifice_force():
    car = params.preset("front", oil_viscosity=0.0)
    p = _p(car)
    ir, ic = physics.orifice_factors(p, 0, 1e-5)
    assert physics.damping_force(p, 0, 0.0, 5.0, ir, ic) == pytest.approx(-car.strut.relief_force)
    assert physics.damping_force(p, 0, 0.0, -50.0, ir, ic) == pytest.approx(
        car.strut.relief_force)


def test_simulate_rejects_bad_arguments():
    car = params.preset()
    with pytest.raises(ValueError, match="orifice_area"):
        physics.simulate(car, roads.FlatRoad(), 1.0, orifice_area=-1.0)
    with pytest.raises(ValueError, match="substeps"):
        physics.simulate(car, roads.FlatRoad(), 1.0, substeps=0)
    with pytest.raises(ValueError, match="dt"):
        physics.simulate(car, roads.FlatRoad(), 1.0, dt=float("nan"))


def test_parameter_validation_names_the_bad_value():
    with pytest.raises(ValueError, match="sprung_mass"):
        params.preset(sprung_mass=-1.0)
    with pytest.raises(ValueError, match="orifice_area"):
        params.preset(orifice_area=float("nan"))
    with pytest.raises(ValueError, match="bump_travel"):
        params.preset(bump_travel=0.6)  # beyond the gas column V0 / A_b = 0.52 m
    with pytest.raises(KeyError, match="orifce_area"):
        params.preset(orifce_area=1e-5)
    with pytest.raises(ValueError, match="axle"):
        params.preset("middle")


def test_physics_caches_are_bound_to_the_roads_source():
    """Editing any file of hps_gym.roads, or streaming.py, must recompile the physics kernels.

    The stamp must be the hash of the dependencies physics.py binds, and those must
    hold the file of every kernel physics takes from another module and of the slot
    constants its kernels read: a dependency left out, or a package hashed by its
    ``__init__.py`` only, fails here.
    """
    from numba.extending import is_jitted

    from hps_gym._numba_cache import source_files, source_hash, stamp_holder

    dependencies = ["hps_gym.roads", "hps_gym.streaming"]
    stamp = stamp_holder(physics.advance)._source_stamp
    assert isinstance(stamp, tuple)
    assert stamp[1] == source_hash(dependencies)
    inlined = [obj.py_func for obj in vars(physics).values()
               if is_jitted(obj) and obj.py_func.__module__ != physics.__name__]
    assert {f.__name__ for f in inlined} >= {"road_eval", "tire_road_eval", "sos_block_flat"}
    hashed = set(source_files(dependencies))
    for obj in [*inlined, roads.Sine, roads.Bump, roads.Profile]:
        assert Path(inspect.getfile(obj)) in hashed, obj


@pytest.mark.parametrize("car", CARS, ids=IDS)
def test_newton_on_body_and_axle(car):
    """m_b ddz_b = F_k + F_c + F_stop and m_a ddz_a = F_t - F_h, sample by sample."""
    road = roads.ISO8608Road("E", 12.0, seed=4)
    r = physics.simulate(car, road, 3.0, dt=0.002, substeps=2)
    fh = r["elastic_force"] + r["damping_force"] + r["stop_force"]
    assert np.allclose(r["suspension_force"], fh, rtol=1e-12, atol=1e-9)
    assert np.allclose(car.sprung_mass * r["body_acc"], fh, rtol=1e-12, atol=1e-6)
    assert np.allclose(car.unsprung_mass * r["axle_acc"], r["tire_force"] - fh, rtol=1e-12,
                       atol=1e-6)
    # and the accelerations are the derivatives of the sampled velocities
    dv = np.gradient(r["body_vel"], r["t"])[5:-5]
    assert np.allclose(dv, r["body_acc"][5:-5], atol=0.05 * np.abs(r["body_acc"]).max())
