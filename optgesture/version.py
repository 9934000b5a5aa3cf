"""The package's version (pyproject.toml's), readable from any floor of the house."""

__version__ = "0.1.0"
