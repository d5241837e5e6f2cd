"""``rockfrag converge STUDY.toml --out DIR [--only KEY ...] [--workers N] [--repeats LIST] [--analyze-only]``."""
from __future__ import annotations

import sys

from rockfrag.cli.errors import print_problems
from rockfrag.cli.sweep import point_list


def register(subparsers) -> None:
    p = subparsers.add_parser("converge", help="convergence study: one setting varied at a time",
                              description="Run a convergence study (rockfrag.convergence): for each "
                              "[[converge.vary]] setting a sweep in DIR/<key>/ with common random "
                              "numbers, then the tables, figures and summary in DIR/analysis/. Started "
                              "again with the same command it skips finished runs.")
    p.add_argument("study", metavar="STUDY.toml")
    p.add_argument("--out", required=True, metavar="DIR", help="study directory")
    p.add_argument("--only", nargs="+", metavar="KEY", help="run only these varied settings")
    p.add_argument("--workers", type=int, metavar="N", help="local worker processes (default: CPUs)")
    p.add_argument("--scheduler", metavar="ADDRESS", help="run on the Dask scheduler at ADDRESS")
    p.add_argument("--repeats", metavar="LIST", type=point_list,
                   help="run only these repeats of every value, e.g. 0-2 (grow a study a few repeats at "
                   "a time; the same command with more repeats resumes it)")
    p.add_argument("--analyze-only", action="store_true", help="analyse the finished runs, run nothing")
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    p.set_defaults(func=_converge)


def _converge(args) -> int:
    from rockfrag.config import ConfigError
    from rockfrag.convergence import analyze_convergence, load_study, run_study
    from rockfrag.sweeper import SweepError
    if args.workers is not None and args.workers < 1:
        return print_problems(ValueError(f"--workers = {args.workers}: must be an integer >= 1"))
    try:
        study = load_study(args.study)
    except (ConfigError, ValueError) as err:
        return print_problems(err)
    failed = None
    if not args.analyze_only:
        try:
            run_study(study, args.out, only=args.only, workers=args.workers, scheduler=args.scheduler,
                      progress=not args.quiet, repeats=args.repeats)
        except SweepError as err:
            failed = err
        except ValueError as err:
            return print_problems(err)
    if failed is not None:  # said first: an analysis of no runs must not hide why they failed
        for run_id, message in sorted(failed.failures.items()):
            print(f"error: run {run_id}: {message}", file=sys.stderr)
        print(f"{args.out}: {len(failed.failures)} run(s) failed; the same command retries them", file=sys.stderr)
    try:
        result = analyze_convergence(args.out, study)
    except ValueError as err:
        print_problems(err)
        return 1 if failed is not None else 2
    for note in result["notes"]:
        print(f"note: {note}", file=sys.stderr)
    for _, v in result["verdicts"].iterrows():
        print(f"{v['setting']} [{v['case']}]: {v['verdict']}")
    if result["files"]:
        print(f"{args.out}/analysis: values.csv, verdicts.csv, figures/, summary.md")
    return 1 if failed is not None else 0
