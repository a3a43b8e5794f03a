"""Command line: `python -m ptreg {train-rpmnet, eval, bench}`."""

from __future__ import annotations

import argparse
import json
import shlex
import sys


def _train(args: argparse.Namespace) -> int:
    from .rpmnet import default_config
    from .train import TrainConfig, train

    config = TrainConfig(
        steps=args.steps, batch_size=args.batch_size, lr=args.lr, max_angle_deg=args.max_angle_deg,
        task_fraction=args.task_fraction,
        seed=args.seed, max_minutes=args.max_minutes, val_every=args.val_every, save_every=args.save_every,
    )
    command = "python -m ptreg " + " ".join(shlex.quote(a) for a in sys.argv[1:])
    summary = train(config, default_config(), workdir=args.workdir, ship_dir=args.ship_dir, command=command,
                    threads=args.threads, init_from=args.init_from)
    print(json.dumps(summary))
    return 0


def _eval(args: argparse.Namespace) -> int:
    from .evaluate import evaluate

    methods = [m.strip() for m in args.methods.split(",") if m.strip()]
    opts = {}
    if args.rotations:
        opts["rotations"] = args.rotations
    if args.chamfer_weight is not None:
        opts["chamfer_weight"] = args.chamfer_weight
    if args.checkpoint:
        opts["checkpoint"] = args.checkpoint
    table = evaluate(methods, n=args.n, seed=args.seed, objects_dir=args.objects, progress=not args.json, **opts)
    if args.json:
        print(json.dumps(table))
    else:
        _print_table(table)
    return 0


def _print_table(table: dict) -> None:
    print(f"{'method':<22}{'success':>9}{'rot med':>9}{'rot mean':>10}{'t med mm':>10}{'t mean mm':>11}{'ms/call':>9}")
    for name, row in table["methods"].items():
        print(f"{name:<22}{row['success_rate']:>9.2f}{row['rot_err_deg']['median']:>9.2f}{row['rot_err_deg']['mean']:>10.2f}"
              f"{1000 * row['trans_err_m']['median']:>10.2f}{1000 * row['trans_err_m']['mean']:>11.2f}"
              f"{row['ms_per_call']:>9.1f}")


def _bench(args: argparse.Namespace) -> int:
    from .evaluate import bench

    methods = [m.strip() for m in args.methods.split(",") if m.strip()]
    result = bench(methods, n=args.n, seed=args.seed)
    print(json.dumps(result) if args.json else json.dumps(result, indent=1))
    return 0


def main(argv: list[str] | None = None) -> int:
    """Parse arguments and run the chosen command."""
    parser = argparse.ArgumentParser(prog="python -m ptreg", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)

    tr = sub.add_parser("train-rpmnet", help="train RPM-Net on generated partial views (resumes from --workdir)")
    tr.add_argument("--workdir", default="runs/ptreg_rpmnet")
    tr.add_argument("--ship-dir", default=None, help="also copy rpmnet.pt/.json here at every save")
    tr.add_argument("--steps", type=int, default=4000)
    tr.add_argument("--batch-size", type=int, default=16)
    tr.add_argument("--lr", type=float, default=1e-3)
    tr.add_argument("--max-angle-deg", type=float, default=70.0)
    tr.add_argument("--task-fraction", type=float, default=0.0,
                    help="share of pairs (and validation cases) with the tasks' goal transforms (yaw +-180, flips)")
    tr.add_argument("--init-from", default=None, help="start a new run from these RPM-Net weights (fine-tune)")
    tr.add_argument("--max-minutes", type=float, default=75.0, help="stop (and save) after this much training time")
    tr.add_argument("--val-every", type=int, default=250)
    tr.add_argument("--save-every", type=int, default=100)
    tr.add_argument("--threads", type=int, default=1)
    tr.add_argument("--seed", type=int, default=0)
    tr.set_defaults(func=_train)

    ev = sub.add_parser("eval", help="registration benchmark generated on the fly")
    ev.add_argument("--methods", default="icp,fpfh,kiss,rpmnet,multi-rpmnet")
    ev.add_argument("--n", type=int, default=100)
    ev.add_argument("--seed", type=int, default=0)
    ev.add_argument("--objects", default=None, help="directory of .obj meshes (metres) instead of held-out shapes")
    ev.add_argument("--rotations", default=None, help="hypothesis set for multi-: cube24 (default) or random6")
    ev.add_argument("--chamfer-weight", type=float, default=None)
    ev.add_argument("--checkpoint", default=None, help="RPM-Net checkpoint (default: the shipped one)")
    ev.add_argument("--json", action="store_true")
    ev.set_defaults(func=_eval)

    be = sub.add_parser("bench", help="milliseconds per call of each method and of the processing functions")
    be.add_argument("--methods", default="icp,fpfh,kiss,rpmnet,multi-rpmnet,multi-rpmnet+icp")
    be.add_argument("--n", type=int, default=10)
    be.add_argument("--seed", type=int, default=0)
    be.add_argument("--json", action="store_true")
    be.set_defaults(func=_bench)

    args = parser.parse_args(argv)
    return args.func(args)


if __name__ == "__main__":
    raise SystemExit(main())
