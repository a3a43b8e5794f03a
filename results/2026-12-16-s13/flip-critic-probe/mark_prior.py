"""One-off: mark the planner's transitions in a replay buffer saved before pcpolicy 0.1.5 (runs/flip_clear)."""
import pickle, sys, time
import numpy as np
import pcpolicy

path = sys.argv[1]
with open(path, "rb") as f:
    buf = pickle.load(f)
n = buf.buffer_size if buf.full else buf.pos
planner = pcpolicy.PlanningPolicy(legs=("FL", "FR"), motion_scale=float(sys.argv[2]))
marks = np.zeros((buf.buffer_size, buf.n_envs), bool)
t0 = time.time(); close = 0
for t in range(n):
    for e in range(buf.n_envs):
        obs = pcpolicy.Observation.from_dict({k: v[t, e] for k, v in buf.observations.items()})
        a = planner.act(obs)
        v = pcpolicy.spaces.encode_action(a, ("FL", "FR"))
        stored = buf.actions[t, e]
        same_loc = int(round(stored[0])) == int(v[0]) and int(round(stored[1])) == int(v[1])
        if same_loc:
            close += np.abs(stored[2:] - v[2:]).max() < 0.5
            marks[t, e] = np.abs(stored[2:] - v[2:]).max() < 0.5
print("transitions", n * buf.n_envs, "marked", int(marks.sum()), "same location", "close", close, f"{time.time()-t0:.0f}s")
buf.from_prior = marks
with open(path + ".tmp", "wb") as f:
    pickle.dump(buf, f)
