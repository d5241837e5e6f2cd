"""The report of one impact run (``rockfrag report RUN_DIR``, ``make demo``).

Reads a run directory laid out as docs/results.md says (result.json, timeseries.parquet,
fragments.parquet, optional contacts_<k>.parquet) and writes, beside it or to ``out``:
``figures/`` (PNG and SVG: block energy and breakage probability against time, the energy
balance, the fragment grading, the force chains) and ``report.html`` (self-contained).
"""
from __future__ import annotations

import html
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

import rockfrag
from rockfrag._files import write_atomic
from rockfrag.analysis.figures import save_figure
from rockfrag.analysis.force_chains import (force_chain_figure, force_chain_sequence_figure, read_snapshot,
                                           sequence_snapshots, strongest_snapshot)
from rockfrag.analysis.sweep import contact_snapshots
from rockfrag.analysis.report import _CSS, _img, _json_block, _table
from rockfrag.analysis.sizes import grading_statistics, passing_curve

#: Energy terms of timeseries.parquet drawn in the balance figure, with their labels.
_ENERGY_TERMS = {
    "kinetic": "kinetic",
    "potential": "potential (relative to t = 0)",
    "elastic": "elastic (stored in contacts)",
    "dissipated_normal": "dissipated, normal hysteresis",
    "dissipated_friction": "dissipated, friction",
    "total": "total (relative to t = 0)",
}


@dataclass
class RunData:
    """The files of one run directory."""

    path: Path
    result: dict
    timeseries: pd.DataFrame
    fragments: pd.DataFrame

    @property
    def outcome(self) -> dict:
        return self.result["outcome"]


def load_run(run_dir) -> RunData:
    """Read result.json, timeseries.parquet and fragments.parquet of a run directory.

    Raises
    ------
    ValueError
        When a file is missing (the message names it) or the run is not complete.
    """
    path = Path(run_dir)
    needed = ["result.json", "timeseries.parquet", "fragments.parquet"]
    missing = [n for n in needed if not (path / n).is_file()]
    if missing:
        raise ValueError(f"{path}: not a finished run directory ({', '.join(missing)} missing)")
    result = json.loads((path / "result.json").read_text())
    return RunData(path, result, pd.read_parquet(path / "timeseries.parquet"),
                   pd.read_parquet(path / "fragments.parquet"))


def _mark_events(ax, outcome: dict) -> None:
    for key, label, style in (("t_imp", "first contact", ":"), ("t_frac", "fracture", "--")):
        t = outcome.get(key)
        if t is not None:
            ax.axvline(t * 1e3, color="k", linestyle=style, linewidth=1, label=f"{label} ({t * 1e3:.2f} ms)")


def block_energy_figure(run: RunData) -> Figure:
    """The block's cumulative specific energy E_cum(t) (J/kg) and its breakage probability
    P(E_cum) = 1 − exp(−S E_cum D/d_ref) against time, with first contact and fracture marked."""
    ts, outcome = run.timeseries, run.outcome
    fig = Figure(figsize=(7.0, 4.5), layout="constrained")
    ax = fig.add_subplot()
    t_ms = ts["time"].to_numpy() * 1e3
    ax.plot(t_ms, ts["block_e_cum"], color="tab:blue", label="E_cum")
    ax.set_xlabel("time t (ms)")
    ax.set_ylabel("cumulative specific energy E_cum (J/kg)", color="tab:blue")
    _mark_events(ax, outcome)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    twin = ax.twinx()
    twin.plot(t_ms, ts["block_p"], color="tab:red", label="P(E_cum)")
    twin.set_ylim(-0.02, 1.02)
    twin.set_ylabel("breakage probability P(E_cum) (–)", color="tab:red")
    return fig


def energy_balance_figure(run: RunData) -> Figure:
    """The energy terms (J) against time; potential and total relative to their initial value,
    so the total's line shows the balance error directly."""
    ts = run.timeseries
    fig = Figure(figsize=(7.0, 4.5), layout="constrained")
    ax = fig.add_subplot()
    t_ms = ts["time"].to_numpy() * 1e3
    for column, label in _ENERGY_TERMS.items():
        if column not in ts.columns:
            continue
        values = ts[column].to_numpy(float)
        if column in ("potential", "total"):
            values = values - values[0]
        ax.plot(t_ms, values, label=label, linewidth=2 if column == "total" else 1.2)
    ax.set_xlabel("time t (ms)")
    ax.set_ylabel("energy (J)")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    return fig


