"""``python -m legsim bench``: step and capture cost of each backend, Go1 + one box at 1 kHz."""

from __future__ import annotations

import os
import time

import numpy as np

from .factory import BACKENDS, make
from .robot import GO1


def _best_of(fn, calls: int, repeats: int, clock=time.perf_counter) -> float:
    """Fastest mean seconds per call over ``repeats`` runs of ``calls`` calls, on ``clock``."""
    best = np.inf
    for _ in range(repeats):
        start = clock()
        for _ in range(calls):
            fn()
        best = min(best, (clock() - start) / calls)
    return float(best)


def _timings(fn, calls: int, repeats: int, cpu_clock) -> tuple[float, float]:
    """(CPU seconds per call, wall seconds per call), each the best of ``repeats``.

    On a shared machine wall time mostly measures the other tenants; CPU time of this thread (or
    process, for multi-threaded rendering) is what the call itself costs and equals wall time on
    an idle core.
    """
    return _best_of(fn, calls, repeats, cpu_clock), _best_of(fn, calls, repeats, time.perf_counter)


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
    step_cpu, step_wall = _timings(lambda: sim.step(tau), steps, repeats, time.thread_time)
    state_cpu, state_wall = _timings(sim.state, steps // 2, repeats, time.thread_time)
    loop_cpu, loop_wall = _timings(control_step, steps, repeats, time.thread_time)
    # The proxy fidelity's step: trunk welded where it stands (one more 6-row constraint in the solver).
    sim.hold_base()
    held_cpu, held_wall = _timings(lambda: sim.step(tau), steps, repeats, time.thread_time)
    sim.release_base()
    sim.capture()  # the first capture creates the GL context / renderer
    # Rendering may run on helper threads (llvmpipe), so capture CPU time counts the whole process.
    capture_cpu, capture_wall = _timings(sim.capture, captures, 3, time.process_time)
    height = float(sim.state().base_pos[2])
    sim.close()
    return {
        "step_us": step_cpu * 1e6,
        "held_step_us": held_cpu * 1e6,
        "capture_ms": capture_cpu * 1e3,
        "state_us": state_cpu * 1e6,
        "control_loop_us": loop_cpu * 1e6,
        "wall": {"step_us": step_wall * 1e6, "held_step_us": held_wall * 1e6, "capture_ms": capture_wall * 1e3,
                 "state_us": state_wall * 1e6, "control_loop_us": loop_wall * 1e6},
        "trunk_height_m": height,
    }


def run_bench() -> dict:
    """Bench of every backend: {backend: {step_us, held_step_us, state_us, control_loop_us, capture_ms, ...}}."""
    out = {b: bench_backend(b) for b in BACKENDS}
    out["config"] = {
        "scene": "Go1 standing under joint PD + one 8x8x6 cm box",
        "dt_s": 0.001,
        "camera": "head 320x240, depth + segmentation + base-frame cloud",
        "timing": "best of 5 repeats; step/state/control_loop: CPU time of the calling thread; capture: "
                  "CPU time of the process (renderer threads included); 'wall': wall-clock, inflated "
                  "when the machine is shared",
        "cpu_count": os.cpu_count(),
        "load_average_1min": os.getloadavg()[0],
    }
    return out
