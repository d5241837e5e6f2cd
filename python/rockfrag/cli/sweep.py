"""rockfrag sweep: expand the sweep file into runs and run them, each into DIR/runs/<run_id>/, with
DIR/runs.parquet as the index. Started again with the same command it skips finished runs
(docs/results.md)."""
from __future__ import annotations

import sys

from rockfrag.cli.errors import print_problems
from rockfrag.cli.options import add_file_to_directory_command


def register(subparsers) -> None:
    from rockfrag.sweeper import CLUSTERS
    p = add_file_to_directory_command(subparsers, "sweep", ("sweep", "SWEEP.toml"), "sweep directory",
                                      help="run a grid of impacts (process pool or Dask)", description=__doc__)
    p.add_argument("--workers", type=int, metavar="N", help="local worker processes (default: CPUs), "
                   "or job-queue jobs with --cluster")
    where = p.add_mutually_exclusive_group()
    where.add_argument("--scheduler", metavar="ADDRESS", help="run on the Dask scheduler at ADDRESS")
    where.add_argument("--cluster", choices=sorted(CLUSTERS), help="start a dask-jobqueue cluster "
                       "(configured in ~/.config/dask/jobqueue.yaml)")
    p.add_argument("--retries", type=int, default=3, metavar="N",
                   help="Dask: reruns of a task whose worker died (default 3)")
    p.add_argument("--points", metavar="LIST", type=point_list,
                   help="run only these grid points, e.g. 0-5,8 (a part of the sweep; join parts "
                   "run elsewhere with `rockfrag merge`)")
    p.add_argument("--repeats", metavar="LIST", type=point_list,
                   help="run only these repeats of each point, e.g. 0-2 (grow a study a few repeats "
                   "at a time; the same command with more repeats resumes it)")
    p.set_defaults(func=_sweep)


def point_list(text: str) -> list[int]:
    """Grid points from "0-5,8": comma-separated indices and inclusive ranges."""
    import argparse
    points = []
    try:
        for part in text.split(","):
            first, _, last = part.strip().partition("-")
            points += list(range(int(first), int(last or first) + 1))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: give grid points as indices and ranges, e.g. 0-5,8") from None
    if not points:
        raise argparse.ArgumentTypeError(f"{text!r}: no grid point")
    return points


def _sweep(args) -> int:
    from rockfrag.config import ConfigError, load_sweep_file
    from rockfrag.sweeper import SweepError, sweep
    if args.workers is not None and args.workers < 1:
        return print_problems(ValueError(f"--workers = {args.workers}: must be an integer >= 1"))
    try:
        spec = load_sweep_file(args.sweep)
        index = sweep(spec, args.out, workers=args.workers, scheduler=args.scheduler, cluster=args.cluster,
                      retries=args.retries, progress=not args.quiet, points=args.points,
                      repeats=args.repeats)
    except ConfigError as err:
        return print_problems(err)
    except SweepError as err:
        for run_id, message in sorted(err.failures.items()):
            print(f"error: run {run_id}: {message}", file=sys.stderr)
        print(f"{args.out}: {len(err.failures)} run(s) failed; the same command retries them", file=sys.stderr)
        return 1
    except ValueError as err:
        return print_problems(err)
    except OSError as err:          # an output folder not writable, a full disk: finished runs are kept
        print(f"error: {err}", file=sys.stderr)
        return 1
    broke = int(index["broke"].sum())
    print(f"{args.out}: {len(index)} runs finished, {broke} broke; index {args.out}/runs.parquet")
    return 0
