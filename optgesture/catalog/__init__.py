"""The object catalog: what the robot knows how to gesture (:mod:`optgesture.catalog.catalog`)."""

from optgesture.catalog.catalog import Catalog, Entry, load_catalog

__all__ = ["Catalog", "Entry", "load_catalog"]
