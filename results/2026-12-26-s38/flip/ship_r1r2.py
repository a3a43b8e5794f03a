"""Ships the 10-member flip ensemble (flip/r1r2/ranker_r1r2.pt) as checkpoints/rankers/box-flip-push__ours.pt and
rewrites its card, every figure read from the eval files named in it (the previous ranker's figures kept under
`previous_ranker`).

Usage: python ship_r1r2.py
"""
import hashlib
import json
import shutil
import sys
from pathlib import Path

sys.path.insert(0, "tools")
from summarise_screens import load, mcnemar_p, paired  # noqa: E402

from legmanip import rerank  # noqa: E402

S36, S37, S38 = "results/2026-12-24-s36/flip", "results/2026-12-25-s37/flip", "results/2026-12-26-s38/flip"
RANKERS = Path("integration/src/legmanip/checkpoints/rankers")
NEW = Path(f"{S38}/r1r2/ranker_r1r2.pt")
BUNDLED = {0: "results/2026-12-22-s30/recheck/box-flip-push__ours__mujoco__full.json",
           1: "results/2026-12-24-s32/kp/kp450_box-flip-push_seed1_full40.json",
           2: "results/2026-12-22-s29/screens/bundled_box-flip-push_seed2_full40.json",
           3: "results/2026-12-24-s32/kp/bundled_box-flip-push_seed3_full40.json",
           4: "results/2026-12-24-s32/kp/bundled_box-flip-push_seed4_full40.json",
           5: f"{S37}/evals/bundled_seed5.json", 6: f"{S37}/evals/bundled_seed6.json"}
PREVIOUS = {s: f"{S36}/evals/r1fp10c0_seed{s}.json" for s in range(5)} | {
    s: f"{S37}/evals/r1c0_seed{s}.json" for s in (5, 6)} | {s: f"{S38}/evals/shipped_seed{s}.json" for s in range(7, 11)}
NEW_MUJOCO = {s: f"{S38}/evals/r1r2_seed{s}.json" for s in range(11)}
PYBULLET = {arm: {s: f"{S36 if s < 2 else S37}/pybullet/{arm}_seed{s}.json" for s in range(4)}
            for arm in ("bundled", "rerank")}
NEW_PYBULLET = {s: f"{S38}/pybullet/r1r2_seed{s}.json" for s in range(4)}


def wins(path):
    return sum(e["success"] for e in load(Path(path))["per_episode"])


def split(base, new, seeds):
    """Returns the paired comparison of the files `base[s]` and `new[s]` over `seeds`, as the card records it."""
    per_seed = [[wins(base[s]), wins(new[s])] for s in seeds]
    only = [paired(Path(base[s]), Path(new[s])) for s in seeds]
    only_base, only_new = sum(len(a) for a, _ in only), sum(len(b) for _, b in only)
    return {"seeds": list(seeds), "before": sum(a for a, _ in per_seed), "after": sum(b for _, b in per_seed),
            "of": 40 * len(seeds), "per_seed": per_seed, "lost": only_base, "gained": only_new,
            "mcnemar_p": round(mcnemar_p(only_base, only_new), 4)}


def main():
    card_path = RANKERS / "box-flip-push__ours.json"
    old = json.loads(card_path.read_text())
    members = rerank.load_rankers(NEW)
    fits = sorted({m.provenance["states"] for m in members})
    shutil.copyfile(NEW, RANKERS / "box-flip-push__ours.pt")
    card = {
        "ranker": old["ranker"],
        "sha256": hashlib.sha256(NEW.read_bytes()).hexdigest(),
        "kind": "legmanip.CandidateRankers: an ensemble of 10 CandidateRanker MLPs (width 64): session 36's five "
                "(seeds 0-4, fitted on rounds 0-1) and session 37's five (seeds 0-4, fitted on rounds 0-2)",
        "members": len(members),
        "proposer": old["proposer"], "proposer_sha256": old["proposer_sha256"],
        "serves": old["serves"], "default_for": old["default_for"], "acts_with": old["acts_with"],
        "command": "the members of results/2026-12-24-s36/flip/ranker_r1_fp10.pt (the previous shipped ranker) and "
                   "results/2026-12-25-s37/flip/ranker_r2_fp10.pt in one file (rerank.save_rankers; "
                   "results/2026-12-26-s38/commands.sh); each made by `legmanip rerank fit --data <its files> "
                   "--members 5 --flip-penalty 0.10` (defaults: --epochs 60 --win-bonus 0.10 --dead-end 0.0 --width 64)",
        "data": {
            "fits": [{"states": fits[0], "files": old["data"]["files"], "commands": old["data"]["commands"]},
                     {"states": fits[1], "files": old["data"]["files"] + [
                         "round 2 (going on from the previous shipped ranker's choice at caution 0): seeds 205 and "
                         "206, 80 episodes each (654 states)"], "commands": "results/2026-12-25-s37/commands.sh"}],
            "objects": "random boxes of box-flip-push's training episodes (seeds 201-206; the eval seeds are 0-10)",
            "labels": old["data"]["labels"],
        },
        "held_out_object_folds": {"round_0_1_members": old["held_out_object_folds"],
                                  "round_0_2_members": "results/2026-12-25-s37/flip/ranker_r2_fp10.folds.log "
                                                       "(one-step regret 1.48 / 1.78 / 1.47 cm against the policy "
                                                       "pick's 2.27 / 2.43 / 2.30)"},
        "measured": {
            "how": "MuJoCo, full fidelity, 40 episodes per seed, the bundled flip policy with its acts_with, paired on "
                   "the same episodes; 'before' is the arm named",
            "against_the_policy_alone": split(BUNDLED, NEW_MUJOCO, range(7)),
            "against_the_previous_ranker": split(PREVIOUS, NEW_MUJOCO, range(11)),
            "fresh_seeds_7_10_against_the_previous_ranker": split(PREVIOUS, NEW_MUJOCO, range(7, 11)),
            "note": "the ensemble was chosen on seeds 0-6 (188 against 181 of 280); seeds 7-10 were first run after "
                    "that choice, both arms the same day",
            "pybullet_against_the_policy_alone": split(PYBULLET["bundled"], NEW_PYBULLET, range(4)),
            "pybullet_against_the_previous_ranker": split(PYBULLET["rerank"], NEW_PYBULLET, range(4)),
            "files": "results/2026-12-26-s38/flip/evals/r1r2_seed*.json, shipped_seed*.json, pybullet/r1r2_seed*.json "
                     "(the baselines' files: ship_r1r2.py)",
        },
        "previous_ranker": {"sha256": old["sha256"], "kind": old["kind"], "measured": old["measured"]},
        "acting": old["acting"],
    }
    card_path.write_text(json.dumps(card, indent=1) + "\n")
    print(json.dumps(card["measured"], indent=1))


if __name__ == "__main__":
    main()
