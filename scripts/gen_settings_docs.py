#!/usr/bin/env python3
"""Rewrites docs' key tables from the settings tables declared in C++ (softgrip.settings_docs).

    python scripts/gen_settings_docs.py          # rewrite the pages
    python scripts/gen_settings_docs.py --check  # exit 1 naming the pages that are out of date
"""

import argparse
import sys
from pathlib import Path

from softgrip.settings_docs import generate, stale_pages

ROOT = Path(__file__).resolve().parent.parent


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true", help="only report pages that differ")
    args = ap.parse_args()
    if args.check:
        stale = stale_pages(ROOT)
        for p in stale:
            print(f"{p.relative_to(ROOT)}: key table out of date; run scripts/gen_settings_docs.py", file=sys.stderr)
        return 1 if stale else 0
    for path, text in generate(ROOT).items():
        if path.read_text() != text:
            path.write_text(text)
            print(f"wrote {path.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
