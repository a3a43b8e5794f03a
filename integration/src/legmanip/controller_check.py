"""Closed-loop checks of legctl's controller in legsim's simulators (`legmanip controller-check`).

Scenarios: stand, lift_FL / lift_FR, track_FL / track_FR, walk, push_recovery; each in MuJoCo and PyBullet.
`--short` runs brief versions (what the default test suite runs); the full versions are the acceptance runs.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time

import numpy as np

import legctl
import legsim

__all__ = ["SCENARIOS", "TARGETS", "ScenarioResult", "to_controller_state", "run_scenario", "run_checks",
           "main"]

SCENARIOS = ("stand", "lift_FL", "lift_FR", "track_FL", "track_FR", "walk", "push_recovery")
# Not in the default matrix; `--scenario NAME` runs them.
EXTRA_SCENARIOS = ("proxy_track_FL", "proxy_track_FR", "push_box_FL", "push_box_FR", "press_FL", "press_FR")
# metric -> upper bound (issue 3)
TARGETS = {
    "stand": {"base_height_err_m": 0.01},
    "lift": {"foot_err_m": 0.01},
    "track": {"track_rms_m": 0.015},
    "walk": {"final_pos_err_m": 0.05, "final_yaw_err_rad": float(np.radians(5.0))},
    "push_recovery": {},
}
_STATE_FIELDS = tuple(f.name for f in dataclasses.fields(legctl.RobotState))


@dataclasses.dataclass(frozen=True, kw_only=True)
class ScenarioResult:
    """One scenario in one simulator: metrics, whether it fell, solver timing and speed."""

    scenario: str
    sim: str
    fell: bool
    metrics: dict
    passed: bool
    mpc_solve_ms_median: float
    realtime_factor: float  # simulated seconds per wall-clock second (simulator + controller)
    cpu_realtime_factor: float  # the same per second of this process's CPU time
    sim_seconds: float
    events: list

    def to_dict(self) -> dict:
        """JSON-ready dict with the metrics also at the top level."""
        out = {"scenario": self.scenario, "sim": self.sim, "fell": self.fell, **self.metrics,
               "metrics": dict(self.metrics), "pass": self.passed,
               "mpc_solve_ms_median": self.mpc_solve_ms_median, "realtime_factor": self.realtime_factor,
               "cpu_realtime_factor": self.cpu_realtime_factor,
               "sim_seconds": self.sim_seconds, "events": self.events}
        return out


def to_controller_state(state) -> legctl.RobotState:
    """legsim.RobotState -> legctl.RobotState, field by field (the two share field names)."""
    return legctl.RobotState(**{name: getattr(state, name) for name in _STATE_FIELDS})


class _Runner:
    """Steps simulator + controller together, recording what the metrics need."""

    def __init__(self, backend: str, seed: int = 0, estimator: str = "ground_truth", scene="flat"):
        self.backend = backend
        self.sim = legsim.make(backend, scene, dt=0.001, seed=seed)
        self.model = legctl.RobotModel.from_urdf(legsim.urdf_path())
        config = dataclasses.replace(legctl.default_config(), estimator=estimator)
        self.controller = legctl.LocoManipController(self.model, config)
        self.wall = 0.0
        self.cpu = 0.0  # process CPU time: the real-time factor without other jobs' load on shared cores
        self.sim_time = 0.0
        self.fell = False
        self.state = to_controller_state(self.sim.state())
        self.max_limit_violation = 0.0  # rad beyond a joint range, worst over the run

    def run(self, seconds: float, record=None, until=None) -> None:
        """Advance `seconds` (stops early if until(runner) is true or the robot falls)."""
        steps = int(round(seconds / self.sim.dt))
        for _ in range(steps):
            start = time.perf_counter()
            start_cpu = time.process_time()
            self.state = to_controller_state(self.sim.state())
            torques = self.controller.step(self.state)
            self.sim.step(torques)
            self.wall += time.perf_counter() - start
            self.cpu += time.process_time() - start_cpu
            self.sim_time += self.sim.dt
            violation = max(float(np.max(self.model.joint_lower - self.state.q)),
                            float(np.max(self.state.q - self.model.joint_upper)), 0.0)
            self.max_limit_violation = max(self.max_limit_violation, violation)
            if record is not None:
                record(self)
            if self.controller.fsm_state == "fallen":
                self.fell = True
                return
            if until is not None and until(self):
                return

    def foot_world(self, leg: str) -> np.ndarray:
        """(3,) current world position of a foot (controller's kinematics on the simulator state)."""
        feet = self.model.foot_positions_world(self.state.base_pos, self.state.base_quat, self.state.q)
        return feet[self.model.leg_index(leg)]

    def result(self, scenario: str, metrics: dict, limits: dict) -> ScenarioResult:
        """Package metrics with pass/fail against limits (and joint ranges kept within 0.01 rad)."""
        metrics = {**metrics, "joint_limit_violation_rad": self.max_limit_violation}
        limits = {**limits, "joint_limit_violation_rad": 0.01}
        passed = (not self.fell) and all(np.isfinite(metrics[k]) and metrics[k] < v for k, v in limits.items())
        solve = self.controller.solve_times_ms
        events = [dataclasses.asdict(e) for e in self.controller.events]
        return ScenarioResult(
            scenario=scenario, sim=self.backend, fell=self.fell,
            metrics={k: float(v) for k, v in metrics.items()}, passed=bool(passed),
            mpc_solve_ms_median=float(np.median(solve)) if solve else float("nan"),
            realtime_factor=float(self.sim_time / max(self.wall, 1e-9)),
            cpu_realtime_factor=float(self.sim_time / max(self.cpu, 1e-9)), sim_seconds=float(self.sim_time),
            events=events)

    def close(self) -> None:
        """Release the simulator."""
        self.sim.close()


def _stand(backend: str, short: bool, estimator: str = "ground_truth") -> ScenarioResult:
    r = _Runner(backend, estimator=estimator)
    duration = 3.0 if short else 10.0
    height = r.controller.config.stand_height
    errors = []

    def record(run):
        if run.sim_time > 1.5:
            errors.append(abs(run.state.base_pos[2] - height))

    r.run(duration, record)
    metrics = {"base_height_err_m": max(errors) if errors else float("inf")}
    out = r.result("stand", metrics, TARGETS["stand"])
    r.close()
    return out


def _lift_targets(model: legctl.RobotModel, leg: str) -> list[np.ndarray]:
    stand_foot = model.foot_positions_base(np.tile([0.0, 0.9, -1.8], 4))[model.leg_index(leg)]
    side = 1.0 if stand_foot[1] > 0 else -1.0
    offsets = [np.array([0.06, 0.0, 0.08]), np.array([0.12, 0.02 * side, 0.06]), np.array([0.08, -0.02 * side, 0.12])]
    return [stand_foot + o for o in offsets]


def _lift(backend: str, leg: str, short: bool, estimator: str = "ground_truth") -> ScenarioResult:
    r = _Runner(backend, estimator=estimator)
    hold = 1.5 if short else 3.0
    steady_after = 1.0 if short else 1.5  # s into each hold before the error counts as steady
    r.run(1.0)
    targets = _lift_targets(r.model, leg)
    errors = []
    for i, target in enumerate(targets if not short else targets[:2]):
        ok = r.controller.lift_leg(leg, target)
        if not ok:
            raise RuntimeError(f"lift target {target} unexpectedly unreachable: {r.controller.events[-1]}")
        if i == 0:
            # COM shift + lift + placement before the first hold begins
            r.run(8.0, until=lambda run: run.controller.phase == "hold")
        else:
            r.run(3.0, until=lambda run: run.controller.phase == "hold")
        start = r.sim_time

        def record(run, start=start):
            if run.sim_time - start >= steady_after:
                desired = run.controller.foot_targets_world[run.model.leg_index(leg)]
                errors.append(float(np.linalg.norm(run.foot_world(leg) - desired)))

        r.run(hold, record)
        if r.fell:
            break
    r.controller.stand()
    r.run(4.0, until=lambda run: not run.controller.busy)
    metrics = {"foot_err_m": max(errors) if errors else float("inf"),
               "back_on_four_legs": float(r.controller.fsm_state == "qp_stand")}
    out = r.result(f"lift_{leg}", metrics, TARGETS["lift"])
    r.close()
    return out


def _track(backend: str, leg: str, short: bool, estimator: str = "ground_truth") -> ScenarioResult:
    r = _Runner(backend, estimator=estimator)
    r.run(1.0)
    stand_foot = r.model.foot_positions_base(np.tile([0.0, 0.9, -1.8], 4))[r.model.leg_index(leg)]
    contact = stand_foot + np.array([0.10, 0.0, 0.05])
    motion = np.array([0.10, 0.0, 0.0])
    if not r.controller.manipulate(leg, contact, motion):
        raise RuntimeError(f"track contact unexpectedly unreachable: {r.controller.events[-1]}")
    errors = []

    def record(run):
        if run.controller.fsm_state == "manipulation" and run.controller.phase in ("approach", "touch", "push"):
            desired = run.controller.foot_targets_world[run.model.leg_index(leg)]
            errors.append(float(np.linalg.norm(run.foot_world(leg) - desired)))

    r.run(15.0, record, until=lambda run: not run.controller.busy)
    done = any(e.kind == "done" and e.command == "manipulate" for e in r.controller.events)
    metrics = {"track_rms_m": float(np.sqrt(np.mean(np.square(errors)))) if errors else float("inf"),
               "track_max_m": max(errors) if errors else float("inf"), "completed": float(done)}
    out = r.result(f"track_{leg}", metrics, TARGETS["track"])
    if not done:
        out = dataclasses.replace(out, passed=False)
    r.close()
    return out


def _walk(backend: str, short: bool, estimator: str = "ground_truth") -> ScenarioResult:
    r = _Runner(backend, estimator=estimator)
    r.run(0.5)
    if short:
        target = (0.15, 0.05, float(np.radians(10.0)))
    else:
        target = (0.5, 0.2, float(np.radians(30.0)))
    r.controller.walk_to(*target)
    r.run(25.0 if not short else 10.0, until=lambda run: not run.controller.busy)
    r.run(1.0)
    yaw = r.state.rpy[2]
    metrics = {"final_pos_err_m": float(np.linalg.norm(r.state.base_pos[:2] - np.array(target[:2]))),
               "final_yaw_err_rad": abs(legctl.state.wrap_angle(yaw - target[2])),
               "walk_done": float(any(e.kind == "done" and e.command == "walk_to" for e in r.controller.events))}
    out = r.result("walk", metrics, TARGETS["walk"])
    if not metrics["walk_done"]:
        out = dataclasses.replace(out, passed=False)
    r.close()
    return out


def _push_recovery(backend: str, short: bool, estimator: str = "ground_truth") -> ScenarioResult:
    r = _Runner(backend, estimator=estimator)
    r.run(1.0)
    y0 = r.state.base_pos[1]
    r.sim.apply_base_force(np.array([0.0, 30.0, 0.0]), 0.1)
    peak = []
    r.run(2.0 if short else 4.0, lambda run: peak.append(abs(run.state.base_pos[1] - y0)))
    metrics = {"max_lateral_displacement_m": max(peak) if peak else float("inf"),
               "final_roll_rad": abs(float(r.state.rpy[0]))}
    out = r.result("push_recovery", metrics, TARGETS["push_recovery"])
    r.close()
    return out


def _proxy_track(backend: str, leg: str, short: bool, estimator: str = "ground_truth") -> ScenarioResult:
    """Proxy fidelity: stand, COM-shift, then hold the trunk there and drive only the leg
    (legctl.LegImpedanceExecutor) through pre-contact + a 10 cm push; track_rms_m as in track_*."""
    r = _Runner(backend, estimator=estimator)
    r.run(1.0)
    pose = r.model.com_shift_pose(leg, r.state.base_pos, r.state.base_quat, r.state.q,
                                  margin=r.controller.config.com_shift_margin)
    T = np.eye(4)
    T[:3, :3] = legctl.state.quat_to_matrix(pose.base_quat)
    T[:3, 3] = pose.base_pos
    r.sim.set_robot_state(pose.base_pos, pose.base_quat, pose.q)
    r.sim.hold_base(T)
    executor = legctl.LegImpedanceExecutor(r.model, r.controller.config)
    state = to_controller_state(r.sim.state())
    stand_foot = r.model.foot_positions_base(np.tile([0.0, 0.9, -1.8], 4))[r.model.leg_index(leg)]
    contact = stand_foot + np.array([0.10, 0.0, 0.05])
    if not executor.manipulate(state, leg, contact, np.array([0.10, 0.0, 0.0])):
        raise RuntimeError(f"proxy contact unexpectedly unreachable: {executor.poll_event()}")
    errors = []
    li = r.model.leg_index(leg)
    steps = int(round(executor._traj.duration / r.sim.dt)) + 200
    start = time.perf_counter()
    start_cpu = time.process_time()
    for _ in range(steps):
        state = to_controller_state(r.sim.state())
        torques = executor.step(state)
        r.sim.step(torques)
        label = executor._traj.segment_at(state.time).label
        if label in ("approach", "touch", "push"):
            desired, _ = executor._traj.sample(state.time)
            foot = r.model.foot_positions_world(state.base_pos, state.base_quat, state.q)[li]
            errors.append(float(np.linalg.norm(foot - desired)))
    r.wall += time.perf_counter() - start
    r.cpu += time.process_time() - start_cpu
    r.sim_time += steps * r.sim.dt
    r.sim.release_base()
    metrics = {"track_rms_m": float(np.sqrt(np.mean(np.square(errors)))) if errors else float("inf"),
               "completed": float(executor.done)}
    out = r.result(f"proxy_track_{leg}", metrics, TARGETS["track"])
    r.close()
    return out


def _push_box(backend: str, leg: str, short: bool, estimator: str = "ground_truth") -> ScenarioResult:
    """A real manipulation: push an 8 x 8 x 6 cm, 0.2 kg box 10 cm forward with a front foot (contact on its
    rear face at mid-height); box_dx_m is how far it moved along x."""
    side = 1.0 if leg == "FL" else -1.0
    box = legsim.BoxObject(name="box", position=(0.38, 0.10 * side, 0.03))
    r = _Runner(backend, estimator=estimator, scene=legsim.SceneConfig().with_objects(box))
    r.run(1.0)
    start = r.sim.object_pose("box")[:3, 3].copy()
    rot = r.state.rotation
    contact_w = start - np.array([0.04, 0.0, 0.0])
    contact_b = rot.T @ (contact_w - r.state.base_pos)
    if not r.controller.manipulate(leg, contact_b, rot.T @ np.array([0.10, 0.0, 0.0])):
        raise RuntimeError(f"box contact unexpectedly unreachable: {r.controller.events[-1]}")
    r.run(15.0, until=lambda run: not run.controller.busy)
    end = r.sim.object_pose("box")[:3, 3]
    done = any(e.kind == "done" and e.command == "manipulate" for e in r.controller.events)
    metrics = {"box_dx_m": float(end[0] - start[0]), "box_dy_m": float(end[1] - start[1]), "completed": float(done)}
    out = r.result(f"push_box_{leg}", metrics, {})
    if not (done and metrics["box_dx_m"] > 0.03):
        out = dataclasses.replace(out, passed=False)
    r.close()
    return out


def _press(backend: str, leg: str, short: bool, estimator: str = "ground_truth") -> ScenarioResult:
    """HACMan's "motion beyond reach sets the force": push a 30 kg box that cannot slide with motions of 5 and
    10 cm; the foot's impedance force during the push must grow with the commanded motion (up to legctl's
    max_push_force cap) and the robot must stay up."""
    side = 1.0 if leg == "FL" else -1.0
    forces, moved, last = {}, 0.0, None
    for motion in (0.05, 0.10):
        box = legsim.BoxObject(name="box", position=(0.38, 0.10 * side, 0.03), mass=30.0, friction=0.8)
        r = _Runner(backend, estimator=estimator, scene=legsim.SceneConfig().with_objects(box))
        r.run(1.0)
        start = r.sim.object_pose("box")[:3, 3].copy()
        rot = r.state.rotation
        contact_b = rot.T @ (start - np.array([0.04, 0.0, 0.0]) - r.state.base_pos)
        if not r.controller.manipulate(leg, contact_b, rot.T @ np.array([motion, 0.0, 0.0])):
            raise RuntimeError(f"press contact unexpectedly unreachable: {r.controller.events[-1]}")
        peak = [0.0]

        def record(run, peak=peak):
            if run.controller.phase in ("push", "hold"):
                peak[0] = max(peak[0], float(np.linalg.norm(run.controller.manipulation_force)))

        r.run(15.0, record, until=lambda run: not run.controller.busy)
        moved = max(moved, float(np.linalg.norm(r.sim.object_pose("box")[:3, 3] - start)))
        forces[f"push_force_{int(round(motion * 100))}cm_N"] = peak[0]
        if last is not None:
            r.sim_time += last.sim_time
            r.wall += last.wall
            r.cpu += last.cpu
            r.fell = r.fell or last.fell
        r.close()
        last = r
    metrics = {**forces, "box_moved_m": moved}
    out = last.result(f"press_{leg}", metrics, {})
    if not (forces["push_force_10cm_N"] > forces["push_force_5cm_N"] + 3.0 > 3.0 and moved < 0.01):
        out = dataclasses.replace(out, passed=False)
    return out


def run_scenario(scenario: str, backend: str, short: bool = False, estimator: str = "ground_truth") -> ScenarioResult:
    """Run one scenario ('stand', 'lift_FL', ...) in one backend ('mujoco' or 'pybullet'); estimator is
    'ground_truth' (simulator state) or 'kalman' (legctl's IMU + leg-kinematics filter)."""
    if scenario == "stand":
        return _stand(backend, short, estimator)
    if scenario in ("lift_FL", "lift_FR"):
        return _lift(backend, scenario[-2:], short, estimator)
    if scenario in ("track_FL", "track_FR"):
        return _track(backend, scenario[-2:], short, estimator)
    if scenario == "walk":
        return _walk(backend, short, estimator)
    if scenario == "push_recovery":
        return _push_recovery(backend, short, estimator)
    if scenario in ("press_FL", "press_FR"):
        return _press(backend, scenario[-2:], short, estimator)
    if scenario in ("push_box_FL", "push_box_FR"):
        return _push_box(backend, scenario[-2:], short, estimator)
    if scenario in ("proxy_track_FL", "proxy_track_FR"):
        return _proxy_track(backend, scenario[-2:], short, estimator)
    raise ValueError(f"unknown scenario {scenario!r}; choose from {SCENARIOS + EXTRA_SCENARIOS}")


def run_checks(sims: list[str], scenarios: list[str] | None = None, short: bool = False,
               estimator: str = "ground_truth") -> dict:
    """All requested scenarios in all requested simulators -> {"results": [...], "pass": bool}."""
    results = []
    for backend in sims:
        for scenario in scenarios or SCENARIOS:
            try:
                results.append(run_scenario(scenario, backend, short, estimator).to_dict())
            except Exception as err:  # noqa: BLE001 - one broken scenario must not hide the others' results
                results.append({"scenario": scenario, "sim": backend, "fell": None, "metrics": {}, "pass": False,
                                "mpc_solve_ms_median": float("nan"), "realtime_factor": float("nan"),
                                "cpu_realtime_factor": float("nan"), "error": f"{type(err).__name__}: {err}"})
    return {"results": results, "pass": bool(results) and all(r["pass"] for r in results), "short": short,
            "estimator": estimator}


def main(argv: list[str] | None = None) -> int:
    """CLI: legmanip controller-check --sim mujoco|pybullet|both [--json] [--short] [--scenario NAME ...]."""
    parser = argparse.ArgumentParser(prog="legmanip controller-check",
                                     description="Closed-loop checks of the legctl controller in legsim.")
    parser.add_argument("--sim", choices=("mujoco", "pybullet", "both"), default="both")
    parser.add_argument("--json", action="store_true", help="print the report as JSON")
    parser.add_argument("--short", action="store_true", help="brief versions of the scenarios")
    parser.add_argument("--scenario", action="append", choices=SCENARIOS + EXTRA_SCENARIOS,
                        help="run only this scenario (repeatable)")
    parser.add_argument("--estimator", choices=("ground_truth", "kalman"), default="ground_truth",
                        help="state the controller sees: simulator ground truth or legctl's Kalman filter")
    args = parser.parse_args(argv)
    sims = ["mujoco", "pybullet"] if args.sim == "both" else [args.sim]
    report = run_checks(sims, args.scenario, args.short, args.estimator)
    if args.json:
        print(json.dumps(report, indent=2))
    else:
        for r in report["results"]:
            if "error" in r:
                print(f"{r['sim']:8s} {r['scenario']:14s} ERROR {r['error']}")
                continue
            keys = [k for k in r["metrics"]]
            values = ", ".join(f"{k}={r[k]:.4f}" for k in keys)
            print(f"{r['sim']:8s} {r['scenario']:14s} {'PASS' if r['pass'] else 'FAIL'} fell={r['fell']} {values} "
                  f"mpc={r['mpc_solve_ms_median']:.2f}ms rtf={r['realtime_factor']:.2f} "
                  f"cpu_rtf={r['cpu_realtime_factor']:.2f}")
        print("PASS" if report["pass"] else "FAIL")
    return 0 if report["pass"] else 1


if __name__ == "__main__":
    sys.exit(main())
