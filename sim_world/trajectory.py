"""Reference trajectory from a mission: smooth (C-infinity) position, heading and their derivatives.

Planning has two steps. (1) A kinematic "unicycle" integrates each segment at the sample rate: speed
changes at the mission's ``accel_m_s2``, heading changes through path curvature (arcs, turns) and the
height above ground moves toward each segment's target at a limited climb rate. This path is C1.
(2) Gaussian smoothing (sigma ``smoothing_s`` horizontally, ``vertical_smoothing_s`` for height) with
analytic derivative kernels gives p, v, a, jerk (and yaw, yaw rate) that are smooth to any order, so jerk
is continuous. Height follows the terrain: the smoothed reference rides on the running maximum of the
ground under the path and is lifted where it would come closer than ``min_clearance_m``.

Frames: world ENU; yaw is the heading of body x (FLU) counter-clockwise from east.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from scipy.ndimage import maximum_filter1d
from scipy.signal import oaconvolve

from measurements.config import ConfigError
from sim_world.mission import (
    CircleSegment,
    ClimbSegment,
    FigureEightSegment,
    GotoSegment,
    HoverSegment,
    LandingSegment,
    LawnmowerSegment,
    MissionConfig,
    RestSegment,
    Segment,
    StraightSegment,
    TakeoffSegment,
)
from sim_world.terrain import Terrain
from sim_world.truth import GRAVITY_M_S2

LANDING_SINK_M = 0.05  # the landing reference ends this far below the touchdown height (keeps the feet down)
GROUND_TYPES = ("rest", "takeoff", "landing")  # segments near the ground: no clearance requirement
_TURN_IN_PLACE_RATE_RAD_S = 0.5
_EDGE_MARGIN_M = 50.0


@dataclass(frozen=True)
class Reference:
    """Reference samples at the control rate for the body origin (centre of mass), world ENU."""

    dt_s: float
    t_s: np.ndarray  # (N,)
    p_w_m: np.ndarray  # (N, 3)
    v_w_m_s: np.ndarray  # (N, 3)
    a_w_m_s2: np.ndarray  # (N, 3)
    j_w_m_s3: np.ndarray  # (N, 3)
    yaw_rad: np.ndarray  # (N,)
    yaw_rate_rad_s: np.ndarray  # (N,)
    segment_index: np.ndarray  # (N,) index into mission.segments
    motors_on: np.ndarray  # (N,) bool: False in rest segments
    in_flight: np.ndarray  # (N,) bool: outside rest/take-off/landing, where min clearance applies
    ground_m: np.ndarray  # (N,) terrain height under the reference

    def __len__(self) -> int:
        return int(self.t_s.shape[0])

    @property
    def clearance_m(self) -> np.ndarray:
        """(N,) height of the reference above the terrain under it."""
        return self.p_w_m[:, 2] - self.ground_m

    def flat_attitude(
        self, gravity_m_s2: float = GRAVITY_M_S2, drag_1_s: float = 0.0
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Differential flatness (Mellinger & Kumar 2011): R_wB (N,3,3) FLU, body rate and its rate (N,3).

        Thrust direction z_B = t/|t| with t = a + g e3 + c v (c: isotropic linear drag per mass [1/s]);
        y_B = z_B x x_c/|.| with x_c = (cos yaw, sin yaw, 0), x_B = y_B x z_B. p = -h.y_B, q = h.x_B with
        h = dz_B/dt = (t' - (z_B.t') z_B)/|t|, t' = j + c a; r from dy_B/dt . x_B = -r, exact for this yaw
        construction. The rate derivative is a central difference of the smooth body rate.
        """
        t = self.a_w_m_s2 + drag_1_s * self.v_w_m_s + np.array([0.0, 0.0, gravity_m_s2])
        t_dot = self.j_w_m_s3 + drag_1_s * self.a_w_m_s2
        t_norm = np.linalg.norm(t, axis=1, keepdims=True)
        z_b = t / t_norm
        cy, sy = np.cos(self.yaw_rad), np.sin(self.yaw_rad)
        x_c = np.stack([cy, sy, np.zeros_like(cy)], axis=1)
        y_c = np.stack([-sy, cy, np.zeros_like(cy)], axis=1)
        zx = np.cross(z_b, x_c)
        n = np.linalg.norm(zx, axis=1, keepdims=True)
        y_b = zx / n
        x_b = np.cross(y_b, z_b)
        h = (t_dot - np.sum(z_b * t_dot, axis=1, keepdims=True) * z_b) / t_norm
        p = -np.sum(h * y_b, axis=1)
        q = np.sum(h * x_b, axis=1)
        # y_B' . x_B = -r with y_B' = (z_B' x x_c + yaw' z_B x y_c)/n - (n'/n) y_B and z_B' = h.
        dy_dot_x = np.sum(np.cross(h, x_c) * x_b, axis=1)
        dy_dot_x += self.yaw_rate_rad_s * np.sum(np.cross(z_b, y_c) * x_b, axis=1)
        r = -dy_dot_x / n[:, 0]
        omega = np.stack([p, q, r], axis=1)
        R_wB = np.stack([x_b, y_b, z_b], axis=2)
        return R_wB, omega, np.gradient(omega, self.dt_s, axis=0)


