"""Impact benchmark (issue #3): a 1 m rock hits a settled bed of 2000 rocks at 14.0 m/s.

    .venv/bin/python bench/impact_bench.py --threads N --duration SECONDS

Scenario (the same as ../shared/bench-peers/ for LIGGGHTS and Yade): a bed of 2000 ore rocks
of size d = 0.2 m settled in a 2 m x 2 m box (deposited on the first run, then read from the
cache dir), a D = 1 m ore rock placed centred above it with its lowest point 5 mm above the
highest bed point, moving down at v = sqrt(2 g h) = 14.007 m/s (h = 10 m). Fixed dt = 1e-5 s
with stiffness_scale f_s = 0.1 (K_p = f_s E L; the engine refuses a dt above its stability
bound), no breakage. Only the impact run is timed. Prints the bodies, steps, wall time,
particle-steps/s, the time per step split by phase and the resident memory before and after the
impact; the last line is one JSON object.
Wall-clock figures on a shared 2-core machine are noisy: the load average is printed, and the
process CPU time next to the wall time (with one thread it is the uncontended wall time).
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


# Deposition of the bench bed: the defaults of `rockfrag.deposit_bed` (at rest meaning KE below
# 1e-6 of the potential energy scale and every rock's surface drifting below 5 mm/s over 0.05 s,
# then the undamped hold). On 2 threads the 2000-rock bed takes about 10 min (583 s: pour 144 s,
# settle 84 s, stiffening 16 s, relax 321 s, holds 13 s; 2026-12-17), 3.849 m high, packing
# fraction 0.569; its three holds missed by a hair (a top rock moved 5.35e-3 d in 0.1 s, the limit
# is 5e-3 d), so it comes with a warning. Figures of bench/RESULTS.md before 2026-12-17 evening
# are on an older bed deposited with loose settings (KE/PE <= 1e-3, vmax <= 1 m/s, no hold).
# That bed is kept in git: `--cache-dir results/beds` reads it instead of depositing it (26 CPU
# min on one thread, results/beds/README.md).



def _parse(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--threads", type=int, default=1, help="rayon threads (default 1)")
    p.add_argument("--duration", type=float, default=0.2, help="simulated impact time, s (default 0.2)")
    p.add_argument("--bed-count", type=int, default=2000, help="rocks in the bed (default 2000)")
    p.add_argument("--stiffness-scale", type=float, default=0.1, help="f_s of every contact (default 0.1)")
    p.add_argument("--dt", type=float, default=1e-5, help="fixed time step, s (default 1e-5)")
    p.add_argument("--seed", type=int, default=1, help="bed and block seed (default 1)")
    p.add_argument("--contact-energy", default="depth", choices=("depth", "smooth", "volume", "manifold"),
                   help="the polyhedra's contact energy of the impact (solver.contact_energy; default depth); "
                        "the bed is the one settled with depth, the same bed for every choice")
    p.add_argument("--no-sleep", action="store_true", help="integrate every body every step "
                   "(default: the engine's sleeping of bodies at rest is on)")
    p.add_argument("--cache-dir", default=str(ROOT / ".cache" / "beds"), help="settled bed cache")
    p.add_argument("--state-out", default=None,
                   help="write the end state (positions, orientations, velocities, angular velocities, energy) "
                        "to this .npz file, for comparing two builds bit for bit")
    p.add_argument("--bed-settings", type=json.loads, default={},
                   help="JSON object of deposition settings replacing the defaults of rockfrag.deposit_bed "
                        "(e.g. '{\"max_speed\": 0.1}'); a bad key or value is named in the error")
    args = p.parse_args(argv)
    if not isinstance(args.bed_settings, dict):
        p.error(f"--bed-settings {json.dumps(args.bed_settings)}: must be a JSON object of deposition settings")
    if args.threads < 1:
        p.error(f"--threads {args.threads}: must be >= 1")
    if not args.duration > 0:
        p.error(f"--duration {args.duration}: must be > 0")
    return args


def _deposit_progress(state: dict) -> None:
    if state["steps"] % 5000 == 0:
        print(f"  deposit {state['stage']:8s} f_s={state['stiffness_scale']:.0e} t={state['time']:7.3f} s "
              f"steps={state['steps']:7d} KE/PE={state['kinetic_ratio']:.2e} vmax={state['max_speed']:.2e} "
              f"drift={state['drift_speed']:.2e} m/s asleep={state['asleep']} fixed={state['fixed']}",
              file=sys.stderr, flush=True)


def _loadavg() -> str:
    """The 1, 5 and 15 minute load averages (/proc/loadavg; the machine is shared)."""
    try:
        return " ".join(Path("/proc/loadavg").read_text().split()[:3])
    except OSError:
        return "unknown"


def _resident_mib() -> float:
    """The process's resident memory now (MiB; /proc/self/statm, 4 KiB pages)."""
    try:
        return int(Path("/proc/self/statm").read_text().split()[1]) * 4096 / 2**20
    except OSError:
        return float("nan")


