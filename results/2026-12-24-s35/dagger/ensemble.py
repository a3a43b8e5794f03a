"""A cautious chooser: an ensemble of rankers (legmanip.rerank.fit_ranker, seeds 0..K-1, the same labels), each
candidate scored by the members' mean predicted progress minus CAUTION times their spread; the policy's own pick
is kept unless another candidate's lower bound beats the pick's mean.

  python ensemble.py fit K OUT_PREFIX DATA.npz ...            (writes OUT_PREFIX_{0..K-1}.pt)
  [CAUTION=1] python ensemble.py eval TASK SEED OUT.json RANKER.pt ...   (40 episodes, as legmanip eval --rerank)
"""

import json
import os
import sys

import numpy as np

from legmanip import rerank
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import (acting_stack, bundled_acting_settings, bundled_checkpoint, make_policy, run_episodes,
                               summarise)

CAUTION = float(os.environ.get("CAUTION", "1"))


class CautiousChoice(rerank.RankedChoice):
    def __init__(self, proposer, env, rankers):
        super().__init__(proposer, env, rankers[0])
        self.rankers = rankers

    def act(self, observation):
        candidates = rerank.lookahead_candidates(self.env, self.proposer, n_pairs=self.n_pairs)
        legs, scale = self.env.config.legs, self.env.executor_config.motion_scale_m
        scores = np.stack([r.predicted_progress_cm(self.env.observation, candidates, legs, scale) for r in self.rankers])
        mean, spread = scores.mean(0), scores.std(0)
        lower = mean - CAUTION * spread
        k = int(np.argmax(lower))
        k = k if k > 0 and lower[k] > mean[0] else 0
        self.acts += 1
        self.overrides += int(k > 0)
        return candidates[k]


def main():
    if sys.argv[1] == "fit":
        k, prefix, paths = int(sys.argv[2]), sys.argv[3], sys.argv[4:]
        labels = rerank.load_labels(paths)
        for seed in range(k):
            ranker = rerank.fit_ranker(labels, seed=seed)
            ranker.provenance["data"] = paths
            ranker.save(f"{prefix}_{seed}.pt")
        return
    task, seed, out, paths = sys.argv[2], int(sys.argv[3]), sys.argv[4], sys.argv[5:]
    checkpoint = bundled_checkpoint(task, "ours")
    executor, tip_shield = bundled_acting_settings(checkpoint)
    env = LegManipEnv(EnvConfig(task=task, fidelity="full", legs=("FL", "FR"),
                                task_overrides=(("object_split", "test"),), executor_overrides=executor))
    proposer = acting_stack(make_policy("ours", task, checkpoint, seed, env.executor_config.motion_scale_m), "ours",
                            env, tip_shield=tip_shield, reach_filter=False).policy
    chooser = CautiousChoice(proposer, env, [rerank.CandidateRanker.load(p) for p in paths])
    outcomes = run_episodes(env, chooser, 40, seed)
    env.close()
    result = summarise(outcomes, task=task, method="ours", sim="mujoco", fidelity="full", seed=seed, split="test",
                       rerank={"ensemble": paths, "caution": CAUTION, **chooser.stats()})
    with open(out, "w") as f:
        json.dump(result, f, indent=1)
    print(out, round(40 * result["success_rate"]), chooser.stats())


if __name__ == "__main__":
    main()
