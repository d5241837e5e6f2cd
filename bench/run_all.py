"""``make bench``: run every benchmark once, one after the other, and print their figures.

Benchmarks are the core's ``crates/rockfrag-core/examples/*_bench.rs`` (run with
``cargo run --release``) and the Python scripts ``bench/*_bench.py``. They print wall-clock
figures and assert nothing; on a shared machine the figures are noisy.
"""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def _commands() -> list[tuple[str, list[str]]]:
    rust = sorted((ROOT / "crates" / "rockfrag-core" / "examples").glob("*_bench.rs"))
    python = sorted((ROOT / "bench").glob("*_bench.py"))
    return ([(p.stem, ["cargo", "run", "--release", "--quiet", "-p", "rockfrag-core", "--example", p.stem])
             for p in rust]
            + [(p.stem, [sys.executable, str(p)]) for p in python])


def main() -> int:
    failed = []
    for name, cmd in _commands():
        print(f"== {name}: {' '.join(cmd)}", flush=True)
        if subprocess.call(cmd, cwd=ROOT) != 0:
            failed.append(name)
    if failed:
        print(f"failed: {', '.join(failed)}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
