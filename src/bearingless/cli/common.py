"""Shared pieces of the command line (private to :mod:`bearingless.cli.main`).

The usage error and parser, the one-line messages, the configuration and output
options every subcommand takes, and atomic writing of results.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, NoReturn

from ..config import Config, load_config
from ..io import write_csv, write_json

__all__ = ["PROG"]

PROG = "bearingless"


class _UsageError(Exception):
    """Bad command-line input that is not a configuration error (exit status 2)."""


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors become one line instead of usage + exit."""

    def error(self, message: str) -> NoReturn:
        """Raise :class:`_UsageError` for ``message``.

        Parameters
        ----------
        message
            The argparse error message.
        """
        raise _UsageError(f"{message} (see '{self.prog} --help')")


def _say(message: str) -> None:
    """Write one line to stderr (newlines inside ``message`` are folded)."""
    print(f"{PROG}: {' '.join(message.split())}", file=sys.stderr)


# --------------------------------------------------------------------------- helpers


def _add_config_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "config",
        nargs="?",
        default="nominal",
        metavar="CONFIG",
        help="preset name (see 'bearingless presets') or TOML file (default: nominal)",
    )
    p.add_argument(
        "--set",
        action="append",
        default=[],
        dest="overrides",
        metavar="KEY=VALUE",
        help="override a key, e.g. --set flexbeam.precone=0.05 (repeatable; VALUE is TOML)",
    )


def _add_output_arguments(p: argparse.ArgumentParser, out_help: str) -> None:
    p.add_argument("--json", action="store_true", help="print JSON on stdout instead of a table")
    p.add_argument("--out", metavar="FILE", type=Path, help=out_help)


def _load(args: argparse.Namespace) -> Config:
    return load_config(args.config, args.overrides)


def _write(
    path: Path,
    data: Mapping[str, Any],
    cfg: Config,
    table: tuple[Sequence[str], Sequence[Sequence[Any]]] | None = None,
) -> None:
    """Write ``data`` to ``path`` atomically: CSV of ``table`` for ``.csv``, else JSON."""
    try:
        if path.suffix.lower() == ".csv":
            if table is None:
                raise _UsageError(f"--out {path}: this command writes JSON, not CSV")
            write_csv(path, table[0], table[1], cfg)
        else:
            write_json(path, data, cfg)
    except OSError as error:
        raise _UsageError(f"cannot write {path}: {error.strerror or error}") from None
    _say(f"wrote {path}")


def _check_writable(path: Path | None) -> None:
    """Refuse before any work an output whose directory is missing or not writable."""
    if path is None:
        return
    if path.is_dir():  # '--out DIR', or '--out ""' (the current directory)
        raise _UsageError(f"cannot write {path}: it is a directory; give a file name")
    directory = path.parent
    if not directory.is_dir():
        raise _UsageError(f"cannot write {path}: no directory {directory}")
    if not os.access(directory, os.W_OK | os.X_OK):
        raise _UsageError(f"cannot write {path}: directory {directory} is not writable")


#: What the first run's compilation takes, measured (README.md, docs/performance.md).
COMPILE_SECONDS = "about 45 s"


def _terminal() -> bool:
    """Whether stderr is a terminal (notes of progress are for a person watching)."""
    return bool(getattr(sys.stderr, "isatty", lambda: False)())


def _note_compilation() -> None:
    """Say so before the numerical kernels compile (a first run), which takes a while.

    On a terminal only, as the progress bar: a log or a pipe gets the results alone.
    """
    if not _terminal():
        return
    from .. import analysis  # noqa: F401  (imports every kernel)
    from ..jit import cached

    if not cached():
        _say(f"compiling the numerical kernels (first run, {COMPILE_SECONDS}; cached afterwards)")


def _source(args: argparse.Namespace) -> str:
    text = f"{args.config}"
    return text + "".join(f" --set {o}" for o in args.overrides)


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{value} must be >= 1")
    return value
