"""The two manifold searches a Monte Carlo estimate can run (names only; no heavy imports).

``"converged"`` is the toolkit's search (nearest seeds alternating with restarts, every seed
explained, :mod:`~fault_tolerant_design.analysis.manifold_search`); ``"reference"`` is Section
6.4.2's: the five cloud configurations nearest each point
(:func:`~fault_tolerant_design.analysis.search_options.reference_search`: no restarts and no
polish of the traced maxima), kept to reproduce
the printed figures, which it biases low (docs/errata.md).
"""

from __future__ import annotations

from typing import Literal, get_args

from fault_tolerant_design.errors import InvalidArgumentError

__all__ = ["SEARCH_MODES", "SearchMode", "check_search_mode"]

SearchMode = Literal["converged", "reference"]
#: The search modes, in the order the CLI lists them.
SEARCH_MODES: tuple[SearchMode, ...] = get_args(SearchMode)


def check_search_mode(search: object) -> SearchMode:
    """Validate a search mode name.

    Raises:
        InvalidArgumentError: If ``search`` is not one of :data:`SEARCH_MODES` (the message
            lists them).
    """
    if isinstance(search, str) and search in SEARCH_MODES:
        return search  # type: ignore[return-value]
    raise InvalidArgumentError(
        f"unknown search {search!r}; valid: {', '.join(SEARCH_MODES)}", search
    )
