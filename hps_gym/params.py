"""Physical parameters of the HPS quarter-car, as frozen dataclasses with units.

The numbers come from Table II of Long et al. (the paper in
``shared/paper/hps-mining-truck-paper.txt``) where it gives them; every other
value is chosen in ``docs/parameters.md``, which also says which ERRATA item
each choice answers. The presets are built by :func:`preset`:

* ``axle``: ``"front"`` (i = 1) or ``"rear"`` (i = 2);
* ``load``: ``"full"`` (the paper's case), ``"empty"``, or the payload as a
  fraction in [0, 1] (0 = empty, 1 = full; the sprung mass is interpolated);
* ``gas``: ``"balanced"`` (default: the static gas pressure carries the
  sprung load, ERRATA 9) or ``"paper"`` (Table II read literally: 14 bar
  about x = 0, the strut much softer and not able to carry the load);
* ``plant``: ``"paper"`` (default: the printed model, Table II's point-contact
  tire) or ``"field"`` (the machine as built: the 24.00R35 earthmover tires'
  stiffness, the road averaged over their contact patch, and the rebound
  chamber's cavitation limit on compression damping; docs/field-plant.md).

Sign convention (ERRATA header): x = z_b - z_a is the strut extension,
compression is x < 0 and v = dx/dt < 0.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hps_gym.validate import positive

G = 9.81
"""Gravitational acceleration [m/s^2]."""


def circle_area(diameter: float) -> float:
    """Area of a circle [m^2] from its diameter [m]."""
    return math.pi * diameter**2 / 4.0


@dataclass(frozen=True)
class StrutParams:
    """One hydro-pneumatic strut (Eqs. 2-10), written about static equilibrium."""

    d_a: float
    """Cylinder inner diameter d_a [m] (Table II)."""
    d_b: float
    """Rod outer diameter d_b [m]; A_b acts on the gas (Table II)."""
    d_c: float
    """Rod inner diameter d_c [m], friction length scale of Eq. 6 (Table II)."""
    annulus_area: float
    """Effective annular area A_a - A_b pushing oil through the orifice [m^2].
    Front: from Table II. Rear: |A_a2 - A_b2| (ERRATA 8)."""
    p_static: float
    """Gas pressure at static equilibrium, p_0 of Eq. 2-4 [Pa] (ERRATA 9)."""
    v_static: float
    """Gas volume at static equilibrium, V_0 of Eq. 3 [m^3] (Table II V_oil)."""
    polytropic_index: float = 1.4
    """Polytropic index n of Eq. 3 [-]; 1.4 = adiabatic nitrogen."""
    orifice_area: float = circle_area(7.5e-3)
    """Passive orifice area A_1 [m^2]; the semi-active valve varies it."""
    check_valve_area: float = circle_area(9.0e-3)
    """Check (backflow) valve area A_2 [m^2]; open in compression (ERRATA 1)."""
    relief_pressure: float = 45.0e6
    """Pressure drop at which the damper's relief (blow-off) valve opens [Pa]; caps the
    orifice force at relief_pressure * annulus_area. Not in the paper: set above the
    paper's sine cases (~41 MPa peak, rear at 4 Hz); it keeps RK4 stable with a nearly
    closed valve (see physics.max_stable_step)."""
    discharge_coeff: float = 0.7
    """Orifice discharge coefficient C_d [-]."""
    oil_density: float = 870.0
    """Oil density rho [kg/m^3]."""
    oil_viscosity: float = 0.04
    """Oil dynamic viscosity mu [Pa s] (ISO VG 46 at 40 C)."""
    seal_length: float = 0.10
    """Guide/seal contact length L of Eq. 6 [m] (ERRATA 6)."""
    film_thickness: float = 5.0e-5
    """Oil film thickness h of Eq. 6 [m]."""
    bump_travel: float = 0.15
    """Compression travel from static to the bump stop [m] (> 0)."""
    rebound_travel: float = 0.10
    """Extension travel from static to the rebound stop [m] (> 0)."""
    stop_stiffness: float = 1.0e7
    """Contact stiffness of the bump and rebound stops [N/m]."""
    stop_damping: float = 2.0e7
    """Hunt-Crossley damping of the stops [N s/m^2] (force = c * pen * rate)."""
    min_gas_fraction: float = 0.05
    """Numerical floor of V_A / V_0 [-]; never reached while the stops hold."""
    min_chamber_pressure: float = -math.inf
    """Lowest pressure the rebound (annulus) chamber C can reach before the oil
    cavitates [Pa], on the same gauge scale as p_static. In compression the orifice
    drop p_B - p_C cannot exceed p_gas(x) - this, so the compression damping force is
    capped at (p_gas(x) - min_chamber_pressure) (A_a - A_b). -inf = no limit (Eq. 7
    as printed, the paper plant); the field plant uses -1 bar (absolute vacuum)."""

    @property
    def rod_area(self) -> float:
        """Gas-side piston area A_b [m^2]."""
        return circle_area(self.d_b)

    @property
    def friction_coeff(self) -> float:
        """Viscous seal friction mu pi d_c L / h of Eq. 6 [N s/m]."""
        return self.oil_viscosity * math.pi * self.d_c * self.seal_length / self.film_thickness

    @property
    def damping_constant(self) -> float:
        """rho (A_a - A_b)^3 / (2 C_d^2) of Eq. 8 [kg m^3]; force = this * v^2 / A^2."""
        return self.oil_density * self.annulus_area**3 / (2.0 * self.discharge_coeff**2)

    @property
    def relief_force(self) -> float:
        """Largest orifice force, relief_pressure * (A_a - A_b) [N]."""
        return self.relief_pressure * self.annulus_area

    def gas_pressure(self, x: float) -> float:
        """Gas (and main chamber B) pressure p_0 (V_0 / V_A)^n at extension x [m] [Pa]."""
        vol = max(self.v_static + self.rod_area * x, self.min_gas_fraction * self.v_static)
        return self.p_static * (self.v_static / vol) ** self.polytropic_index

    @property
    def gas_stiffness(self) -> float:
        """Linearised gas stiffness n p_0 A_b^2 / V_0 at static equilibrium [N/m]."""
        return self.polytropic_index * self.p_static * self.rod_area**2 / self.v_static


@dataclass(frozen=True)
class QuarterCarParams:
    """The 2-DOF quarter car of Eqs. 11-13 with one strut."""

    sprung_mass: float
    """Sprung (body) mass on this strut m_b [kg]."""
    unsprung_mass: float
    """Unsprung (axle) mass m_a [kg]."""
    tire_stiffness: float
    """Tire vertical stiffness k_t [N/m] (Table II prints N.m, ERRATA 5)."""
    tire_damping: float
    """Tire vertical damping c_t [N s/m]."""
    strut: StrutParams
    """The strut between body and axle."""
    tire_can_pull: bool = False
    """True reads Eq. 13 literally (a bilateral tire, no lift-off); the default tire
    cannot pull (ERRATA 4). For sensitivity studies only."""
    contact_length: float = 0.0
    """Length of the tire's contact patch [m] over which the tire averages the road
    (enveloping, :func:`hps_gym.roads.tire_road_eval`); 0 = point contact (the paper)."""
    name: str = field(default="custom", compare=False)
    """Preset name, for reports only."""

    def __post_init__(self) -> None:
        validate(self)

    @property
    def static_tire_load(self) -> float:
        """Static tire load (m_a + m_b) g [N]; the tire cannot pull (ERRATA 4)."""
        return (self.sprung_mass + self.unsprung_mass) * G

    def replace(self, **changes: Any) -> QuarterCarParams:
        """Copy with changes; strut fields may be given by name too.

        Raises:
            KeyError: a name that is neither a car nor a strut field.
        """
        car_keys = {f.name for f in dataclasses.fields(self)}
        strut_keys = {f.name for f in dataclasses.fields(StrutParams)}
        unknown = set(changes) - car_keys - strut_keys
        if unknown:
            raise KeyError(f"unknown parameter(s) {sorted(unknown)}; valid: "
                           f"{sorted(car_keys | strut_keys)}")
        car_changes = {k: v for k, v in changes.items() if k in car_keys}
        strut_changes = {k: v for k, v in changes.items() if k in strut_keys}
        strut = dataclasses.replace(car_changes.pop("strut", self.strut), **strut_changes)
        return dataclasses.replace(self, **car_changes, strut=strut)

    def to_vector(self) -> np.ndarray:
        """The flat float64 parameter vector the compiled kernel reads (see physics)."""
        from hps_gym import physics

        return physics.pack_params(self)


_POSITIVE_STRUT = (
    "d_a", "d_b", "d_c", "annulus_area", "p_static", "v_static", "polytropic_index",
    "orifice_area", "discharge_coeff", "oil_density", "seal_length", "film_thickness",
    "bump_travel", "rebound_travel", "stop_stiffness", "relief_pressure",
)
_NONNEGATIVE_STRUT = ("check_valve_area", "oil_viscosity", "stop_damping")


def validate(car: QuarterCarParams) -> None:
    """Raise ValueError naming the first impossible parameter.

    Checks finiteness and sign of every field, and that the gas volume at the
    bump stop stays well above the numerical floor (no state of the hardware
    makes the gas volume reach zero).
    """
    s = car.strut
    for name in ("sprung_mass", "unsprung_mass", "tire_stiffness"):
        positive(name, getattr(car, name))
    positive("tire_damping", car.tire_damping, allow_zero=True)
    positive("contact_length", car.contact_length, allow_zero=True)
    pmin = s.min_chamber_pressure
    if not isinstance(pmin, (int, float)) or isinstance(pmin, bool) or math.isnan(pmin) \
            or pmin == math.inf:
        raise ValueError(f"min_chamber_pressure={pmin!r} must be a real number or -inf")
    if pmin >= s.p_static:
        raise ValueError(f"min_chamber_pressure={pmin!r} Pa must be below the static gas "
                         f"pressure p_static={s.p_static:.4g} Pa: the strut could not "
                         "damp compression at all")
    for name in _POSITIVE_STRUT:
        positive(name, getattr(s, name))
    for name in _NONNEGATIVE_STRUT:
        positive(name, getattr(s, name), allow_zero=True)
    if not 0.0 < s.min_gas_fraction < 0.5:
        raise ValueError(f"min_gas_fraction={s.min_gas_fraction!r} must lie in (0, 0.5)")
    v_at_stop = s.v_static - s.rod_area * s.bump_travel
    if v_at_stop < 2.0 * s.min_gas_fraction * s.v_static:
        raise ValueError(
            f"bump_travel={s.bump_travel!r} m leaves {v_at_stop:.3g} m^3 of gas at the bump stop "
            f"(v_static={s.v_static!r} m^3, A_b={s.rod_area:.4g} m^2): the gas would be "
            "crushed before the stop; shorten bump_travel or enlarge v_static")


# --- Table II and the choices of docs/parameters.md -------------------------------------

PAPER_CHARGE_PRESSURE = 14.0e5
"""p_0air of Table II [Pa]."""
PAPER_GAS_VOLUME = 13.0e-3
"""V_oil of Table II [m^3], read as the gas volume V_0 of Eq. 3 (ERRATA 9)."""

_TABLE_II = {
    "front": dict(m_a=1500.0, m_b=15800.0, k_t=1.5e7, d_a=0.203, d_b=0.178, d_c=0.118),
    "rear": dict(m_a=3500.0, m_b=27270.0, k_t=3.0e7, d_a=0.140, d_b=0.178, d_c=0.216),
}

EMPTY_SPRUNG_MASS = {"front": 7450.0, "rear": 6600.0}
"""Empty sprung mass per strut of the paper plant [kg]: Cat 773E empty mass ~38 t split
47/53 % front/rear less the axle masses, halved (docs/parameters.md)."""
FIELD_EMPTY_SPRUNG_MASS = {"front": 8570.0, "rear": 5430.0}
"""Empty sprung mass per strut of the field plant [kg]: ~38 t empty split 53/47 %
front/rear as published for the 773 series, halved, less the axle masses."""

TIRE_DAMPING_RATIO = 0.02
"""Tire damping as a fraction of 2 sqrt(k_t m_a) [-] (radial-ply earthmover tire)."""

AXLES = ("front", "rear")
LOADS = ("full", "empty")
LOAD_FRACTIONS = {"full": 1.0, "empty": 0.0}
"""Payload fraction of each named load [-]."""
GAS_MODELS = ("balanced", "paper")
PLANTS = ("paper", "field")
"""``"paper"``: the printed model (Table II). ``"field"``: the machine as built
(:data:`FIELD_TIRE`, enveloping, cavitation; docs/field-plant.md)."""


@dataclass(frozen=True)
class TireData:
    """Published data of one earthmover tire, from which the field plant's tire is derived."""

    size: str
    """Tire size designation."""
    free_radius: float
    """Unloaded radius, half the overall diameter [m]."""
    static_loaded_radius: float
    """Static loaded radius at ``rated_load`` [m]."""
    rated_load: float
    """Load at which the static loaded radius is stated [N]."""
    damping_ratio: float
    """Damping c_t as a fraction of 2 sqrt(k_t m_a) on the wheel-hop mode [-]."""
    source: str = field(default="", compare=False)
    """Where the numbers come from (docs/parameters.md gives the derivation)."""

    @property
    def stiffness(self) -> float:
        """Secant vertical stiffness rated_load / (free_radius - static_loaded_radius) [N/m]."""
        return self.rated_load / (self.free_radius - self.static_loaded_radius)

    def contact_length(self, load: float) -> float:
        """Contact patch length [m] under ``load`` [N]: the chord 2 sqrt(2 R d - d^2) of
        the free circle at the deflection d = load / stiffness."""
        d = load / self.stiffness
        return 2.0 * math.sqrt(max(2.0 * self.free_radius * d - d * d, 0.0))


