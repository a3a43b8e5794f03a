"""Command line: ``python -m legsim {generate,info,objects,crosscheck,bench} [--json]``."""

from __future__ import annotations

import argparse
import json
import os
import sys

import numpy as np


def info() -> dict:
    """Version, backends, robot summary and object sets."""
    from . import GO1, __version__, mjcf_path, urdf_path
    from .factory import BACKENDS
    from .objects import multi_test_names, multi_train_names

    return {
        "version": __version__,
        "backends": list(BACKENDS),
        "robot": {
            "name": GO1.name,
            "mass_kg": GO1.mass,
            "urdf_path": str(urdf_path()),
            "mjcf_path": str(mjcf_path()),
            "legs": list(GO1.leg_names),
            "joints": list(GO1.joint_names),
        },
        "object_sets": {"multi": {"train": len(multi_train_names()), "test": len(multi_test_names())}},
    }


def objects(name: str = "multi") -> dict:
    """Per object of set ``name``: split, extent (cm), mass (kg), centre-of-mass height (cm) and the tipping
    margin it rests with (cm, :func:`legsim.objects.resting_tip_margin`)."""
    from .objects import _resting_margin, object_set
    from .scene import polyhedron_inertia

    test = {o.name for o in object_set(name, "test")} if name == "multi" else set()
    rows = []
    for obj in object_set(name, "all"):
        verts = obj.vertex_array
        com, _ = polyhedron_inertia(verts, obj.face_array, obj.mass)
        rows.append({
            "name": obj.name,
            "split": ("test" if obj.name in test else "train") if name == "multi" else "all",
            "extent_cm": [round(100 * float(e), 2) for e in np.ptp(verts, axis=0)],
            "mass_kg": round(float(obj.mass), 4),
            "com_height_cm": round(100 * float(com[2] - verts[:, 2].min()), 2),
            "resting_tip_margin_cm": round(100 * _resting_margin(obj, com, max_rolls=100), 2),
        })
    return {"set": name, "objects": rows}


def _print(result: dict, as_json: bool) -> None:
    if as_json:
        print(json.dumps(result, indent=2))
        return
    for key, value in result.items():
        print(f"{key}: {value}")


def main(argv: list[str] | None = None) -> int:
    """Run one legsim command; with --json the result goes to stdout as JSON."""
    os.environ.setdefault("MUJOCO_GL", "egl")
    parser = argparse.ArgumentParser(prog="python -m legsim")
    sub = parser.add_subparsers(dest="command", required=True)
    gen = sub.add_parser("generate", help="regenerate the shipped go1.urdf / go1.xml from legsim.GO1")
    gen.add_argument("--out", default=None, help="directory (default: the package's assets)")
    for name, text in (("info", "version, backends, robot, object sets"),
                       ("objects", "per object: size, mass, centre-of-mass height, resting tipping margin"),
                       ("crosscheck", "MuJoCo vs PyBullet agreement checks"),
                       ("bench", "step / capture cost per backend")):
        p = sub.add_parser(name, help=text)
        p.add_argument("--json", action="store_true", help="print JSON")
    sub.choices["objects"].add_argument("--set", default="multi", help="'multi' or a directory of .obj meshes")
    args = parser.parse_args(argv)
    if args.command == "generate":
        from .generate import write_assets

        paths = write_assets(args.out)
        print(json.dumps({"written": [str(p) for p in paths]}))
        return 0
    if args.command == "info":
        _print(info(), args.json)
        return 0
    if args.command == "objects":
        result = objects(args.set)
        if args.json:
            print(json.dumps(result, indent=2))
        else:
            for row in result["objects"]:
                print(" ".join(f"{key}={value}" for key, value in row.items()))
        return 0
    if args.command == "crosscheck":
        from .crosscheck import run_crosscheck

        result = run_crosscheck()
        _print(result, args.json)
        return 0 if result["pass"] else 1
    if args.command == "bench":
        from .bench import run_bench

        _print(run_bench(), args.json)
        return 0
    return 2


if __name__ == "__main__":
    sys.exit(main())
