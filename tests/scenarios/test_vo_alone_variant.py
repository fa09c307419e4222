"""scenarios.variants: what the VO-alone variant hands its VO beside the gyro prior."""

import numpy as np
import pytest

from measurements import BaroSample, RelativePose
from measurements.atmosphere import pressure_pa_from_height_m
from scenarios.variants import _with_baro_height


def test_the_vo_alone_gets_the_barometers_height_above_its_first_reading() -> None:
    heights_m = ((0.0, 100.0), (1.0, 110.0), (2.0, 130.0))
    baro = [BaroSample(t, t, float(pressure_pa_from_height_m(h)), 288.15) for t, h in heights_m]
    prior = RelativePose(0.5, 1.5, np.eye(3), np.zeros(3), np.eye(6) * 1e-4, mode="imu_prior")
    out = list(_with_baro_height(iter([None, prior]), baro))
    assert out[0] is None
    assert out[1].height_m == pytest.approx(20.0, abs=0.05)  # halfway from 110 to 130 m, above the first's 100
    assert list(_with_baro_height(iter([prior]), [])) == [prior]  # no barometer: no height