FIELD_TIRE = TireData(
    size="24.00R35", free_radius=1.09, static_loaded_radius=0.98, rated_load=18500.0 * G,
    damping_ratio=TIRE_DAMPING_RATIO,
    source="overall diameter 2180 mm and load index 209 (18 500 kg at 50 km/h) of a "
           "24.00R35 listing; loaded radius estimated (docs/parameters.md)")
"""The Cat 773E's 24.00R35 radial tire (front single, rear dual per side)."""
TIRES_PER_STRUT = {"front": 1, "rear": 2}
"""Tires under one strut: single front wheels, dual rear wheels."""
FIELD_MIN_CHAMBER_PRESSURE = -1.0e5
"""Cavitation limit of the field plant's rebound chamber [Pa gauge]: absolute
vacuum; mineral oil's vapour pressure (well below 1 kPa) is negligible next to
the 2.1-10.8 MPa chamber pressures."""


def preset(axle: str = "front", load: str | float = "full", gas: str = "balanced",
           plant: str = "paper", **overrides: Any) -> QuarterCarParams:
    """Build a preset quarter car.

    Args:
        axle: ``"front"`` or ``"rear"``.
        load: ``"full"``, ``"empty"`` or a payload fraction in [0, 1]; the sprung mass
            is m_empty + load (m_full - m_empty), the unsprung mass does not change.
        gas: ``"balanced"`` (p_0 = m_b g / A_b, default) or ``"paper"`` (p_0 = 14 bar).
        plant: ``"paper"`` (Table II's tire, point contact, no cavitation) or
            ``"field"`` (the 24.00R35 tires, their contact patch, cavitation).
        **overrides: any car or strut field, e.g. ``orifice_area=3e-5``.

    Raises:
        ValueError: an unknown axle, load, gas or plant name, or an impossible value.
        KeyError: an unknown override name.
    """
    _choose("axle", axle, AXLES)
    _choose("gas", gas, GAS_MODELS)
    _choose("plant", plant, PLANTS)
    frac = load_fraction(load)
    t = _TABLE_II[axle]
    m_empty = (FIELD_EMPTY_SPRUNG_MASS if plant == "field" else EMPTY_SPRUNG_MASS)[axle]
    m_b = m_empty + frac * (t["m_b"] - m_empty)
    if load in LOAD_FRACTIONS:
        m_b = t["m_b"] if load == "full" else m_empty  # the exact masses
    label = load if isinstance(load, str) else f"load{frac:g}"
    name = f"{axle}-{label}-{gas}" + ("" if plant == "paper" else f"-{plant}")
    car = preset_for_mass(axle, m_b, gas, plant, name=name)
    return car.replace(**overrides) if overrides else car


