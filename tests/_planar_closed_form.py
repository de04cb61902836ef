"""Closed-form planar nR kinematics for tests ONLY (cross-checks the engine; never in production).

Joint i rotates about z at the tip of link i-1; link lengths ``a``; joint 1 at the origin; the
absolute angle of link i is ``q_1 + ... + q_i`` (design angles are part of ``q``). Follows
``fault_tolerant_design.analysis.selfmotion.task.TaskKinematics`` (task "planar").
"""

from __future__ import annotations

import numpy as np


class PlanarArm:
    task = "planar"
    task_dim = 2
    point_dim = 2

    def __init__(self, lengths):
        self.a = np.asarray(lengths, dtype=np.float64)
        self.dof = len(self.a)

    def _phi(self, Q):
        return np.cumsum(np.asarray(Q, dtype=np.float64), axis=-1)

    def point(self, Q):
        phi = self._phi(Q)
        return np.stack([(self.a * np.cos(phi)).sum(-1), (self.a * np.sin(phi)).sum(-1)], -1)

    position = point

    def jacobian(self, Q):
        phi = self._phi(Q)
        cx = self.a * np.cos(phi)
        cy = self.a * np.sin(phi)
        # column i: sum over links j >= i
        sx = np.cumsum(cx[..., ::-1], -1)[..., ::-1]
        sy = np.cumsum(cy[..., ::-1], -1)[..., ::-1]
        return np.stack([-sy, sx], axis=-2)

    def residual(self, Q, targets):
        return np.asarray(targets) - self.point(Q), self.jacobian(Q)

    def random_angles(self, count, seed=None):
        rng = np.random.default_rng(20260101 if seed is None else seed)
        return -np.pi + 2 * np.pi * rng.random((count, self.dof))


def design_configuration(J):
    """Joint angles of a planar arm whose Jacobian (2 x n, joint 1 at the origin) is ``J``."""
    J = np.asarray(J, dtype=np.float64)
    pe = np.array([J[1, 0], -J[0, 0]])
    pts = [pe - np.array([J[1, i], -J[0, i]]) for i in range(J.shape[1])] + [pe]
    links = np.diff(np.array(pts), axis=0)
    phi = np.arctan2(links[:, 1], links[:, 0])
    q = np.diff(np.concatenate([[0.0], phi]))
    return (q + np.pi) % (2 * np.pi) - np.pi, np.linalg.norm(links, axis=1)
