"""The ``rotorcas`` command.

    rotorcas run PROBLEM.toml --out DIR      every analysis the file names
    rotorcas ANALYSIS PROBLEM.toml [flags]   one analysis (static, modal, campbell, simulate,
                                             periodic, continuation, sweep); its flags are its
                                             options (``rotorcas simulate -h``)
    rotorcas check PROBLEM.toml              validate the rotor and every analysis table

Exit status: 0 success; 1 an internal error (a bug: the traceback is printed, please report
it); 2 bad input (the message names the file, the table and the key; also a problem file
without any analysis table given to ``run``); 3 a solver failed; 4 partial results (every
analysis ran, but a sweep has points that failed: NaN rows with a reason in sweep.csv);
130 interrupted (Ctrl-C); 141 the standard output was closed (``rotorcas run ... | head -1``):
the command stops quietly, as Unix tools do, after recording the analysis that finished.
Messages go to stderr; ``-v`` logs progress (``-vv`` debug).
"""

from __future__ import annotations

import argparse
import logging
import os
import signal
import sys
import traceback
from pathlib import Path

from .analyses import ANALYSES
from .errors import ConvergenceError, FilmOverloadError, ModelError

__all__ = ["main"]

log = logging.getLogger("rotorcas")

#: longest file name accepted for the output folder's last component
MAX_NAME = 200

#: the exit statuses (the module's docstring and ``rotorcas --help`` explain them)
EXIT_OK, EXIT_BUG, EXIT_INPUT, EXIT_SOLVER, EXIT_PARTIAL = 0, 1, 2, 3, 4
EXIT_INTERRUPTED = 128 + signal.SIGINT
EXIT_PIPE = 128 + signal.SIGPIPE

EXIT_HELP = """exit status:
  0    success
  1    internal error (a bug: the traceback is printed, please report it)
  2    bad input (the message names the file, the table and the key; a problem file
       without analysis tables given to 'run')
  3    a solver failed
  4    partial results: every analysis ran, but a sweep has points that failed (NaN rows
       with a reason in sweep.csv; summary.json's run state is "partial")
  130  interrupted (Ctrl-C)
  141  standard output closed (e.g. '| head -1'): stopped quietly, as Unix tools do"""


def _version() -> str:
    try:
        from importlib.metadata import version

        return version("rotorcas")
    except Exception:  # not installed (a source tree on sys.path)
        from . import __version__

        return __version__


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="rotorcas", description="Misaligned rotors on oil-film "
                                "bearings (Sarkar et al. 2010) with CasADi.", epilog=EXIT_HELP,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--version", action="version", version=f"rotorcas {_version()}")
    p.add_argument("-v", "--verbose", action="count", default=0,
                   help="log what is done (-vv: debug)")
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("-v", "--verbose", action="count", default=0, dest="verbose_sub",
                        help="log what is done (-vv: debug)")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    commands = {"run": "run every analysis of the file", **{
        name: decl.help for name, decl in ANALYSES.items()}, "check": "validate the problem only"}
    for name, text in commands.items():
        # allow_abbrev=False: "campbell --speed" must not pass for "--speeds"
        sp = sub.add_parser(name, help=text, description=text, parents=[common],
                            allow_abbrev=False)
        sp.add_argument("problem", type=Path, help="the TOML problem file")
        if name != "check":
            sp.add_argument("--out", type=Path, default=None,
                            help="output folder (default: out/<problem name>)")
            sp.add_argument("--quiet", action="store_true", help="no summary or progress bars")
        if name in ANALYSES:
            ANALYSES[name].add_flags(sp)
    return p


def _unknown_flags(parser: argparse.ArgumentParser, command: str, extra: list[str]) -> None:
    import difflib

    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    sp = sub.choices[command]
    flags = [o for a in sp._actions for o in a.option_strings if o.startswith("--")]
    hint = ""
    for word in extra:
        if not word.startswith("--"):
            continue
        close = difflib.get_close_matches(word.split("=")[0], flags, n=1, cutoff=0.8)
        if close:
            hint = f" (did you mean {close[0]}?)"
            break
    sp.error(f"unrecognized arguments: {' '.join(extra)}{hint}")


