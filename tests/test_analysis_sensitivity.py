"""``rockfrag analyze --compare``: sweeps of one grid that differ in a setting, compared per value
and point (synthetic sweeps of tests/test_analysis_cli.py)."""
import numpy as np
import pandas as pd

from rockfrag import model
from rockfrag.analysis.relative_breakage import relative_breakage
from rockfrag.analysis.sweep import read_sweep
from rockfrag.cli import main
from test_analysis_cli import BED, make_sweep


def test_compare_two_sweeps(tmp_path, capsys):
    a, b = make_sweep(tmp_path / "a", seed=3), make_sweep(tmp_path / "b", seed=4)
    out = tmp_path / "cmp"
    assert main(["analyze", "--compare", f"one={a}", f"two={b}", "--out", str(out)]) == 0
    table = pd.read_csv(out / "comparison.csv")
    assert set(table["label"]) == {"one", "two"}
    runs = read_sweep(a).runs
    one = table[table["label"] == "one"]
    for _, row in one.iterrows():
        g = runs[(runs["block_size"] == row["block_size"]) & (runs["drop_height"] == row["drop_height"])]
        assert (row["runs"], row["broken"]) == (len(g), int(g["broke"].sum()))
        m = float(model.breakage_probability(row["drop_height"], row["block_size"], BED))
        assert np.isclose(row["model"], m)
        assert row["model_in_interval"] == (row["wilson_low"] <= m <= row["wilson_high"])
        # B_r: the mean over the broken runs of each run's own B_r
        brs = [relative_breakage(f["size"], f["mass"], row["block_size"], 0.05, "cutoff", 2.5)
               for f in (pd.read_parquet(d / "fragments.parquet") for d in
                         (a / "runs" / r for r in g.loc[g["broke"], "run_id"]))]
        assert np.isclose(row["br_cutoff"], np.mean(brs)) if brs else np.isnan(row["br_cutoff"])
        if np.isfinite(row["cu"]):
            assert np.isclose(row["cu"], row["d60_rel"] / row["d10_rel"])
    trends = pd.read_csv(out / "trends.csv")
    assert len(trends) == 4 and {"cu_slope_per_ln_h", "br_cutoff_slope_per_ln_h"} <= set(trends.columns)
    for stem in ("cu_vs_height", "br_vs_height", "passing_curves"):
        assert (out / f"{stem}.png").stat().st_size > 0 and (out / f"{stem}.svg").is_file()
    assert "model" in capsys.readouterr().out
    assert main(["analyze", "--compare", "nolabel", "--out", str(out)]) == 2
    assert main(["analyze", str(a), "--compare", f"one={a}"]) == 2
