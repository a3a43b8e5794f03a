import dataclasses, sys, time, json
import torch
from pcpolicy.selftest import SelftestConfig, train
from pcpolicy.testing import evaluate, tiny_env_config
torch.set_num_threads(1)
env = dataclasses.replace(tiny_env_config(), max_steps=1)
steps, seeds = int(sys.argv[1]), [int(s) for s in sys.argv[2].split(",")]
for seed in seeds:
    t = time.time()
    config = SelftestConfig(env=env, total_steps=steps, learning_starts=300, n_envs=4, learning_rate=1e-3, log_every=0, seed=seed)
    model = train(config)
    r = evaluate(model.to_policy(), env, episodes=40, seed=100_000)
    print(json.dumps({"steps": steps, "seed": seed, "success": r.success_rate, "flow": round(r.mean_final_flow, 4), "s": round(time.time() - t, 1)}), flush=True)
