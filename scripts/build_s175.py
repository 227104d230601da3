"""Regenerate the built-in S175 data file from the MSS toolbox's ``s175.mat``.

Usage (from the repository root)::

    python scripts/build_s175.py [../shared/data/mss-vessels/s175.mat] [src/ridecontrol/data/s175.nc]
"""

from __future__ import annotations

import sys
from pathlib import Path

from ridecontrol.hydro.dataset import save_hydro_dataset
from ridecontrol.hydro.mss_import import build_s175_dataset, find_in_ancestors

ROOT = Path(__file__).resolve().parents[1]
MAT_RELATIVE = "shared/data/mss-vessels/s175.mat"


def default_mat() -> Path:
    """``../shared/data/mss-vessels/s175.mat`` beside the repository (or beside a parent folder of it)."""
    found = find_in_ancestors(ROOT, MAT_RELATIVE)
    return found if found is not None else ROOT.parent / MAT_RELATIVE


def main(argv: list[str]) -> int:
    """Import ``argv[0]`` (default :func:`default_mat`) and write ``argv[1]``."""
    mat = Path(argv[0]) if argv else default_mat()
    out = Path(argv[1]) if len(argv) > 1 else ROOT / "src" / "ridecontrol" / "data" / "s175.nc"
    ds = build_s175_dataset(mat)
    save_hydro_dataset(ds, out)
    print(f"wrote {out} ({out.stat().st_size} bytes): {ds.sizes['forward_speed']} speeds, "
          f"{ds.sizes['omega']} wave frequencies, from {mat}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