def preset_for_mass(axle: str, sprung_mass: float, gas: str = "balanced",
                    plant: str = "paper", name: str = "custom") -> QuarterCarParams:
    """The preset strut of ``axle`` and ``plant`` carrying ``sprung_mass`` [kg].

    What :func:`preset` builds once it has the sprung mass: the gas is balanced on
    this mass (``gas="balanced"``) and the field tire's contact patch is the one
    under this load. The half-truck (:mod:`hps_gym.half_truck.params`) builds its
    struts with it from its own axle loads.

    Raises:
        ValueError: an unknown axle, gas or plant name, or an impossible mass.
    """
    _choose("axle", axle, AXLES)
    _choose("gas", gas, GAS_MODELS)
    _choose("plant", plant, PLANTS)
    m_b = positive("sprung_mass", sprung_mass)
    t = _TABLE_II[axle]
    a_a, a_b = circle_area(t["d_a"]), circle_area(t["d_b"])
    annulus = abs(a_a - a_b)  # ERRATA 8: the rear prints d_a2 < d_b2
    p_static = m_b * G / a_b if gas == "balanced" else PAPER_CHARGE_PRESSURE
    strut = StrutParams(d_a=t["d_a"], d_b=t["d_b"], d_c=t["d_c"], annulus_area=annulus,
                        p_static=p_static, v_static=PAPER_GAS_VOLUME)
    k_t, zeta, contact = t["k_t"], TIRE_DAMPING_RATIO, 0.0
    if plant == "field":
        n_tires = TIRES_PER_STRUT[axle]
        k_t, zeta = n_tires * FIELD_TIRE.stiffness, FIELD_TIRE.damping_ratio
        contact = FIELD_TIRE.contact_length((m_b + t["m_a"]) * G / n_tires)
        strut = dataclasses.replace(strut, min_chamber_pressure=FIELD_MIN_CHAMBER_PRESSURE)
    c_t = zeta * 2.0 * math.sqrt(k_t * t["m_a"])
    return QuarterCarParams(sprung_mass=m_b, unsprung_mass=t["m_a"], tire_stiffness=k_t,
                            tire_damping=c_t, strut=strut, contact_length=contact, name=name)


