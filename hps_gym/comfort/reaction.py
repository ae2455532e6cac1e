"""The comfort scale of ISO 2631-1:1997 Annex C.2.3: likely reactions to a weighted level."""

from __future__ import annotations

from hps_gym.validate import real

#: ISO 2631-1 Annex C.2.3 comfort scale: (lower edge [m/s^2], reaction).
COMFORT_REACTIONS: tuple[tuple[float, str], ...] = (
    (0.0, "not uncomfortable"),
    (0.315, "a little uncomfortable"),
    (0.5, "fairly uncomfortable"),
    (0.8, "uncomfortable"),
    (1.25, "very uncomfortable"),
    (2.0, "extremely uncomfortable"),
)


def comfort_reaction(a_w_rms: float) -> str:
    """Likely reaction to a weighted r.m.s. level (ISO 2631-1 Annex C.2.3).

    The standard's bands overlap (0.315-0.63, 0.5-1, 0.8-1.6, 1.25-2.5, > 2
    m/s^2). Rule used: the reaction is that of the band with the largest lower
    edge not above the value, i.e. inside an overlap the more severe reaction
    is reported. Edges (m/s^2): < 0.315 "not uncomfortable"; [0.315, 0.5)
    "a little uncomfortable"; [0.5, 0.8) "fairly uncomfortable"; [0.8, 1.25)
    "uncomfortable"; [1.25, 2.0) "very uncomfortable"; >= 2.0 "extremely
    uncomfortable".

    Args:
        a_w_rms: Weighted r.m.s. acceleration [m/s^2], finite and >= 0
            (ISO uses the total value of the axes combined).

    Returns:
        The reaction text from :data:`COMFORT_REACTIONS`.
    """
    value = real("a_w_rms", a_w_rms)
    if value < 0.0:
        raise ValueError(f"a_w_rms must be >= 0; got {a_w_rms!r}")
    reaction = COMFORT_REACTIONS[0][1]
    for edge, label in COMFORT_REACTIONS:
        if value >= edge:
            reaction = label
    return reaction
