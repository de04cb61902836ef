"""The shared array type aliases of the package (a leaf utility: no imports of the package)."""

from __future__ import annotations

from typing import TypeAlias

import numpy as np
from numpy.typing import NDArray

__all__ = ["BoolArray", "FloatArray", "IntArray"]

#: A float64 array; docstrings give its shape and units.
FloatArray: TypeAlias = NDArray[np.float64]
#: An int64 array.
IntArray: TypeAlias = NDArray[np.int64]
#: A boolean array.
BoolArray: TypeAlias = NDArray[np.bool_]
