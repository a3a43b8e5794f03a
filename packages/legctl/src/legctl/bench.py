"""`python -m legctl bench --json`: MPC solve times per contact pattern, impedance and kinematics timings."""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import platform
import time

import numpy as np

from .controller import LegImpedanceExecutor, LocoManipController, default_config, reachable_contacts
from .impedance import ImpedanceGains, impedance_torques
from .model import RobotModel
from .mpc import GRAVITY, ConvexMPC
from .state import RobotState

__all__ = ["run_benchmarks", "main"]

_DEFAULT_URDF = os.path.join(os.path.dirname(__file__), "..", "..", "tests", "data", "go1.urdf")


def _schedules(horizon: int) -> dict[str, np.ndarray]:
    half = horizon // 2
    return {
        "stand": np.ones((horizon, 4), bool),
        "three_leg": np.tile([False, True, True, True], (horizon, 1)),
        "trot": np.array([[True, False, False, True]] * half + [[False, True, True, False]] * (horizon - half)),
    }


def _mpc_times(model: RobotModel, config, n: int, seed: int) -> dict:
    stand_q = np.tile([0.0, 0.9, -1.8], 4)
    mpc = ConvexMPC(model.mass, model.centroidal_inertia(stand_q), config)
    feet = model.foot_positions_base(stand_q)
    com = model.com_base(stand_q)
    rng = np.random.default_rng(seed)
    out = {}
    for name, schedule in _schedules(config.horizon).items():
        shift = np.array([-0.04, -0.03, 0.0]) if name == "three_leg" else np.zeros(3)
        times, cpu = [], []
        for _ in range(n):
            x0 = np.zeros(13)
            x0[0:3] = rng.normal(0, 0.02, 3)
            x0[3:6] = np.array([0.0, 0.0, 0.28 + com[2]]) + shift + rng.normal(0, 0.005, 3)
            x0[6:9] = rng.normal(0, 0.1, 3)
            x0[9:12] = rng.normal(0, 0.05, 3)
            x0[12] = GRAVITY
            x_ref = np.tile(x0, (config.horizon, 1))
            x_ref[:, 0:3] = 0.0
            x_ref[:, 3:6] = np.array([0.0, 0.0, 0.28 + com[2]]) + shift
            x_ref[:, 6:12] = 0.0
            foot_rel = feet - com - shift + rng.normal(0, 0.005, (4, 3))
            start, start_cpu = time.perf_counter(), time.process_time()
            mpc.solve(x0, x_ref, foot_rel, schedule)
            times.append((time.perf_counter() - start) * 1e3)
            cpu.append((time.process_time() - start_cpu) * 1e3)
        times = np.array(times)
        # Wall clock is what the targets mean; CPU time (this process) shows the cost without other jobs'
        # load on shared cores (its clock is coarse per call, so only the mean is given).
        out[name] = {"median": float(np.median(times)), "p95": float(np.percentile(times, 95)),
                     "cpu_mean": float(np.mean(cpu)),
                     "n_variables": int(3 * sum(int(schedule[b0].sum()) for b0, _ in mpc._blocks(schedule)))}
    return out


def _time_us(fn, n: int) -> float:
    fn()
    start = time.perf_counter()
    for _ in range(n):
        fn()
    return (time.perf_counter() - start) / n * 1e6


