"""The ``ftd`` command line: thin wrappers that parse, call the library and print.

Each subcommand lives in a module ``fault_tolerant_design.cli.cmd_<name>`` defining
``register(subparsers)``; :func:`main` discovers them, so adding a command touches one file.
Errors of the library (:class:`~fault_tolerant_design.errors.FaultTolerantDesignError`) are
printed as one line on stderr with exit status 2; anything unexpected as one line naming a bug
report with exit status 1 (``ftd --debug COMMAND ...`` shows the traceback of such a bug; an
input error stays one line); Ctrl-C exits with status 130. Output goes through the stream guards
of :mod:`fault_tolerant_design.cli.common`: a standard output that cannot be written (full
device, closed, an encoding that cannot represent the text) is one line and exit status 2, a
reader that went away (``| head``) ends quietly with 141 (128 + ``SIGPIPE``), and a standard
error that cannot be written never fails the run.
"""

from __future__ import annotations

import argparse
import contextlib
import errno
import importlib
import pkgutil
import sys
import traceback
import warnings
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
    parser.add_argument(
        "--debug",
        action="store_true",
        help="show the Python traceback of an error (give it before COMMAND)",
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


BUG_REPORT = "please report this bug with the command line at the project's issue tracker"


def _one_line(text: str, limit: int = 500) -> str:
    msg = " ".join(str(text).split())
    return msg if len(msg) <= limit else msg[: limit - 3] + "..."


#: Exit status after a broken pipe on stdout: that of a process killed by SIGPIPE (128 + 13).
EXIT_BROKEN_PIPE = 141

#: ``OSError`` numbers that name a problem of the user's paths or devices, not a bug: one line,
#: exit status 2, wherever they surface (e.g. reading a path longer than the file system allows).
_ENVIRONMENT_ERRNOS = frozenset(
    getattr(errno, name)
    for name in (
        "ENAMETOOLONG",
        "ENOTDIR",
        "EISDIR",
        "ELOOP",
        "EACCES",
        "EPERM",
        "EROFS",
        "ENOSPC",
        "EDQUOT",
        "EFBIG",
        "EIO",
        "ENXIO",
        "ENODEV",
        "ETXTBSY",
        "EMFILE",
        "ENFILE",
    )
    if hasattr(errno, name)
)


def main(argv: Sequence[str] | None = None) -> int:
    """Run ``ftd``; returns the exit status.

    Any :class:`~fault_tolerant_design.errors.FaultTolerantDesignError`, and an ``OSError`` of
    the user's paths or devices (a name too long, no space left, permission denied, ...),
    becomes one line on stderr and exit status 2, also with ``--debug``; any other exception one
    line naming a bug report and exit status 1 (the traceback only with ``--debug`` before the
    command); Ctrl-C, also during start-up, one line and 130. Standard output that cannot be
    written is one line and 2 (closed at start: refused before any work); a broken pipe on it
    ends quietly with :data:`EXIT_BROKEN_PIPE`. Warnings raised while a command runs are held
    back: printed one line each after a success, dropped after an error (the error line is the
    whole story).

    Args:
        argv: Arguments without the program name (default: ``sys.argv[1:]``).

    Returns:
        0 on success, 1 on an internal error, 2 on a usage or input error or an unwritable
        stdout, 130 on interruption, 141 when the reader of stdout went away.
    """
    from .common import guarded_streams, stdout_closed

    args_list = list(sys.argv[1:] if argv is None else argv)
    debug = bool(args_list) and args_list[0] == "--debug"
    if debug:
        args_list = args_list[1:]
    command = next((a for a in args_list if not a.startswith("-")), "")
    prog = f"ftd {command}".rstrip()
    if stdout_closed():
        if sys.stderr is not None:
            with contextlib.suppress(OSError, ValueError):
                print(
                    f"{prog}: error: stdout is closed; redirect it (e.g. > FILE or > /dev/null)",
                    file=sys.stderr,
                )
        return 2
    try:
        with guarded_streams() as out:
            status = _run(args_list, prog, debug)
            if status == 0:  # a cut stream never looks like success
                out.flush()
                out.check()
    except BrokenPipeError:
        return EXIT_BROKEN_PIPE
    except FaultTolerantDesignError as exc:  # stdout failed in the final flush
        with contextlib.suppress(OSError, ValueError):
            print(f"{prog}: error: {_one_line(str(exc))}", file=sys.stderr)
        return 2
    return status


def _run(args_list: list[str], prog: str, debug: bool) -> int:
    from .execution_options import EXIT_SIGINT, EXIT_SIGTERM, Terminated, sigterm_as_interrupt

    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            parser = build_parser()
            args = parser.parse_args(args_list)
            prog = f"ftd {args.command}"
            with sigterm_as_interrupt():
                result = args.func(args)
    except FaultTolerantDesignError as exc:
        print(f"{prog}: error: {_one_line(str(exc))}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as exc:
        detail = f"; {_one_line(str(exc))}" if str(exc) else ""
        by = " by SIGTERM" if isinstance(exc, Terminated) else ""
        print(f"{prog}: interrupted{by}{detail}", file=sys.stderr)
        return EXIT_SIGTERM if by else EXIT_SIGINT
    except BrokenPipeError:
        raise
    except SystemExit:
        raise
    except OSError as exc:
        if exc.errno not in _ENVIRONMENT_ERRNOS:
            return _internal(prog, exc, debug)
        where = f" {_one_line(str(exc.filename), 120)!r}" if exc.filename is not None else ""
        print(f"{prog}: error: cannot use{where}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    except Exception as exc:
        return _internal(prog, exc, debug)
    for w in _unique(caught):
        print(f"{prog}: warning: {_one_line(str(w.message), 300)}", file=sys.stderr)
    return int(result or 0)


def _internal(prog: str, exc: Exception, debug: bool) -> int:
    """One line naming a bug report (the traceback before it with ``--debug``); status 1."""
    if debug:
        traceback.print_exception(exc, file=sys.stderr)
    print(
        f"{prog}: internal error ({type(exc).__name__}: {_one_line(str(exc), 200)}); "
        f"{BUG_REPORT} (rerun with --debug for the traceback)",
        file=sys.stderr,
    )
    return 1


def _unique(caught: list[warnings.WarningMessage]) -> list[warnings.WarningMessage]:
    seen: set[str] = set()
    out = []
    for w in caught:
        key = f"{w.category.__name__}:{w.message}"
        if key not in seen:
            seen.add(key)
            out.append(w)
    return out


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
