"""The `legmanip` command line: one subcommand per job of the whole system."""

from __future__ import annotations

import argparse
import importlib
import os
import sys

# Each subcommand lives in its own module with a `main(argv) -> int`; imported lazily so that
# `legmanip --help` does not pay for torch, MuJoCo and Open3D.
SUBCOMMANDS = {
    "demo": ("legmanip.demo", "run the main job and write its video and figures to out/"),
    "controller-check": ("legmanip.controller_check", "closed-loop controller scenarios in MuJoCo/PyBullet"),
    "train": ("legmanip.train", "train a manipulation policy on a task"),
    "eval": ("legmanip.evaluate", "evaluate a policy or baseline on a task"),
    "lookahead": ("legmanip.lookahead", "privileged ceiling: a policy's candidates tried in simulator copies"),
    "rerank": ("legmanip.rerank", "label a policy's candidates by lookahead, fit a ranker to choose among them"),
    "report": ("legmanip.report", "turn eval JSON files into a table and a bar plot"),
    "bench": ("legmanip.bench", "env steps per second and training updates per second"),
    "long-push": ("legmanip.long_horizon", "push an object to a distant goal, walking between pushes"),
}


def main(argv: list[str] | None = None) -> int:
    """Runs one `legmanip` subcommand and returns its exit code."""
    argv = list(sys.argv[1:] if argv is None else argv)
    os.environ.setdefault("MUJOCO_GL", "egl")
    os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
    parser = argparse.ArgumentParser(prog="legmanip", description=__doc__)
    parser.add_argument("command", choices=sorted(SUBCOMMANDS), help="; ".join(
        f"{name}: {text}" for name, (_, text) in sorted(SUBCOMMANDS.items())))
    if not argv or argv[0] in ("-h", "--help"):
        parser.print_help()
        return 0 if argv else 2
    args = parser.parse_args(argv[:1])
    module = importlib.import_module(SUBCOMMANDS[args.command][0])
    return int(module.main(argv[1:]) or 0)


if __name__ == "__main__":
    raise SystemExit(main())
