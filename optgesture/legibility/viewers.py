"""The audience: viewer eyes, weights, and the perspective image plane of each.

A viewer looks at the object's centre with the base frame's z axis up. Its image plane is
scaled to metres at the object's depth, so projected shapes keep their size: ``(right, up)``
coordinates [m] of a point, as the viewer sees it, relative to the object's centre.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from optgesture.errors import SpecError

FRONT = 1.5  # [m] the default viewer stands this far in front of the gesture space
UP = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class Viewer:
    """One viewer and its camera.

    Attributes:
        eye: (3,) eye position, base frame [m].
        weight: relative weight.
        target: (3,) the point looked at (the object's centre) [m].
        R_base_cam: (3, 3) columns: right, up, forward (towards the target); an orthonormal
            basis, left-handed like image coordinates.
        depth: distance from the eye to the target [m].
        key: the spec key it came from (for error messages).

    """

    eye: np.ndarray
    weight: float
    target: np.ndarray
    R_base_cam: np.ndarray
    depth: float
    key: str

    @property
    def direction(self) -> np.ndarray:
        """Unit vector from the target towards the eye (the "view direction")."""
        return -self.R_base_cam[:, 2]

    def project(self, points: np.ndarray) -> np.ndarray:
        """(N, 2) image coordinates (right, up) [m at the target's depth], centred on it.

        Points at or behind the eye's plane get NaN.
        """
        d = (np.atleast_2d(points) - self.eye) @ self.R_base_cam  # (N, 3): right, up, depth
        z = d[:, 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            xy = d[:, :2] * (self.depth / z)[:, None]
        xy[z <= 1e-9] = np.nan
        return xy

    def across(self, points: np.ndarray) -> np.ndarray:
        """(N, 3, 3) projectors onto the plane across the line of sight at each point."""
        u = np.atleast_2d(points) - self.eye
        u /= np.linalg.norm(u, axis=1, keepdims=True)
        return np.eye(3)[None] - u[:, :, None] * u[:, None, :]


@dataclass(frozen=True)
class Audience:
    """Every viewer, and how their legibility combines.

    Attributes:
        viewers: the viewers.
        combine: ``weighted`` or ``worst``.

    """

    viewers: tuple[Viewer, ...]
    combine: str

    @property
    def weights(self) -> np.ndarray:
        """(V,) weights, normalized to sum 1."""
        w = np.array([v.weight for v in self.viewers], float)
        return w / w.sum()

    @property
    def direction(self) -> np.ndarray:
        """The weighted mean view direction (unit; the outline's view for several viewers)."""
        d = self.weights @ np.array([v.direction for v in self.viewers])
        n = np.linalg.norm(d)
        return d / n if n > 1e-9 else self.viewers[0].direction

    def reduce(self, values: np.ndarray, worst: str = "max") -> float:
        """Combine per-viewer values: weighted mean, or the worst (``max`` or ``min``)."""
        values = np.asarray(values, float)
        if self.combine == "worst":
            return float(values.max() if worst == "max" else values.min())
        return float(self.weights @ values)


def camera(eye: np.ndarray, target: np.ndarray) -> tuple[np.ndarray, float]:
    """Rotation (right, up, forward columns) of a camera at ``eye`` looking at ``target``."""
    f = np.asarray(target, float) - np.asarray(eye, float)
    depth = float(np.linalg.norm(f))
    f = f / depth
    up = UP if abs(f @ UP) < 0.99 else np.array([1.0, 0.0, 0.0])
    r = np.cross(f, up)
    r /= np.linalg.norm(r)
    return np.column_stack([r, np.cross(r, f), f]), depth


def make_audience(
    spec, source: str, target: np.ndarray, size: float, default_eye: np.ndarray
) -> Audience:
    """The viewers of a spec's ``audience`` section, looking at the object's centre.

    Args:
        spec: the ``AudienceSpec``.
        source: the spec file (for errors).
        target: (3,) the object's centre, base frame [m].
        size: the object's largest extent [m].
        default_eye: the viewer used when the spec names none [m].

    Raises:
        SpecError: a viewer within the object's bounding sphere (``audience.viewers[i]``).

    """
    eyes: list[tuple[np.ndarray, float, str]] = []
    for i, v in enumerate(spec.viewers):
        eyes.append((np.asarray(v.position, float), v.weight, f"audience.viewers[{i}].position"))
    if spec.area is not None:
        a = spec.area
        xs = np.linspace(-0.5, 0.5, a.n[0]) * a.size[0] if a.n[0] > 1 else np.zeros(1)
        ys = np.linspace(-0.5, 0.5, a.n[1]) * a.size[1] if a.n[1] > 1 else np.zeros(1)
        for x in xs:
            for y in ys:
                eye = np.asarray(a.centre, float) + [x, y, 0.0]
                eyes.append((eye, a.weight, "audience.area"))
    if not eyes:
        eyes.append((np.asarray(default_eye, float), 1.0, "audience"))
    viewers = []
    for eye, weight, key in eyes:
        gap = float(np.linalg.norm(eye - target))
        if key == "audience" and gap <= 0.5 * size + 0.1:  # the default steps back
            away = (eye - target) / gap if gap > 1e-9 else np.array([1.0, 0.0, 0.0])
            eye, gap = target + away * (0.5 * size + FRONT), 0.5 * size + FRONT
        if gap <= 0.5 * size:
            raise SpecError(
                source,
                key,
                f"viewer at {np.round(eye, 3).tolist()} is {gap:.3f} m from the object's "
                f"centre, inside the object ({0.5 * size:.3f} m across half); put it in front",
            )
        R, depth = camera(eye, target)
        viewers.append(Viewer(eye, float(weight), np.asarray(target, float), R, depth, key))
    return Audience(tuple(viewers), spec.combine)