def load_fraction(load: str | float) -> float:
    """Payload fraction [0, 1] of a load name or number.

    Raises:
        ValueError: an unknown name, or a number outside [0, 1].
    """
    if isinstance(load, str):
        _choose("load", load, LOADS)
        return LOAD_FRACTIONS[load]
    if isinstance(load, bool) or not isinstance(load, (int, float, np.integer, np.floating)) \
            or not 0.0 <= float(load) <= 1.0:
        raise ValueError(f"load={load!r} must be one of {list(LOADS)} or a payload fraction "
                         "in [0, 1]")
    return float(load)


def _choose(name: str, value: str, options: tuple[str, ...]) -> None:
    if value not in options:
        raise ValueError(f"{name}={value!r} is not one of {list(options)}")


def from_mapping(spec: Mapping[str, Any] | QuarterCarParams) -> QuarterCarParams:
    """A car from a mapping ``{"axle":..., "load":..., "gas":..., "plant":..., <field>: value}``."""
    if isinstance(spec, QuarterCarParams):
        return spec
    if not isinstance(spec, Mapping):
        raise TypeError(f"car parameters must be a mapping or QuarterCarParams, got {spec!r}")
    spec = dict(spec)
    return preset(spec.pop("axle", "front"), spec.pop("load", "full"),
                  spec.pop("gas", "balanced"), spec.pop("plant", "paper"), **spec)
