"""Cost of a sweep grid (issue: the study reproduced): sample runs per block size, extrapolated.

    .venv/bin/python bench/grid_cost.py scenarios/paper.toml --sizes 0.1 1 2 --heights 5 25 \
        --cache-dir out/grid-cost/beds [--repeat 0] [--json OUT.json]

For every sampled block size D and height h it takes the sweep's run of that grid point and
repeat (the same scenario and seeds as ``rockfrag sweep``), deposits its bed (timed apart: a
bed serves every point of its repeat with the same bed inputs) and runs it on one engine
thread. Each line gives wall time and the process CPU time (on a shared machine the CPU time is
the uncontended wall time of one thread). The extrapolation: every run of a block size costs
the mean of its sampled runs, every distinct bed (one per repeat and bed box) its sampled
deposition; total CPU = Σ runs + Σ beds, and the wall time on W workers is at least
total / W (perfect packing) and at least the longest single job. Prints a JSON summary last.
"""
from __future__ import annotations

import argparse
import json
import resource
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def _timed(fn):
    wall, cpu = time.perf_counter(), _cpu()
    value = fn()
    return value, time.perf_counter() - wall, _cpu() - cpu


def bed_class(scenario) -> str:
    """The bed inputs of result.json but the seed and cache: beds of one class cost the same;
    with the seed it is one bed (every point of a repeat with those inputs shares it)."""
    from rockfrag.runner import resolved_inputs
    bed = dict(resolved_inputs(scenario).get("bed", {}))
    bed.pop("cache_dir", None)
    bed.pop("seed", None)
    return json.dumps(bed, sort_keys=True, default=str)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep_file")
    parser.add_argument("--sizes", type=float, nargs="+", required=True, help="block sizes D to sample (m)")
    parser.add_argument("--heights", type=float, nargs="+", default=[5.0, 25.0], help="heights h to sample (m)")
    parser.add_argument("--repeat", type=int, default=0, help="which repeat's seeds to run")
    parser.add_argument("--cache-dir", required=True, help="bed cache (a cold one times the depositions)")
    parser.add_argument("--json", help="also write the summary here")
    args = parser.parse_args(argv)

    import rockfrag
    from rockfrag.config import load_sweep_file
    from rockfrag.runner import deposit

    spec = load_sweep_file(args.sweep_file)
    runs = spec.runs()
    sampled, beds = [], {}
    for D in args.sizes:
        for h in args.heights:
            match = [r for r in runs if r.repeat == args.repeat and r.scenario["block.size"] == D
                     and r.scenario["drop.height"] == h]
            if not match:
                print(f"no run of D = {D} m, h = {h} m in {args.sweep_file}", file=sys.stderr)
                return 2
            for r in match:   # every other swept key's value at this (D, h)
                scenario = r.scenario.replace({"bed.cache_dir": args.cache_dir, "solver.threads": 1})
                key = bed_class(r.scenario)
                if key not in beds:
                    bed, wall, cpu = _timed(lambda: deposit(scenario, args.cache_dir))
                    beds[key] = {"length": r.scenario["bed.length"], "rocks": 0 if bed is None else len(bed.positions),
                                 "wall_s": wall, "cpu_s": cpu}
                    print(f"bed {r.scenario['bed.length']:.3g} m box, {beds[key]['rocks']} rocks: "
                          f"{wall:.1f} s wall, {cpu:.1f} s CPU", flush=True)
                result, wall, cpu = _timed(lambda: rockfrag.run(scenario, progress=False, cache_dir=args.cache_dir))
                o = result.outcome
                sampled.append({"run_id": r.run_id, "D": D, "h": h, "wall_s": wall, "cpu_s": cpu,
                                "simulated_s": float(result.timeseries["time"].iloc[-1]),
                                "end_reason": o["end_reason"], "broke": o["broke"], "p_run": o["p_run"]})
                print(f"run {r.run_id} D = {D} m, h = {h} m: {wall:.1f} s wall, {cpu:.1f} s CPU, "
                      f"{sampled[-1]['simulated_s']:.3f} s simulated, {o['end_reason']}", flush=True)

    # extrapolation over the whole grid
    per_size = {D: sum(s["cpu_s"] for s in sampled if s["D"] == D) / max(1, sum(s["D"] == D for s in sampled))
                for D in args.sizes}
    total_runs, total_beds, missing, grid_beds = 0.0, 0.0, set(), {}
    for r in runs:
        D = r.scenario["block.size"]
        cost = per_size.get(D)
        if cost is None:
            missing.add(D)
            continue
        total_runs += cost
        key = (bed_class(r.scenario), r.scenario["bed.seed"])
        if key not in grid_beds and key[0] in beds:
            grid_beds[key] = beds[key[0]]["cpu_s"]
    total_beds = sum(grid_beds.values())
    total = total_runs + total_beds
    longest = max([s["cpu_s"] for s in sampled] + [b["cpu_s"] for b in beds.values()])
    summary = {"sweep_file": args.sweep_file, "runs_in_grid": len(runs), "sampled": sampled,
               "beds": list(beds.values()), "cpu_per_run_by_size": per_size,
               "sizes_not_sampled": sorted(missing), "grid_run_cpu_s": total_runs,
               "grid_bed_cpu_s": total_beds, "grid_beds": len(grid_beds), "grid_cpu_s": total,
               "wall_h_at_least": {str(w): max(total / w, longest) / 3600 for w in (2, 16, 64)}}
    text = json.dumps(summary, indent=1, default=str)
    print(text)
    if args.json:
        Path(args.json).write_text(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
