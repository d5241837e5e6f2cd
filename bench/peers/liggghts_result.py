"""Print one ``RESULT {json}`` line from the log of a LIGGGHTS ``in.impact`` run.

    python3 liggghts_result.py LOG

Same fields as ``liggghts_result`` in ../shared/bench-peers/run_bench.sh (whose parser lives in
a script that runs the benchmarks when sourced): wall_s is the "Loop time" of the impact run,
particle_steps_per_s = atoms x steps / wall_s; plus the LIGGGHTS version from the log header.
"""
import json
import re
import sys


def parse(txt):
    wall, procs, steps, atoms = re.findall(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", txt)[-1]
    wall, procs, steps, atoms = float(wall), int(procs), int(steps), int(atoms)
    zi, vzi = re.findall(r"IMPACT_END zi=(\S+) vzi=(\S+)", txt)[-1]
    nbed, ztop, zimp = re.findall(r"IMPACT_SETUP nbed=(\S+) ztop=(\S+) zimp=(\S+)", txt)[-1]
    version = re.findall(r"^LIGGGHTS \(Version ([^)]*)\)", txt, re.M)
    return dict(code='liggghts-spheres', version=version[0] if version else None, phase='impact', threads=procs,
                N=atoms, N_bed=int(float(nbed)), dt=1e-5, steps=steps, sim_time=steps * 1e-5, wall_s=wall,
                particle_steps_per_s=atoms * steps / wall, v0=14.00714104, impactor_z0=float(zimp),
                bed_top=float(ztop), impactor_z_end=float(zi), impactor_vz_end=float(vzi))


if __name__ == '__main__':
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    print('RESULT ' + json.dumps(parse(open(sys.argv[1]).read())))
