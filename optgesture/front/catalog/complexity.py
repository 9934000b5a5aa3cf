"""How complex a shape is to trace: a number in [0, 1] from its silhouette.

The silhouette seen from the front (+x for 3D forms, the outline itself for 2D ones) is
simplified by Douglas-Peucker at :data:`TOLERANCE` of its size; its vertex count, over
:data:`CORNERS`, is half the measure (a square has 4, a circle 11, a star 10). The other half
is its concavity, 1 - area / convex hull area (a disc 0, a star 0.5, a ring's hole counts).
"""

from __future__ import annotations

import numpy as np
import shapely
import trimesh
from shapely.geometry import Polygon
from shapely.geometry.base import BaseGeometry

TOLERANCE = 0.02
CORNERS = 40


def front_silhouette(mesh: trimesh.Trimesh) -> BaseGeometry:
    """The union of the front-facing triangles projected along x (y, z coordinates).

    Args:
        mesh: the shape (a 2D outline is a slab facing +x).

    Returns:
        The silhouette seen from +x, a shapely (multi)polygon in the (y, z) plane.

    """
    front = mesh.face_normals[:, 0] > 0
    tris = mesh.vertices[mesh.faces[front]][:, :, 1:]
    return shapely.union_all(shapely.polygons(tris))


def complexity(shape: BaseGeometry) -> float:
    """The complexity of a 2D shape (see the module docstring).

    Args:
        shape: a shapely geometry (a silhouette).

    Returns:
        In [0, 1]: half its simplified corners over :data:`CORNERS` (at most 1), half its
        concavity; 0 for an empty shape.

    """
    if shape.is_empty:
        return 0.0
    minx, miny, maxx, maxy = shape.bounds
    size = max(maxx - minx, maxy - miny)
    simple = shape.simplify(TOLERANCE * size)
    polys = list(getattr(simple, "geoms", [simple]))
    corners = 0
    for p in polys:
        if isinstance(p, Polygon):
            corners += len(p.exterior.coords) - 1
            corners += sum(len(i.coords) - 1 for i in p.interiors)
    hull = shape.convex_hull.area
    concave = 1.0 - shape.area / hull if hull > 0 else 0.0
    return float(np.clip(0.5 * min(1.0, corners / CORNERS) + 0.5 * concave, 0.0, 1.0))