def main(argv=None) -> int:
    args = _parse(argv)
    os.environ["RAYON_NUM_THREADS"] = str(args.threads)  # before the engine's thread pool starts
    import numpy as np
    import rockfrag
    from rockfrag.geometry import random_rock

    ore = rockfrag.Material.ore().replace(stiffness_scale=args.stiffness_scale)
    t0 = time.perf_counter()
    bed = rockfrag.deposit_bed(args.bed_count, 0.2, 2.0, 2.0, ore, args.seed, cache_dir=args.cache_dir,
                               settings=args.bed_settings, progress=_deposit_progress)
    bed_s = time.perf_counter() - t0
    sim = rockfrag.Simulation(dt=args.dt, contact_energy=args.contact_energy)
    sim.sleep = not args.no_sleep
    sim.add_bed(bed, wall_height=bed.height + 2.0)
    block = random_rock(1.0, args.seed + 1_000_003)  # centroid at the origin, unrotated
    gap = 0.005
    z = bed.height + gap - np.asarray(block.vertices)[:, 2].min()
    v_imp = math.sqrt(2 * 9.81 * 10.0)
    sim.add_body(block, ore, position=(0.0, 0.0, z), velocity=(0.0, 0.0, -v_imp))
    bodies = len(sim.body_ids)
    steps = int(round(args.duration / sim.dt))
    resident_before = _resident_mib()
    before = sim.timings()
    t0, c0 = time.perf_counter(), time.process_time()
    sim.step(steps)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    after = sim.timings()
    resident_after = _resident_mib()
    phases = {k: (after[k] - before[k]) / steps for k in after if k != "steps"}
    rate = bodies * steps / wall
    e = sim.energy()
    block_z, block_vz = sim.positions[-1, 2], sim.velocities[-1, 2]
    print(f"bed: {bed.count} rocks, height {bed.height:.3f} m, packing fraction {bed.packing_fraction:.3f} "
          f"({'cached' if bed_s < 5 else 'deposited'} in {bed_s:.1f} s)")
    print(f"bodies {bodies}, steps {steps} (dt {sim.dt:g} s, {args.duration:g} s simulated), threads {args.threads}, "
          f"sleeping {'off' if args.no_sleep else 'on'}, contact energy {args.contact_energy}")
    print(f"wall {wall:.2f} s (CPU {cpu:.2f} s, all threads), {rate:.3e} particle-steps/s, {1e6 * wall / steps:.1f} us/step")
    print(f"awake at the end: {int(np.count_nonzero(~sim.asleep))} of {bodies} bodies; load average {_loadavg()}")
    print("per step: " + ", ".join(f"{k} {1e6 * v:.1f} us" for k, v in phases.items()))
    print(f"resident memory {resident_before:.1f} MiB before the impact, {resident_after:.1f} MiB after "
          f"({1024 * resident_after / bodies:.1f} KiB per body, the interpreter included)")
    print(f"block at z = {block_z:.4f} m, vz = {block_vz:.3f} m/s; contacts {len(sim.contacts()['overlaps'])}; "
          f"energy total {e['total']:.6e} J")
    if args.state_out:
        np.savez(args.state_out, positions=sim.positions, orientations=sim.orientations, velocities=sim.velocities,
                 angular_velocities=sim.angular_velocities, energy=np.array([e[k] for k in sorted(e)]),
                 energy_keys=np.array(sorted(e)))
    print(json.dumps({"bodies": bodies, "steps": steps, "threads": args.threads, "wall_s": wall, "cpu_s": cpu,
                      "particle_steps_per_s": rate, "dt": sim.dt, "duration": args.duration,
                      "stiffness_scale": args.stiffness_scale, "sleep": not args.no_sleep,
                      "contact_energy": args.contact_energy,
                      "phase_us_per_step": {k: 1e6 * v for k, v in phases.items()},
                      "block_z_end": float(block_z), "block_vz_end": float(block_vz),
                      "awake_end": int(np.count_nonzero(~sim.asleep)), "loadavg": _loadavg(),
                      "resident_mib_before": resident_before, "resident_mib_after": resident_after}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
