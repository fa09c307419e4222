"""What each estimator variant is (DESIGN.md §3 names): the one table that the scenario runner, the variants
module and evaluation read, instead of comparing variant names as strings.

A row says what a variant consumes (rendered frames, the dataset's ideal relative poses), how its VO is
configured (overrides of the scenario's ``vo:`` block), how it is scored (alignment to the truth; whether it
states a covariance) and whether its frames go into the rerun recording. An external estimator
(``scenarios.external``) is one more row, made by :func:`external_kind` from its scenario entry.
Adding a built-in variant is one line in ``KINDS`` (and its run in ``scenarios.variants`` if it is a new
kind of estimator).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Literal

Estimator = Literal["ekf", "vo", "external"]  # the paper's EKF; the VO alone; a command of the user's
Alignment = Literal["none", "se3", "origin"]  # evaluation.align's modes


@dataclass(frozen=True)
class VariantKind:
    name: str
    estimator: Estimator
    description: str
    frames: bool = False  # consumes the rendered stereo frames (runs the long-range stereo VO on them)
    vo_overrides: tuple[tuple[str, object], ...] = ()  # VO settings changed from the scenario's ``vo:`` block
    # the dataset's ideal relative poses it fuses: "ideal_vo0" (truth with white noise), "ideal_vo1" (truth with
    # the real VO's per-frame noise and drift; measurements.euroc.dataset.IDEAL_VO_FOLDERS), "" none
    ideal_vo: str = ""
    alignment: Alignment = "none"  # scored in the nav frame ("none"), or aligned to the truth first
    rerun_frames: bool = False  # its frames, tracked features and VO outputs go into run.rrd
    covariance: bool = True  # states a position covariance (NEES, within-3σ, ±3σ bands)

    @property
    def is_ekf(self) -> bool:
        """The paper's EKF (with or without VO), run by ``scenarios.variants.run_ekf_variant``."""
        return self.estimator == "ekf"

    @property
    def vo_alone(self) -> bool:
        """The VO without the EKF: the paper's Table 1 (VO path RMSE), not its Table 2."""
        return self.estimator == "vo"


_ROWS = (
    VariantKind("ekf", "ekf", "the paper's full system: IMU, GPS, barometer and the long-range stereo VO",
                frames=True, rerun_frames=True),
    VariantKind("ekf_no_vo", "ekf", "IMU, GPS and barometer"),
    VariantKind("vo_only", "vo", "the long-range stereo VO alone, chained, with a gyro prior only",
                frames=True, vo_overrides=(("relative_to", "previous_frame"),), alignment="origin",
                covariance=False),
    VariantKind("ekf_ideal_vo", "ekf", "IMU, GPS, barometer and the dataset's ideal relative poses (truth with "
                "the VO's stated noise)", ideal_vo="ideal_vo0"),
    VariantKind("ekf_ideal_vo_drift", "ekf", "IMU, GPS, barometer and ideal relative poses with the real VO's "
                "statistics (its stated per-frame noise, a correlated scale drift and a rotation drift it does not "
                "state)", ideal_vo="ideal_vo1"),
    VariantKind("ekf_stereo_vo", "ekf", "the EKF with a static-baseline stereo VO (the long-range mechanisms off)",
                frames=True, vo_overrides=(("long_range", False),)),
)  # fmt: skip
KINDS: Mapping[str, VariantKind] = MappingProxyType({k.name: k for k in _ROWS})
NAMES: tuple[str, ...] = tuple(KINDS)  # the built-in variants, in the table's order


def external_kind(name: str, alignment: Alignment = "se3") -> VariantKind:
    """The row of an external estimator: it reads the dataset folder itself and writes a trajectory in its own
    world frame (SE(3)-aligned by default); its covariance, where it writes one, is scored."""
    return VariantKind(name, "external", "an external estimator", alignment=alignment)


def kind_of(name: str) -> VariantKind:
    """The row of ``name``; a name outside the table (a trajectory scored by ``evaluation.score``, an external
    variant read back from a run folder) is an estimator with its own covariance, scored as it is given."""
    kind = KINDS.get(name)
    return kind if kind is not None else VariantKind(name, "external", "a trajectory from outside the harness")
