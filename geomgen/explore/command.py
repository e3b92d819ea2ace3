"""``geomgen explore STUDY.toml``: the command line of a study (its options, progress and exit)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from geomgen.terminal import StatusLine

EXIT_OK, EXIT_NONE_FEASIBLE, EXIT_INVALID, EXIT_INTERNAL, EXIT_ENVIRONMENT = 0, 1, 2, 3, 4


def add_parser(sub: Any) -> None:
    """Add the ``explore`` command to the CLI's subparsers."""
    e = sub.add_parser(
        "explore", help="search a design space for designs that work",
        description="Run a study: vary keys of a parameter file, judge every candidate as 'check' does "
                    "(with the certified sweep), and write results.csv, results.parquet, best/*.toml, "
                    "pareto.png and study.md. Exit 0 when a feasible design is found, 1 when none is, "
                    "2 for a bad study file, 4 when the output cannot be written.")
    e.add_argument("study", type=Path, metavar="STUDY.toml", help="study file")
    e.add_argument("--out", type=Path, metavar="DIR", help="output folder (default out/studies/<file stem>)")
    e.add_argument("--workers", type=_positive, metavar="N", default=None,
                   help="worker processes (default: every core this process may use)")
    e.add_argument("--scheduler", type=_address, metavar="ADDRESS", default=None,
                   help="run on a Dask cluster: tcp://host:port or tls://host:port (Dask's TLS settings "
                        "apply), or 'local' to start one with --workers processes on 127.0.0.1")
    e.add_argument("--budget", type=_positive, metavar="N", default=None, help="candidates (default: the file's)")
    e.add_argument("--seed", type=_whole, metavar="N", default=None, help="seed (default: the file's)")
    e.add_argument("--resume", action="store_true", help="go on with the study already in the output folder")
    e.add_argument("-q", "--quiet", action="store_true", help="no progress bar and no summary")


def _address(text: str) -> str:
    if text == "local" or (text.startswith(("tcp://", "tls://")) and ":" in text[6:]):
        return text
    raise argparse.ArgumentTypeError(f"not a scheduler address: {text!r}; allowed: tcp://host:port, "
                                     "tls://host:port or local")


def _whole(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a whole number: {text!r}") from None


def _positive(text: str) -> int:
    value = _whole(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"{value} is out of range; allowed: a whole number >= 1")
    return value


class Bar(StatusLine):
    """A progress bar on stderr, only on a terminal and without --quiet."""

    def __init__(self, enabled: bool, name: str) -> None:
        super().__init__(enabled)
        self.name = name

    def __call__(self, done: int, total: int, feasible: int) -> None:
        n = 30
        filled = n * done // max(total, 1)
        self.show(f"explore {self.name} [{'#' * filled}{'-' * (n - filled)}] {done}/{total}, {feasible} feasible")


def _error(message: str, status: int, bar: StatusLine | None = None) -> int:
    """Clear the progress bar, print one error line; returns ``status``."""
    if bar is not None:
        bar.done()
    print(f"geomgen: error: {message}", file=sys.stderr)
    return status


def main(args: argparse.Namespace) -> int:
    """Run ``geomgen explore``; returns the exit status (3 with a traceback for a bug)."""
    import traceback
    try:
        return _main(args)
    except Exception:               # not 1: that status means no feasible design
        traceback.print_exc()
        print("geomgen: internal error (a bug in geomgen, not in your study); the finished candidates are kept",
              file=sys.stderr)
        return EXIT_INTERNAL


def _main(args: argparse.Namespace) -> int:
    from geomgen.explore.loop import run_study
    from geomgen.explore.runners import Unreachable
    from geomgen.explore.store import Busy
    from geomgen.explore.study import load_study
    from geomgen.export.oserrors import WRITE_ERRNOS, WriteError
    from geomgen.export.study import write_outputs
    from geomgen.params import ParamError
    from geomgen.pipeline import sweep_workers
    try:
        study = load_study(args.study, budget=args.budget, seed=args.seed)
    except ParamError as exc:
        return _error(f"{exc} (nothing was written)", EXIT_INVALID)
    out = args.out if args.out is not None else Path("out") / "studies" / args.study.stem
    if args.out is None:
        out.parent.mkdir(parents=True, exist_ok=True)
    elif not out.resolve().parent.is_dir():
        return _error(f"cannot write {out}: its parent folder does not exist (nothing was written)",
                      EXIT_ENVIRONMENT)
    bar = Bar(not args.quiet, study.name)
    kept = "the finished candidates are kept; --resume goes on"
    try:
        outcome = run_study(study, out, workers=args.workers or sweep_workers(), scheduler=args.scheduler,
                            resume=args.resume, progress=bar)
        bar.done()
        best = write_outputs(study, outcome.rows, out)
    except ParamError as exc:
        return _error(f"{exc} (nothing was changed)", EXIT_INVALID, bar)
    except (Unreachable, WriteError) as exc:
        return _error(f"{exc} ({kept})", EXIT_ENVIRONMENT, bar)
    except Busy as exc:
        return _error(f"{exc}; wait for it or give another --out (nothing was changed)", EXIT_ENVIRONMENT, bar)
    except OSError as exc:
        if exc.errno not in WRITE_ERRNOS:
            bar.done()
            raise
        return _error(f"cannot write {exc.filename or out}: {exc.strerror} ({kept})", EXIT_ENVIRONMENT, bar)
    except KeyboardInterrupt:
        bar.done()
        print(f"geomgen: interrupted; the finished candidates are kept in {out} (--resume goes on)",
              file=sys.stderr)
        return 130
    if not args.quiet:
        n = len(outcome.rows) - 1
        where = f"; best designs in {out / 'best'}" if best else ""
        print(f"{study.name}: {outcome.feasible} of {n} candidates feasible{where} (see {out / 'study.md'})")
    return EXIT_OK if outcome.feasible else EXIT_NONE_FEASIBLE
