"""The time response of the rotating arm to one base command: modal coordinates turned into
nodal displacements, the rigid and flexible end of the arm (Eq. 7-8) and their difference."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np

from .. import _validate as check
from .._numerics import rotate
from ..shapes import deformed_shape
from ..validity import SMALL_DEFLECTION, SmallDeflectionWarning

__all__ = ["SMALL_DEFLECTION", "Response", "SmallDeflectionWarning"]

if TYPE_CHECKING:
    from .commands import Command
    from .rotating import RotatingArm


@dataclass(frozen=True, eq=False)
class Response:
    """The time response of a :class:`~flexarm.motion.RotatingArm` to one base command."""

    arm: RotatingArm
    command: Command
    t: np.ndarray
    move_index: int  # sample at which the move ends
    eta: np.ndarray  # (n_t, k) modal coordinates
    eta_dot: np.ndarray
    physics: str = "linear"  # "coupled": the floating-frame terms of motion.coupled
    final_eta: np.ndarray | None = None  # static sag at the final angle (None: the linear one)

    @cached_property
    def theta(self) -> np.ndarray:
        """Base angle (rad) at each sample."""
        return self.command.theta(self.t)

    @property
    def move_end(self) -> float:
        """Time at which the move ends (s)."""
        return float(self.t[self.move_index])

    @property
    def dt(self) -> float:
        """Sample interval (s)."""
        return float(self.t[1] - self.t[0])

    def displacements(self, frame: str = "body") -> np.ndarray:
        """Elastic nodal displacements (n_t, n_dof); ``frame="fixed"`` rotates (u, v) by theta1."""
        q = self.eta @ self.arm.modes.T
        if frame == "body":
            return q
        check.choice("frame", frame, ("body", "fixed"))
        nodal = q.reshape(len(self.t), -1, 3)
        nodal[..., :2] = rotate(self.theta, nodal[..., :2])
        return nodal.reshape(len(self.t), -1)

    def deformed_shape(self, index: int, scale: float = 1.0, points: int = 11) -> np.ndarray:
        """Centre line of the robot at sample ``index`` in the fixed frame, elastic deflection
        magnified by ``scale`` (0 gives the rigid robot), shape (n_elements, points, 2)."""
        q = self.eta[index] @ self.arm.modes.T
        body = deformed_shape(self.arm.mesh, q, scale, points)
        return rotate(np.full(len(body), self.theta[index]), body)

    def velocities(self) -> np.ndarray:
        """Elastic nodal velocities in the body frame (n_t, n_dof)."""
        return self.eta_dot @ self.arm.modes.T

    @cached_property
    def tip_deflection(self) -> np.ndarray:
        """End-of-arm elastic deflection in the body frame, (n_t, 2)."""
        return self.eta @ self.arm.modes[self.arm.tip_dofs].T

    @cached_property
    def rigid(self) -> np.ndarray:
        """Rigid end-of-arm position ``R(theta1) r_tip`` in the fixed frame, (n_t, 2)."""
        tip = np.broadcast_to(self.arm.tip_body, (len(self.t), 2))
        return rotate(self.theta, tip)

    @cached_property
    def error(self) -> np.ndarray:
        """Flexible minus rigid end-of-arm position in the fixed frame, ``R(theta1) u_tip``."""
        return rotate(self.theta, self.tip_deflection)

    @property
    def flexible(self) -> np.ndarray:
        """Flexible end-of-arm position ``r + R(theta1) u_tip`` in the fixed frame, (n_t, 2)."""
        return self.rigid + self.error

    def error_components(self, about_final: bool = False) -> np.ndarray:
        """Tip deflection along (radial) and across (tangential) the hub-to-tip line, (n_t, 2);
        ``about_final=True`` subtracts the static sag at the final angle first."""
        e = self.arm.tip_body / np.linalg.norm(self.arm.tip_body)
        n = np.array([-e[1], e[0]])
        d = self.tip_deflection - (self.static_final if about_final else 0.0)
        return np.column_stack([d @ e, d @ n])

    @cached_property
    def deflection_ratio(self) -> float:
        """Largest elastic deflection of the end of the arm over the robot's length, u / L
        (static sag included; L the sum of the arm lengths; see :data:`SMALL_DEFLECTION`)."""
        reach = sum(a.length for a in self.arm.body.arms)
        return float(np.linalg.norm(self.tip_deflection, axis=1).max() / reach)

    @property
    def peak_error(self) -> float:
        """Largest distance between the flexible and rigid end of the arm (m), sag included."""
        return float(np.linalg.norm(self.error, axis=1).max())

    @cached_property
    def static_final(self) -> np.ndarray:
        """Static sag of the end of the arm (body frame) at the final angle, (2,)."""
        return self.arm.modes[self.arm.tip_dofs] @ self._final_eta

    @cached_property
    def _final_eta(self) -> np.ndarray:
        """Modal coordinates of the static sag at the final angle, of the response's model."""
        if self.final_eta is not None:
            return self.final_eta
        return self.arm.static_coordinates(self.theta[-1])[0]

    def residual(self) -> np.ndarray:
        """Distance of the end of the arm from its final static position after the move (m)."""
        after = self.tip_deflection[self.move_index :]
        return np.linalg.norm(after - self.static_final, axis=1)

    @property
    def residual_amplitude(self) -> float:
        """Largest residual distance over the observation window after the move (m)."""
        return float(self.residual().max())

    def energy(self) -> np.ndarray:
        """Elastic + kinetic energy of the vibration about the final static state (per sample),
        ``0.5 (u'^T M u' + (u - u_s)^T K (u - u_s))`` from the free-DOF M and K (without K_G,
        also for ``physics="coupled"``)."""
        free = self.arm.mesh.free_dofs
        u = self.displacements()[:, free]
        v = self.velocities()[:, free]
        us = self.arm.modes[free] @ self._final_eta
        d = u - us
        return 0.5 * (
            np.einsum("ti,ti->t", v, (self.arm.M @ v.T).T)
            + np.einsum("ti,ti->t", d, (self.arm.K @ d.T).T)
        )

    def summary(self) -> dict:
        """The numbers the CLI prints."""
        shaper = getattr(self.command, "shaper", None)
        return {
            "omega1_rad_s": self.arm.omega1,
            "peak_error_m": self.peak_error,
            "residual_amplitude_m": self.residual_amplitude,
            "shaper": "none" if shaper is None else shaper.name,
            "move_end_s": self.move_end,
            "n_modes": self.arm.n_modes,
            "physics": self.physics,
            "design_omega_rad_s": None if shaper is None else shaper.omega,
            "deflection_ratio": self.deflection_ratio,
        }
