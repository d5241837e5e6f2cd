"""``make demo``: the main job. Replaced by the impact simulation and its report as it lands;
until then it shows the geometry (``rockfrag.geometry_demo``)."""
from __future__ import annotations


def main() -> int:
    import rockfrag
    from rockfrag import geometry_demo

    print(f"rockfrag {rockfrag.__version__}: geometry demo (the impact simulation is not yet available)")
    geometry_demo.main("out/demo")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
