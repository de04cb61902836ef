"""The exception hierarchy of fault_tolerant_design.

Every error the library raises on bad input is a :class:`FaultTolerantDesignError`. Each carries the
offending value in ``value`` (``None`` when there is no single value to name) so that callers and
the CLI can report it; the message names the problem and, where there is a finite set of valid
choices, the alternatives.
"""

from __future__ import annotations

__all__ = [
    "DHError",
    "FaultTolerantDesignError",
    "InputFileError",
    "InvalidArgumentError",
    "InvalidJacobianError",
    "ModelError",
    "NotPlanarError",
    "NotRevoluteError",
    "URDFError",
    "UnknownNameError",
    "ViewerError",
]


class FaultTolerantDesignError(Exception):
    """Root of every error raised by fault_tolerant_design on bad input or an impossible request.

    Attributes:
        value: The offending value, or ``None``.
    """

    def __init__(self, message: str, value: object = None) -> None:
        super().__init__(message)
        self.value = value


class InvalidArgumentError(FaultTolerantDesignError, ValueError):
    """An argument has the wrong type, shape or range (a count, a seed, a tolerance, ...)."""


class InvalidJacobianError(FaultTolerantDesignError, ValueError):
    """A Jacobian has the wrong rank (array dimension), shape, or non-finite entries."""


class NotPlanarError(InvalidJacobianError):
    """A Jacobian is not a 2 x n planar positional Jacobian where one is required."""


class NotRevoluteError(InvalidJacobianError):
    """A 6 x n Jacobian column is not a revolute twist (unit omega, v orthogonal to omega)."""


class UnknownNameError(FaultTolerantDesignError, KeyError):
    """A name (Jacobian, robot, frame, joint, option) is not one of the known ones."""

    def __str__(self) -> str:  # KeyError quotes its message; keep it readable.
        return str(self.args[0]) if self.args else ""


class InputFileError(FaultTolerantDesignError, OSError):
    """A file cannot be read, is empty, or does not hold what it should."""


class DHError(FaultTolerantDesignError, ValueError):
    """A DH table is malformed or cannot be computed from the given input."""


class URDFError(FaultTolerantDesignError, ValueError):
    """A URDF fails the input gate (:mod:`fault_tolerant_design.engine.urdf_input`).

    Raised for text that is not UTF-8 or well-formed XML, declared entities, unknown joint types,
    missing or duplicate links and joints, loops, zero or non-finite axes, origins beyond
    ``MAX_URDF_LENGTH`` / ``MAX_URDF_ANGLE``, revolute or prismatic limits without
    ``lower < upper``, no movable (revolute, continuous or prismatic) joint, a mimic joint on the
    chain that moves the tool, or a model Pinocchio cannot build. Prismatic joints are accepted.
    """


class ModelError(FaultTolerantDesignError, ValueError):
    """A robot model cannot be built or does not fit the request (tool frame, task space, q size)."""


class ViewerError(FaultTolerantDesignError, RuntimeError):
    """The MeshCat viewer cannot be started or written."""
