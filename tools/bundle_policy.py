"""Copies a training run's policy into legmanip's package data, with how it was made recorded beside it.

    python tools/bundle_policy.py RUN_DIR NAME [--policy PATH] [--env-steps N] [--eval JSON ...] [--note TEXT]
        [--acts-with-executor NAME=VALUE ...] [--acts-with-tip-shield]

RUN_DIR is a `legmanip train --out` directory (policy.pt, train_config.json, evals.jsonl, tb/progress*.csv);
NAME is the file stem under integration/src/legmanip/checkpoints, e.g. `box-push-random__ours` (eval and the
demo look up `{task}__{method}.pt`, then `any__{method}.pt`). Writes NAME.pt and NAME.json.
"""

from __future__ import annotations

import argparse
import csv
import hashlib
import json
import shutil
from pathlib import Path

CHECKPOINTS = Path(__file__).resolve().parents[1] / "integration" / "src" / "legmanip" / "checkpoints"


def _last_progress_row(run: Path, up_to_steps: int | None = None) -> dict:
    """The last logged training row of a run, or the last at or before `up_to_steps` env steps (for a policy
    picked from before the run's end, whose record must not show what the run did after it)."""
    rows = []
    for path in sorted((run / "tb").glob("progress*.csv")):
        with open(path) as handle:
            rows.extend(csv.DictReader(handle))
    rows = [r for r in rows if r.get("time/total_timesteps")]
    if up_to_steps is not None:
        rows = [r for r in rows if int(r["time/total_timesteps"]) <= up_to_steps]
    return max(rows, key=lambda r: int(r["time/total_timesteps"])) if rows else {}


def _continuations(run: Path, up_to_steps: int | None = None) -> list[dict]:
    """The run's resumes (`resumes.jsonl`), those before `up_to_steps` env steps where it is given."""
    path = run / "resumes.jsonl"
    resumes = [json.loads(line) for line in path.read_text().splitlines() if line] if path.exists() else []
    return [r for r in resumes if up_to_steps is None or r.get("at_steps", 0) < up_to_steps]


def _training_evals(run: Path, up_to_steps: int | None = None) -> list[dict]:
    """The run's periodic evaluations (`evals.jsonl`), those at or before `up_to_steps` env steps where it is given."""
    path = run / "evals.jsonl"
    evals = [json.loads(line) for line in path.read_text().splitlines() if line] if path.exists() else []
    return [e for e in evals if up_to_steps is None or e.get("steps", 0) <= up_to_steps]


#: What a record keeps of each `legmanip eval` JSON: its headline, not the per-episode rows (the file named by
#: `source` holds those), so that records stay small as fine-tunes chain through `init_from`.
EVAL_HEADLINE = ("task", "method", "sim", "fidelity", "seed", "split", "checkpoint_sha256", "executor_overrides",
                 "tip_shield", "reach_filter", "episodes", "success_rate", "ci95", "mean_final_flow_m", "mean_steps",
                 "falls", "unreachable", "versions")


def eval_headline(result: dict, source: str | None = None) -> dict:
    """Returns an eval result's headline fields, its successes by object ("won/episodes") and its source file."""
    from legmanip.report import per_object  # the report's tally; legmanip is what this tool bundles for

    headline = {key: result[key] for key in EVAL_HEADLINE + ("by_object", "source") if key in result}
    if result.get("per_episode"):
        headline["by_object"] = {name: f"{w}/{n}" for name, (w, n) in sorted(per_object(result).items())}
    if source is not None:
        headline["source"] = source
    return headline


def _shrunk(record: dict) -> dict:
    """A bundle record with its evaluations (and those of the records it chains to) cut to their headlines."""
    record = dict(record)
    record["evaluations"] = [eval_headline(e) for e in record.get("evaluations", [])]
    if isinstance(record.get("init_from"), dict) and isinstance(record["init_from"].get("record"), dict):
        record["init_from"] = record["init_from"] | {"record": _shrunk(record["init_from"]["record"])}
    return record


def _init_from(config: dict) -> dict | None:
    """The policy a fine-tuning run started from (`train --init-from`), with its own record where it has one.

    The record beside the path is attached only if it is that policy's (same sha256): a bundled file a run
    started from may since have been replaced, by this very run's policy when it is bundled again."""
    start = config.get("init_from")
    if not start:
        return None
    record_path = Path(start["path"]).with_suffix(".json")
    if record_path.exists():
        record = json.loads(record_path.read_text())
        if record.get("sha256") == start.get("sha256"):
            return start | {"record": _shrunk(record)}
        return start | {"record": None, "record_note": f"{record_path} now describes another policy "
                                                      f"(sha256 {str(record.get('sha256'))[:8]}...), not this one"}
    return start


