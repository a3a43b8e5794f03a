"""Command line: ``python -m legsim {generate,info,crosscheck,bench} [--json]``."""

from __future__ import annotations

import argparse
import json
import sys


def main(argv: list[str] | None = None) -> int:
    """Run one legsim command; JSON goes to stdout."""
    parser = argparse.ArgumentParser(prog="python -m legsim")
    sub = parser.add_subparsers(dest="command", required=True)
    gen = sub.add_parser("generate", help="regenerate the shipped go1.urdf / go1.xml")
    gen.add_argument("--out", default=None, help="directory (default: the package's assets)")
    args = parser.parse_args(argv)
    if args.command == "generate":
        from .generate import write_assets

        paths = write_assets(args.out)
        print(json.dumps({"written": [str(p) for p in paths]}))
        return 0
    return 2


if __name__ == "__main__":
    sys.exit(main())
