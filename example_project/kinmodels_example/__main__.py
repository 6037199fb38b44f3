"""Use the generated models: pose, Jacobian, gravity, frames, dynamics, analytic IK, Newton
steps of IK, a Gauss-Newton step of optimal control on the dynamics' derivatives, and the
feet of a quadruped on a floating base.

Run with ``python -m kinmodels_example`` after ``pip install .``.
"""

from __future__ import annotations

import numpy as np

from kinmodels_example import models


def pose_error(T_goal: np.ndarray, T: np.ndarray) -> np.ndarray:
    """6-vector (position error, rotation error as axis * angle), both in the base frame."""
    dp = T_goal[:3, 3] - T[:3, 3]
    R_err = T_goal[:3, :3] @ T[:3, :3].T
    angle = np.arccos(np.clip((np.trace(R_err) - 1.0) / 2.0, -1.0, 1.0))
    w = np.array([R_err[2, 1] - R_err[1, 2], R_err[0, 2] - R_err[2, 0], R_err[1, 0] - R_err[0, 1]])
    if angle < 1e-12:
        return np.concatenate([dp, 0.5 * w])
    return np.concatenate([dp, angle / (2.0 * np.sin(angle)) * w])


def solve_ik(
    model, T_goal: np.ndarray, q0: np.ndarray, steps: int = 20
) -> tuple[np.ndarray, float]:
    """Damped Newton steps on the pose error; returns (q, final error norm)."""
    q = np.array(q0, dtype=float)
    for _ in range(steps):
        T, J = model.fk_jacobian(q)
        e = pose_error(T_goal, T)
        if np.linalg.norm(e) < 1e-12:
            break
        q = q + J.T @ np.linalg.solve(J @ J.T + 1e-9 * np.eye(6), e)
    return q, float(np.linalg.norm(pose_error(T_goal, model.fk(q))))


def simulate(model, q0: np.ndarray, seconds: float = 0.5, dt: float = 1e-4) -> None:
    """Let the arm fall from q0 with no joint torque (semi-implicit Euler steps of
    forward dynamics) and check that inverse dynamics gives the torques back."""
    M = model.mass_matrix(q0)
    print("mass matrix M(q) diagonal:", np.diag(M))
    q, qd = np.array(q0, dtype=float), np.zeros(model.NJ)
    tau = np.zeros(model.NJ)
    for _ in range(round(seconds / dt)):
        qdd = model.forward_dynamics(q, qd, tau)
        qd = qd + dt * qdd
        q = q + dt * qd
    qdd = model.forward_dynamics(q, qd, tau)
    residual = np.abs(model.inverse_dynamics(q, qd, qdd) - tau).max()
    print(f"after {seconds} s of free fall: q =", q)
    print(f"  inverse_dynamics(forward_dynamics(tau)) - tau: {residual:.1e} N m")


def step(model, q, qd, tau, dt):
    """One semi-implicit Euler step of forward dynamics: the next (q, qd)."""
    qd1 = qd + dt * model.forward_dynamics(q, qd, tau)
    return q + dt * qd1, qd1


def gauss_newton_control(model, q, qd, qd_goal, dt: float = 0.02, weight: float = 1e-8):
    """One Gauss-Newton (a one-step iLQR) update of the torques that take the arm from
    (q, qd) to moving at ``qd_goal`` after one step of ``dt``: the discrete dynamics are
    linearised with ``forward_dynamics_derivatives`` (x1 = x + dt f: A = dx1/dx, B = dx1/dtau),
    and the torque moves by the minimiser of ``|x1 - x_goal|^2 + weight |tau|^2`` on that
    linear model. The prediction is checked against the step actually taken."""
    n = model.NJ
    tau = model.gravity(q)  # start from holding still
    dq, dqd, minv = model.forward_dynamics_derivatives(q, qd, tau)
    eye = np.eye(n)
    A = np.block([[eye + dt * dt * dq, dt * eye + dt * dt * dqd], [dt * dq, eye + dt * dqd]])
    B = np.vstack([dt * dt * minv, dt * minv])
    x_goal = np.concatenate([q + dt * qd_goal, qd_goal])

    def cost(u: np.ndarray) -> float:
        x1 = np.concatenate(step(model, q, qd, u, dt))
        return float(np.sum((x1 - x_goal) ** 2) + weight * np.sum(u**2))

    r = np.concatenate(step(model, q, qd, tau, dt)) - x_goal
    du = -np.linalg.solve(B.T @ B + weight * eye, B.T @ r + weight * tau)
    predicted = float(np.sum((r + B @ du) ** 2) + weight * np.sum((tau + du) ** 2))
    print(f"Gauss-Newton step on the torques (dt = {dt} s), from cost {cost(tau):.3e}:")
    print(f"  predicted by the linearisation {predicted:.3e}, taken {cost(tau + du):.3e}")
    print(f"  |A| = {np.abs(A).max():.3f}; torque change:", du)
    return tau + du


