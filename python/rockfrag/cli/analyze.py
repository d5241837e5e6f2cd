"""``rockfrag analyze SWEEP_DIR [--out DIR]``: tables, figures, k.json and report.html of a sweep;
``rockfrag analyze --compare LABEL=SWEEP_DIR ... --out DIR``: sweeps of one grid that differ in a
setting, compared per value (:mod:`rockfrag.analysis.sensitivity`)."""
from __future__ import annotations

from pathlib import Path

from rockfrag.analysis.relative_breakage import ULTIMATE_GRADINGS
from rockfrag.cli.errors import EXIT_BAD_INPUT, call_reporting


def register(subparsers) -> None:
    """Add ``rockfrag analyze``."""
    p = subparsers.add_parser(
        "analyze", help="analyse a sweep: P with error bars, the fit of k, sizes, B_r, report",
        description="Analyse a sweep directory (docs/results.md) and write tables/ (CSV and "
        "Parquet), figures/ (PNG and SVG), k.json (use with `rockfrag model ... --k-file`) and "
        "report.html (self-contained).")
    p.add_argument("sweep_dir", type=Path, nargs="?", metavar="SWEEP_DIR", help="the sweep directory")
    p.add_argument("--compare", nargs="+", metavar="LABEL=SWEEP_DIR", default=None,
                   help="instead of one sweep: compare sweeps of the same grid that differ in one "
                   "setting (per value and point P with its Wilson interval and the model, fragment "
                   "count, d10/d50/d60, Cu, B_r with both ultimate gradings, trends with h, passing "
                   "curves) into --out")
    p.add_argument("--out", type=Path, default=None,
                   help="output directory (default SWEEP_DIR/analysis)")
    p.add_argument("--cutoff", type=float, default=0.05,
                   help="relative breakage cutoff as a fraction of the block size (default 0.05)")
    p.add_argument("--ultimate", choices=ULTIMATE_GRADINGS, default="cutoff",
                   help="ultimate grading of B_r: all mass at the cutoff, or fractal "
                   "(s/D)^(3-alpha) (default cutoff)")
    p.add_argument("--alpha", type=float, default=2.5,
                   help="fractal dimension of the fractal ultimate grading (default 2.5)")
    p.add_argument("--bootstrap", type=int, default=1000,
                   help="bootstrap resamples over runs for the interval of k (default 1000, 0: none)")
    p.add_argument("--seed", type=int, default=0, help="seed of the bootstrap (default 0)")
    p.add_argument("--plane", default="xz", help="projection of the force-chain picture (default xz)")
    p.add_argument("--fines", choices=("include", "ignore"), default="include",
                   help="booked fines (breakage.fines = \"book\") in the gradings and B_r: counted "
                   "below the cutoff, or ignored as in the study (default include)")
    p.set_defaults(func=_cmd_analyze)


def _cmd_analyze(args) -> int:
    from rockfrag.analysis.pipeline import AnalysisSettings, analyze_sweep
    from rockfrag.cli.errors import print_problems

    if (args.sweep_dir is None) == (args.compare is None):
        return print_problems(ValueError("give either SWEEP_DIR or --compare LABEL=SWEEP_DIR ..."))
    if args.compare is not None:
        return _cmd_compare(args)

    def compute():
        settings = AnalysisSettings(cutoff_fraction=args.cutoff, ultimate=args.ultimate,
                                    alpha=args.alpha, n_bootstrap=args.bootstrap,
                                    seed=args.seed, plane=args.plane, fines=args.fines)
        return analyze_sweep(args.sweep_dir, args.out, settings)
    result, ok = call_reporting(compute)
    if not ok:
        return EXIT_BAD_INPUT
    fits = [("broken/repeats", result.fit)] + ([("probe P̂", result.probe_fit)] if result.probe_fit else [])
    for name, fit in fits:
        boot = (f", bootstrap [{fit.bootstrap_low:.4f}, {fit.bootstrap_high:.4f}]"
                if fit.n_bootstrap else "")
        print(f"k ({name}) = {fit.k:.4f} ± {fit.k_se:.4f}, 95 % CI [{fit.ci_low:.4f}, {fit.ci_high:.4f}]"
              f"{boot}, R² = {fit.r_squared:.3f} ({fit.n_points} points)")
    k_file = result.out_dir / "k.json"
    print(f"wrote {len(result.files)} files to {result.out_dir}; report: "
          f"{result.out_dir / 'report.html'}"
          + (f"; k file: {k_file} (rockfrag model ... --k-file {k_file})"
             if k_file in result.files else ""))
    return 0


def _cmd_compare(args) -> int:
    from rockfrag.analysis.pipeline import AnalysisSettings
    from rockfrag.analysis.sensitivity import compare_sweeps
    from rockfrag.cli.errors import print_problems

    sweeps = {}
    for item in args.compare:
        label, sep, path = item.partition("=")
        if not sep or not label or not path:
            return print_problems(ValueError(f"--compare {item!r}: give LABEL=SWEEP_DIR"))
        sweeps[label] = Path(path)
    if args.out is None:
        return print_problems(ValueError("--compare needs --out DIR"))

    def compute():
        settings = AnalysisSettings(cutoff_fraction=args.cutoff, alpha=args.alpha, n_bootstrap=0,
                                    fines=args.fines)
        return compare_sweeps(sweeps, args.out, settings)
    tables, ok = call_reporting(compute)
    if not ok:
        return EXIT_BAD_INPUT
    import pandas as pd
    with pd.option_context("display.width", 200, "display.max_columns", 30):
        print(tables["comparison"].to_string(index=False, float_format=lambda x: f"{x:.3g}"))
        print(tables["trends"].to_string(index=False, float_format=lambda x: f"{x:.3g}"))
    print(f"wrote comparison, trends, passing_curves (CSV, Parquet) and figures to {args.out}")
    return 0
