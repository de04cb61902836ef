"""The ``ftd`` command line: thin wrappers that parse, call the library and print.

Each subcommand lives in a module ``fault_tolerant_design.cli.cmd_<name>`` defining
``register(subparsers)``; :func:`main` discovers them, so adding a command touches one file.
Errors of the library (:class:`~fault_tolerant_design.errors.FaultTolerantDesignError`) are
printed as one line on stderr with exit status 2; Ctrl-C exits with status 130.
"""

from __future__ import annotations

import argparse
import importlib
import pkgutil
import sys
from collections.abc import Sequence
from typing import NoReturn

from fault_tolerant_design.errors import FaultTolerantDesignError

__all__ = ["build_parser", "main"]


class _Parser(argparse.ArgumentParser):
    """An argument parser whose usage errors are one line on stderr (exit 2), no usage dump."""

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {' '.join(message.split())} (see --help)\n")


def build_parser() -> argparse.ArgumentParser:
    """Build the ``ftd`` argument parser with every discovered subcommand."""
    parser = _Parser(
        prog="ftd",
        description="Design and analyse optimally fault-tolerant redundant manipulators.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    package = importlib.import_module(__name__)
    names = sorted(
        m.name for m in pkgutil.iter_modules(package.__path__) if m.name.startswith("cmd_")
    )
    for name in names:
        module = importlib.import_module(f"{__name__}.{name}")
        module.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``ftd``; returns the exit status.

    Args:
        argv: Arguments without the program name (default: ``sys.argv[1:]``).

    Returns:
        0 on success, 2 on a usage or input error, 130 on interruption.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        result = args.func(args)
    except FaultTolerantDesignError as exc:
        msg = " ".join(str(exc).split())
        print(f"ftd {args.command}: error: {msg}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"ftd {args.command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 1
    return int(result or 0)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
