"""Left images of the default world for the docs: ``python -m sim_world.render.snapshot --out docs``.

Writes ``low_altitude_left.png`` (10 m above the take-off field, looking east at the road and its two cars)
and ``high_altitude_left.png`` (150 m above ground, over forest and roads).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import cv2
import numpy as np

from measurements.so3 import R_from_euler_zyx
from sim_world.render import CameraConfig, RenderWorldConfig, StereoRenderer
from sim_world.terrain import Terrain

R_ENU_NED = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
VIEWS = {  # name: (x east m, y north m, height above ground m, NED yaw deg)
    "low_altitude_left.png": (0.0, 0.0, 10.0, 90.0),
    "high_altitude_left.png": (350.0, -420.0, 150.0, 200.0),
}


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=Path("docs"))
    ap.add_argument("--seed", type=int, default=7)
    args = ap.parse_args(argv)
    terrain = Terrain()
    args.out.mkdir(parents=True, exist_ok=True)
    with StereoRenderer(RenderWorldConfig(), CameraConfig(), terrain, args.seed) as r:
        for name, (x, y, agl, yaw) in VIEWS.items():
            p_w = np.array([x, y, float(terrain.height_m(x, y)) + agl])
            R_wb = R_ENU_NED @ R_from_euler_zyx(0.0, 0.0, np.deg2rad(yaw))
            cv2.imwrite(str(args.out / name), r.render(1.0, p_w, R_wb).left)
            print(args.out / name)


if __name__ == "__main__":
    main()
