"""The stochastic-cloning EKF (Sec. 4): a timeline of IMU steps with a ring buffer for delayed data.

Every IMU sample makes a step (t0, t1] holding its pre-state; measurements and clones are events at their
own measurement time inside a step. A measurement newer than the newest state waits until the IMU covers
it; an older one (but inside the ``buffer_s`` ring buffer, Sec. 4.4, Fig. 8) is inserted into its step and
all later steps are re-integrated, re-applying their events. Fusing late or in order therefore gives the
same numbers. Update records are final when their step leaves the buffer.

Input problems never stop the filter: each is rejected, recorded and counted in ``counters`` by
``<sensor>_<reason>``; update outcomes are counted the same way (``gps_ok``, ``gps_chi2``, ...).
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.stats import chi2

from estimator import alignment
from estimator.config import EkfConfig, VoFusionConfig
from estimator.imu_gap import gap_counter, gap_noise
from estimator.state import IDX, NavState
from estimator.state_helper import StateHelper, rejected
from estimator.updates import frames
from estimator.updates.baro import BaroReference, baro_height_m, update_baro
from estimator.updates.gps_control import gps_observation, gps_sigmas, update_gps
from estimator.updates.vo_pseudo_absolute import update_vo_pseudo_absolute
from estimator.updates.vo_relative import predicted_measurement, update_vo_relative
from measurements import BaroSample, GpsFix, ImuSample, RelativePose, UpdateRecord

_SYMMETRISE_EVERY = 100  # IMU steps between explicit symmetrisations of P during pure propagation
_TRIM_EVERY = 16  # IMU steps between ring-buffer trims (the buffer holds buffer_s plus at most this many)
_KIND_ORDER = {"gps": 0, "baro": 1, "vo": 2, "clone": 3}  # same-time events: absolute first, clone last
_I3 = np.eye(3)
_ORTHONORMAL_TOL = 1e-6 + 1e-5 * _I3  # np.allclose(R^T R, I, atol=1e-6)


@dataclass(slots=True)
class _Event:
    t_s: float
    key: tuple[float, int, int]  # (time, kind order, arrival sequence)
    kind: str
    data: Any
    record: UpdateRecord | None = None


@dataclass(slots=True)
class _Step:
    t0: float
    t1: float
    gyro: np.ndarray
    accel: np.ndarray
    x0: NavState
    P0: np.ndarray
    symmetrise: bool
    events: list[_Event]
    x1: NavState | None = None
    P1: np.ndarray | None = None
    helper: StateHelper | None = None  # an IMU gap's own (estimator.imu_gap); None: the filter's


def _finite(*values: Any) -> bool:
    return all(np.isfinite(np.asarray(v, dtype=float)).all() for v in values)


class Ekf:
    """Feed records with ``process_imu`` / ``process_gps`` / ``process_baro`` / ``process_relative_pose``."""

    def __init__(self, config: EkfConfig) -> None:
        config.require_calibration()
        self.config = config
        b, g = config.baro, config.gps
        rw = b.bias_random_walk_m_sqrt_s if b.bias_state else 0.0
        gps_bias = (g.bias_sigma_m, g.bias_tau_s) if g.bias_state else (0.0, math.inf)
        v = config.vo
        scale_rw = v.scale_random_walk_per_sqrt_s if v.scale_state else 0.0
        self._helper_args = (config.min_eigenvalue, rw, *gps_bias, scale_rw)  # also for the helpers of IMU gaps
        self.helper = StateHelper(config.imu, *self._helper_args)
        self._baro_bias_sigma_m = b.bias_sigma_m if b.bias_state else 0.0
        self._vo_scale_sigma = v.scale_sigma if v.scale_state else 0.0
        self._vo_scale_walk = (
            scale_rw,
            v.scale_random_walk_per_sqrt_s_per_m if v.scale_state else 0.0,
            v.scale_random_walk_from_height_m,
        )
        self._gps_bias_sigma_m = gps_bias[0]
        self.counters: dict[str, int] = {}
        self.updates: list[UpdateRecord] = []  # final records (committed when their step leaves the buffer)
        self.nav_origin: tuple[float, float, float] | None = None
        self._gates = {
            "gps": float(chi2.ppf(config.gps.gate_quantile, 4)),
            "baro": float(chi2.ppf(config.baro.gate_quantile, 1)),
            "vo": float(chi2.ppf(config.vo.gate_quantile, 6)),
        }
        # a calibration the filter does not need (require_calibration) may be unset: NaN, so that a use would show
        T_bc = np.asarray(config.vo.T_bc if config.vo.T_bc is not None else np.full((4, 4), np.nan), float)
        self._R_bc, self._t_bc = T_bc[:3, :3], T_bc[:3, 3]
        self._R_cb, self._t_cb = frames.inverse(self._R_bc, self._t_bc)
        self._t_bg = np.asarray(config.gps.t_bg_m if config.gps.t_bg_m is not None else np.full(3, np.nan), float)
        self._steps: list[_Step] = []
        self._head = 0  # index of the oldest step still in the ring buffer
        self._pending: list[_Event] = []
        self._seq = 0
        self._last_t: dict[str, float] = {}
        self._align: list[tuple[float, np.ndarray, np.ndarray]] = []
        self._init_fix: GpsFix | None = None
        self._x: NavState | None = None
        self._P: np.ndarray | None = None
        self._baro_ref: BaroReference | None = None
        self._baro_align: list[float] = []
        self._n_steps = 0
        self._max_dt = config.imu.max_dt_s
        self._imu_jump_t: float | None = None

    # ---- public state -------------------------------------------------------------------------------

    @property
    def initialized(self) -> bool:
        return self._x is not None

    @property
    def state(self) -> NavState:
        """The newest state (raises before initialisation)."""
        if self._x is None:
            raise RuntimeError("EKF not initialised yet: it needs alignment_s of IMU at rest and a GPS fix")
        return self._x

    @property
    def covariance(self) -> np.ndarray:
        """The newest error-state covariance (IDX.dim square: Eq. 26 plus the optional baro-bias and GPS slots)."""
        if self._P is None:
            raise RuntimeError("EKF not initialised yet")
        return self._P

    def count(self, key: str, n: int = 1) -> None:
        self.counters[key] = self.counters.get(key, 0) + n

    # ---- inputs -------------------------------------------------------------------------------------

    def process(self, rec: ImuSample | GpsFix | BaroSample | RelativePose) -> None:
        """Dispatch one record by type (stereo frames go through the pipeline's odometry instead)."""
        if isinstance(rec, ImuSample):
            self.process_imu(rec)
        elif isinstance(rec, GpsFix):
            self.process_gps(rec)
        elif isinstance(rec, BaroSample):
            self.process_baro(rec)
        elif isinstance(rec, RelativePose):
            self.process_relative_pose(rec)
        else:
            self.count("unknown_record")

    def process_imu(self, s: ImuSample) -> None:
        """Propagate to ``s.t_s`` with the sample (Eq. 18, 29); fuse pending events that it covers."""
        gyro = np.asarray(s.gyro_b_rad_s, dtype=float)
        accel = np.asarray(s.accel_b_m_s2, dtype=float)
        # a NaN/inf anywhere makes the dot product non-finite (one cheap check on the hot path)
        if gyro.shape != (3,) or accel.shape != (3,) or not (math.isfinite(s.t_s) and math.isfinite(gyro.dot(accel))):
            self.count("imu_nan")
            return
        last = self._last_t.get("imu")
        if last is not None and s.t_s - last > self.config.imu.max_gap_s and not self._jump_confirms(s.t_s):
            self.count("imu_time_jump")
            return
        if not self._in_order("imu", s.t_s):
            return
        if self._x is None:
            self._align.append((s.t_s, gyro, accel))
            self._try_initialise()
            return
        dt = s.t_s - self._x.t_s
        gap_helper = None
        if dt > self.config.imu.max_dt_s:  # bridged in sub-steps with this sample held, covariance grown
            self.count(gap_counter(self.config.imu, dt))
            gap_helper = StateHelper(gap_noise(self.config.imu, dt), *self._helper_args)
        self._n_steps += 1
        events: list[_Event] = []
        if self._pending and self._pending[0].t_s <= s.t_s:
            n_due = bisect.bisect_right(self._pending, s.t_s, key=lambda e: e.t_s)
            events, self._pending = self._pending[:n_due], self._pending[n_due:]
        symmetrise = self._n_steps % _SYMMETRISE_EVERY == 0
        step = _Step(self._x.t_s, s.t_s, gyro, accel, self._x, self._P, symmetrise, events, helper=gap_helper)
        self._execute(step)
        self._steps.append(step)
        self._x, self._P = step.x1, step.P1
        if self._n_steps % _TRIM_EVERY == 0:
            self._trim()

    def process_gps(self, fix: GpsFix) -> None:
        """Queue a GPS update (Eq. 39-40) at ``fix.t_s``; the first fix sets the nav origin."""
        if not _finite(fix.t_s, fix.lat_deg, fix.lon_deg, fix.height_m, fix.v_ned_m_s, fix.h_acc_m, fix.speed_acc_m_s):
            self._reject("gps", fix.t_s, "nan")
            return
        if np.shape(fix.v_ned_m_s) != (3,) or fix.h_acc_m <= 0 or fix.speed_acc_m_s <= 0 or abs(fix.lat_deg) > 90:
            self._reject("gps", fix.t_s, "invalid")
            return
        if not self._in_order("gps", fix.t_s):
            return
        if self.config.init.nav_origin == "first_pose":  # the nav frame is not geodetic: nothing to fuse into
            self.count("gps_disabled")
            return
        if self.nav_origin is None:
            self.nav_origin = (float(fix.lat_deg), float(fix.lon_deg), float(fix.height_m))
        if self._x is None:
            self._init_fix = self._init_fix or fix
            self._try_initialise()
            return
        if not self.config.gps.enabled:
            self.count("gps_disabled")
            return
        sigmas = gps_sigmas(fix, self.config.gps)
        if sigmas is None:
            self._reject("gps", fix.t_s, "health")
            return
        self._add_event("gps", fix.t_s, gps_observation(fix, self.nav_origin, sigmas, self.config.gps))

    def process_baro(self, b: BaroSample) -> None:
        """Queue a barometer update (Eq. 41-42).

        The reference is the mean height of the readings during the at-rest alignment (the first reading
        after initialisation if there were none), matched to the initial -p_d.
        """
        if not _finite(b.t_s, b.pressure_pa, b.temperature_k):
            self._reject("baro", b.t_s, "nan")
            return
        if b.pressure_pa <= 0:
            self._reject("baro", b.t_s, "invalid")
            return
        if not self._in_order("baro", b.t_s):
            return
        height = baro_height_m(b.pressure_pa)
        if self._x is None:
            self._baro_align.append(height)  # at rest: averaged into the reference at initialisation
            return
        if not self.config.baro.enabled:
            self.count("baro_disabled")
            return
        if self._baro_ref is None:
            self._baro_ref = BaroReference(height, self._x.height_m)
        self._add_event("baro", b.t_s, height)

    def process_relative_pose(self, rp: RelativePose) -> None:
        """Queue a VO update through the clone (Eq. 31-38) at ``rp.t_to_s``, followed by a re-clone there."""
        R, p, cov = (np.asarray(a, dtype=float) for a in (rp.R_c0c1, rp.p_c0c1_m, rp.cov))
        reason = _relative_pose_problem(rp.t_from_s, rp.t_to_s, R, p, cov)
        if reason is not None:
            self._reject("vo", rp.t_to_s, reason)
            self.clone_at(rp.t_to_s)
            return
        if not self._in_order("vo", rp.t_to_s):
            return
        if self._x is None:
            self.count("vo_before_init")
            return
        if not self.config.vo.enabled:
            self.count("vo_disabled")
            self._add_event("clone", rp.t_to_s, None)
            return
        R_b, p_b, cov_b = frames.conjugate(self._R_bc, self._t_bc, R, p, cov)  # Eq. 36
        x = self._x  # the newest state: a frame apart from the relative pose's end
        floor_cov = rotation_floor_cov(self.config.vo, x.R_nb, x.height_m)
        if floor_cov is not None:
            cov_b[3:, 3:] += floor_cov
        cov_b = scaled_translation_cov(cov_b, self.config.vo.translation_cov_scale)
        self._add_event("vo", rp.t_to_s, (R_b, p_b, cov_b, rp.t_from_s))

    def clone_at(self, t_s: float) -> None:
        """Re-set the clone at a frame time that brought no VO measurement."""
        if not _finite(t_s) or self._x is None:
            self.count("clone_before_init" if self._x is None else "clone_nan")
            return
        self._add_event("clone", t_s, None)

    def predict_relative_pose(self, t_from_s: float, t_to_s: float) -> RelativePose | None:
        """IMU-integral prior for the VO: camera pose at t_to in the camera at t_from (the clone), with
        covariance H P H^T (Eq. 34), in the VO's own scale where the VO-scale state is on, and the height above
        the nav origin at t_to (``VoConfig.long_range_min_height_m``); None if the clone is not at ``t_from_s``
        or the time is unknown."""
        xp = self.state_at(t_to_s)
        if xp is None:
            return None
        x, P = xp
        if abs(x.t_clone_s - t_from_s) > self.config.vo.clone_time_tol_s:
            return None
        dR, p_b, H = predicted_measurement(x)
        R_c, p_c, cov_c = frames.conjugate(self._R_cb, self._t_cb, dR, p_b, H.dot(P).dot(H.T))
        return RelativePose(t_from_s, t_to_s, R_c, p_c, cov_c, mode="imu_prior", height_m=x.height_m)

    def state_at(self, t_s: float) -> tuple[NavState, np.ndarray] | None:
        """(x, P) at ``t_s``: re-integrated inside the buffer, extrapolated with the last sample beyond it."""
        if self._x is None:
            return None
        if t_s >= self._x.t_s:
            if not self._steps:
                return self._x, self._P
            last = self._steps[-1]
            return self._span(self._x, self._P, last.gyro, last.accel, self._x.t_s, t_s)
        i = self._step_index(t_s)
        if i is None:
            return None
        return self._execute(self._steps[i], t_stop=t_s)

    def flush(self) -> None:
        """Commit every record still in the buffer; count events that the IMU never reached."""
        for step in self._steps[self._head :]:
            self._commit(step)
        self._steps, self._head = [], 0
        for ev in self._pending:
            if ev.kind == "clone":
                self.count("clone_unprocessed")
            else:
                self._reject(ev.kind, ev.t_s, "unprocessed")
        self._pending = []

    # ---- internals ----------------------------------------------------------------------------------

    def _try_initialise(self) -> None:
        """Initialise at rest once alignment_s of IMU and a GPS fix are there (Sec. 5.2); with
        ``init.nav_origin: first_pose`` the IMU alone (the nav origin is then the IMU's first pose)."""
        from_pose = self.config.init.nav_origin == "first_pose"
        if (self._init_fix is None and not from_pose) or not self._align:
            return
        t_first, t_last = self._align[0][0], self._align[-1][0]
        if t_last - t_first < self.config.init.alignment_s:
            return
        window = [a for a in self._align if a[0] - t_first <= self.config.init.alignment_s]
        gyro = np.mean([a[1] for a in window], axis=0)
        accel = np.mean([a[2] for a in window], axis=0)
        self._x, self._P = alignment.initial_state(
            t_last,
            gyro,
            accel,
            np.zeros(3) if from_pose else self._t_bg,
            0.0 if from_pose else self._init_fix.h_acc_m,
            self.config.init,
            self._baro_bias_sigma_m,
            self._gps_bias_sigma_m,
            self._vo_scale_sigma,
        )
        self._align = []
        if self._baro_align:
            self._baro_ref = BaroReference(float(np.mean(self._baro_align)), self._x.height_m)

    def _jump_confirms(self, t_s: float) -> bool:
        """True if the previous sample jumped too and this one follows it: a real IMU dropout."""
        prev, self._imu_jump_t = self._imu_jump_t, t_s
        return prev is not None and prev < t_s <= prev + self.config.imu.max_gap_s

    def _in_order(self, sensor: str, t_s: float) -> bool:
        """Per-sensor time order; also refuses a measurement ahead of the IMU by more than ``max_future_s``."""
        if self._x is not None and sensor != "imu" and t_s > self._x.t_s + self.config.max_future_s:
            self._reject(sensor, t_s, "future")
            return False
        last = self._last_t.get(sensor)
        if last is not None and t_s <= last:
            self._reject(sensor, t_s, "duplicate" if t_s == last else "out_of_order")
            return False
        self._last_t[sensor] = t_s
        return True

    def _reject(self, sensor: str, t_s: float, reason: str) -> None:
        self.count(f"{sensor}_{reason}")
        if sensor != "imu":
            self.updates.append(rejected(sensor, float(t_s), reason))

    def _add_event(self, kind: str, t_s: float, data: Any) -> None:
        self._seq += 1
        ev = _Event(t_s, (t_s, _KIND_ORDER[kind], self._seq), kind, data)
        if t_s > self._x.t_s:
            bisect.insort(self._pending, ev, key=lambda e: e.key)
            return
        i = self._step_index(t_s)
        if i is None:
            self._reject(kind, t_s, "too_old")
            return
        step = self._steps[i]
        if i == len(self._steps) - 1 and t_s == step.t1 and (not step.events or step.events[-1].key < ev.key):
            # At the newest state's time, after every other event: applying it to x1 is the same as re-executing.
            step.events.append(ev)
            step.x1, step.P1, ev.record = self._apply(ev, step.x1, step.P1)
            self._x, self._P = step.x1, step.P1
            return
        bisect.insort(step.events, ev, key=lambda e: e.key)
        self._replay(i)

    def _step_index(self, t_s: float) -> int | None:
        """Index of the buffered step with t0 < t_s <= t1, or None if older than the buffer."""
        steps = self._steps
        if len(steps) == self._head or t_s <= steps[self._head].t0:
            return None
        return bisect.bisect_left(steps, t_s, lo=self._head, key=lambda s: s.t1)

    def _replay(self, i: int) -> None:
        """Re-execute step i and re-integrate every later step (Fig. 8)."""
        steps = self._steps
        self._execute(steps[i])
        for j in range(i + 1, len(steps)):
            steps[j].x0, steps[j].P0 = steps[j - 1].x1, steps[j - 1].P1
            self._execute(steps[j])
        self.count("reintegrated_steps", len(steps) - i)
        self._x, self._P = steps[-1].x1, steps[-1].P1

    def _execute(self, step: _Step, t_stop: float | None = None) -> tuple[NavState, np.ndarray]:
        """Propagate through the step, applying its events at their times; store x1, P1 unless ``t_stop``."""
        x, P, t = step.x0, step.P0, step.t0
        if step.symmetrise:
            P = 0.5 * (P + P.T)
        if not step.events and t_stop is None and step.t1 - t <= self._max_dt:  # the common case
            step.x1, step.P1 = self.helper.propagate(x, P, step.gyro, step.accel, step.t1 - t, step.t1)
            return step.x1, step.P1
        helper = step.helper
        for ev in step.events:
            if t_stop is not None and ev.t_s > t_stop:
                break
            x, P = self._span(x, P, step.gyro, step.accel, t, ev.t_s, helper)
            t = ev.t_s
            x, P, rec = self._apply(ev, x, P)
            if t_stop is None:
                ev.record = rec
        end = step.t1 if t_stop is None else t_stop
        x, P = self._span(x, P, step.gyro, step.accel, t, end, helper)
        if t_stop is None:
            step.x1, step.P1 = x, P
        return x, P

    def _span(
        self,
        x: NavState,
        P: np.ndarray,
        gyro: np.ndarray,
        accel: np.ndarray,
        t0: float,
        t1: float,
        helper: StateHelper | None = None,
    ) -> tuple[NavState, np.ndarray]:
        """Propagate from t0 to t1 with one held sample, in sub-steps of at most ``imu.max_dt_s``, by ``helper``
        (an IMU gap's; default the filter's).

        Spans under 1 ns (a measurement time that differs from an IMU time by rounding) are not integrated.
        """
        dt = t1 - t0
        if dt < 1e-9:
            return (x if dt <= 0.0 else x._replace(t_s=t1)), P
        n = max(1, math.ceil(dt / self.config.imu.max_dt_s - 1e-9))
        helper = helper or self.helper
        for i in range(1, n + 1):
            x, P = helper.propagate(x, P, gyro, accel, dt / n, t1 if i == n else t0 + i * dt / n)
        return x, P

    def _apply(self, ev: _Event, x: NavState, P: np.ndarray) -> tuple[NavState, np.ndarray, UpdateRecord | None]:
        cfg, helper = self.config, self.helper
        if ev.kind == "gps":
            return update_gps(helper, x, P, ev.data, cfg.gps, self._gates["gps"])
        if ev.kind == "baro":
            return update_baro(helper, x, P, ev.data, self._baro_ref, cfg.baro.sigma_m, ev.t_s, self._gates["baro"])
        if ev.kind == "clone":
            return (*helper.clone(x, P), None)
        R_b, p_b, cov_b, t_from = ev.data
        if abs(x.t_clone_s - t_from) > cfg.vo.clone_time_tol_s:
            rec = rejected("vo", ev.t_s, "clone_mismatch", 6, self._gates["vo"])
            x = x._replace(T_vo=None)  # a missing link: the pseudo-absolute chain re-anchors at the next clone
        else:
            P = self._vo_scale_walk_with_height(x, P, ev.t_s)
            pseudo = cfg.vo.vo_mode == "pseudo_absolute" and ev.t_s <= cfg.vo.pseudo_absolute_until_s
            update = update_vo_pseudo_absolute if pseudo else update_vo_relative
            x, P, rec = update(helper, x, P, R_b, p_b, cov_b, ev.t_s, self._gates["vo"])
        return (*helper.clone(x, P), rec)

    def _vo_scale_walk_with_height(self, x: NavState, P: np.ndarray, t_s: float) -> np.ndarray:
        """P with the VO-scale walk's height-dependent part added since the clone (``scale_walk_extra_var``, the
        height counted from ``scale_random_walk_from_height_m``)."""
        q0, q1, h0 = self._vo_scale_walk
        if q1 == 0.0:
            return P
        P = P.copy()
        P[IDX.s_vo, IDX.s_vo] += scale_walk_extra_var(q0, q1, x.height_m - h0, t_s - x.t_clone_s)
        return P

    def _trim(self) -> None:
        """Drop (and commit) the steps that fell out of the ring buffer."""
        steps, t_new = self._steps, self._x.t_s
        while self._head < len(steps) and t_new - steps[self._head].t1 > self.config.buffer_s:
            self._commit(steps[self._head])
            steps[self._head] = None  # type: ignore[call-overload]  # release memory; never read again
            self._head += 1
        if self._head > 4096:
            del steps[: self._head]
            self._head = 0

    def _commit(self, step: _Step) -> None:
        for ev in step.events:
            if ev.record is not None:
                self.updates.append(ev.record)
                self.count(f"{ev.record.sensor}_{ev.record.reason}")


def growing_with_height(at_origin: float, per_m: float, height_m: float) -> float:
    """``at_origin + per_m h``, h the height above the nav origin clamped at 0: the VO-scale walk's and the VO
    rotation floor's model (a stereo map's errors grow with the depth of the scene)."""
    return at_origin + per_m * max(0.0, height_m)


def rotation_floor_cov(cfg: VoFusionConfig, R_nb: np.ndarray, height_m: float) -> np.ndarray | None:
    """(3, 3) covariance in body axes added to a relative pose's rotation (``VoFusionConfig``'s rotation floor), None
    where the floor is 0: sigma = f0 + f1 h at ``height_m`` above the nav origin (``growing_with_height``), times
    I ("all") or u u^T with u = R_nb^T e_z, the nav vertical in body axes ("heading")."""
    sigma = growing_with_height(cfg.rotation_sigma_floor_rad, cfg.rotation_sigma_floor_rad_per_m, height_m)
    if sigma <= 0.0:
        return None
    return sigma * sigma * (np.eye(3) if cfg.rotation_sigma_floor_axes == "all" else np.outer(R_nb[2], R_nb[2]))


def scaled_translation_cov(cov_b: np.ndarray, k: float) -> np.ndarray:
    """D cov_b D with D = diag(sqrt(k) I3, I3): a (translation, rotation) covariance whose translation block is k
    times ``cov_b``'s and whose cross terms are sqrt(k) times (``VoFusionConfig.translation_cov_scale``); ``cov_b``
    itself where k is 1."""
    if k == 1.0:
        return cov_b
    d = np.concatenate([np.full(3, np.sqrt(k)), np.ones(3)])
    return cov_b * np.outer(d, d)


def scale_walk_extra_var(q0: float, q1: float, height_m: float, dt_s: float) -> float:
    """The VO-scale variance to add over ``dt_s`` at ``height_m`` above the nav origin (clamped at 0) beyond the
    propagation's q0^2 dt: the rest of (q0 + q1 h)^2 dt. Lumped at the VO update, the only measurement of s: s
    enters neither the dynamics nor the other updates, so where its variance grows in between changes nothing."""
    q = growing_with_height(q0, q1, height_m)
    return (q * q - q0 * q0) * max(0.0, dt_s)


def _relative_pose_problem(t_from: float, t_to: float, R: np.ndarray, p: np.ndarray, cov: np.ndarray) -> str | None:
    """Why a relative-pose record is unusable, or None.

    The tests are those of ``np.allclose`` (|a - b| <= atol + rtol |b|, rtol 1e-5), written out because this
    runs at the VO rate: rotation orthonormal to 1e-6 with det > 0, covariance symmetric and positive definite.
    """
    if R.shape != (3, 3) or p.shape != (3,) or cov.shape != (6, 6):
        return "nan"
    if not (math.isfinite(t_from) and math.isfinite(t_to) and np.isfinite(R).all() and np.isfinite(p).all()):
        return "nan"
    if not np.isfinite(cov).all():
        return "nan"
    if not t_from < t_to:
        return "bad_interval"
    (r0, r1, r2), (r3, r4, r5), (r6, r7, r8) = R.tolist()
    det = r0 * (r4 * r8 - r5 * r7) - r1 * (r3 * r8 - r5 * r6) + r2 * (r3 * r7 - r4 * r6)
    if not ((np.abs(R.T.dot(R) - _I3) <= _ORTHONORMAL_TOL).all() and det > 0):
        return "bad_rotation"
    abs_cov = np.abs(cov)
    if not (np.abs(cov - cov.T) <= (1e-12 + 1e-9 * abs_cov.max()) + 1e-5 * abs_cov.T).all():
        return "bad_cov"
    try:
        np.linalg.cholesky(cov)  # succeeds exactly when the smallest eigenvalue is positive
    except np.linalg.LinAlgError:
        return "bad_cov"
    return None