def legged(model) -> None:
    """A robot on a floating base (``FLOATING``): q = (trunk position, quaternion x y z w,
    joints), velocities = (trunk twist in the trunk frame, joint rates). Prints where the
    feet and the centre of mass are in the world standing, after turning the trunk, and what
    holding it up takes."""
    q = model.neutral()
    q[2] = 0.32  # the trunk 32 cm up, level: the feet near the ground
    for k, name in enumerate(model.JOINT_NAMES):  # a crouched stance
        q[7 + k] = 0.7 if name.endswith("hip_pitch") else -1.4 if name.endswith("knee") else 0.0
    print(f"feet in the world frame ({model.NQ} configuration entries, {model.NV} velocities):")
    for name, T_foot in zip(model.FRAMES, model.fk_frames(q), strict=True):
        print(f"  {name:10s}", T_foot[:3, 3])
    turn = np.zeros(model.NV)
    turn[5] = 0.5  # yaw at 0.5 rad/s about the trunk's z axis
    turned = model.integrate(q, turn, 1.0)  # the SE(3) exponential, as pinocchio.integrate
    print("after yawing the trunk by 0.5 rad:", model.fk_frames(turned)[0][:3, 3], "(first foot)")
    c = model.com(q)  # the "centroidal" kind: world frame, every body the trunk carries
    print(f"centre of mass {c} m in the world, {model.TOTAL_MASS:.3f} kg in all")
    h = model.centroidal_momentum_matrix(q) @ turn  # linear, then angular about the com
    print("yawing: centroidal momentum", h, "(kg m/s, kg m^2/s)")
    g = model.gravity(q)
    print(f"holding it up: a base force of {g[:3]} N (its weight), joint torques", g[6:])
    a = model.forward_dynamics(q, np.zeros(model.NV), np.zeros(model.NV))
    print("falling with no torque: trunk acceleration", a[:3], "m/s^2 (trunk frame)")
    qpos, qvel = model.to_mujoco(q, turn)  # MuJoCo's free joint: w first, world velocity
    print("as MuJoCo's qpos:", qpos[:7], "and qvel:", qvel[:6])


def main() -> None:
    np.set_printoptions(precision=4, suppress=True)
    rng = np.random.default_rng(0)
    for name in models.ROBOTS:
        model = getattr(models, name)
        chain = f"{model.BASE} -> {model.TIP}"
        print(
            f"== {model.NAME}: {model.NJ} joints {model.JOINT_NAMES}, {chain}, "
            f"backend {model.BACKEND}"
        )
        if model.FLOATING:
            legged(model)
            print()
            continue
        q = rng.uniform(-1.0, 1.0, model.NJ)
        T = model.fk(q)
        print("pose T_base_tip at q =", q, "\n", T)
        print("Jacobian (6 x n), base frame:\n", model.jacobian(q))
        if hasattr(model, "gravity"):
            print("gravity torques:", model.gravity(q))
        if hasattr(model, "forward_dynamics"):
            simulate(model, q)
        if hasattr(model, "forward_dynamics_derivatives"):
            gauss_newton_control(model, q, np.zeros(model.NJ), np.full(model.NJ, 0.2))
        if model.FRAMES:
            print(f"positions of its {len(model.FRAMES)} frames (base frame):")
            for name, T_frame in zip(model.FRAMES, model.fk_frames(q), strict=True):
                print(f"  {name:16s}", T_frame[:3, 3])
        if hasattr(model, "ik"):
            solutions = model.ik(T, q_near=q)
            print(f"analytic IK ({model.IK_CLASS}): {len(solutions)} solutions, nearest first:")
            for s in solutions:
                print("  ", s, f"pose error {np.abs(model.fk(s) - T).max():.1e}")
        if model.NJ >= 6:
            q_start = q + rng.normal(0.0, 0.1, model.NJ)
            q_ik, err = solve_ik(model, T, q_start)
            print(f"IK from a perturbed start: pose error {err:.2e} at q =", q_ik)
        print()


if __name__ == "__main__":
    main()
