"""Folders of the repository the tests read (the source tree, the docs)."""

from pathlib import Path

import ridecontrol
from ridecontrol.hydro.mss_import import find_in_ancestors

REPO_ROOT = Path(__file__).resolve().parents[2]
# The package's own folder's parent: src/ in a clone, site-packages in a plain install.
SRC = Path(ridecontrol.__file__).resolve().parents[1]


def s175_mat() -> Path | None:
    """MSS's ``s175.mat`` in ``shared/data/mss-vessels`` next to the clone or next to a parent folder, or None.

    Returns
    -------
    pathlib.Path or None
        The file, when present.
    """
    return find_in_ancestors(REPO_ROOT, "shared/data/mss-vessels/s175.mat")
