"""Probe: `legmanip eval` with the critic searching motions around the actor's at every (point, leg).

SEARCH_K perturbations (fixed, drawn once from seed 0, N(0, SEARCH_SIGMA) in the action's [-1, 1] units) are added
to the actor map; each candidate map passes the policy's map constraint (the tip shield's, where it is on) and is
scored by the critic (SEARCH_SCORE=q1: the first head, as the location choice scores; min: the twin minimum for
every candidate, the actor's included). Each pair keeps its best-scoring motion. Usage:
  SEARCH_K=32 SEARCH_SIGMA=0.1 python motion_search.py eval --task ... (legmanip's arguments)
"""
import os
import sys

import numpy as np
import torch

import pcpolicy
from pcpolicy.maps import apply_map_constraint, mask_scores, observation_indices, prepare_inputs
from pcpolicy.policy import _batch, as_observation, observation_to_tensors

K = int(os.environ.get("SEARCH_K", "32"))
SIGMA = float(os.environ.get("SEARCH_SIGMA", "0.1"))
SCORE = os.environ.get("SEARCH_SCORE", "q1")
OFFSETS = torch.as_tensor(np.random.default_rng(0).normal(0.0, SIGMA, size=(K, 1, 1, 3)), dtype=torch.float32)


@torch.no_grad()
def searched_maps(self, observation):
    obs = as_observation(observation)
    tensors = observation_to_tensors(_batch(obs), self.device)
    indices = observation_indices(tensors, self.config.network)
    inputs = prepare_inputs(tensors, self.config.network.flow_scale)
    actor_motion = self.actor(inputs, indices)  # (1, N_o, L, 3)
    features = self.critic.point_features(inputs, indices)  # (1, N_o, F)
    candidates = torch.cat([actor_motion, (actor_motion + OFFSETS).clamp(-1.0, 1.0)], dim=0)  # (K+1, N_o, L, 3)
    batch = {k: v.expand(len(candidates), *v.shape[1:]) for k, v in tensors.items()}
    candidates, allowed = apply_map_constraint(self.map_constraint, batch, candidates)
    feats = features.expand(len(candidates), *features.shape[1:])
    heads = self.critic.q_maps(feats, candidates, n_heads=None if SCORE == "min" else 1)
    q = torch.minimum(heads[0], heads[1]) if SCORE == "min" else heads[0]
    q = mask_scores(q, allowed)  # (K+1, N_o, L)
    best = q.argmax(dim=0)  # (N_o, L)
    motion = candidates.gather(0, best[None, ..., None].expand(1, *best.shape, 3))[0]
    scores = q.gather(0, best[None])[0]
    return scores.cpu().numpy(), motion.cpu().numpy()


pcpolicy.Policy.maps = searched_maps

if __name__ == "__main__":
    from legmanip.cli import main
    sys.exit(main(sys.argv[1:]))
