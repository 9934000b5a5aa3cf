"""The robot config's ``collision`` section: margin, pairs to check, proxies for the meshes."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from optgesture.robot.config_types import Distance, Length, StrictModel, Vec3


class ProxyConfig(StrictModel):
    """A capsule standing in for a link's meshes (when they are not installed).

    Attributes:
        link: the link it belongs to (it moves with it).
        radius: the capsule's radius [m].
        start: one end of its axis, in the link's frame [m].
        end: the other end, in the link's frame [m]; or
        to: a frame whose origin is the other end (a child link's origin is fixed in its
            parent's frame, whatever the joint between them does).

    Without ``end`` or ``to`` the proxy is a sphere around ``start``.

    """

    link: str
    radius: Length
    start: Vec3 = (0.0, 0.0, 0.0)
    end: Vec3 | None = None
    to: str | None = None

    @model_validator(mode="after")
    def _one_end(self) -> ProxyConfig:
        if self.end is not None and self.to is not None:
            raise ValueError("give end or to, not both")
        return self


class CollisionConfig(StrictModel):
    """Self-collision checking of the arms (see :mod:`optgesture.collision`).

    Pairs are checked between the links of different arms and between arm links and the body
    (every other link with collision geometry). Pairs that are always in collision or never
    close are found by sampling random arm configurations; the lists below edit the result.

    Attributes:
        margin: safety distance the links should keep from each other [m].
        disabled_pairs: link pairs never checked, in addition to the sampled ones.
        enabled_pairs: link pairs always checked, even when sampling would disable them.
        samples: number of random arm configurations used to find the pairs to disable.
        use_visual: when the URDF has no collision geometry, use its visual geometry instead
            (without it, such a URDF is an error).
        body_parts: the most convex parts a concave body link's mesh is split into (1: its
            plain convex hull).
        capsules: arm links whose convex proxy is a fitted capsule instead of the hull, or
            "auto" (where the capsule is at most 1.5x the hull's volume).
        proxies: capsules (radii, ends) that stand in for the meshes when the robot's meshes
            are not installed (Pepper and NAO without SoftBank's meshes); playback draws them.

    """

    margin: Distance = 0.01
    disabled_pairs: list[tuple[str, str]] = []
    enabled_pairs: list[tuple[str, str]] = []
    samples: Annotated[int, Field(ge=100, le=1_000_000)] = 2000
    use_visual: bool = False
    body_parts: Annotated[int, Field(ge=1, le=64)] = 8
    capsules: list[str] | Literal["auto"] = []
    proxies: list[ProxyConfig] = []
