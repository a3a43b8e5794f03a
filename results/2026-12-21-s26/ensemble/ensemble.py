"""Probe: `legmanip eval` with a critic ensemble. ENSEMBLE=A.pt,B.pt,... (the run's own policy is not added).
Every pair (object point, leg) gets one candidate motion from each policy's actor; each candidate is scored by
every policy's first critic, standardised by that critic's scores of its own actor's map (mean, std over the
pairs), and the scores are averaged over critics. Each pair keeps its best candidate; the reachability filter then
walks that ranking as usual. Usage: ENSEMBLE=... python ensemble.py eval --task ... (legmanip's arguments)
"""
import os
import sys

import numpy as np
import torch

import pcpolicy
import legmanip.evaluate as evaluate
from pcpolicy.maps import observation_indices, observation_to_tensors, prepare_inputs
from pcpolicy.policy import _batch, as_observation

PATHS = [p for p in os.environ["ENSEMBLE"].split(",") if p]


class CriticEnsemble(pcpolicy.PointCloudPolicy):
    def __init__(self, paths):
        self.policies = [pcpolicy.Policy.from_checkpoint(p) for p in paths]
        self.legs = self.policies[0].legs
        assert all(p.legs == self.legs for p in self.policies)

    @torch.no_grad()
    def scored_maps(self, observation):
        obs = as_observation(observation)
        motions, features = [], []
        for policy in self.policies:
            tensors = observation_to_tensors(_batch(obs), policy.device)
            indices = observation_indices(tensors, policy.config.network)
            inputs = prepare_inputs(tensors, policy.config.network.flow_scale)
            motions.append(policy.actor(inputs, indices))
            features.append(policy.critic.point_features(inputs, indices))
        z = torch.zeros(len(motions), *motions[0].shape[1:3])  # (candidates, N_o, L)
        for policy, feature, own in zip(self.policies, features, motions, strict=True):
            own_q = policy.critic.q_maps(feature, own, n_heads=1)[0][0]
            mean, std = own_q.mean(), own_q.std().clamp_min(1e-6)
            for j, motion in enumerate(motions):
                z[j] += (policy.critic.q_maps(feature, motion, n_heads=1)[0][0] - mean) / std
        z /= len(self.policies)
        best = z.argmax(dim=0)  # (N_o, L)
        stacked = torch.cat(motions, dim=0)  # (candidates, N_o, L, 3)
        motion = stacked.gather(0, best[None, ..., None].expand(1, *best.shape, 3))[0]
        return z.gather(0, best[None])[0].double().numpy(), motion.numpy()

    def act(self, observation):
        scores, motions = self.scored_maps(observation)
        point, leg = np.unravel_index(int(np.argmax(scores)), scores.shape)
        return pcpolicy.Action(leg=self.legs[int(leg)], point_index=int(point), motion=motions[point, leg])

    def critic_map(self, observation):
        return self.scored_maps(observation)[0]


_make_policy = evaluate.make_policy


def make_policy(method, task, checkpoint, seed, motion_scale_m):
    return CriticEnsemble(PATHS) if method == "ours" else _make_policy(method, task, checkpoint, seed, motion_scale_m)


evaluate.make_policy = make_policy

if __name__ == "__main__":
    from legmanip.cli import main
    sys.exit(main(sys.argv[1:]))
