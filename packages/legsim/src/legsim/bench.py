"""``python -m legsim bench``: step and capture cost of each backend, Go1 + one box at 1 kHz."""

from __future__ import annotations

import time

import numpy as np

from .factory import BACKENDS, make
from .robot import GO1


def _best_of(fn, calls: int, repeats: int) -> float:
    """Fastest mean seconds per call over ``repeats`` runs of ``calls`` calls (shared-CPU noise)."""
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(calls):
            fn()
        best = min(best, (time.perf_counter() - start) / calls)
    return float(best)


def bench_backend(backend: str, *, steps: int = 1000, repeats: int = 5, captures: int = 5) -> dict:
    """Per-step and per-capture cost of ``backend`` while the Go1 stands under joint PD next to a box."""
    sim = make(backend, "box")
    q_des = GO1.standing_q

    def control_step():
        s = sim.state()
        sim.step(80.0 * (q_des - s.q) - 2.0 * s.dq)

    for _ in range(300):  # settle onto the feet so contacts are those of a standing robot
        control_step()
    s = sim.state()
    # Torques that hold the current stance; reused so that the step timing excludes state reads.
    tau = 80.0 * (q_des - s.q)
    step_s = _best_of(lambda: sim.step(tau), steps, repeats)
    state_s = _best_of(sim.state, steps // 2, repeats)
    loop_s = _best_of(control_step, steps, repeats)
    sim.capture()  # first capture creates the GL context / renderer
    capture_s = _best_of(sim.capture, captures, 3)
    height = float(sim.state().base_pos[2])
    sim.close()
    return {
        "step_us": step_s * 1e6,
        "state_us": state_s * 1e6,
        "control_loop_us": loop_s * 1e6,
        "capture_ms": capture_s * 1e3,
        "trunk_height_m": height,
    }


def run_bench() -> dict:
    """Bench of every backend: {backend: {step_us, state_us, control_loop_us, capture_ms, ...}}."""
    out = {b: bench_backend(b) for b in BACKENDS}
    out["config"] = {"scene": "Go1 + one 8x8x6 cm box", "dt_s": 0.001, "camera": "head 320x240",
                     "timing": "best of 5 repeats (shared CPU)"}
    return out
