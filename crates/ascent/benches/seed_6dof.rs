//! `cargo bench -p ascent --bench seed_6dof`: the seed vehicle as a rigid body under PEG
//! (`examples/seed-6dof.toml`), lift-off to SECO, against the same scenario as a point mass,
//! and the rigid body under the additive method ARK4(3)6L\[2\]SA at 1e-7 (`ark436`, implicit in
//! the gimbal actuator).

use ascent::{FlyOptions, Mission, Scenario};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

const SEED_6DOF: &str = include_str!("../../../examples/seed-6dof.toml");

fn mission(text: &str) -> Mission {
    Scenario::from_toml(text).unwrap().to_mission().unwrap()
}

fn seed_6dof(c: &mut Criterion) {
    let rigid = mission(SEED_6DOF);
    let start = SEED_6DOF.find("\n[rigid_body]\n").unwrap();
    let end = SEED_6DOF.find("\n[integrator]\n").unwrap();
    let point = mission(&format!("{}{}", &SEED_6DOF[..start], &SEED_6DOF[end..]));
    let ark = mission(
        &SEED_6DOF
            .replacen("method = \"dp5\"", "method = \"ark436\"", 1)
            .replacen("rtol = 1e-6", "rtol = 1e-7", 1)
            .replacen("atol = 1e-6", "atol = 1e-7", 1),
    );
    assert_eq!(ark.run.integrator.method, ode::Method::Ark436);
    c.bench_function("seed_6dof_ascent", |b| {
        b.iter(|| {
            let flight = rigid.fly(black_box(&FlyOptions::SUMMARY_ONLY)).unwrap();
            black_box(flight.budget.ideal_m_s)
        })
    });
    c.bench_function("seed_6dof_ascent_ark436_1e-7", |b| {
        b.iter(|| {
            let flight = ark.fly(black_box(&FlyOptions::SUMMARY_ONLY)).unwrap();
            black_box(flight.budget.ideal_m_s)
        })
    });
    c.bench_function("seed_6dof_as_point_mass", |b| {
        b.iter(|| {
            let flight = point.fly(black_box(&FlyOptions::SUMMARY_ONLY)).unwrap();
            black_box(flight.budget.ideal_m_s)
        })
    });
}

criterion_group!(benches, seed_6dof);
criterion_main!(benches);