def planned_duration_s(mission: MissionConfig, rate_hz: float = 50.0) -> float:
    """The flight's duration [s] from the mission alone (the planner's raw path; no terrain, no physics).

    Cheap (a coarse ``rate_hz``) and within a few samples of the flown duration: for checks at load time.
    """
    return (len(_Planner(mission, 1.0 / rate_hz).run()[4]) - 1) / rate_hz


def plan_reference(mission: MissionConfig, terrain: Terrain, rate_hz: float, rest_height_m: float) -> Reference:
    """Sample the mission's reference at ``rate_hz`` for a vehicle whose origin rests ``rest_height_m`` up."""
    dt = 1.0 / rate_hz
    raw = _Planner(mission, dt).run()
    x_raw, y_raw, yaw_raw, agl_raw, seg = raw
    sig = mission.smoothing_s / dt
    xy = [np.stack([_smooth(x_raw, sig, k, dt), _smooth(y_raw, sig, k, dt)], axis=1) for k in range(4)]
    half = terrain.config.size_m / 2.0 - _EDGE_MARGIN_M
    reach = float(np.abs(xy[0]).max())
    if reach > half:
        raise ConfigError(f"{mission.name}: path reaches {reach:.0f} m from the origin; terrain allows {half:.0f} m")
    types = np.array(mission.segment_types)
    seg_types = types[seg]
    in_flight = ~np.isin(seg_types, GROUND_TYPES)
    ground = terrain.height_m(xy[0][:, 0], xy[0][:, 1])
    sig_z = mission.vertical_smoothing_s / dt
    window = 2 * math.ceil(3.0 * sig_z) + 1
    envelope = np.where(in_flight, maximum_filter1d(ground, window, mode="nearest"), ground)
    z_raw = envelope + agl_raw + rest_height_m
    for _ in range(20):  # lift the raw height where the smoothed one comes too close to the terrain
        z = _smooth(z_raw, sig_z, 0, dt)
        deficit = np.where(in_flight, mission.min_clearance_m + rest_height_m - (z - ground), 0.0)
        if deficit.max() <= 0.0:
            break
        z_raw = z_raw + maximum_filter1d(np.clip(deficit, 0.0, None) + 0.05, window, mode="nearest")
    else:
        raise ConfigError(f"{mission.name}: could not keep {mission.min_clearance_m} m clearance above the terrain")
    z = [_smooth(z_raw, sig_z, k, dt) for k in range(4)]
    p, v, a, j = (np.column_stack([xy[k], z[k]]) for k in range(4))
    return Reference(
        dt_s=dt,
        t_s=np.arange(len(seg)) * dt,
        p_w_m=p,
        v_w_m_s=v,
        a_w_m_s2=a,
        j_w_m_s3=j,
        yaw_rad=_smooth(yaw_raw, sig, 0, dt),
        yaw_rate_rad_s=_smooth(yaw_raw, sig, 1, dt),
        segment_index=seg,
        motors_on=seg_types != "rest",
        in_flight=in_flight,
        ground_m=terrain.height_m(p[:, 0], p[:, 1]),
    )


def _smooth(x: np.ndarray, sigma_samples: float, order: int, dt: float) -> np.ndarray:
    """Gaussian-smoothed signal (order 0) or its order-th time derivative; ends padded with the end values."""
    h = _gaussian_kernel(sigma_samples, order)
    half = (h.size - 1) // 2
    return oaconvolve(np.pad(x, half, mode="edge"), h, mode="valid") / dt**order


@functools.lru_cache(maxsize=16)
def _gaussian_kernel(sigma_samples: float, order: int) -> np.ndarray:
    """Sampled Gaussian derivative kernel (orders 0-3), truncated at 6 sigma.

    Truncation and sampling leave the kernel's moments slightly off, which breaks the consistency between
    orders (d/dt of the order-k output vs the order-k+1 output) at the 1e-3 level for order 3. So each kernel
    is the combination of the analytic derivatives of order k and k-2 that meets the moment conditions
    sum h(m) (-m)^j / j! = [j == k] for j = k and k-2 exactly: it differentiates cubics exactly.
    """
    L = math.ceil(6.0 * sigma_samples)
    m = np.arange(-L, L + 1, dtype=float)
    s2 = sigma_samples**2
    g = np.exp(-0.5 * m * m / s2)
    hermite = [g, -m / s2 * g, (m * m / s2 - 1.0) / s2 * g, (3.0 * m / s2 - m**3 / s2**2) / s2 * g]
    basis = [hermite[order]] + ([hermite[order - 2]] if order >= 2 else [])
    moments = [order] + ([order - 2] if order >= 2 else [])
    A = np.array([[np.sum(b * (-m) ** j) / math.factorial(j) for b in basis] for j in moments])
    c = np.linalg.solve(A, [1.0] + [0.0] * (len(moments) - 1))
    return sum(ci * b for ci, b in zip(c, basis, strict=True))


