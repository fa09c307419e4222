import io

import numpy as np

from measurements.io import format_rows


def test_format_rows_writes_the_bytes_of_savetxt():
    rng = np.random.default_rng(5)
    data = rng.normal(0.0, 1e3, (500, 7)) * rng.choice([1e-12, 1.0, 1e9], (500, 7))
    data[3, 2], data[4, 1], data[5, 0], data[6, 3] = np.nan, np.inf, -0.0, -np.inf
    for fmt in ("%.6f %.6f %.6f %.6f %.9f %.9f %.9f", "%d,%.9e,%.9e,%.9e,%.9e,%.9e,%.4f"):
        buf = io.StringIO()
        np.savetxt(buf, data, fmt=fmt)
        assert format_rows(data, fmt) == buf.getvalue()
    assert format_rows(np.zeros((0, 7)), "%.3f") == ""
