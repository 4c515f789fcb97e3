"""The G-sensor fall detector (seed §2.4: "the message from the G-Sensor indicating which side
the robot had fallen onto"): the gravity direction in the trunk frame, filtered, with hysteresis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from quadgait_env.errors import QuadGaitError, check_in_range
from quadgait_env.gait.motion.graph import FallSide

__all__ = ["FallDetector", "FallDetectorConfig"]

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class FallDetectorConfig:
    """Settings of the G-sensor fall detector.

    The accelerometer's specific force is low-pass filtered (time constant ``filter_tau_s``)
    and its direction compared with the trunk's z axis: upright it reads +g along z. A fall is
    declared once the tilt stays above ``fall_tilt_deg`` for ``fall_hold_s``; it is over once
    the tilt stays below ``upright_tilt_deg`` for ``upright_hold_s`` (hysteresis: the kick's
    and the hard step's short tilts and shocks never add up to a fall).

    Attributes:
        filter_tau_s: accelerometer low-pass time constant, s.
        fall_tilt_deg: tilt that starts a fall, degrees.
        fall_hold_s: how long the tilt must stay above it, s.
        upright_tilt_deg: tilt under which the robot counts as upright again, degrees.
        upright_hold_s: how long it must stay under it, s.
        min_specific_force: readings weaker than this (m/s², free fall or a sensor fault) do
            not update the filter.
        rest_rate_radps: the up direction turning slower than this counts as at rest.
    """

    filter_tau_s: float = 0.04
    fall_tilt_deg: float = 50.0
    fall_hold_s: float = 0.06
    upright_tilt_deg: float = 25.0
    upright_hold_s: float = 0.2
    min_specific_force: float = 2.0
    rest_rate_radps: float = 0.3

    def __post_init__(self) -> None:
        check_in_range("filter_tau_s", self.filter_tau_s, 0.0, 5.0)
        check_in_range("rest_rate_radps", self.rest_rate_radps, 0.0, 100.0)
        check_in_range("fall_tilt_deg", self.fall_tilt_deg, 1.0, 179.0)
        check_in_range("fall_hold_s", self.fall_hold_s, 0.0, 5.0)
        check_in_range("upright_tilt_deg", self.upright_tilt_deg, 0.0, self.fall_tilt_deg)
        check_in_range("upright_hold_s", self.upright_hold_s, 0.0, 5.0)
        check_in_range("min_specific_force", self.min_specific_force, 0.0, 50.0)


class FallDetector:
    """Falls from the G-sensor: the gravity direction in the trunk frame, with hysteresis.

    Args:
        config: thresholds and filter.
    """

    def __init__(self, config: FallDetectorConfig | None = None) -> None:
        self.config = config or FallDetectorConfig()
        self.reset()

    def reset(self) -> None:
        """Upright, at rest."""
        self._up = np.array([0.0, 0.0, 1.0])
        self._still = 0.0
        self._over = 0.0
        self._under = 0.0
        #: True while a fall is declared.
        self.fallen = False
        #: The side the robot lies on (while fallen), else None.
        self.side: FallSide | None = None

    @property
    def up_b(self) -> FloatArray:
        """(3,) the filtered up direction in the trunk frame (unit)."""
        return self._up.copy()

    @property
    def still_s(self) -> float:
        """How long the filtered up direction has hardly moved (the robot at rest), s."""
        return self._still

    @property
    def tilt_deg(self) -> float:
        """Angle between the trunk's z axis and up, degrees (0 upright, 180 on its back)."""
        return math.degrees(math.acos(max(-1.0, min(1.0, float(self._up[2])))))

    def classify(self) -> FallSide:
        """The side the filtered up direction says the robot lies on."""
        ux, uy, uz = (float(v) for v in self._up)
        # Up along -x: nose down (front); +x: sitting on the tail, or -z: on the back (back);
        # up along -y: the left side is down (left); +y: right.
        scores = {
            FallSide.FRONT: -ux,
            FallSide.BACK: max(ux, -uz),
            FallSide.LEFT: -uy,
            FallSide.RIGHT: uy,
        }
        return max(scores, key=lambda k: scores[k])

    def update(
        self, accelerometer: npt.ArrayLike, dt: float, allowed_tilt_deg: float = 0.0
    ) -> bool:
        """Feeds one reading (trunk frame, m/s²); returns `fallen`.

        ``allowed_tilt_deg``: a tilt the current motion makes on purpose; a fall then needs the
        larger of it and ``fall_tilt_deg``.
        """
        cfg = self.config
        a = np.asarray(accelerometer, dtype=np.float64).reshape(-1)
        if a.shape != (3,) or not np.isfinite(a).all():
            raise QuadGaitError(f"accelerometer must be 3 finite numbers, got {a.tolist()}")
        norm = float(np.linalg.norm(a))
        if norm >= cfg.min_specific_force:
            alpha = 1.0 if cfg.filter_tau_s == 0.0 else 1.0 - math.exp(-dt / cfg.filter_tau_s)
            up = self._up + alpha * (a / norm - self._up)
            up /= max(float(np.linalg.norm(up)), 1e-12)
            rate = float(np.linalg.norm(up - self._up)) / dt
            self._still = self._still + dt if rate < cfg.rest_rate_radps else 0.0
            self._up = up
        tilt = self.tilt_deg
        threshold = max(cfg.fall_tilt_deg, allowed_tilt_deg)
        if not self.fallen:
            self._over = self._over + dt if tilt > threshold else 0.0
            if self._over >= cfg.fall_hold_s - 1e-12:
                self.fallen = True
                self._under = 0.0
        else:
            self._under = self._under + dt if tilt < cfg.upright_tilt_deg else 0.0
            if self._under >= cfg.upright_hold_s - 1e-12:
                self.fallen = False
                self._over = 0.0
        self.side = self.classify() if self.fallen else None
        return self.fallen
