//! `cargo bench -p ascent --bench guidance_laws`: one ascent under each of the new laws, lift-off
//! to SECO at rtol 1e-10, and the targeting of the linear tangent law.

use ascent::targeting::solve_linear_tangent;
use ascent::{FlyOptions, Mission, Scenario};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn mission(toml: &str) -> Mission {
    Scenario::from_toml(toml).unwrap().to_mission().unwrap()
}

fn guidance_laws(c: &mut Criterion) {
    for (name, toml) in [
        ("peg", include_str!("../../../examples/seed-peg.toml")),
        (
            "peg_coast",
            include_str!("../../../examples/seed-peg-coast.toml"),
        ),
        (
            "seed_g_limit",
            include_str!("../../../examples/seed-g-limit.toml"),
        ),
    ] {
        let m = mission(toml);
        c.bench_function(name, |b| {
            b.iter(|| {
                let flight = m.fly(black_box(&FlyOptions::SUMMARY_ONLY)).unwrap();
                black_box(flight.budget.ideal_m_s)
            })
        });
    }
    let lt = mission(include_str!("../../../examples/seed-linear-tangent.toml"));
    c.bench_function("linear_tangent_targeting", |b| {
        b.iter(|| black_box(solve_linear_tangent(black_box(&lt)).unwrap().coefficients))
    });
}

criterion_group!(benches, guidance_laws);
criterion_main!(benches);
