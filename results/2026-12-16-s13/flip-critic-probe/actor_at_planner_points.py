import sys, numpy as np, pcpolicy
from legmanip.env import EnvConfig, LegManipEnv
from legmanip.evaluate import reset_seed
from legmanip.tasks import episodes
env = LegManipEnv(EnvConfig(task="box-flip-push", sim="mujoco", fidelity="proxy", legs=("FL", "FR")))
planner = pcpolicy.PlanningPolicy(legs=("FL", "FR"), motion_scale=env.executor_config.motion_scale_m)
for ck in sys.argv[1:]:
    pol = pcpolicy.Policy.from_checkpoint(ck)
    sat, dist, greedy = [], [], []
    for i, ep in enumerate(episodes(env.task, 6, 0)):
        obs, _ = env.reset(seed=reset_seed(0, i), options={"episode": ep})
        o = pcpolicy.Observation.from_dict(obs)
        q, m = pol.maps(o)
        a = planner.act(o)
        sat.append(np.mean(np.abs(m) > 0.95, axis=(0, 1)))
        dist.append(np.abs(m[a.point_index, ("FL", "FR").index(a.leg)] - a.motion))
        p, l = np.unravel_index(np.argmax(q), q.shape)
        greedy.append((np.round(m[p, l], 2).tolist(), int(p) == a.point_index))
    print(ck, "saturated share x/y/z", np.round(np.mean(sat, 0), 2), "|actor - planner| at planner point", np.round(np.mean(dist, 0), 2), "greedy point is the planner's:", sum(g[1] for g in greedy), "of", len(greedy), "greedy motions", [g[0] for g in greedy])
