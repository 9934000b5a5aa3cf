"""Object shapes: primitives, mesh files, and evenly spaced samples on them."""

from optgesture.shapes.meshes import MESH_FORMATS, clean_mesh, load_mesh, normalize, require_file
from optgesture.shapes.primitives import PRIMITIVES, make_primitive, primitive_defaults
from optgesture.shapes.samples import SampleMode, Samples
from optgesture.shapes.sampling import (
    SAMPLE_MODES,
    sample,
    sample_outline,
    sample_surface,
    silhouette,
    view_basis,
)

__all__ = [
    "MESH_FORMATS",
    "PRIMITIVES",
    "SAMPLE_MODES",
    "SampleMode",
    "Samples",
    "clean_mesh",
    "load_mesh",
    "require_file",
    "make_primitive",
    "normalize",
    "primitive_defaults",
    "sample",
    "sample_outline",
    "sample_surface",
    "silhouette",
    "view_basis",
]