def run_benchmarks(urdf_path: str, n: int = 300, seed: int = 0) -> dict:
    """All timings as a dict (ms for the MPC, us for the rest)."""
    model = RobotModel.from_urdf(urdf_path)
    cfg = default_config()
    stand_q = np.tile([0.0, 0.9, -1.8], 4)
    result = {"mpc_solve_ms": _mpc_times(model, cfg.mpc, n, seed)}
    unblocked = dataclasses.replace(cfg.mpc, input_blocking=1)
    result["mpc_solve_ms_unblocked"] = _mpc_times(model, unblocked, max(50, n // 3), seed)
    kin = model.kinematics(stand_q)
    gains = ImpedanceGains()
    target = kin.foot_pos[0] + np.array([0.05, 0.0, 0.05])
    result["impedance_us"] = _time_us(lambda: impedance_torques(kin.jacobians[0], kin.foot_pos[0], kin.foot_vel[0],
                                                                target, np.zeros(3), gains,
                                                                kin.gravity_torques[:3]), 5 * n)
    result["kinematics_us"] = _time_us(lambda: model.kinematics(stand_q, np.zeros(12)), 5 * n)
    # Single-leg IK, as the reachability test runs it: a reachable target, and one beyond reach (both seeds run
    # their 60 iterations)
    result["ik_reachable_us"] = _time_us(lambda: model.inverse_kinematics("FL", target, q_init=stand_q), n)
    far = kin.foot_pos[0] + np.array([0.4, 0.0, 0.3])
    result["ik_unreachable_us"] = _time_us(lambda: model.inverse_kinematics("FL", far, q_init=stand_q), n // 3)
    state = RobotState(time=0.0, base_pos=np.array([0.0, 0.0, 0.28]), base_quat=np.array([1.0, 0, 0, 0]),
                       base_lin_vel=np.zeros(3), base_ang_vel=np.zeros(3), q=stand_q, dq=np.zeros(12),
                       foot_contact=np.ones(4, bool))
    # The reachability test (one COM shift, then IK per contact), on 16 contacts ahead of the front-left foot at
    # 3 cm above the ground, half beyond the level stance's reach: level, and with a 5 cm crouch (two more COM
    # shifts for the contacts still out).
    stand_height = cfg.stand_height
    contacts = np.column_stack([np.linspace(0.36, 0.50, 16), np.full(16, 0.13), np.full(16, 0.03 - stand_height)])
    pushes = np.tile([0.03, 0.0, 0.0], (16, 1))
    crouching = dataclasses.replace(cfg, reach_crouch=0.05)
    result["reachable_contacts_16_level_us"] = _time_us(
        lambda: reachable_contacts(model, cfg, state, "FL", contacts, pushes), max(5, n // 30))
    result["reachable_contacts_16_crouch_us"] = _time_us(
        lambda: reachable_contacts(model, crouching, state, "FL", contacts, pushes), max(5, n // 30))
    result["reachable_contacts_16_counts"] = {
        "level": int(reachable_contacts(model, cfg, state, "FL", contacts, pushes).sum()),
        "crouch": int(reachable_contacts(model, crouching, state, "FL", contacts, pushes).sum())}
    # Proxy fidelity's per-tick work, as legmanip's ProxyExecutor runs it: the torques from the joints alone, and
    # the phase it records.
    proxy = LegImpedanceExecutor(model, cfg)
    if not proxy.manipulate(state, "FL", target, np.array([0.04, 0.0, 0.0])):
        raise RuntimeError("the benchmark's proxy primitive is out of reach")
    ticks = [0]

    def proxy_tick():
        ticks[0] += 1
        proxy.step_joints(ticks[0] * cfg.dt, stand_q, np.zeros(12))
        return proxy.phase

    result["proxy_tick_us"] = _time_us(proxy_tick, 5 * n)
    result["proxy_phase_us"] = _time_us(lambda: proxy.phase, 5 * n)
    controller = LocoManipController(model, cfg)
    steps = [0]

    def control_step():
        steps[0] += 1
        controller.step(dataclasses.replace(state, time=steps[0] * cfg.dt))

    # Amortised over solves: one MPC solve every cfg.mpc.solve_every steps, as in closed loop.
    result["controller_step_us"] = _time_us(control_step, 10 * cfg.mpc.solve_every)
    start_cpu = time.process_time()
    for _ in range(10 * cfg.mpc.solve_every):
        control_step()
    result["controller_step_cpu_us"] = (time.process_time() - start_cpu) / (10 * cfg.mpc.solve_every) * 1e6
    result["config"] = {"horizon": cfg.mpc.horizon, "mpc_dt_s": cfg.mpc.dt, "input_blocking": cfg.mpc.input_blocking,
                        "solve_every_steps": cfg.mpc.solve_every}
    result["machine"] = {"cpus": os.cpu_count(), "python": platform.python_version(),
                         "load_avg_1min": os.getloadavg()[0]}
    return result


def main(argv: list[str] | None = None) -> int:
    """CLI entry: bench [--json] [--urdf PATH] [-n N]."""
    parser = argparse.ArgumentParser(prog="python -m legctl")
    sub = parser.add_subparsers(dest="command", required=True)
    bench = sub.add_parser("bench", help="time the MPC, impedance law and kinematics")
    bench.add_argument("--json", action="store_true")
    bench.add_argument("--urdf", default=os.path.normpath(_DEFAULT_URDF),
                       help="robot URDF (default: the Go1 copy in legctl's tests/data)")
    bench.add_argument("-n", type=int, default=300, help="solves per contact pattern")
    args = parser.parse_args(argv)
    if not os.path.isfile(args.urdf):
        parser.error(f"URDF not found: {args.urdf}; pass --urdf (e.g. the output of legsim.urdf_path())")
    result = run_benchmarks(args.urdf, n=args.n)
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        for name, stats in result["mpc_solve_ms"].items():
            print(f"mpc {name:10s} median {stats['median']:.3f} ms  p95 {stats['p95']:.3f} ms  "
                  f"({stats['n_variables']} variables)")
        print(f"impedance {result['impedance_us']:.1f} us, kinematics {result['kinematics_us']:.1f} us, "
              f"controller step {result['controller_step_us']:.1f} us")
    return 0
