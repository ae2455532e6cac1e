"""The road base class: a road packs itself and is evaluated by the road kernels.

A :class:`Road` gives its packed form (:meth:`Road.encode`, the layout of
:mod:`hps_gym.roads.packed`); its height and rate at any time come from the
compiled :func:`~hps_gym.roads.road_eval` (or, for a tire with a contact length,
:func:`~hps_gym.roads.tire_road_eval`), so the Python side and the physics
kernels evaluate the same road. :class:`FlatRoad` is q = 0.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields, is_dataclass
from typing import Any

import numpy as np

from hps_gym.roads.envelope import check_contact_length
from hps_gym.roads.kernels import eval_many
from hps_gym.roads.packed import FLAT, N_ROAD_PARAMS


class Road:
    """Base class: a packed road evaluated by :func:`~hps_gym.roads.road_eval`."""

    kind: int = FLAT
    type_name: str = "flat"

    def encode(self, duration: float, contact_length: float = 0.0
               ) -> tuple[int, np.ndarray, np.ndarray | None]:
        """Packed form ``(kind, rp (8,), profile (M, C) or None)`` for the kernel.

        Args:
            duration: Time span the profile must cover [s].
            contact_length: Tire contact length L [m] the tire averages the road
                over (:func:`~hps_gym.roads.tire_road_eval`); 0 = point contact.
        """
        return self.kind, np.zeros(N_ROAD_PARAMS), None

    def height_rate(self, t, contact_length: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """Height [m] and rate [m/s] at times t [s] (scalar or array).

        Args:
            t: Times [s].
            contact_length: 0 (default) gives the road itself; L > 0 [m] gives the
                enveloped road a tire of that contact length feels.
        """
        t = np.atleast_1d(np.asarray(t, dtype=float))
        duration = float(np.max(t)) if t.size else 0.0
        kind, rp, prof = self.encode(max(duration, 0.0), check_contact_length(contact_length))
        prof = np.zeros((1, 1, 2)) if prof is None else prof[None]
        q, dq = np.empty_like(t), np.empty_like(t)
        eval_many(kind, rp[None], prof, t.ravel(), q.reshape(-1), dq.reshape(-1),
                   contact_length > 0)
        return q, dq

    def height(self, t) -> np.ndarray:
        """Height q(t) [m]."""
        return self.height_rate(t)[0]

    def rate(self, t) -> np.ndarray:
        """Rate dq/dt(t) [m/s]."""
        return self.height_rate(t)[1]

    def cache_key(self) -> Any:
        """A light hashable identity: the type and the compared field values.

        It holds no profile arrays, so caches keyed by it (the env's passive
        reference) stay small. Only a frozen dataclass with field equality is
        identified by its fields; any other road is its own key.
        """
        dc = getattr(type(self), "__dataclass_params__", None)
        if is_dataclass(self) and dc is not None and dc.eq and dc.frozen:
            return (type(self),) + tuple(getattr(self, f.name) for f in fields(self) if f.compare)
        return self

    def to_dict(self) -> dict[str, Any]:
        """The plain mapping that :func:`~hps_gym.roads.as_road` turns back into this road."""
        d = {"type": self.type_name}
        d.update({k: v for k, v in asdict(self).items() if not k.startswith("_")})
        return d


@dataclass(frozen=True)
class FlatRoad(Road):
    """A flat road, q = 0."""
