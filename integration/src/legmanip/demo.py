"""`legmanip demo`: one `box-push-random` episode in MuJoCo at full fidelity, with a video and a critic-map figure.

The learned policy is the bundled one; where no learned policy ships yet for the task, the demo says so
and runs the paper's planning baseline through the same loop (camera, perception, the FSM controller)
instead, so that what exists is shown and nothing is pretended.

The episode is episode `--episode` (default 0) of `legmanip eval --seed SEED`, drawn and reset as eval does, so the
demo replays one row of an evaluation's `per_episode` list.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import (
    acting_stack,
    add_walking_arguments,
    bundled_acting_settings,
    bundled_checkpoint,
    bundled_checkpoint_of_run,
    choose_or_walk,
    make_policy,
    reset_to_episode,
    walking_settings,
)
from legmanip.methods import method_legs
from legmanip.reach_filter import ReachabilityFilter


def critic_map_figure(observation: pcpolicy.Observation, action: pcpolicy.Action, path: Path,
                      q_map: np.ndarray | None, motion_scale_m: float, title: str) -> Path:
    """Writes the paper's Figure 9 view: object points coloured by Q (or by goal-flow length without a critic),
    the goal cloud, the chosen contact point and its motion arrow, seen from above and from the side."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    points = observation.object_points
    goal = points + observation.goal_flow
    if q_map is not None:
        legs = list(getattr(action, "legs", ())) or None
        column = 0 if q_map.ndim == 1 else (legs.index(action.leg) if legs else 0)
        colour = np.asarray(q_map if q_map.ndim == 1 else q_map[:, column], dtype=np.float64)
        label = f"Q ({action.leg})"
        if not np.isfinite(colour).all():  # -inf: pairs a map constraint (the tip shield) rules out
            colour = np.where(np.isfinite(colour), colour, np.nan)
            label += "; grey: ruled out"
    else:
        colour = np.linalg.norm(observation.goal_flow, axis=1)
        label = "goal flow (m) — no critic: planning baseline"
    contact = points[action.point_index]
    motion = np.asarray(action.motion) * motion_scale_m
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6), layout="constrained")
    for ax, (i, j, name) in zip(axes, ((0, 1, "top view (x, y)"), (0, 2, "side view (x, z)")), strict=True):
        ax.scatter(goal[:, i], goal[:, j], s=4, c="tab:blue", alpha=0.35, label="goal cloud")
        sc = ax.scatter(points[:, i], points[:, j], s=6, c=colour, label="observed object", plotnonfinite=True,
                        cmap=matplotlib.colormaps["viridis"].with_extremes(bad="lightgrey"))
        ax.scatter([contact[i]], [contact[j]], s=80, c="red", marker="*", label="chosen contact")
        end = (contact[i] + motion[i], contact[j] + motion[j])
        # The arrow's head may lie beyond the clouds: widen the limits to it, or matplotlib clips the arrow away.
        ax.update_datalim([end])
        ax.autoscale_view()
        ax.annotate("", xy=end, xytext=(contact[i], contact[j]), annotation_clip=False,
                    arrowprops=dict(arrowstyle="->", color="red", lw=2))
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_title(name)
        ax.set_xlabel("x (m, base frame)")
        ax.set_ylabel(("y" if j == 1 else "z") + " (m, base frame)")
    fig.colorbar(sc, ax=axes, label=label, shrink=0.8)
    axes[0].legend(fontsize=7, loc="best")
    fig.suptitle(title)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def write_video(frames: list[np.ndarray], path: Path, fps: int = 25) -> Path:
    """Writes RGB frames (H, W, 3) uint8 as an animated GIF."""
    import imageio.v3 as iio

    if not frames:
        raise ValueError("no frames were recorded")
    path.parent.mkdir(parents=True, exist_ok=True)
    iio.imwrite(path, np.stack(frames), duration=1000 / fps, loop=0)
    return path