def append_history(path: Path, name: str, sha256: str, legmanip_version: str) -> None:
    """Adds a file to bundled name `name`'s history (`legmanip report` tells rows of earlier files from it); a file
    the name holds already (the same sha256 as its last) is not added again."""
    history = json.loads(path.read_text())
    files = history["files"].setdefault(name, [])
    if not files or files[-1]["sha256"] != sha256:
        files.append({"sha256": sha256, "legmanip": legmanip_version})
    path.write_text(json.dumps(history, indent=2) + "\n")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("run", type=Path)
    parser.add_argument("name")
    parser.add_argument("--note", default="")
    parser.add_argument("--policy", type=Path, default=None,
                        help="the policy file to ship (default RUN/policy.pt; e.g. RUN/checkpoint/policy.pt for a "
                             "run stopped at a checkpoint)")
    parser.add_argument("--eval", type=Path, nargs="*", default=[],
                        help="`legmanip eval --out` JSON files of this policy, recorded beside it")
    parser.add_argument("--env-steps", type=int, default=None,
                        help="env steps of the policy (default: the last logged row, which can lag a few steps); the "
                             "record's last rollout and resumes are then those up to it")
    parser.add_argument("--acts-with-executor", action="append", default=[], metavar="NAME=VALUE",
                        help="an executor setting the policy acts with (repeatable; recorded as acts_with, which "
                             "`legmanip eval` applies to the bundled policy), e.g. contact_standoff_m=0.023")
    parser.add_argument("--acts-with-tip-shield", action="store_true",
                        help="the policy acts under legmanip.tip_shield.TipShield (recorded as acts_with)")
    args = parser.parse_args()
    from legmanip.env import parse_executor_overrides  # checks the names and values

    acts_with_executor = dict(parse_executor_overrides(args.acts_with_executor))

    policy = args.policy or args.run / "policy.pt"
    config = json.loads((args.run / "train_config.json").read_text())
    evals = _training_evals(args.run, args.env_steps)
    last = _last_progress_row(args.run, args.env_steps)

    CHECKPOINTS.mkdir(parents=True, exist_ok=True)
    target = CHECKPOINTS / f"{args.name}.pt"
    shutil.copyfile(policy, target)
    record = {
        "checkpoint": target.name,
        "sha256": hashlib.sha256(target.read_bytes()).hexdigest(),
        "command": config["command"],
        "resume": "the same command with --resume continues from RUN/checkpoint (model, optimisers, replay "
                  "buffer, counters)",
        "task": config["task"], "method": config["method"], "fidelity": config["fidelity"], "sim": config["sim"],
        "seed": config["seed"], "env_steps": args.env_steps or int(last.get("time/total_timesteps", config["steps"])),
        "n_envs": config["n_envs"], "network": config["network"], "proxy_dt": config["proxy_dt"],
        "learning_starts": config["learning_starts"], "lateral_offset_m": config.get("lateral_offset_m"),
        "prior": config.get("prior"), "prior_fraction": config.get("prior_fraction"),
        "tip_shield_in_training": config.get("tip_shield"),
        "map_constraint_in_training": config.get("map_constraint"),  # `train --map-constraint` (legmanip 0.1.33)
        "executor_overrides_in_training": config.get("executor_overrides"),
        "step_cost_in_training": config.get("step_cost"),
        "acts_with": ({"executor": acts_with_executor, "tip_shield": args.acts_with_tip_shield}
                      if acts_with_executor or args.acts_with_tip_shield else None),
        "versions": config["legmanip"],
        "init_from": _init_from(config),
        "training_evals": evals,
        "continuations": _continuations(args.run, args.env_steps),
        "evaluations": [eval_headline(json.loads(path.read_text()), str(path)) for path in args.eval],
        "last_rollout": {k: last[k] for k in ("rollout/success_rate", "rollout/ep_rew_mean") if k in last},
        "note": args.note,
    }
    (CHECKPOINTS / f"{args.name}.json").write_text(json.dumps(record, indent=2) + "\n")
    import legmanip  # the tree the file is bundled into (its version is bumped after the evaluations, if at all)

    append_history(CHECKPOINTS / "history.json", args.name, record["sha256"], legmanip.__version__)
    print(json.dumps({"wrote": [str(target), str(CHECKPOINTS / f"{args.name}.json"),
                                str(CHECKPOINTS / "history.json")]}))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
