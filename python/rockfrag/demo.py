"""``make demo``: the main job. Replaced by the impact simulation and its report as it lands."""
from __future__ import annotations


def main() -> int:
    import rockfrag

    print(f"rockfrag {rockfrag.__version__}: demo not yet available")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
