"""Probe: TD errors of a run's critic over its replay buffer, real transitions against relabelled ones.

A relabelled transition repeats the points of the real one it came from (stored earlier), so the first
occurrence of an observation's points is the real transition. Usage: python td_errors.py RUN_DIR
"""
import sys

import numpy as np
import torch

import pcpolicy
from pcpolicy.maps import apply_map_constraint, prepare_inputs
from pcpolicy.td3 import HybridReplayBufferSamples, critic_target_values

run = sys.argv[1]
model = pcpolicy.HybridTD3.load_training_state(f"{run}/checkpoint", None)
buffer = model.replay_buffer
n = buffer.pos if not buffer.full else buffer.buffer_size
pairs = [(t, e) for t in range(n) for e in range(buffer.n_envs)]  # in the order they were stored
seen, relabelled = set(), np.zeros(len(pairs), dtype=bool)
for k, (t, e) in enumerate(pairs):
    key = buffer.observations["object_points"][t, e].tobytes() + buffer.actions[t, e].tobytes()
    relabelled[k] = key in seen
    seen.add(key)
errors = []
for start in range(0, len(pairs), 64):
    chunk = np.array(pairs[start:start + 64])
    rows, buffer_env = chunk[:, 0], chunk[:, 1]

    def take(arrays, rows=rows, buffer_env=buffer_env):
        return {k: v[rows, buffer_env] for k, v in arrays.items()}

    def idx(arrays, rows=rows, buffer_env=buffer_env):
        return {k: torch.as_tensor(v[rows, buffer_env]).long() if buffer.index_shapes[k][1] == "index"
                else torch.as_tensor(v[rows, buffer_env]) for k, v in arrays.items()}

    data = HybridReplayBufferSamples(
        observations={k: torch.as_tensor(v) for k, v in take(buffer.observations).items()},
        actions=torch.as_tensor(buffer.actions[rows, buffer_env]),
        next_observations={k: torch.as_tensor(v) for k, v in take(buffer.next_observations).items()},
        dones=torch.as_tensor(buffer.dones[rows, buffer_env] * (1 - buffer.timeouts[rows, buffer_env])),
        rewards=torch.as_tensor(buffer.rewards[rows, buffer_env]),
        indices=idx(buffer.indices), next_indices=idx(buffer.next_indices))
    # the critic loss's pieces, without a gradient step
    with torch.no_grad():
        cfg = model.config
        next_inputs = prepare_inputs(data.next_observations, cfg.network.flow_scale)
        next_motion = model.actor_target(next_inputs, data.next_indices)
        next_motion, allowed = apply_map_constraint(None, data.next_observations, next_motion)
        q1n, q2n = model.critic_target(next_inputs, data.next_indices, next_motion)[:2]
        target = critic_target_values(data.rewards, data.dones, q1n, q2n, beta=model.beta, gamma=model.gamma,
                                      q_clamp=cfg.q_clamp, allowed=allowed)
        point = data.actions[:, 0].round().long()
        leg = data.actions[:, 1].round().long()
        features = model.critic.point_features(data.observations, data.indices, targets=point.unsqueeze(1))[:, 0]
        q = model.critic.q_at(features, data.actions[:, 2:], leg)[0]
    errors.append(np.stack([q.numpy(), target.numpy(), data.rewards.numpy(), data.dones.numpy()], 1))
e = np.concatenate(errors)
for name, mask in (("real", ~relabelled), ("relabelled", relabelled)):
    q, tgt, r, d = e[mask].T
    print(f"{name}: n={mask.sum()} mean r={r.mean():.3f} done={d.mean():.2f} Q={q.mean():.3f} target={tgt.mean():.3f} "
          f"mse={np.mean((q - tgt) ** 2):.3f} | r<-0.9 (falls): {(r < -0.9).mean():.3f}")
