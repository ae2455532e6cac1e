"""Parameters of the half-truck: the 773-class truck in the pitch plane.

The body (sprung mass M, pitch inertia I about its centre of gravity) rides on one
lumped strut per axle: the two struts of an axle in parallel, each the quarter car's
strut (:func:`hps_gym.params.preset_for_mass`). Every number and its source is in
``docs/parameters.md`` ("Half-truck"); this module holds them:

* the wheelbase of the 773F, 4.215 m (published dimensions);
* the axle loads from the published axle splits of the 773 series, 35/65 % front/rear
  loaded and 53/47 % empty, applied to the quarter car's total masses (Table II's
  loaded truck, 96.14 t, and the ~38 t empty truck);
* the pitch inertia of the empty sprung mass from a component estimate
  (:data:`EMPTY_COMPONENTS`), plus the payload as a box at the payload's centre of
  gravity (the one the two axle splits imply);
* the operator's seat point, above the front axle (:data:`SEAT_BEHIND_FRONT_AXLE`).

Coordinates: x is measured backwards from the front axle [m]; z up; the pitch angle
theta [rad] is positive when the front rises, so a body point a distance d ahead of the
centre of gravity moves by z + d theta.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

from hps_gym import params as qc
from hps_gym.validate import positive, real

WHEELBASE = 4.215
"""Wheelbase of the Cat 773F [m] (published dimensions: 4215 mm)."""
FRONT_SHARE = {"full": 0.35, "empty": 0.53}
"""Front axle's share of the total weight [-], published for the 773 series
(loaded 35/65 %, empty 53/47 % front/rear)."""
TOTAL_MASS = {"full": 2.0 * (15800.0 + 1500.0 + 27270.0 + 3500.0), "empty": 38000.0}
"""Total mass of the truck [kg]: loaded, twice the four quarter cars of Table II
(96 140 kg); empty, the ~38 t of the quarter car's empty presets."""
STRUTS_PER_AXLE = 2
"""Struts of one axle (left and right), lumped in parallel."""
SEAT_BEHIND_FRONT_AXLE = 0.3
"""Longitudinal position of the operator's seat point behind the front axle [m]; an
estimate (the cab sits on the deck above the front axle; docs/parameters.md)."""

EMPTY_COMPONENTS: tuple[tuple[str, float, float, float], ...] = (
    ("dump body", 9500.0, 3.0, 7.0),
    ("engine and powertrain", 7000.0, 0.3, 2.5),
    ("cab, deck and radiator", 3000.0, -0.5, 2.0),
    ("frame, tanks and hoist", 8500.0, 2.0, 7.0),
)
"""Component estimate of the empty sprung mass: (name, mass [kg], centre behind the
front axle [m], length [m]); each is a uniform bar about its centre (k^2 = length^2 / 12).
The masses sum to the empty sprung mass (38 t less 10 t of axles)."""
PAYLOAD_LENGTH = 6.0
"""Length of the heaped payload in the body [m] (its pitch inertia as a box)."""
PAYLOAD_HEIGHT = 2.5
"""Height of the heaped payload [m] (adds its vertical extent to the box's inertia)."""