def _output_folder(out: Path | None, name: str) -> Path:
    if out is not None:
        if out.exists() and not out.is_dir():
            raise ModelError(f"--out {out}: is an existing file, not a folder")
        return out
    # the default folder is named after the problem: keep it inside out/
    safe = "".join(c if c.isalnum() or c in "-_." else "_" for c in Path(name).name)
    safe = safe.strip(".") or "problem"
    if len(safe) > MAX_NAME:
        raise ModelError(f"[problem] name is {len(name)} characters long; the output folder "
                         f"needs one of at most {MAX_NAME}: shorten it or pass --out")
    return Path("out") / safe


def _setup_logging(verbose: int) -> None:
    if verbose:
        logging.basicConfig(format="%(levelname)s %(name)s: %(message)s", stream=sys.stderr)
        logging.getLogger("rotorcas").setLevel(logging.DEBUG if verbose > 1 else logging.INFO)


class _StdoutClosed(BrokenPipeError):
    """The standard output went away while the command wrote to it."""


def _say(line: str) -> None:
    """Print a line at once (a pipe's reader sees it as the run goes; a reader that has gone
    away is noticed here, not in the interpreter's last flush)."""
    try:
        print(line, flush=True)
    except BrokenPipeError as exc:
        raise _StdoutClosed(*exc.args) from None


def _stdout_closed() -> int:
    """Stop quietly, as a Unix tool killed by SIGPIPE would (its status, 128 + 13); stdout
    goes to /dev/null so that the interpreter's last flush does not complain."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, AttributeError):  # no real stdout (a test's capture)
        pass
    return EXIT_PIPE


def main(argv: list[str] | None = None) -> int:
    """Entry point; returns the exit status."""
    parser = _parser()
    args, extra = parser.parse_known_args(argv)
    if extra:
        # report an unknown flag with the subcommand's own usage and the nearest flag it
        # has (the top-level parser printed its usage, which does not list the flags)
        _unknown_flags(parser, args.command, extra)
    _setup_logging(args.verbose + getattr(args, "verbose_sub", 0))
    try:
        from .problem import load_problem

        problem = load_problem(args.problem)
        if args.command == "check":
            for name in problem.analyses:
                problem.options(name)
            _say(f"{args.problem}: valid ({problem.rotor.model.n_nodes} nodes, analyses: "
                 f"{', '.join(problem.analyses) or 'none'})")
            return EXIT_OK
        from .runner import run_problem

        analyses = None if args.command == "run" else [args.command]
        overrides = {}
        if args.command in ANALYSES:
            overrides[args.command] = ANALYSES[args.command].flag_values(args)
        out = _output_folder(args.out, problem.name)
        log.info("output folder %s", out)
        summary = run_problem(problem, out, analyses, overrides, quiet=args.quiet,
                              echo=(lambda _: None) if args.quiet else _say)
        if not args.quiet:
            _say(f"results in {out}/ (summary.json, arrays, figures)")
        run = summary.get("run", {})
        if run.get("state") == "partial":
            parts = "; ".join(f"{name}: {summary[name].get('partial', '')}"
                              for name in run.get("partial", []))
            print(f"rotorcas: partial results: {parts}", file=sys.stderr)
            return EXIT_PARTIAL
        return EXIT_OK
    except _StdoutClosed:
        return _stdout_closed()
    except FilmOverloadError as exc:  # a ModelError too: the solve found no answer (exit 3)
        print(f"rotorcas: solver failure: {exc}", file=sys.stderr)
        return EXIT_SOLVER
    except ModelError as exc:
        print(f"rotorcas: error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    except ConvergenceError as exc:
        print(f"rotorcas: solver failure: {exc}", file=sys.stderr)
        return EXIT_SOLVER
    except KeyboardInterrupt:
        print("rotorcas: interrupted; summary.json holds the analyses that finished",
              file=sys.stderr)
        return EXIT_INTERRUPTED
    except OSError as exc:  # the output folder or a file in it cannot be written
        print(f"rotorcas: error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    except Exception:  # a bug, not bad input: say so, with the traceback
        print("rotorcas: internal error (please report it with the problem file):",
              file=sys.stderr)
        traceback.print_exc()
        return EXIT_BUG


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
