"""Seeds: every random procedure in the toolkit takes one, defaulting to :data:`DEFAULT_SEED`."""

from __future__ import annotations

import numpy as np

from fault_tolerant_design.errors import InvalidArgumentError

__all__ = ["DEFAULT_SEED", "make_rng"]

#: The seed used when none is given; results record the seed they used.
DEFAULT_SEED = 20260101


def make_rng(seed: int | None = None) -> np.random.Generator:
    """A NumPy generator (PCG64) for ``seed`` (``None`` means :data:`DEFAULT_SEED`).

    Args:
        seed: A non-negative integer or ``None``.

    Returns:
        The generator.

    Raises:
        InvalidArgumentError: If ``seed`` is not a non-negative integer.
    """
    if seed is None:
        seed = DEFAULT_SEED
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise InvalidArgumentError(f"seed must be a non-negative integer; got {seed!r}", seed)
    return np.random.default_rng(int(seed))