@dataclass(frozen=True)
class HalfTruckParams:
    """The truck in the pitch plane: a rigid body on two lumped struts.

    The struts are the quarter car's (one side of an axle each, its sprung mass the
    static share of the body that one strut carries); the body's mass and centre of
    gravity follow from them, so the static balance holds by construction.
    """

    front: qc.QuarterCarParams
    """One front strut and its tire, with the static sprung load one front strut carries
    (m_b) and half the front axle's mass (m_a) [SI units]."""
    rear: qc.QuarterCarParams
    """One rear strut and its (dual) tires, likewise."""
    pitch_inertia: float
    """Pitch moment of inertia I of the sprung mass about its centre of gravity [kg m^2]."""
    wheelbase: float = WHEELBASE
    """Distance from the front to the rear axle L [m]."""
    seat_behind_front_axle: float = SEAT_BEHIND_FRONT_AXLE
    """Longitudinal position of the seat point behind the front axle [m] (negative:
    ahead of it)."""
    struts_per_axle: int = STRUTS_PER_AXLE
    """Struts of one axle in parallel [-]."""
    name: str = field(default="custom", compare=False)
    """Preset name, for reports only."""

    def __post_init__(self) -> None:
        for name in ("front", "rear"):
            if not isinstance(getattr(self, name), qc.QuarterCarParams):
                raise ValueError(f"{name}={getattr(self, name)!r} must be a QuarterCarParams")
        positive("pitch_inertia", self.pitch_inertia)
        positive("wheelbase", self.wheelbase)
        real("seat_behind_front_axle", self.seat_behind_front_axle, lo=-self.wheelbase,
             hi=2.0 * self.wheelbase)
        n = self.struts_per_axle
        if isinstance(n, bool) or int(n) != n or n < 1:
            raise ValueError(f"struts_per_axle={n!r} must be a positive integer")

    @property
    def body_mass(self) -> float:
        """Sprung mass M [kg]: every strut's static sprung load."""
        return self.struts_per_axle * (self.front.sprung_mass + self.rear.sprung_mass)

    @property
    def cg_behind_front_axle(self) -> float:
        """Distance a from the front axle back to the sprung centre of gravity [m]."""
        m_f, m_r = self.front.sprung_mass, self.rear.sprung_mass
        return self.wheelbase * m_r / (m_f + m_r)

    @property
    def cg_ahead_of_rear_axle(self) -> float:
        """Distance b = L - a from the sprung centre of gravity to the rear axle [m]."""
        m_f, m_r = self.front.sprung_mass, self.rear.sprung_mass
        return self.wheelbase * m_f / (m_f + m_r)

    @property
    def dynamic_index(self) -> float:
        """I / (M a b) [-]: 1 decouples the axles (each is then a quarter car)."""
        return self.pitch_inertia / (self.body_mass * self.cg_behind_front_axle
                                     * self.cg_ahead_of_rear_axle)

    @property
    def seat_lever(self) -> float:
        """Distance from the centre of gravity forward to the seat point [m]: the seat
        moves by z + seat_lever theta."""
        return self.cg_behind_front_axle - self.seat_behind_front_axle

    @property
    def total_mass(self) -> float:
        """Sprung plus unsprung mass [kg]."""
        return self.body_mass + self.struts_per_axle * (self.front.unsprung_mass
                                                        + self.rear.unsprung_mass)

    @property
    def front_share(self) -> float:
        """Front axle's share of the total static weight [-]."""
        front = self.struts_per_axle * (self.front.sprung_mass + self.front.unsprung_mass)
        return front / self.total_mass

    def replace(self, **changes: Any) -> HalfTruckParams:
        """Copy with some fields changed.

        Raises:
            KeyError: an unknown field (the message lists the valid ones).
        """
        valid = {f.name for f in dataclasses.fields(self)}
        unknown = set(changes) - valid
        if unknown:
            raise KeyError(f"unknown half-truck parameter(s) {sorted(unknown)}; valid: "
                           f"{sorted(valid)}")
        return dataclasses.replace(self, **changes)

    def decoupled(self) -> HalfTruckParams:
        """This truck with I = M a b (dynamic index 1): its axles are two quarter cars."""
        return self.replace(pitch_inertia=self.body_mass * self.cg_behind_front_axle
                            * self.cg_ahead_of_rear_axle)


def axle_sprung_masses(load: str | float) -> tuple[float, float]:
    """Sprung mass on the front and on the rear axle [kg] at a payload.

    Axle load = share x total mass (:data:`FRONT_SHARE`, :data:`TOTAL_MASS`) less the
    two quarter-car axle masses; a payload fraction interpolates linearly between empty
    and full (the payload sits at one point, :func:`payload_position`).
    """
    frac = qc.load_fraction(load)
    out = []
    for k, axle in enumerate(qc.AXLES):
        m_axle = STRUTS_PER_AXLE * qc.preset(axle).unsprung_mass  # Table II's m_a
        empty, full = (
            (s if k == 0 else 1.0 - s) * TOTAL_MASS[lo] - m_axle
            for lo, s in (("empty", FRONT_SHARE["empty"]), ("full", FRONT_SHARE["full"])))
        out.append(empty + frac * (full - empty))
    return out[0], out[1]


