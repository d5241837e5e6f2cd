"""Write the LIGGGHTS input data of the impact benchmark from the shared settled sphere bed.

    python3 liggghts_bed_data.py BED_SPHERES_TXT OUT_DIR

Reads ``bed_spheres.txt`` (``x y z d`` per line, ``#`` comments; the LIGGGHTS-settled bed of
../shared/bench-peers/) and writes into OUT_DIR:

- ``bed_impact.data``: a LIGGGHTS ``atom_style granular`` data file (``id type diameter density
  x y z``) with the bed spheres as type 1 and the impactor as type 2 (own type so that the
  bed-bed neighbour cutoff stays d + skin instead of D + skin), rho = 2930 kg/m^3;
- ``impact_vars.in``: ``variable`` lines (nbed, ztop, zimp, nimp, v0) that ``in.impact`` includes.

The impactor (D = 1 m) is centred at x = y = 1 m with its lowest point GAP = 5 mm above the
highest bed point ztop = max(z + d/2), moving down at v0 = sqrt(2 g h), h = 10 m, g = 9.81 m/s^2
(14.00714 m/s): the scenario of ../shared/bench-peers/README.md.
"""
import math
import os
import sys

L, RHO, D_IMP, GAP, G, H = 2.0, 2930.0, 1.0, 0.005, 9.81, 10.0


def main(bed_path, out_dir):
    bed = []
    with open(bed_path) as f:
        for line in f:
            if line.strip() and not line.startswith('#'):
                x, y, z, d = (float(v) for v in line.split()[:4])
                bed.append((x, y, z, d))
    ztop = max(z + d / 2 for _, _, z, d in bed)
    zimp = ztop + GAP + D_IMP / 2
    v0 = math.sqrt(2 * G * H)
    zhi = zimp + D_IMP  # fixed boundaries: room above the impactor's start
    n = len(bed) + 1
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, 'bed_impact.data'), 'w') as f:
        f.write('LIGGGHTS impact benchmark: %d bed spheres from %s + 1 impactor\n\n' % (len(bed), bed_path))
        f.write('%d atoms\n2 atom types\n\n' % n)
        f.write('0.0 %g xlo xhi\n0.0 %g ylo yhi\n0.0 %.6f zlo zhi\n\nAtoms\n\n' % (L, L, zhi))
        for i, (x, y, z, d) in enumerate(bed, start=1):
            f.write('%d 1 %.6f %g %.10f %.10f %.10f\n' % (i, d, RHO, x, y, z))
        f.write('%d 2 %.6f %g %.10f %.10f %.10f\n' % (n, D_IMP, RHO, L / 2, L / 2, zimp))
    with open(os.path.join(out_dir, 'impact_vars.in'), 'w') as f:
        f.write('variable nbed equal %d\nvariable nimp equal %d\n' % (len(bed), n))
        f.write('variable ztop equal %.10f\nvariable zimp equal %.10f\nvariable v0 equal %.8f\n' % (ztop, zimp, v0))
    print('bed %d spheres, top z = %.5f m, impactor at z = %.5f m, v0 = %.8f m/s' % (len(bed), ztop, zimp, v0))


if __name__ == '__main__':
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