def main(argv: list[str] | None = None) -> int:
    """Runs one episode, writes out/demo.gif, out/critic_map.png and out/demo.json, prints the summary."""
    parser = argparse.ArgumentParser(prog="legmanip demo", description=__doc__)
    parser.add_argument("--task", default="box-push-random")
    parser.add_argument("--sim", default="mujoco", choices=("mujoco", "pybullet"))
    parser.add_argument("--fidelity", default="full", choices=("full", "proxy"))
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--episode", type=int, default=0,
                        help="which episode of `legmanip eval --seed SEED` to run (its index there)")
    parser.add_argument("--checkpoint", default=None)
    parser.add_argument("--out", type=Path, default=Path("out"))
    parser.add_argument("--no-reach-filter", action="store_true",
                        help="act on the critic map's top pair even where the leg cannot reach it")
    add_walking_arguments(parser)  # as `legmanip eval`'s
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    if args.episode < 0:
        parser.error(f"--episode must be >= 0, got {args.episode}")
    started = time.perf_counter()

    # The policy: the bundled learned one, else the planning baseline (said plainly)
    checkpoint = args.checkpoint or bundled_checkpoint(args.task, "ours")
    method = "ours" if checkpoint else "planning"
    note = (f"learned policy {checkpoint}" if args.checkpoint else "bundled learned policy" if checkpoint else
            "no learned policy is bundled for this task yet: running the planning baseline through the same "
            "camera, perception and controller loop")
    # A bundled policy acts with the executor settings and shield its record says it was measured with, as in eval
    bundled = bundled_checkpoint_of_run(args.task, method, args.checkpoint)
    executor_overrides, tip_shield = bundled_acting_settings(bundled)
    walk_closer, executor_overrides, walk_heading, recentre_m = walking_settings(parser, args, executor_overrides,
                                                                                 bundled)
    config = EnvConfig(task=args.task, sim=args.sim, fidelity=args.fidelity, legs=method_legs(method),
                       executor_overrides=executor_overrides,
                       walk_heading=walk_heading)
    learned = make_policy(method, args.task, checkpoint, args.seed, config.executor_config().motion_scale_m)

    # One episode, recording frames during every primitive and walk
    env = LegManipEnv(config, render_mode="rgb_array")
    stack = acting_stack(learned, method, env, tip_shield=tip_shield, reach_filter=not args.no_reach_filter)
    policy = stack.policy
    obs, info, _ = reset_to_episode(env, args.seed, args.episode)
    frames = [env.sim.render(320, 240)]
    figure = None
    steps, walks, walked, flows = 0, 0, False, [info["mean_flow_m"]]
    done = info["is_success"]
    while not done:
        observation = pcpolicy.Observation.from_dict(obs)
        action, walk = choose_or_walk(env, policy, observation, walk_closer and not walked, recentre_m)
        if walk is not None:
            # Walked closer: choose again, as `legmanip eval`
            frames.extend(env.frames)
            walks, walked = walks + 1, True
            if walk["fell"] or walk["lost_sight"]:
                info = info | {"is_success": False, "mean_flow_m": env.mean_flow()}  # the episode ends here
                break
            obs = env.observation.to_dict()
            continue
        walked = False
        if figure is None:
            # the map the policy acted on: under the shield, the pairs it rules out are -inf
            q_map = stack.scorer.critic_map(observation) if stack.scorer is not None else None
            figure = critic_map_figure(observation, action, args.out / "critic_map.png", q_map,
                                       config.executor_config().motion_scale_m,
                                       f"{args.task}, step 1: {method} ({args.sim}, {args.fidelity})")
        obs, _, terminated, truncated, info = env.step(pcpolicy.spaces.encode_action(action, config.legs))
        frames.extend(env.frames)
        steps += 1
        flows.append(info["mean_flow_m"])
        done = terminated or truncated
    frames.append(env.sim.render(320, 240))
    video = write_video(frames, args.out / "demo.gif")
    env.close()

    summary = {
        "task": args.task, "sim": args.sim, "fidelity": args.fidelity, "method": method, "policy": note,
        "seed": args.seed, "episode": args.episode,
        "reach_filter": isinstance(policy, ReachabilityFilter),
        "executor_overrides": dict(executor_overrides), "tip_shield": tip_shield,
        "walk_closer": walk_closer, "walk_heading": config.walk_heading if walk_closer else None,
        "recentre_m": recentre_m, "walks": walks,
        "success": bool(info["is_success"]), "final_flow_m": round(float(info["mean_flow_m"]), 4),
        "flow_per_step_m": [round(float(f), 4) for f in flows], "steps": steps,
        "artifacts": [str(video)] + ([str(figure)] if figure else []),
        "wall_s": round(time.perf_counter() - started, 1),
    }
    (args.out / "demo.json").write_text(json.dumps(summary, indent=2) + "\n")
    if args.json:
        print(json.dumps(summary))
    else:
        print(f"legmanip demo: {args.task} in {args.sim} ({args.fidelity} fidelity), {note}.", file=sys.stderr)
        print(json.dumps(summary, indent=2))
    return 0
