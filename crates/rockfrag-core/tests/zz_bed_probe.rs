use rockfrag_core::geometry::RockParams;
use rockfrag_core::material::Material;
use rockfrag_core::scenario::{deposit_bed, BedSpec, DepositSettings};
#[test]
fn probe() {
    let mut material = Material::ore();
    material.stiffness_scale = 1e-3;
    let mut wall_material = Material::steel();
    wall_material.stiffness_scale = 1e-3;
    let spec = BedSpec { count: 300, particle_size: 0.2, length: 2.0, width: 2.0, material, wall_material, rock: RockParams::default(), gravity: 9.81, seed: 42 };
    let settings = DepositSettings { hold_displacement: 1.0, ..DepositSettings::default() };
    let t = std::time::Instant::now();
    let d = deposit_bed(&spec, &settings, &mut |_| Ok(())).unwrap();
    for s in &d.stages { println!("{} fs {:.1e} dt {:.2e} steps {} time {:.3} wall {:.1} kin {:.2e} speed {:.2e} disp {:.3e}", s.stage, s.stiffness_scale, s.dt, s.steps, s.time, s.wall_s, s.kinetic_ratio, s.max_speed, s.displacement); }
    println!("total wall {:.1} s, phi {:.3}", t.elapsed().as_secs_f64(), d.bed.packing_fraction());
}
