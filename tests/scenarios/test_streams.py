from __future__ import annotations

import numpy as np
import pytest

from measurements import BaroSample, GpsFix, ImuSample
from scenarios.streams import FanOut, merge_streams, sort_by_arrival


def test_records_in_arrival_order_imu_first_on_ties() -> None:
    imu = [ImuSample(0.01 * k, np.zeros(3), np.zeros(3)) for k in range(1, 31)]
    gps = [GpsFix(0.1, 0.2, 0, 0, 0, np.zeros(3), 1, 2, 9)]  # measured at 0.1, arrives at 0.2
    baro = [BaroSample(0.15, 0.15, 1e5, 288.0)]
    out = sort_by_arrival([*gps, *baro, *imu])
    kinds = [type(r).__name__ for r in out]
    assert kinds.index("BaroSample") == kinds.index("ImuSample") + 15  # after the IMU sample at 0.15
    assert out[kinds.index("GpsFix") - 1].t_s == pytest.approx(0.2)
    assert list(merge_streams(imu, gps, baro)) == out


def test_fan_out_gives_every_consumer_every_item_and_the_source_error() -> None:
    fan = FanOut(iter(range(100)), 3, maxsize=4)
    import threading

    got: dict[int, list[int]] = {}
    threads = [threading.Thread(target=lambda i=i: got.__setitem__(i, list(fan.consumer(i)))) for i in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert all(got[i] == list(range(100)) for i in range(3))

    def bad():
        yield 1
        raise OSError("disk gone")

    fan = FanOut(bad(), 1)
    with pytest.raises(OSError, match="disk gone"):
        list(fan.consumer(0))
