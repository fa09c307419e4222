"""The EKF's configuration for one dataset: the config's tuning plus the dataset's calibration.

Shared by ``python -m estimator.run`` and the scenario runner, so that both run the same filter on the same
folder. From the dataset (:mod:`measurements.euroc.calibration`), as a user of a real rig would:

- ``vo.T_bc``: the (rectified) left camera in body, ``cam0/sensor.yaml`` ``T_BS``;
- ``gps.t_bg_m``: the antenna lever arm, ``gps0/sensor.yaml``;
- the IMU noise: ``imu0/sensor.yaml``'s Kalibr densities and random walks times the config's
  ``imu.in_flight_inflation`` factors (a density stated in the config's ``imu`` block is used as stated);
- no ``gps0``: ``gps.enabled`` false and the nav frame at the first pose; no ``baro0``: ``baro.enabled`` false;
  no ``cam0``: ``vo.enabled`` false;
- ``init.heading_deg``: the true heading at take-off where the ground truth is geodetically referenced (our
  exports; the paper aligns the heading with NED), unless the config states it.

A calibration stated in the config that disagrees with the dataset's is an error, never a silent choice; so is
one that the filter needs and neither the dataset nor the config gives (``EkfConfig.require_calibration``).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from estimator.config import EkfConfig, load_ekf_config
from measurements import so3
from measurements.config import ConfigError, merge
from measurements.euroc.calibration import KALIBR_KEYS, DatasetCalibration
from measurements.euroc.dataset import Dataset

_TOL = 1e-6  # agreement of a stated calibration with the dataset's (m, and rotation-matrix entries)


def configure(
    data: Mapping[str, Any] | None, ds: Dataset, calib: DatasetCalibration, path: str = "estimator"
) -> EkfConfig:
    """``EkfConfig`` from the config mapping ``data`` (parsed YAML, the ``estimator:`` block) and the dataset."""
    data = merge({}, dict(data or {}))
    imu, gps, vo, init = (dict(data.get(k) or {}) for k in ("imu", "gps", "vo", "init"))
    base = load_ekf_config(data, path)  # validates the config as stated, and gives the inflation factors
    if calib.stereo is not None:
        vo["T_bc"] = _agree(vo, "T_bc", calib.stereo.T_bc, f"{path}.vo.T_bc", "cam0/sensor.yaml T_BS")
    elif vo.get("enabled") is True:
        raise ConfigError(f"{path}.vo.enabled: true, but the dataset has no cam0/sensor.yaml")
    else:
        vo["enabled"] = False
    if calib.t_bg_m is not None:
        gps["t_bg_m"] = _agree(gps, "t_bg_m", calib.t_bg_m, f"{path}.gps.t_bg_m", "gps0/sensor.yaml t_bg_m")
    if calib.imu_noise is not None:
        factors = base.imu.in_flight_inflation
        for key in KALIBR_KEYS:
            imu.setdefault(key, getattr(calib.imu_noise, key) * getattr(factors, key))
    if not calib.has_gps:
        if gps.get("enabled") is True:
            raise ConfigError(f"{path}.gps.enabled: true, but the dataset has no gps0/data.csv")
        gps["enabled"] = False
        init.setdefault("nav_origin", "first_pose")
    if not calib.has_baro:
        if (data.get("baro") or {}).get("enabled") is True:
            raise ConfigError(f"{path}.baro.enabled: true, but the dataset has no baro0/data.csv")
        data["baro"] = {**(data.get("baro") or {}), "enabled": False}
    heading = true_heading_deg(ds)
    if heading is not None:
        init.setdefault("heading_deg", heading)
    data.update(imu=imu, gps=gps, vo=vo, init=init)
    cfg = load_ekf_config(data, path)
    cfg.require_calibration(path)
    return cfg


def true_heading_deg(ds: Dataset) -> float | None:
    """Yaw (NED, deg) of the first ground-truth pose where the truth is in a geodetically referenced ENU
    world (its sensor.yaml states ``origin``, as our exports do); else None."""
    gt = ds.ground_truth
    if gt is None or "origin" not in ds.sensor_yaml.get("state_groundtruth_estimate0", {}):
        return None
    R_nb0 = so3.R_NED_ENU @ gt.R_wb[0]
    return float(np.rad2deg(so3.euler_zyx_from_R(R_nb0)[2]))


def _agree(block: dict, key: str, value: np.ndarray, where: str, source: str) -> list:
    """The dataset's ``value`` as a plain list; a differing value stated in ``block`` is a ConfigError."""
    if key in block:
        try:
            stated = np.asarray(block[key], dtype=float)
        except (TypeError, ValueError):
            stated = None
        if stated is None or stated.shape != value.shape or not np.allclose(stated, value, atol=_TOL):
            raise ConfigError(
                f"{where}: {block[key]!r} disagrees with the dataset's {source} {np.round(value, 6).tolist()}; "
                "remove the key to take the dataset's calibration"
            )
    return value.tolist()
