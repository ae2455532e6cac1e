"""Tire enveloping: the road a tire feels is the road averaged over its contact patch.

Enveloping is the moving average of the height over the contact length L
(the footprint filter of ride analysis: the IRI quarter car averages the
profile over 250 mm; Pacejka, *Tire and Vehicle Dynamics*, 3rd ed., 2012,
Chap. 10 on the effective road of a tire on short obstacles). Its transfer is
H(n) = sin(pi n L) / (pi n L) at spatial frequency n [cycle/m]
(:func:`envelope_factor`), applied per road type in closed form: a sine by
wavelength is scaled by H, a half-sine bump series is averaged through its
antiderivative (:func:`hps_gym.roads.tire_road_eval`), and an ISO 8608 profile
(a finite Fourier series) is filtered by H in the frequency domain. A sine
given only by frequency is a rig input q(t) (the plate moves under the whole
footprint): it has no wavelength and is not enveloped.
"""

from __future__ import annotations

import math

import numpy as np


def envelope_factor(spatial_frequency, contact_length: float):
    """Transfer H(n) = sin(pi n L) / (pi n L) of the contact-patch average [-].

    Args:
        spatial_frequency: n [cycle/m] (scalar or array).
        contact_length: L [m]; 0 gives 1 (point contact).
    """
    return np.sinc(np.asarray(spatial_frequency, dtype=float) * float(contact_length))


def check_contact_length(contact_length: float) -> float:
    """``contact_length`` [m] as a float, finite and >= 0.

    Raises:
        ValueError: otherwise (the message names the value).
    """
    value = float(contact_length)
    if not math.isfinite(value) or value < 0.0:
        raise ValueError(f"contact_length={contact_length!r} must be finite and >= 0")
    return value
