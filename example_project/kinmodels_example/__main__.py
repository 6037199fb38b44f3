"""Use the generated models: pose, Jacobian, gravity, frames, dynamics, analytic IK and
Newton steps of IK.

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


def main() -> None:
    np.set_printoptions(precision=4, suppress=True)
    rng = np.random.default_rng(0)
    for name in models.ROBOTS:
        model = getattr(models, name)
        q = rng.uniform(-1.0, 1.0, model.NJ)
        chain = f"{model.BASE} -> {model.TIP}"
        print(
            f"== {model.NAME}: {model.NJ} joints {model.JOINT_NAMES}, {chain}, "
            f"backend {model.BACKEND}"
        )
        T = model.fk(q)
        print("pose T_base_tip at q =", q, "\n", T)
        print("Jacobian (6 x n), base frame:\n", model.jacobian(q))
        if hasattr(model, "gravity"):
            print("gravity torques:", model.gravity(q))
        if hasattr(model, "forward_dynamics"):
            simulate(model, q)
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
