"""Seeds: every random procedure in the toolkit takes one, defaulting to :data:`DEFAULT_SEED`."""

from __future__ import annotations

import numpy as np

from fault_tolerant_design.errors import InvalidArgumentError
from fault_tolerant_design.validation import is_integer

__all__ = ["DEFAULT_SEED", "make_rng", "resolve_seed"]

#: The seed used when none is given; results record the seed they used.
DEFAULT_SEED = 20260101


def resolve_seed(seed: object = None) -> int:
    """The seed a procedure runs with and records: ``seed`` as a Python int, ``None`` meaning
    :data:`DEFAULT_SEED`.

    Args:
        seed: A non-negative integer (Python or numpy) or ``None``.

    Returns:
        The seed, ``>= 0``.

    Raises:
        InvalidArgumentError: If ``seed`` is a bool, a float (``1.5`` is not run as ``1``), any
            other non-integer, or negative.
    """
    if seed is None:
        return DEFAULT_SEED
    if not is_integer(seed) or seed < 0:
        raise InvalidArgumentError(
            f"seed must be a non-negative integer or None (the default, {DEFAULT_SEED}); "
            f"got {seed!r} ({type(seed).__name__})",
            seed,
        )
    return int(seed)


def make_rng(seed: int | None = None) -> np.random.Generator:
    """A NumPy generator (PCG64) for :func:`resolve_seed` ``(seed)``.

    Args:
        seed: A non-negative integer or ``None`` (:data:`DEFAULT_SEED`).

    Returns:
        The generator.

    Raises:
        InvalidArgumentError: If ``seed`` is not a non-negative integer.
    """
    return np.random.default_rng(resolve_seed(seed))