def grading_figure(run: RunData) -> Figure:
    """Mass-weighted cumulative passing of the block's fragments against size relative to the
    block size (log axis)."""
    fr, block = run.fragments, run.outcome["block_size"]
    knots, passing = passing_curve(fr["size"], fr["mass"])
    fig = Figure(figsize=(6.5, 4.5), layout="constrained")
    ax = fig.add_subplot()
    ax.step(np.concatenate([[knots[0]], knots]) / block, np.concatenate([[0.0], passing]),
            where="post", marker=".")
    ax.set_xscale("log")
    ax.set_xlabel("fragment size / block size D (–)")
    ax.set_ylabel("cumulative mass passing (–)")
    ax.set_ylim(-0.02, 1.02)
    ax.grid(True, which="both", alpha=0.3)
    ax.set_title(f"{len(fr)} fragment(s), D = {block:g} m ({run.outcome.get('size_measure', 'size')})",
                 fontsize=9)
    return fig


def _outcome_table(run: RunData) -> pd.DataFrame:
    keep = ["broke", "end_reason", "block_size", "bed_particle_size", "drop_height",
            "impact_velocity", "t_imp", "t_frac", "e_cum_peak", "e_cum_final", "p_run",
            "n_fragments", "size_measure"]
    o = run.outcome
    return pd.DataFrame({"quantity": [k for k in keep if k in o],
                         "value": [str(o[k]) for k in keep if k in o]})


def write_run_report(run_dir, out=None, plane: str = "xz") -> Path:
    """Figures and ``report.html`` of one run.

    Parameters
    ----------
    run_dir : path
        A finished run directory (docs/results.md).
    out : path, optional
        Output directory (default: the run directory).
    plane : str
        Projection of the force-chain picture ("xz", "yz", ...).

    Returns
    -------
    Path of report.html.
    """
    run = load_run(run_dir)
    out = Path(out) if out is not None else run.path
    fig_dir = out / "figures"
    figures = [("Block energy and breakage probability", save_figure(block_energy_figure(run), fig_dir, "block_energy")[0]),
               ("Energy balance", save_figure(energy_balance_figure(run), fig_dir, "energy_balance")[0]),
               ("Fragment size distribution", save_figure(grading_figure(run), fig_dir, "grading")[0])]
    snapshot = strongest_snapshot([run.path])
    if snapshot is not None:
        _, k, contacts = snapshot
        title = f"Contact force chains at t = {contacts['time'].iloc[0] * 1e3:.2f} ms (snapshot {k})"
        fig = force_chain_figure(contacts, plane=plane, title=title)
        figures.append((title, save_figure(fig, fig_dir, "force_chains")[0]))
        sequence = sequence_snapshots([(k, read_snapshot(p)) for k, p in contact_snapshots(run.path)],
                                      run.outcome.get("t_imp"))
        if len(sequence) >= 3:
            title = "Force chains from first contact to quasi-static (one force scale)"
            figures.append((title, save_figure(force_chain_sequence_figure(sequence, plane=plane), fig_dir,
                                               "force_chain_sequence")[0]))
    fragments = run.fragments.sort_values("size", ascending=False)
    grading = grading_statistics(*passing_curve(fragments["size"], fragments["mass"]))
    energy = pd.DataFrame({"term": list(run.result.get("energy", {})),
                           "value (J or –)": [str(v) for v in run.result.get("energy", {}).values()]})
    o = run.outcome
    verdict = "broke" if o["broke"] else "did not break"
    body = [f"<h1>rockfrag impact run: the block {verdict}</h1>",
            f"<p>Run directory <code>{html.escape(str(run.path))}</code>, seed {run.result.get('seed')}, "
            f"rockfrag {html.escape(str(run.result.get('rockfrag_version')))} "
            f"(report by {html.escape(rockfrag.__version__)}), wall time {run.result.get('wall_s', float('nan')):.1f} s.</p>",
            "<h2>Outcome</h2>", _table(_outcome_table(run)),
            "<h2>Energy balance</h2>", _table(energy),
            "<h2>Figures</h2>", *[_img(p, t) for t, p in figures],
            f"<h2>Fragments ({len(fragments)})</h2>",
            f"<p>d10 = {grading['d10']:.4g} m, d50 = {grading['d50']:.4g} m, d60 = {grading['d60']:.4g} m, "
            f"Cu = d60/d10 = {grading['cu']:.4g}.</p>",
            _table(fragments.head(50)),
            "<h2>Breakage events</h2>", _json_block(run.result.get("breakage_events", [])),
            "<h2>Inputs</h2>", _json_block(run.result.get("inputs", {}))]
    page = ("<!DOCTYPE html><html><head><meta charset='utf-8'><title>rockfrag run</title>"
            f"<style>{_CSS}</style></head><body>{''.join(body)}</body></html>")
    path = out / "report.html"
    write_atomic(path, page.encode("utf-8"))
    return path
