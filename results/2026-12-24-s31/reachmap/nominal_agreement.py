"""Is the leg's reach a function of the observation alone? Over every (point, leg) pair of each observation: the true
reach test (the env's robot state now) against the same test from one nominal stand (the first episode's, after
reset), and against legmanip.reach_map's grid built at that stand in cells of RES m (ReachMapConstraint; where the
grid allows no pair the constraint falls back to all, which counts here as disagreement).

Episodes are played by the task's bundled policy behind the reachability filter, acting with its record's settings
(full fidelity, MuJoCo). Also per observation: the time the true test took, and how far the stand has moved (joint
angles, base height) from the nominal one.
  python results/2026-12-24-s31/reachmap/nominal_agreement.py TASK EPISODES SEED RES
"""

import json
import sys
import time

import numpy as np
import torch

import legctl
import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import bundled_acting_settings, bundled_checkpoint
from legmanip.executor import foot_centre_targets, to_controller_state
from legmanip.reach_filter import ReachabilityFilter, scored_maps
from legmanip.reach_map import ReachGrid, ReachMapConstraint
from legmanip.tip_shield import TipShield

task, episodes, seed, resolution = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), float(sys.argv[4])
overrides = (("object_split", "test"),) if task.startswith("multi") else ()
checkpoint = bundled_checkpoint(task, "ours")
executor_settings, tip_shield = bundled_acting_settings(checkpoint)
env = LegManipEnv(EnvConfig(task=task, fidelity="full", legs=("FL", "FR"), task_overrides=overrides,
                            executor_overrides=executor_settings))
policy = pcpolicy.Policy.from_checkpoint(checkpoint)
wrapped = TipShield(policy) if tip_shield else policy
actor = ReachabilityFilter(wrapped, env)
executor = env.executor
nominal = None
rows = []
for episode in range(episodes):
    obs, _ = env.reset(seed=seed * 1000 + episode)
    done, step = False, 0
    while not done:
        observation = pcpolicy.Observation.from_dict(obs)
        state = to_controller_state(env.scene.sim.state())
        if nominal is None:
            nominal = state
            t0 = time.perf_counter()
            grid = ReachGrid.build(executor.model, executor.controller_config, nominal, policy.legs,
                                   low_m=(0.0, -0.35, -0.34), high_m=(0.65, 0.35, 0.04), resolution_m=resolution)
            print(json.dumps({"grid_build_s": round(time.perf_counter() - t0, 1), "cells": grid.reached.shape}))
            constraint = ReachMapConstraint(grid, standoff_m=executor.config.contact_standoff_m,
                                            precontact_offset_m=executor.controller_config.precontact_offset,
                                            motion_scale_m=executor.config.motion_scale_m)
        _, motions = scored_maps(wrapped, observation)
        points = observation.object_points.astype(np.float64)
        pushes = motions.astype(np.float64) * executor.config.motion_scale_m
        true_mask, nominal_mask, seconds = [], [], 0.0
        for j, leg in enumerate(policy.legs):
            t0 = time.perf_counter()
            true_mask.append(env.reachable_actions(leg, np.arange(len(points)), motions[:, j]))
            seconds += time.perf_counter() - t0
            targets = foot_centre_targets(points, pushes[:, j], executor.config.contact_standoff_m)
            nominal_mask.append(legctl.reachable_contacts(executor.model, executor.controller_config, nominal, leg,
                                                          targets, pushes[:, j]))
        true_mask, nominal_mask = np.stack(true_mask, 1), np.stack(nominal_mask, 1)
        grid_mask = constraint({"object_points": torch.as_tensor(points[None])}, torch.as_tensor(motions[None]))[1]
        grid_mask = grid_mask[0].numpy()
        rows.append({"episode": episode, "step": step, "seconds": round(seconds, 3),
                     "reachable": int(true_mask.sum()), "nominal_reachable": int(nominal_mask.sum()),
                     "disagree": int((true_mask != nominal_mask).sum()),
                     "grid_reachable": int(grid_mask.sum()), "grid_disagree": int((true_mask != grid_mask).sum()),
                     "grid_false_reach": int((grid_mask & ~true_mask).sum()),
                     "dq_max_rad": round(float(np.abs(state.q - nominal.q).max()), 4),
                     "dz_m": round(float(state.base_pos[2] - nominal.base_pos[2]), 4)})
        print(json.dumps(rows[-1]), flush=True)
        action = pcpolicy.spaces.encode_action(actor.act(observation), env.config.legs)
        obs, _, terminated, truncated, _ = env.step(action)
        done, step = terminated or truncated, step + 1
env.close()
pairs = 2 * 400 * len(rows)
print(json.dumps({"task": task, "observations": len(rows), "pairs": pairs,
                  "disagree": sum(r["disagree"] for r in rows),
                  "observations_with_disagreement": sum(r["disagree"] > 0 for r in rows),
                  "grid_disagree": sum(r["grid_disagree"] for r in rows),
                  "grid_false_reach": sum(r["grid_false_reach"] for r in rows),
                  "true_unreachable": sum(800 - r["reachable"] for r in rows), "resolution_m": resolution,
                  "mean_true_test_s": round(float(np.mean([r["seconds"] for r in rows])), 3)}))
