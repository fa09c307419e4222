"""``python -m estimator.run DATASET --out DIR [--config FILE]``: the paper's estimator on a dataset folder.

A thin CLI over :func:`estimator.dataset_run.run_on_dataset`. DATASET is any folder in the EuRoC layout: a
real EuRoC MAV sequence as published (IMU + stereo: the nav frame starts at the first pose) or one of our
exports (``python -m scenarios.export``: IMU, GPS, barometer, and stereo images with ``--images``). FILE holds
an ``estimator:`` and a ``vo:`` block, as ``scenarios/presets/tuning.yaml`` does (pass that file for the
harness's tuning). Writes ``DIR/<variant>.tum``, ``<variant>.cov.csv`` and ``<variant>.json``. Exit codes: 0
done, 2 bad usage, a bad dataset or a bad config.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

import yaml

from estimator.dataset_run import run_on_dataset, write_run
from estimator.vo.config import VoConfig
from measurements.config import ConfigError, load
from measurements.euroc.calibration import CalibrationError
from measurements.euroc.dataset import DatasetError

CONFIG_KEYS = ("estimator", "vo")


def read_config_file(path: Path | None) -> tuple[dict[str, Any], VoConfig]:
    """The ``estimator:`` mapping and the VoConfig of a config file (none: the defaults)."""
    if path is None:
        return {}, VoConfig()
    if not path.is_file():
        raise ConfigError(f"{path}: no such config file")
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as e:
        raise ConfigError(f"{path}: not valid YAML ({str(e).splitlines()[0]})") from None
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping with keys {', '.join(CONFIG_KEYS)}")
    unknown = [k for k in data if k not in CONFIG_KEYS]
    if unknown:
        raise ConfigError(f"{path}: {unknown[0]}: unknown key; allowed keys: {', '.join(CONFIG_KEYS)}")
    return dict(data.get("estimator") or {}), load(VoConfig, data.get("vo"), "vo")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m estimator.run", description=__doc__.split("\n")[0])
    p.add_argument("dataset", type=Path, help="dataset folder (EuRoC layout: DATASET/mav0/...)")
    p.add_argument("--out", type=Path, required=True, help="folder for the TUM and covariance files")
    p.add_argument("--config", type=Path, help="YAML with estimator: and vo: blocks (default: built-in defaults)")
    p.add_argument("--no-vo", action="store_true", help="ignore the stereo images (IMU + GPS + barometer)")
    args = p.parse_args(argv)
    try:
        est_data, vo = read_config_file(args.config)
        run = run_on_dataset(args.dataset, est_data, vo, use_images=not args.no_vo)
    except (ConfigError, DatasetError, CalibrationError, FileNotFoundError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    paths = write_run(args.out, run)
    c = run.result.counters
    print(
        f"{run.name}: {len(run.result.track.t_s)} poses -> {paths[0]}; "
        + ", ".join(f"{k} {v}" for k, v in c.items() if k.endswith(("_ok", "_chi2")))
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
