"""The object catalog: what the robot knows how to gesture.

See :mod:`optgesture.front.catalog.catalog`.
"""

from optgesture.front.catalog.catalog import Catalog, Entry, load_catalog

__all__ = ["Catalog", "Entry", "load_catalog"]
