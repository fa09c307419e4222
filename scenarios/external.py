"""External variants: any estimator, run as a command over the scenario's dataset folder, scored beside ours.

A scenario lists it among its variants as a mapping::

    variants:
      - ekf
      - {name: my_vio, command: "my_vio {dataset} {out}/est.tum", output: est.tum}

``{dataset}`` is the EuRoC-layout folder (with ``images: true``, one with the stereo PNGs, rendered once for
the run), ``{out}`` the variant's own work folder in the run folder (``external/<name>/``), ``{python}`` this
interpreter. The command runs without a shell, from the current folder; its output (``output``, relative
to ``{out}``) is a TUM file or, with ``format: euroc``, a EuRoC pose CSV, scored with ``alignment`` (default
``se3``: an estimator's own world frame). A command that fails, times out, or writes no readable trajectory
is an error for that variant only (``variant_errors`` in metrics.json); the other variants go on.
"""

from __future__ import annotations

import re
import shlex
import string
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

from evaluation.score import read_estimate_file
from measurements import EstimateTrack
from measurements.config import ConfigError, load
from measurements.io import atomic_write_text
from measurements.variants import VariantKind, external_kind

PLACEHOLDERS = ("dataset", "out", "python")
_NAME = re.compile(r"^[A-Za-z0-9_.-]+$")


@dataclass(frozen=True)
class ExternalVariant:
    name: str
    command: str
    output: str
    format: Literal["tum", "euroc"] = "tum"
    alignment: Literal["se3", "none", "origin"] = "se3"
    images: bool = False  # the dataset folder with its stereo PNGs (rendered once for the run)
    timeout_s: float = field(default=3600.0, metadata={"range": (1.0, None)})

    @property
    def kind(self) -> VariantKind:
        """Its row of the variant table (``measurements.variants``)."""
        return external_kind(self.name, self.alignment)


class ExternalVariantError(RuntimeError):
    """An external variant that did not deliver a trajectory (the message says why)."""


def load_external(data: dict, path: str, builtin: tuple[str, ...]) -> ExternalVariant:
    """An ExternalVariant from its scenario mapping; bad names and placeholders are ConfigErrors."""
    v = load(ExternalVariant, data, path)
    if not _NAME.match(v.name) or v.name in builtin:
        raise ConfigError(f"{path}.name: {v.name!r}: expected letters, digits, _ . - and not a built-in variant")
    for _, key, _, _ in string.Formatter().parse(v.command):
        if key is not None and key not in PLACEHOLDERS:
            raise ConfigError(f"{path}.command: unknown placeholder {{{key}}}; allowed: {', '.join(PLACEHOLDERS)}")
    if Path(v.output).is_absolute() or ".." in Path(v.output).parts:
        raise ConfigError(f"{path}.output: {v.output!r}: expected a path inside {{out}}")
    return v


def run_external(v: ExternalVariant, dataset_dir: Path, work_dir: Path) -> EstimateTrack:
    """Run the command and read its trajectory; the command's output goes to ``work_dir/log.txt``."""
    work_dir.mkdir(parents=True, exist_ok=True)
    values = {"dataset": dataset_dir.resolve(), "out": work_dir.resolve(), "python": sys.executable}
    argv = shlex.split(v.command.format(**{k: shlex.quote(str(p)) for k, p in values.items()}))
    try:
        proc = subprocess.run(argv, capture_output=True, text=True, timeout=v.timeout_s, check=False)
    except FileNotFoundError:
        raise ExternalVariantError(f"{v.name}: command not found: {argv[0]!r}") from None
    except subprocess.TimeoutExpired:
        raise ExternalVariantError(f"{v.name}: timed out after {v.timeout_s:g} s: {shlex.join(argv)}") from None
    atomic_write_text(work_dir / "log.txt", f"$ {shlex.join(argv)}\n{proc.stdout}{proc.stderr}")
    if proc.returncode != 0:
        last = (proc.stderr.strip().splitlines() or ["(no output)"])[-1]
        raise ExternalVariantError(f"{v.name}: exit code {proc.returncode}: {last}")
    output = work_dir / v.output
    if not output.is_file():
        raise ExternalVariantError(f"{v.name}: the command wrote no {output}")
    try:
        return read_estimate_file(output, v.format)
    except ValueError as e:
        raise ExternalVariantError(f"{v.name}: {e}") from None
