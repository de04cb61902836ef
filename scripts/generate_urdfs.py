#!/usr/bin/env python3
"""Regenerate the design catalog: urdf/NAME.urdf and urdf/NAME.json for every design.

Usage: python scripts/generate_urdfs.py [--out DIR] [NAME ...]

The designs are computed by fault_tolerant_design.design.reference_designs.catalog_designs() from the reference's
data (Tables 2, 3, 8, 11, 13, 16, 18 and eqs 32, 41, 91, 98, 99, 125); the 7R min/max-reach arms
are the extremes of the column-order sweep over all 7! orders of (98) and (99) (seeded, so a second
run writes byte-identical files). tests/test_catalog.py fails if a committed file differs from what
this script writes.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from fault_tolerant_design.design.catalog import catalog_names, write_catalog  # noqa: E402

#: The repository's catalog folder (shipped in the wheel as fault_tolerant_design/catalog_files).
URDF_DIR = ROOT / "urdf"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=URDF_DIR, help="output folder (default urdf/)")
    parser.add_argument(
        "names", nargs="*", help=f"designs (default all: {', '.join(catalog_names())})"
    )
    args = parser.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    paths = write_catalog(args.out, names=args.names or None, overwrite_package_catalog=True)
    print(f"wrote {len(paths)} files to {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
