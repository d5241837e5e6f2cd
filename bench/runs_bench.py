"""Wall time of ``rockfrag run scenarios/demo.toml`` and of one paper-grid point (issue #5).

    .venv/bin/python bench/runs_bench.py [--point-repeats 2] [--skip-demo] [--skip-point]

1. demo: ``rockfrag run scenarios/demo.toml`` twice, in fresh processes: first with an empty
   bed cache (deposition + impact), then with the bed cached (impact only).
2. paper point: the grid point D = 1 m, h = 10 m of scenarios/paper-small.toml as a sweep of
   ``--point-repeats`` repeats, with 1 and with 2 workers (the beds are deposited first, once per
   repeat, and timed apart: both sweeps then read them from the cache).
Prints one line per measurement and a JSON summary last. Wall-clock figures on a shared
2-core machine are noisy.
"""
from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _timed(command: list[str], env_cache: Path) -> float:
    start = time.perf_counter()
    subprocess.run(command, check=True, env={**os.environ, "ROCKFRAG_CACHE": str(env_cache)},
                   stdout=subprocess.DEVNULL)
    return time.perf_counter() - start


def _point_sweep(work: Path, repeats: int):
    """The point D = 1 m, h = 10 m of paper-small.toml, ``repeats`` times, beds cached in ``work``."""
    import tomllib

    from rockfrag.config import SweepSpec
    data = tomllib.loads((ROOT / "scenarios" / "paper-small.toml").read_text())
    data["block"]["size"], data["drop"]["height"] = 1.0, 10.0
    data["sweep"]["repeats"] = repeats
    data["bed"]["cache_dir"] = str(work / "beds")
    return SweepSpec.from_dict(data, "paper-small.toml at D = 1 m, h = 10 m")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--point-repeats", type=int, default=2)
    p.add_argument("--skip-demo", action="store_true")
    p.add_argument("--skip-point", action="store_true")
    args = p.parse_args(argv)
    cli = [sys.executable, "-m", "rockfrag.cli"]
    summary = {}
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        if not args.skip_demo:
            for label in ("demo_fresh_s", "demo_cached_s"):
                summary[label] = _timed(cli + ["run", str(ROOT / "scenarios" / "demo.toml"), "--out",
                                               str(work / label), "--quiet"], work / "demo-beds")
                print(f"{label}: {summary[label]:.1f} s", flush=True)
        if not args.skip_point:
            import rockfrag
            from rockfrag.runner import deposit
            spec = _point_sweep(work, args.point_repeats)
            start = time.perf_counter()
            for r in spec.runs():
                deposit(r.scenario)
            summary["point_beds_s"] = time.perf_counter() - start
            print(f"point beds ({args.point_repeats}): {summary['point_beds_s']:.1f} s", flush=True)
            for workers in (1, 2):
                start = time.perf_counter()
                runs = rockfrag.sweep(spec, work / f"point-{workers}", workers=workers, progress=False)
                wall = time.perf_counter() - start
                summary[f"point_{workers}_workers"] = {"sweep_wall_s": wall, "runs": len(runs),
                                                       "run_wall_s": list(runs["wall_s"]),
                                                       "end_reasons": list(runs["end_reason"]),
                                                       "broke": int(runs["broke"].sum())}
                print(f"point, {workers} worker(s): {wall:.1f} s for {len(runs)} runs "
                      f"(per run {', '.join(f'{w:.1f}' for w in runs['wall_s'])} s)", flush=True)
    print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main())