class _Planner:
    """Unicycle integration of the segments: the C1 raw path (x, y, heading, AGL height) per sample."""

    def __init__(self, mission: MissionConfig, dt: float) -> None:
        self.m, self.dt = mission, dt
        self.x = self.y = self.yaw = self.v = self.agl = 0.0
        self.agl_target, self.climb_rate = 0.0, mission.climb_rate_m_s
        self.seg = 0
        self.rows: list[tuple[float, float, float, float, int]] = []
        self._smoothing_tail_s = 3.0 * mission.vertical_smoothing_s

    def run(self) -> tuple[np.ndarray, ...]:
        handlers = {
            RestSegment: self._rest,
            TakeoffSegment: self._takeoff,
            HoverSegment: self._hover,
            StraightSegment: self._straight,
            GotoSegment: self._goto,
            CircleSegment: self._circle,
            FigureEightSegment: self._figure_eight,
            LawnmowerSegment: self._lawnmower,
            ClimbSegment: self._climb,
            LandingSegment: self._landing,
        }
        for i, s in enumerate(self.m.segments):
            self.seg = i
            self._check(s)
            handlers[type(s)](s)
        self._record()
        cols = np.array(self.rows)
        return cols[:, 0], cols[:, 1], cols[:, 2], cols[:, 3], cols[:, 4].astype(int)

    # --- integration -----------------------------------------------------------------------------------
    def _record(self) -> None:
        self.rows.append((self.x, self.y, self.yaw, self.agl, self.seg))

    def _step(self, v_target: float, curvature_1_m: float = 0.0, yaw_rate_rad_s: float = 0.0) -> float:
        """Record the current sample, then advance one step; returns the heading change [rad]."""
        self._record()
        dt, a = self.dt, self.m.accel_m_s2
        v_new = self.v + min(max(v_target - self.v, -a * dt), a * dt)
        v_mid = 0.5 * (self.v + v_new)
        dyaw = (curvature_1_m * v_mid + yaw_rate_rad_s) * dt
        yaw_mid = self.yaw + 0.5 * dyaw
        self.x += v_mid * math.cos(yaw_mid) * dt
        self.y += v_mid * math.sin(yaw_mid) * dt
        self.yaw += dyaw
        self.v = v_new
        da = self.climb_rate * dt
        self.agl += min(max(self.agl_target - self.agl, -da), da)
        return dyaw

    def _speed(self, s: Segment) -> float:
        speed = getattr(s, "speed_m_s", None)
        return self.v if speed is None else speed

    def _set_height(self, s: Segment) -> None:
        h = getattr(s, "height_agl_m", None)
        if h is not None:
            self.agl_target, self.climb_rate = h, self.m.climb_rate_m_s

    def _check(self, s: Segment) -> None:
        where = f"{self.m.name}.segments[{self.seg}] ({s.type})"
        on_ground = self.agl_target <= 0.0
        if isinstance(s, RestSegment | TakeoffSegment) != on_ground:
            state = "on the ground" if on_ground else "flying"
            raise ConfigError(f"{where}: not allowed while {state}; rest/takeoff only on the ground, others in flight")
        h = getattr(s, "height_agl_m", None)
        if not isinstance(s, TakeoffSegment) and h is not None and h < self.m.min_clearance_m:
            raise ConfigError(f"{where}.height_agl_m: {h} is below min_clearance_m {self.m.min_clearance_m}")

    def _turn(self, angle_rad: float, v_target: float, radius_m: float) -> None:
        """Arc through ``angle_rad`` (> 0 left) of the given radius; turn on the spot when nearly stopped."""
        done, sign = 0.0, math.copysign(1.0, angle_rad)
        while done < abs(angle_rad):
            if max(self.v, v_target) < 1.0:
                done += abs(self._step(0.0, yaw_rate_rad_s=sign * _TURN_IN_PLACE_RATE_RAD_S))
            else:
                done += abs(self._step(v_target, sign / radius_m))

    def _turn_radius(self, v: float) -> float:
        return max(v, 1.0) ** 2 / (GRAVITY_M_S2 * math.tan(math.radians(self.m.turn_tilt_deg)))

    def _radius(self, s: CircleSegment | FigureEightSegment, v: float) -> float:
        if s.radius_m is not None:
            return s.radius_m
        return max(v, 1.0) ** 2 / (GRAVITY_M_S2 * math.tan(math.radians(s.tilt_deg or 0.0)))

    def _stop(self) -> None:
        while self.v > 0.0:
            self._step(0.0)

    def _hold(self, duration_s: float, v_target: float = 0.0) -> None:
        for _ in range(round(duration_s / self.dt)):
            self._step(v_target)

    def _distance(self, length_m: float, v_target: float) -> None:
        done = 0.0
        while done < length_m:
            x, y = self.x, self.y
            self._step(v_target)
            done += math.hypot(self.x - x, self.y - y)
            if self.v <= 0.0 and v_target <= 0.0:
                raise ConfigError(f"{self.m.name}.segments[{self.seg}]: speed_m_s must be > 0 to cover a distance")

    # --- segments --------------------------------------------------------------------------------------
    def _rest(self, s: RestSegment) -> None:
        self._hold(s.duration_s)

    def _takeoff(self, s: TakeoffSegment) -> None:
        self._hold(self._smoothing_tail_s)  # spin-up: the smoothed height starts rising only in this segment
        self.agl_target, self.climb_rate = s.height_agl_m, s.climb_rate_m_s
        while self.agl < s.height_agl_m:
            self._step(0.0)
        self._hold(s.hold_s)

    def _hover(self, s: HoverSegment) -> None:
        self._set_height(s)
        self._stop()
        self._hold(s.duration_s)

    def _straight(self, s: StraightSegment) -> None:
        self._set_height(s)
        v = self._speed(s)
        if s.turn_deg:
            self._turn(math.radians(s.turn_deg), v, self._turn_radius(v))
        self._hold(s.duration_s, v)

    def _goto(self, s: GotoSegment) -> None:
        """Pure pursuit with a bank-limited turn rate; speed tapers to stop at the point."""
        self._set_height(s)
        v_cruise = self._speed(s)
        a = self.m.accel_m_s2
        max_steps = round((math.hypot(s.x_m - self.x, s.y_m - self.y) / max(v_cruise, 0.5) + 120.0) / self.dt)
        for _ in range(max_steps):
            dx, dy = s.x_m - self.x, s.y_m - self.y
            dist = math.hypot(dx, dy)
            if dist < 0.05 or (dist < 0.5 and self.v < 0.05):
                self._stop()
                return
            err = math.atan2(math.sin(math.atan2(dy, dx) - self.yaw), math.cos(math.atan2(dy, dx) - self.yaw))
            v_target = min(v_cruise, math.sqrt(2.0 * a * dist) * abs(math.cos(err)))
            if self.v < 1.0 and abs(err) > 0.2:  # nearly stopped and facing away: turn on the spot
                self._step(0.0, yaw_rate_rad_s=math.copysign(_TURN_IN_PLACE_RATE_RAD_S, err))
                continue
            max_rate = GRAVITY_M_S2 * math.tan(math.radians(self.m.turn_tilt_deg)) / max(self.v, 1.0)
            self._step(v_target, yaw_rate_rad_s=min(max(2.0 * err, -max_rate), max_rate))
        raise ConfigError(f"{self.m.name}.segments[{self.seg}] (goto): did not reach ({s.x_m}, {s.y_m})")

    def _circle(self, s: CircleSegment) -> None:
        self._set_height(s)
        v = self._speed(s)
        sign = 1.0 if s.direction == "left" else -1.0
        self._turn(sign * 2.0 * math.pi * s.turns, v, self._radius(s, v))

    def _figure_eight(self, s: FigureEightSegment) -> None:
        self._set_height(s)
        v = self._speed(s)
        r = self._radius(s, v)
        for _ in range(s.repeats):
            self._turn(2.0 * math.pi, v, r)
            self._turn(-2.0 * math.pi, v, r)

    def _lawnmower(self, s: LawnmowerSegment) -> None:
        self._set_height(s)
        v = self._speed(s)
        sign = 1.0 if s.first_turn == "left" else -1.0
        for lane in range(s.lanes):
            self._distance(s.lane_length_m, v)
            if lane < s.lanes - 1:
                self._turn(sign * math.pi, v, s.spacing_m / 2.0)
                sign = -sign

    def _climb(self, s: ClimbSegment) -> None:
        self.agl_target, self.climb_rate = s.height_agl_m, s.climb_rate_m_s
        v = self._speed(s)
        while self.agl != self.agl_target:
            self._step(v)

    def _landing(self, s: LandingSegment) -> None:
        self._stop()
        self.agl_target, self.climb_rate = -LANDING_SINK_M, s.descent_rate_m_s
        while self.agl > self.agl_target:
            self._step(0.0)
        self._hold(s.settle_s + self._smoothing_tail_s)  # the smoothed height settles before the motors stop
