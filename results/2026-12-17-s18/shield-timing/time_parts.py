import time, json
import numpy as np, pcpolicy
from legmanip.evaluate import make_policy
rng = np.random.default_rng(0)
points = rng.uniform([0.27, -0.03, -0.28], [0.33, 0.03, -0.22], size=(400, 3)).astype(np.float32)
obs = pcpolicy.Observation(object_points=points, background_points=rng.uniform([0.2, -0.3, -0.29], [0.6, 0.3, -0.28], size=(400, 3)).astype(np.float32),
                           goal_flow=np.tile(np.float32([0.15, 0.0, 0.0]), (400, 1)))
p = make_policy("ours", "box-flip-push", None, 0, 0.12)
level = p.actor_map(obs); level[..., 2] = 0
calls = {"maps": lambda: p.maps(obs), "actor_map": lambda: p.actor_map(obs), "critic_map_at": lambda: p.critic_map_at(obs, level),
         "goal_tilt_deg": lambda: pcpolicy.goal_tilt_deg(obs.object_points, obs.goal_flow)}
out = {}
for _round in range(3):
    for name, f in calls.items():
        f(); t = []
        for _ in range(20):
            s = time.perf_counter(); f(); t.append(time.perf_counter() - s)
        out.setdefault(name, []).append(round(1000 * sorted(t)[10], 2))
print(json.dumps(out))
