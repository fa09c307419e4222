"""A tiny stand-in for an external estimator (the README's round trip): reads a dataset folder in the EuRoC
layout and writes a TUM trajectory in its own frame, as OpenVINS or VINS-Fusion would.

``python tests/external_estimator.py DATASET OUT.tum``: the GPS fixes, as local east/north/up metres about the
first fix (equirectangular), held between fixes, identity orientation. Only numpy: it knows nothing of us.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

EARTH_RADIUS_M = 6_378_137.0


def main(dataset: str, out: str) -> int:
    gps = np.loadtxt(Path(dataset) / "mav0" / "gps0" / "data.csv", delimiter=",", comments="#", ndmin=2)
    t, lat, lon, h = gps[:, 0] / 1e9, np.radians(gps[:, 1]), np.radians(gps[:, 2]), gps[:, 3]
    east = (lon - lon[0]) * np.cos(lat[0]) * EARTH_RADIUS_M
    north = (lat - lat[0]) * EARTH_RADIUS_M
    rows = np.column_stack([t, east, north, h - h[0], np.zeros((t.size, 3)), np.ones(t.size)])
    np.savetxt(out, rows, fmt="%.6f", header="t x y z qx qy qz qw", comments="# ")
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:3]))