def payload_position() -> float:
    """Centre of gravity of the payload behind the front axle [m], from the two splits."""
    (f0, r0), (f1, r1) = axle_sprung_masses(0.0), axle_sprung_masses(1.0)
    return WHEELBASE * (r1 - r0) / ((f1 - f0) + (r1 - r0))


def empty_pitch_inertia() -> float:
    """Pitch inertia of the empty sprung mass about its centre of gravity [kg m^2].

    The sum over :data:`EMPTY_COMPONENTS` of m (length^2 / 12 + (x - a_empty)^2), with
    a_empty the centre of gravity from the empty axle split.
    """
    f, r = axle_sprung_masses(0.0)
    a = WHEELBASE * r / (f + r)
    return sum(m * (ln * ln / 12.0 + (x - a) ** 2) for _, m, x, ln in EMPTY_COMPONENTS)


def pitch_inertia(load: str | float) -> float:
    """Pitch inertia of the sprung mass about its centre of gravity at a payload [kg m^2].

    The empty body's (:func:`empty_pitch_inertia`) moved to the loaded centre of gravity,
    plus the payload as a box (:data:`PAYLOAD_LENGTH` x :data:`PAYLOAD_HEIGHT`) at
    :func:`payload_position` (parallel axis theorem).
    """
    frac = qc.load_fraction(load)
    f0, r0 = axle_sprung_masses(0.0)
    f, r = axle_sprung_masses(frac)
    m0, m = f0 + r0, f + r
    a0, a = WHEELBASE * r0 / m0, WHEELBASE * r / m
    m_pay = m - m0
    box = (PAYLOAD_LENGTH ** 2 + PAYLOAD_HEIGHT ** 2) / 12.0
    return (empty_pitch_inertia() + m0 * (a0 - a) ** 2
            + m_pay * (box + (payload_position() - a) ** 2))


def preset(load: str | float = "full", gas: str = "balanced", plant: str = "paper",
           **overrides: Any) -> HalfTruckParams:
    """The half-truck preset at a payload, for a plant.

    Args:
        load: ``"full"``, ``"empty"`` or a payload fraction in [0, 1].
        gas: The strut's gas model (:func:`hps_gym.params.preset`).
        plant: ``"paper"`` or ``"field"`` (the struts' and tires' model).
        **overrides: any :class:`HalfTruckParams` field (``pitch_inertia``,
            ``seat_behind_front_axle``, ...).

    Raises:
        ValueError: an unknown load, gas or plant, or an impossible value.
        KeyError: an unknown override.
    """
    m_f, m_r = axle_sprung_masses(load)
    label = load if isinstance(load, str) else f"load{qc.load_fraction(load):g}"
    name = f"half-{label}-{gas}" + ("" if plant == "paper" else f"-{plant}")
    front = qc.preset_for_mass("front", m_f / STRUTS_PER_AXLE, gas, plant, name=f"{name}:front")
    rear = qc.preset_for_mass("rear", m_r / STRUTS_PER_AXLE, gas, plant, name=f"{name}:rear")
    truck = HalfTruckParams(front=front, rear=rear, pitch_inertia=pitch_inertia(load),
                            name=name)
    return truck.replace(**overrides) if overrides else truck


def from_quarter_cars(front: qc.QuarterCarParams, rear: qc.QuarterCarParams,
                      wheelbase: float = WHEELBASE, dynamic_index: float = 1.0,
                      **fields: Any) -> HalfTruckParams:
    """The half-truck whose axles carry these two quarter cars, I = index x M a b.

    With ``dynamic_index=1`` its axles move exactly as the two quarter cars do
    (the decoupling test).
    """
    truck = HalfTruckParams(front=front, rear=rear, pitch_inertia=1.0, wheelbase=wheelbase,
                            **fields)
    return truck.replace(pitch_inertia=positive("dynamic_index", dynamic_index)
                         * truck.decoupled().pitch_inertia)


def _check() -> None:  # the component table carries the empty sprung mass
    f, r = axle_sprung_masses(0.0)
    assert math.isclose(sum(m for _, m, _, _ in EMPTY_COMPONENTS), f + r), (f + r)


_check()
