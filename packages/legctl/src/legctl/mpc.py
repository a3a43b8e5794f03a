"""Convex MPC on ground-reaction forces (Di Carlo et al. 2018) and the static stand QP, both solved with piqp.

State (13): roll, pitch, yaw, CoM position (world, 3), angular velocity (world, 3), CoM velocity (world, 3),
and a constant gravity magnitude state g = 9.81 so that gravity enters linearly. Inputs: the ground reaction
force (world frame, N) of every foot that is in stance at that horizon step; swing-foot forces are not QP
variables at all (they are removed, not pinned), which keeps the dense QP small.
"""

from __future__ import annotations

import copy
import dataclasses
import time

import numpy as np
import piqp
from threadpoolctl import ThreadpoolController

from .state import skew, yaw_matrix

__all__ = [
    "MPCConfig",
    "MPCSolution",
    "MPCError",
    "ConvexMPC",
    "StandQPConfig",
    "StandQPSolution",
    "solve_stand_qp",
    "GRAVITY",
    "N_STATES",
]

GRAVITY = 9.81
N_STATES = 13
# Paper, Appendix "MPC Parameters": [roll, pitch, yaw, x, y, z, wx, wy, wz, vx, vy, vz, g].
PAPER_MPC_WEIGHTS = (0.25, 0.25, 10.0, 50.0, 50.0, 50.0, 0.0, 0.0, 0.3, 0.2, 0.2, 0.2, 0.0)


class MPCError(RuntimeError):
    """Raised when the force QP cannot produce finite, feasible forces and no fallback is allowed."""


@dataclasses.dataclass(frozen=True, kw_only=True)
class MPCConfig:
    """Convex MPC settings; defaults are the paper's weights with Di Carlo's horizon and force bounds."""

    horizon: int = 10
    dt: float = 0.03  # s per horizon step
    weights: tuple[float, ...] = PAPER_MPC_WEIGHTS
    force_weight: float = 1e-5  # alpha in K = alpha * I
    friction: float = 0.6  # pyramid coefficient (inner approximation of the simulators' 0.8 cone)
    fz_min: float = 2.0  # N, per stance foot
    fz_max: float = 160.0  # N, per stance foot
    solve_every: int = 50  # control steps between re-solves (paper: 50 at 1 kHz)
    input_blocking: int = 1  # horizon steps sharing one force (1 = one force per step, as Di Carlo)
    eps_abs: float = 1e-6
    eps_rel: float = 1e-6
    max_iter: int = 60
    # These QPs are far too small to gain from threads, and on a shared machine OpenBLAS / piqp worker threads
    # made the 120-variable build 8x slower (measured): keep one thread during solves (None: leave as is).
    threads: int | None = 1

    def __post_init__(self):
        if self.horizon < 1:
            raise ValueError(f"MPCConfig.horizon must be >= 1, got {self.horizon}")
        if len(self.weights) != N_STATES:
            raise ValueError(f"MPCConfig.weights needs {N_STATES} entries, got {len(self.weights)}")
        if not (self.dt > 0 and self.force_weight > 0 and self.friction > 0 and 0 <= self.fz_min < self.fz_max):
            raise ValueError(f"MPCConfig has invalid bounds/weights: {self}")
        if self.input_blocking < 1:
            raise ValueError(f"MPCConfig.input_blocking must be >= 1, got {self.input_blocking}")
        if self.solve_every < 1:
            raise ValueError(f"MPCConfig.solve_every must be >= 1, got {self.solve_every}")


@dataclasses.dataclass(frozen=True, kw_only=True)
class MPCSolution:
    """Result of one MPC solve: forces over the horizon and solver diagnostics."""

    forces: np.ndarray  # (horizon, 4, 3) world frame, N; zero for swing feet
    status: str
    solve_ms: float  # wall time of QP construction + solve
    n_variables: int
    predicted_states: np.ndarray  # (horizon, 13)

    @property
    def first_forces(self) -> np.ndarray:
        """(4,3) forces to apply now (world frame, N)."""
        return self.forces[0]


def _piqp_solver(eps_abs: float, eps_rel: float, max_iter: int, threads: int | None = 1) -> piqp.DenseSolver:
    solver = piqp.DenseSolver()
    if threads is not None:
        solver.settings.num_threads = threads
    solver.settings.eps_abs = eps_abs
    solver.settings.eps_rel = eps_rel
    solver.settings.max_iter = max_iter
    solver.settings.verbose = False
    solver.settings.compute_timings = False
    return solver


