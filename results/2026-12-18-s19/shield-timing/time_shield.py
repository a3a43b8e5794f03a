import sys, time, json
sys.path.insert(0, sys.argv[1])  # the tree whose legmanip.tip_shield / pcpolicy to time
import numpy as np, pcpolicy
from legmanip.evaluate import make_policy
from legmanip.tip_shield import TipShield
rng = np.random.default_rng(0)
points = rng.uniform([0.27, -0.03, -0.28], [0.33, 0.03, -0.22], size=(400, 3)).astype(np.float32)
obs = pcpolicy.Observation(object_points=points, background_points=rng.uniform([0.2, -0.3, -0.29], [0.6, 0.3, -0.28], size=(400, 3)).astype(np.float32),
                           goal_flow=np.tile(np.float32([0.15, 0.0, 0.0]), (400, 1)))
shield = TipShield(make_policy("ours", "box-flip-push", None, 0, 0.12))
shield.scored_maps(obs)
t = []
for _ in range(20):
    s = time.perf_counter(); shield.scored_maps(obs); t.append(time.perf_counter() - s)
print(json.dumps({"tree": sys.argv[1], "shielded": shield.last_shielded, "median_ms": round(1000 * sorted(t)[10], 1)}))
