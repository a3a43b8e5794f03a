"""Does the flip critic prefer the planner's actions to its own actor's? Planner acts; critic scores both."""
import json, sys
import numpy as np
import pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import make_policy, reset_seed
from legmanip.methods import method_legs
from legmanip.tasks import episodes

ckpt = sys.argv[1]; n = int(sys.argv[2])
env = LegManipEnv(EnvConfig(task="box-flip-push", sim="mujoco", fidelity="proxy", legs=method_legs("ours")))
scale = env.executor_config.motion_scale_m
planner = make_policy("planning", "box-flip-push", None, 0, scale)
learned = pcpolicy.Policy.from_checkpoint(ckpt)
legs = list(learned.legs)
for i, ep in enumerate(episodes(env.task, n, 0)):
    obs, info = env.reset(seed=reset_seed(0, i), options={"episode": ep})
    done, rows = info["is_success"], []
    while not done:
        o = pcpolicy.Observation.from_dict(obs)
        a = planner.act(o)
        q_map, motion_map = learned.maps(o)
        p, l = a.point_index, legs.index(a.leg)
        m = np.repeat(np.asarray(a.motion, np.float32)[None, None], len(legs), 1).repeat(q_map.shape[0], 0)
        q_plan_map = learned.critic_map_at(o, m)
        rows.append(dict(q_plan=float(q_plan_map[p, l]), q_actor_at_plan_point=float(q_map[p, l]),
                         q_greedy=float(q_map.max()), plan_motion=np.round(a.motion, 2).tolist(),
                         actor_motion=np.round(motion_map[p, l], 2).tolist()))
        obs, r, term, trunc, info = env.step(pcpolicy.spaces.encode_action(a, env.config.legs))
        rows[-1]["reward"] = round(float(r), 3)
        done = term or trunc
    print(json.dumps(dict(episode=i, success=bool(info["is_success"]), steps=rows)), flush=True)