def _friction_rows(n_feet: int, mu: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Pyramid rows for n_feet stacked (fx, fy, fz) variables: |fx| <= mu fz, |fy| <= mu fz, as lo <= G f <= hi."""
    block = np.array([[1.0, 0.0, -mu], [1.0, 0.0, mu], [0.0, 1.0, -mu], [0.0, 1.0, mu]])
    lo_block = np.array([-np.inf, 0.0, -np.inf, 0.0])
    hi_block = np.array([0.0, np.inf, 0.0, np.inf])
    G = np.kron(np.eye(n_feet), block)
    return G, np.tile(lo_block, n_feet), np.tile(hi_block, n_feet)


def _force_bounds(n_feet: int, fz_min: float, fz_max: float) -> tuple[np.ndarray, np.ndarray]:
    lo = np.tile([-np.inf, -np.inf, fz_min], n_feet)
    hi = np.tile([np.inf, np.inf, fz_max], n_feet)
    return lo, hi


class ConvexMPC:
    """Condensed convex MPC of a single rigid body with yaw-only rotation linearisation, solved by piqp."""

    def __init__(self, mass: float, inertia_body: np.ndarray, config: MPCConfig | None = None):
        """mass: kg; inertia_body: (3,3) body-frame inertia about the CoM, kg m^2."""
        self.config = config or MPCConfig()
        inertia_body = np.asarray(inertia_body, dtype=np.float64)
        if not (np.isfinite(mass) and mass > 0):
            raise ValueError(f"mass must be positive and finite, got {mass}")
        if inertia_body.shape != (3, 3) or not np.all(np.isfinite(inertia_body)):
            raise ValueError(f"inertia_body must be a finite (3,3) matrix, got shape {inertia_body.shape}")
        if np.any(np.linalg.eigvalsh(0.5 * (inertia_body + inertia_body.T)) <= 0):
            raise ValueError("inertia_body must be positive definite")
        self.mass = float(mass)
        self.inertia_body = inertia_body
        self._sqrt_weights = np.sqrt(np.tile(np.asarray(self.config.weights, dtype=np.float64),
                                             self.config.horizon))
        mu = self.config.friction
        # f = T s with s1 = mu fz - fx, s2 = mu fz + fx, s3 = mu fz - fy (all >= 0); the fourth pyramid face
        # mu fz + fy >= 0 becomes s1 + s2 - s3 >= 0, and fz bounds become box bounds on s1, s2 (inner).
        self._slack_map = np.array([[-0.5, 0.5, 0.0], [0.5, 0.5, -1.0], [0.5 / mu, 0.5 / mu, 0.0]])
        # One solver per QP size: piqp's update() keeps sizes, setup() re-allocates.
        self._solvers: dict[int, piqp.DenseSolver] = {}
        self._inv_inertia_body = np.linalg.inv(inertia_body)
        self._structure_cache: dict[bytes, tuple] = {}
        self._reg_cache: dict[int, np.ndarray] = {}
        self._blas = ThreadpoolController() if self.config.threads is not None else None
        self._lin_input = np.tile(np.eye(3) / self.mass, (1, 4))
        steps = np.arange(self.config.horizon)
        self._lag = np.clip(steps[:, None] - steps[None, :], 0, None)  # (k, j) -> k - j
        self._causal = (steps[:, None] >= steps[None, :]).astype(np.float64)[:, :, None, None]

    def __deepcopy__(self, memo: dict) -> ConvexMPC:
        """Returns an independent copy: its own caches and no solvers yet (each QP size gets a fresh piqp solver
        on first use; piqp does not warm-start, so the copy solves exactly as the original would). Shares the
        process-wide BLAS thread limiter."""
        twin = type(self).__new__(type(self))
        memo[id(self)] = twin
        for key, value in vars(self).items():
            if key == "_solvers":
                twin._solvers = {}
            elif key == "_blas":
                twin._blas = value
            else:
                setattr(twin, key, copy.deepcopy(value, memo))
        return twin

    # --- model ----------------------------------------------------------------------------------------
    def discrete_dynamics(self, yaw: float, foot_rel: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(Ad (13,13), Bd (13,12)) for the CoM-relative foot positions foot_rel (4,3), world frame, m.

        Exact zero-order-hold discretisation: Ac is nilpotent (Ac^3 = 0, Ac^2 Bc = 0), so the series stops.
        """
        ad, _ = self._state_matrix(yaw)
        return ad, self._input_matrix(yaw, foot_rel[None])[0]

    def _continuous_state_matrix(self, yaw: float) -> np.ndarray:
        ac = np.zeros((N_STATES, N_STATES))
        ac[0:3, 6:9] = yaw_matrix(yaw).T  # Theta_dot = Rz(yaw)^T omega (small roll/pitch)
        ac[3:6, 9:12] = np.eye(3)
        ac[11, 12] = -1.0  # v_z_dot = sum f_z / m - g
        return ac

    def _state_matrix(self, yaw: float) -> tuple[np.ndarray, np.ndarray]:
        dt = self.config.dt
        ac = self._continuous_state_matrix(yaw)
        return np.eye(N_STATES) + ac * dt + ac @ ac * (dt * dt / 2.0), ac

    def _disturbance(self, yaw: float, ac: np.ndarray, force, point) -> np.ndarray:
        """(horizon * 13,) state offsets from a constant external force: row k = sum_{i<=k} Ad^i d."""
        force = np.asarray(force, dtype=np.float64)
        point = np.zeros(3) if point is None else np.asarray(point, dtype=np.float64)
        if force.shape != (3,) or point.shape != (3,) or not np.isfinite(force @ force + point @ point):
            raise ValueError("external_force and external_point must be finite (3,) vectors")
        feet = np.zeros((1, 4, 3))
        feet[0, 0] = point
        d = self._input_matrix(yaw, feet)[0][:, 0:3] @ force  # discrete effect of one step of the force
        k = np.arange(self.config.horizon, dtype=np.float64)
        # sum_{i=0}^{k} Ad^i d = (k+1) d + dt k(k+1)/2 Ac d   (Ac^2 d = 0, as for any input column)
        return ((k + 1.0)[:, None] * d + (self.config.dt * k * (k + 1.0) / 2.0)[:, None] * (ac @ d)).reshape(-1)

    def _slack_inputs(self, bd: np.ndarray) -> np.ndarray:
        """Input matrices (n, 13, 12) acting on slack variables s (f = T s per foot) instead of forces."""
        n = bd.shape[0]
        return (bd.reshape(n, N_STATES, 4, 3) @ self._slack_map).reshape(n, N_STATES, 12)

    def _regulariser(self, n_feet: int) -> np.ndarray:
        """alpha ||f||^2 in slack variables: block-diagonal alpha T^T T, cached per size."""
        reg = self._reg_cache.get(n_feet)
        if reg is None:
            reg = np.kron(np.eye(n_feet), self.config.force_weight * (self._slack_map.T @ self._slack_map))
            self._reg_cache[n_feet] = reg
        return reg

    def _run_structure(self, schedule: np.ndarray):
        """Per-schedule constants, cached: runs, their contact flags, and the power-sum coefficients."""
        key = schedule.tobytes()
        cached = self._structure_cache.get(key)
        if cached is not None:
            return cached
        n_h = schedule.shape[0]
        runs = self._blocks(schedule)
        run_contact = schedule[[b0 for b0, _ in runs]]
        k = np.arange(n_h)[:, None]
        first = np.array([b0 for b0, _ in runs])[None, :]
        last = np.array([b1 - 1 for _, b1 in runs])[None, :]
        hi = np.clip(k - first + 1, 0, None)  # powers Ad^0 .. Ad^(hi-1) of block (k, run): i from lo to hi-1
        lo = np.minimum(np.clip(k - last, 0, None), hi)
        coeff_i = (hi - lo).astype(np.float64)  # sum of 1
        coeff_ac = (hi * (hi - 1) - lo * (lo - 1)) / 2.0  # sum of i
        summing = np.zeros((n_h, len(runs)))
        for i, (b0, b1) in enumerate(runs):
            summing[b0:b1, i] = 1.0
        # Columns (run, leg, axis) of the stance feet in a (rows, n_runs * 12) matrix.
        columns = np.flatnonzero(np.repeat(run_contact.reshape(-1), 3))
        if len(self._structure_cache) > 256:
            self._structure_cache.clear()
        cached = (runs, run_contact, coeff_i, coeff_ac, summing, columns)
        self._structure_cache[key] = cached
        return cached

    def _input_matrix(self, yaw: float, foot_rel: np.ndarray) -> np.ndarray:
        """(n, 13, 12) discrete input matrices for n sets of foot positions foot_rel (n, 4, 3)."""
        dt = self.config.dt
        rz = yaw_matrix(yaw)
        inv_inertia = rz @ self._inv_inertia_body @ rz.T  # yaw-rotated world inertia, inverted
        n = foot_rel.shape[0]
        x, y, z = foot_rel[..., 0], foot_rel[..., 1], foot_rel[..., 2]
        # [r_1]x ... [r_4]x side by side: (n, 3, 12)
        skews = np.zeros((n, 3, 12))
        skews[:, 0, 1::3], skews[:, 0, 2::3] = -z, y
        skews[:, 1, 0::3], skews[:, 1, 2::3] = z, -x
        skews[:, 2, 0::3], skews[:, 2, 1::3] = -y, x
        ang = inv_inertia @ skews  # omega_dot per unit force
        bd = np.empty((n, N_STATES, 12))
        bd[:, 0:3] = (dt * dt / 2.0) * (rz.T @ ang)
        bd[:, 3:6] = (dt * dt / 2.0) * self._lin_input
        bd[:, 6:9] = dt * ang
        bd[:, 9:12] = dt * self._lin_input
        bd[:, 12] = 0.0
        return bd

    # --- solve ----------------------------------------------------------------------------------------
    def _blocks(self, schedule: np.ndarray) -> list[tuple[int, int]]:
        """Split the horizon into (start, stop) runs of equal contact flags, at most input_blocking long."""
        changes = np.flatnonzero(np.any(schedule[1:] != schedule[:-1], axis=1)) + 1
        bounds = [0, *changes.tolist(), schedule.shape[0]]
        runs = []
        for b0, b1 in zip(bounds[:-1], bounds[1:], strict=True):
            runs.extend((k, min(k + self.config.input_blocking, b1))
                        for k in range(b0, b1, self.config.input_blocking))
        return runs

    def solve(self, x0: np.ndarray, x_ref: np.ndarray, foot_rel: np.ndarray, schedule: np.ndarray,
              external_force: np.ndarray | None = None, external_point: np.ndarray | None = None) -> MPCSolution:
        """Solve the horizon QP (see _solve); BLAS limited to config.threads threads meanwhile."""
        if self._blas is None:
            return self._solve(x0, x_ref, foot_rel, schedule, external_force, external_point)
        with self._blas.limit(limits=self.config.threads, user_api="blas"):
            return self._solve(x0, x_ref, foot_rel, schedule, external_force, external_point)

    def _solve(self, x0: np.ndarray, x_ref: np.ndarray, foot_rel: np.ndarray, schedule: np.ndarray,
               external_force: np.ndarray | None = None, external_point: np.ndarray | None = None) -> MPCSolution:
        """Solve the horizon QP.

        external_force (3,) world, N, acting on the body at external_point (3,) (relative to the CoM, world)
        for the whole horizon, e.g. the reaction of an object the manipulating foot pushes: a known
        disturbance the stance forces then counteract.
        x0: (13,) current state [rpy, com_pos_world, omega_world, com_vel_world, g];
        x_ref: (horizon, 13) reference for steps 1..horizon; foot_rel: (4,3) foot minus CoM positions,
        world frame, m (or (horizon,4,3) per step, e.g. with planned footholds); schedule: (horizon, 4) bool
        contact flags per step. Raises MPCError when the QP fails or returns non-finite forces.
        """
        cfg = self.config
        n_h = cfg.horizon
        x0 = np.asarray(x0, dtype=np.float64)
        x_ref = np.asarray(x_ref, dtype=np.float64)
        foot_rel = np.asarray(foot_rel, dtype=np.float64)
        schedule = np.asarray(schedule, dtype=bool)
        if x0.shape != (N_STATES,) or not np.isfinite(x0 @ x0):
            raise ValueError(f"x0 must be a finite ({N_STATES},) vector, got {x0}")
        if x_ref.shape != (n_h, N_STATES) or not np.isfinite(np.sum(x_ref * x_ref)):
            raise ValueError(f"x_ref must be a finite ({n_h}, {N_STATES}) array, got shape {x_ref.shape}")
        per_step_feet = foot_rel.ndim == 3
        if not per_step_feet and foot_rel.shape != (4, 3):
            raise ValueError(f"foot_rel must be (4,3) or ({n_h},4,3), got shape {foot_rel.shape}")
        if per_step_feet and foot_rel.shape != (n_h, 4, 3):
            raise ValueError(f"foot_rel must be (4,3) or ({n_h},4,3), got shape {foot_rel.shape}")
        if not np.isfinite(np.sum(foot_rel * foot_rel)):
            raise ValueError("foot_rel contains non-finite values")
        if schedule.shape != (n_h, 4):
            raise ValueError(f"schedule must be ({n_h}, 4) bool, got shape {schedule.shape}")
        if not np.all(schedule.any(axis=1)):
            raise MPCError("contact schedule has a horizon step with no foot in stance: the QP has no inputs")

        start = time.perf_counter()
        yaw = float(x0[2])
        dt = cfg.dt
        ac = self._continuous_state_matrix(yaw)
        ac2 = ac @ ac
        # Ac^3 = 0, so Ad^k = I + k dt Ac + (k dt)^2 / 2 Ac^2 exactly (Ad = I + N with N^3 = 0).
        steps = np.arange(1, n_h + 1, dtype=np.float64)
        aqp = (np.eye(N_STATES) + (steps * dt)[:, None, None] * ac
               + (0.5 * (steps * dt) ** 2)[:, None, None] * ac2).reshape(-1, N_STATES)
        runs, run_contact, coeff_i, coeff_ac, summing, columns = self._run_structure(schedule)
        n_runs = len(runs)
        n_feet = columns.size // 3
        rows = n_h * N_STATES
        # Friction pyramid as slack variables s >= 0 (f = T s), folded into the input matrices once, so the QP
        # is posed in s directly: only one general inequality row per foot.
        if per_step_feet:
            bd = self._slack_inputs(self._input_matrix(yaw, foot_rel))  # (n_h, 13, 12)
            powers = np.concatenate([np.eye(N_STATES)[None], aqp.reshape(n_h, N_STATES, N_STATES)[:-1]])
            blocks4 = (powers[:, None] @ bd[None])[self._lag, np.arange(n_h)[None, :]] * self._causal
            per_run = np.tensordot(blocks4, summing, axes=([1], [0])).transpose(0, 1, 3, 2)
        else:
            bd = self._slack_inputs(self._input_matrix(yaw, foot_rel[None]))[0]
            # Block (k, run) = sum_{j in run, j <= k} Ad^(k-j) Bd = a I Bd + b Ac Bd (Ac^2 Bd = 0), with the
            # scalar sums a, b of the powers' coefficients precomputed per schedule.
            per_run = coeff_i[:, :, None, None] * bd + (coeff_ac * dt)[:, :, None, None] * (ac @ bd)
            per_run = per_run.transpose(0, 2, 1, 3)  # (n_h, 13, n_runs, 12)
        b_slack = per_run.reshape(rows, n_runs * 12)[:, columns]  # stance feet only: (rows, 3 n_feet)
        b_weighted = b_slack * self._sqrt_weights[:, None]
        free = aqp @ x0
        if external_force is not None:
            free = free + self._disturbance(yaw, ac, external_force, external_point)
        error0 = free - x_ref.reshape(-1)
        hessian = b_weighted.T @ b_weighted
        hessian += self._regulariser(n_feet)
        hessian *= 2.0
        gradient = 2.0 * (b_weighted.T @ (error0 * self._sqrt_weights))

        n_var = 3 * n_feet
        solver = self._solvers.get(n_var)
        hessian = np.asfortranarray(hessian)
        if solver is None:
            mu = cfg.friction
            g_mat = np.asfortranarray(np.kron(np.eye(n_feet), np.array([[1.0, 1.0, -1.0]])))
            x_lo = np.tile([mu * cfg.fz_min, mu * cfg.fz_min, 0.0], n_feet)
            x_hi = np.tile([mu * cfg.fz_max, mu * cfg.fz_max, np.inf], n_feet)
            solver = _piqp_solver(cfg.eps_abs, cfg.eps_rel, cfg.max_iter, cfg.threads)
            solver.setup(hessian, gradient, None, None, g_mat, np.zeros(n_feet), np.full(n_feet, np.inf),
                         x_lo, x_hi)
            self._solvers[n_var] = solver
        else:
            solver.update(P=hessian, c=gradient)
        status = solver.solve()
        slack = np.array(solver.result.x, dtype=np.float64).reshape(-1)
        solve_ms = (time.perf_counter() - start) * 1e3
        if status != piqp.PIQP_SOLVED or not np.all(np.isfinite(slack)):
            # Drop the solver so that a numerically broken factorisation is not reused.
            self._solvers.pop(n_var, None)
            raise MPCError(f"MPC QP failed: status {status}, finite={bool(np.all(np.isfinite(slack)))}")
        run_forces = np.zeros((n_runs, 4, 3))
        run_forces[run_contact] = slack.reshape(n_feet, 3) @ self._slack_map.T
        forces = np.repeat(run_forces, [b1 - b0 for b0, b1 in runs], axis=0)
        predicted = (free + b_slack @ slack).reshape(n_h, N_STATES)
        return MPCSolution(forces=forces, status="solved", solve_ms=solve_ms, n_variables=n_var,
                           predicted_states=predicted)


# --- static stand QP ------------------------------------------------------------------------------------
@dataclasses.dataclass(frozen=True, kw_only=True)
class StandQPConfig:
    """Weights and bounds of the single-step force-distribution QP used to stand and as the MPC fallback."""

    wrench_weights: tuple[float, ...] = (1.0, 1.0, 10.0, 20.0, 20.0, 10.0)  # fx fy fz mx my mz
    force_weight: float = 1e-4
    friction: float = 0.6
    fz_min: float = 2.0
    fz_max: float = 160.0


@dataclasses.dataclass(frozen=True, kw_only=True)
class StandQPSolution:
    """Forces of the stand QP and the wrench they produce."""

    forces: np.ndarray  # (4,3) world, N; zero for feet not in contact
    wrench: np.ndarray  # (6,) achieved [sum f, sum r x f] about the CoM, world
    status: str


def solve_stand_qp(mass: float, foot_rel: np.ndarray, contact: np.ndarray, *,
                   accel: np.ndarray | None = None, angular_accel_term: np.ndarray | None = None,
                   config: StandQPConfig | None = None) -> StandQPSolution:
    """Distribute a desired body wrench over the contact feet (a QP, with friction pyramid and fz bounds).

    mass: kg; foot_rel: (4,3) foot minus CoM, world, m; contact: (4,) bool; accel: (3,) desired CoM
    acceleration, world, m/s^2 (default 0); angular_accel_term: (3,) desired I_world @ omega_dot, N m
    (default 0). Desired wrench = [m (accel + g e_z), angular term]. Raises MPCError when infeasible.
    """
    cfg = config or StandQPConfig()
    foot_rel = np.asarray(foot_rel, dtype=np.float64)
    contact = np.asarray(contact, dtype=bool)
    accel = np.zeros(3) if accel is None else np.asarray(accel, dtype=np.float64)
    ang = np.zeros(3) if angular_accel_term is None else np.asarray(angular_accel_term, dtype=np.float64)
    if foot_rel.shape != (4, 3) or not np.all(np.isfinite(foot_rel)):
        raise ValueError(f"foot_rel must be a finite (4,3) array, got shape {foot_rel.shape}")
    if contact.shape != (4,):
        raise ValueError(f"contact must be (4,) bool, got shape {contact.shape}")
    if not (np.all(np.isfinite(accel)) and np.all(np.isfinite(ang))):
        raise ValueError("desired acceleration terms must be finite")
    legs = np.flatnonzero(contact)
    if legs.size == 0:
        raise MPCError("stand QP: no foot in contact")
    wrench_map = np.zeros((6, 3 * legs.size))
    for i, leg in enumerate(legs):
        wrench_map[0:3, 3 * i:3 * i + 3] = np.eye(3)
        wrench_map[3:6, 3 * i:3 * i + 3] = skew(foot_rel[leg])
    desired = np.concatenate([mass * (accel + np.array([0.0, 0.0, GRAVITY])), ang])
    sqrt_w = np.sqrt(np.asarray(cfg.wrench_weights))
    aw = wrench_map * sqrt_w[:, None]
    hessian = 2.0 * (aw.T @ aw) + 2.0 * cfg.force_weight * np.eye(3 * legs.size)
    gradient = -2.0 * aw.T @ (desired * sqrt_w)
    g_mat, h_lo, h_hi = _friction_rows(legs.size, cfg.friction)
    x_lo, x_hi = _force_bounds(legs.size, cfg.fz_min, cfg.fz_max)
    solver = _piqp_solver(1e-7, 1e-7, 100)
    solver.setup(np.asfortranarray(hessian), gradient, None, None, np.asfortranarray(g_mat), h_lo, h_hi,
                 x_lo, x_hi)
    status = solver.solve()
    u = np.array(solver.result.x, dtype=np.float64)
    if status != piqp.PIQP_SOLVED or not np.all(np.isfinite(u)):
        raise MPCError(f"stand QP failed: status {status}")
    forces = np.zeros((4, 3))
    forces[legs] = u.reshape(-1, 3)
    return StandQPSolution(forces=forces, wrench=wrench_map @ u, status="solved")
