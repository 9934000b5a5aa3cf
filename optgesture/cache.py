"""The on-disk cache: compiled NLPs and collision decompositions, keyed by content hashes.

The folder is ``$OPTGESTURE_CACHE_DIR`` or ``~/.cache/optgesture``. Entries are written
atomically (temporary file, then rename), so concurrent processes (a batch's workers) see an
entry whole or not at all; a corrupt or unreadable entry is recomputed.
"""

from __future__ import annotations

import os
from pathlib import Path


def cache_dir() -> Path:
    """The folder holding cached artefacts."""
    env = os.environ.get("OPTGESTURE_CACHE_DIR")
    return Path(env) if env else Path.home() / ".cache" / "optgesture"
