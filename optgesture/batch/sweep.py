"""Sweeps: one YAML file that expands into a grid of gesture problems.

A sweep file has a single top-level ``sweep`` block::

    sweep:
      base: pr2_ball.yaml           # a spec file, relative to this file (or `spec:` inline)
      name: ball                    # prefix of every problem's name (default: the base's)
      limit: 500                    # refuse to expand to more problems than this
      grid:                         # dotted spec keys; the product of all axes is run
        robot: [pr2, baxter]
        timing.duration: [4.0, 6.0]
        object:                     # a mapping labels its values (needed for mappings)
          ball: {primitive: sphere, size: 0.3}
          box: {primitive: box, size: 0.3}

Each problem is the base spec with one value per axis set at the axis' key, named
``<name>.<axis>-<label>...`` (``ball.robot-pr2.duration-4.object-box``): names are stable
(the same sweep gives the same names in the same order) and readable in a file browser.
Every expanded spec is validated before anything runs (its schema, and that its robot and mesh
exist), so a bad value is reported with the sweep file and the key, not half-way through a
batch.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import math
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from optgesture.errors import SpecError, SweepError, short_repr
from optgesture.spec import LoadedSpec, spec_from_dict
from optgesture.spec.load import read_yaml, set_key

SWEEP_KEYS = ("base", "spec", "name", "limit", "grid")
_SAFE = re.compile(r"[^A-Za-z0-9._+-]+")


@dataclass(frozen=True)
class Job:
    """One problem of a batch, as sent to a worker (plain data: it pickles).

    Attributes:
        name: the problem's name, unique in the batch; its output folder's name.
        data: the spec as a mapping (YAML-parsed).
        source: file named in error messages.
        base_dir: folder that relative paths in the spec start from.
        digest: hash of the spec and its folder: a finished output with another digest is
            stale and is solved again.
        warm_from: the name of the job whose solution this one starts from
            (:mod:`optgesture.batch.warm`), or None.
        initial: that solution's (K, nv) joint angles at the knots [rad], or None.

    """

    name: str
    data: dict[str, Any]
    source: str
    base_dir: str
    digest: str
    warm_from: str | None = None
    initial: np.ndarray | None = field(default=None, compare=False, repr=False)

    def loaded(self) -> LoadedSpec:
        """The validated spec (raises :class:`SpecError` naming the source and key)."""
        return spec_from_dict(self.data, self.source, Path(self.base_dir))


def make_job(name: str, data: dict[str, Any], source: str, base_dir: Path) -> Job:
    """A job with its digest."""
    canon = json.dumps({"spec": data, "dir": str(base_dir)}, sort_keys=True, default=str)
    digest = hashlib.sha256(canon.encode()).hexdigest()[:16]
    return Job(safe_name(name), data, source, str(base_dir), digest)


def safe_name(name: str) -> str:
    """A name usable as a folder name: runs of other characters become ``_``."""
    out = _SAFE.sub("_", name).strip("._") or "gesture"
    return out[:200]


def is_sweep(data: dict[str, Any]) -> bool:
    """Whether a parsed YAML file is a sweep (its top level is a ``sweep`` block)."""
    return "sweep" in data


def label(value: Any) -> str | None:
    """The readable label of a scalar or list axis value, or None for a mapping."""
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, (int, str)) or value is None:
        return str(value)
    if isinstance(value, list) and all(not isinstance(v, (dict, list)) for v in value):
        return "_".join(label(v) or "" for v in value)
    return None


def _axis(source: str, key: str, values: Any) -> list[tuple[str, Any]]:
    where = f"sweep.grid.{key}"
    if not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*(\.[A-Za-z_][A-Za-z0-9_]*)*", key):
        raise SweepError(source, where, "an axis is a dotted spec key such as timing.duration")
    if isinstance(values, dict):
        items = [(str(k), v) for k, v in values.items()]
    elif isinstance(values, list):
        items = []
        for i, v in enumerate(values):
            lab = label(v)
            if lab is None:
                raise SweepError(
                    source,
                    f"{where}[{i}]",
                    "a mapping value needs a label: write the axis as a mapping of label: value",
                )
            items.append((lab, v))
    else:
        raise SweepError(source, where, "an axis is a list of values or a mapping label: value")
    if not items:
        raise SweepError(source, where, "the axis has no values, so the sweep expands to nothing")
    labels = [safe_name(lab) for lab, _ in items]
    dup = sorted({lab for lab in labels if labels.count(lab) > 1})
    if dup:
        raise SweepError(source, where, f"values share a label ({', '.join(dup)}): label them")
    return list(zip(labels, (v for _, v in items), strict=True))


def _short_names(keys: list[str]) -> list[str]:
    last = [k.split(".")[-1] for k in keys]
    return [
        lst if last.count(lst) == 1 else k.replace(".", "_")
        for k, lst in zip(keys, last, strict=True)
    ]


def expand_sweep(path: Path, data: dict[str, Any], limit: int | None = None) -> list[Job]:
    """Expand a sweep file into its jobs, every spec validated.

    Args:
        path: the sweep file (named in errors; ``base`` is relative to its folder).
        data: its parsed content.
        limit: refuse more problems than this (the sweep's own ``limit`` also applies).

    Raises:
        SweepError: a malformed sweep block, an empty axis, too many problems.
        SpecError: an expanded spec is invalid (the message names the problem and the key).

    """
    source = str(path)
    block = _sweep_block(source, data)
    base, base_dir, base_source = _base(source, block, path.resolve().parent)
    keys, axes = _grid(source, block, limit)

    prefix = str(block.get("name") or base.get("name") or Path(base_source).stem)
    if "{" in str(block.get("name") or ""):
        raise SweepError(
            source,
            "sweep.name",
            f"is a prefix, not a template ({prefix!r}): problems are named "
            "<name>.<axis>-<value>..., e.g. ball.robot-pr2.duration-4",
        )
    # here for start-up time: the pipeline's stages load Pinocchio, Coal and trimesh
    from optgesture.pipeline.objects import check_files

    shorts = _short_names(keys)
    jobs = []
    for combo in itertools.product(*axes):
        spec = copy.deepcopy(base)
        parts = [safe_name(prefix)]
        for key, short, (lab, value) in zip(keys, shorts, combo, strict=True):
            try:
                set_key(spec, key, value)
            except ValueError as exc:
                raise SweepError(source, f"sweep.grid.{key}", f"{exc} in the base spec") from None
            parts.append(f"{short}-{lab}")
        name = ".".join(parts)
        spec["name"] = name
        job = make_job(name, spec, f"{source} [{name}]", base_dir)
        check_files(job.loaded())  # validate now: SpecError names this problem and the key
        jobs.append(job)
    return jobs


def _sweep_block(source: str, data: dict[str, Any]) -> dict[str, Any]:
    """The file's ``sweep`` block, its keys checked."""
    block = data.get("sweep")
    extra = sorted(set(data) - {"sweep"})
    if extra:
        raise SweepError(source, extra[0], "a sweep file holds only the 'sweep' block")
    if not isinstance(block, dict):
        raise SweepError(source, "sweep", "must be a mapping with base (or spec) and grid")
    unknown = sorted(set(block) - set(SWEEP_KEYS))
    if unknown:
        raise SweepError(
            source, f"sweep.{unknown[0]}", f"unknown key; valid keys are: {', '.join(SWEEP_KEYS)}"
        )
    if ("base" in block) == ("spec" in block):
        raise SweepError(source, "sweep", "give exactly one of base (a spec file) or spec")
    return block


def _base(source: str, block: dict[str, Any], folder: Path) -> tuple[dict[str, Any], Path, str]:
    """The base spec (``base``: a file relative to ``folder``; or ``spec``), its folder, source."""
    if "base" in block:
        base_path = folder / str(block["base"])
        if not base_path.is_file():
            raise SweepError(source, "sweep.base", f"spec file not found: {base_path}")
        return read_yaml(base_path), base_path.parent, str(base_path)
    base = block["spec"]
    if not isinstance(base, dict):
        raise SweepError(source, "sweep.spec", "must be a mapping (a gesture spec)")
    return base, folder, source


def _grid(
    source: str, block: dict[str, Any], limit: int | None
) -> tuple[list[str], list[list[tuple[str, Any]]]]:
    """The grid's spec keys and their axes (labelled values), within the problem limits."""
    grid = block.get("grid")
    if not isinstance(grid, dict) or not grid:
        raise SweepError(source, "sweep.grid", "must map at least one spec key to its values")
    axes = [_axis(source, str(k), v) for k, v in grid.items()]
    keys = [str(k) for k in grid]
    total = math.prod(len(a) for a in axes)
    own = block.get("limit")
    if own is not None and (not isinstance(own, int) or isinstance(own, bool) or own < 1):
        raise SweepError(
            source, "sweep.limit", f"must be a positive integer, got {short_repr(own)}"
        )
    for lim, where in ((own, "sweep.limit"), (limit, "--max-problems")):
        if lim is not None and total > lim:
            raise SweepError(
                source, "sweep.grid", f"expands to {total} problems, more than {where} = {lim}"
            )
    return keys, axes


def check_unique(jobs: list[Job]) -> None:
    """Refuse two jobs with one name: their outputs would overwrite each other."""
    seen: dict[str, str] = {}
    for j in jobs:
        if j.name in seen and seen[j.name] != j.digest:
            raise SweepError(
                j.source, "name", f"two problems are named '{j.name}'; give them distinct names"
            )
        seen[j.name] = j.digest


__all__ = ["Job", "SpecError", "check_unique", "expand_sweep", "is_sweep", "make_job"]
