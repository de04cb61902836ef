"""fault_tolerant_design: kinematic design of optimally fault-tolerant redundant manipulators.

Nothing is computed at import time; submodules are imported lazily on first attribute access.
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

# name -> submodule that defines it. Keep sorted by name.
_EXPORTS: dict[str, str] = {
    "DEFAULT_SEED": "seeds",
    "FaultToleranceReport": "measures",
    "FaultTolerantDesignError": "errors",
    "JACOBIAN_NAMES": "jacobians",
    "apply_signed_permutation": "jacobians",
    "are_equivalent": "jacobians",
    "failure_sets": "measures",
    "fault_tolerance_index": "measures",
    "find_similarity": "jacobians",
    "gram": "jacobians",
    "isotropy_index": "measures",
    "load_jacobian": "jacobians",
    "make_rng": "seeds",
    "measure": "measures",
    "named_jacobian": "jacobians",
    "sigma_after_failure": "measures",
    "signed_permutations": "jacobians",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    try:
        module = _EXPORTS[name]
    except KeyError:
        raise AttributeError(f"module 'fault_tolerant_design' has no attribute {name!r}") from None
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted([*globals(), *__all__])
