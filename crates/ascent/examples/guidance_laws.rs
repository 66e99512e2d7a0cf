//! The guidance tables of `docs/guidance.md`: every law on the seed vehicle to 200 km
//! circular, and PEG against the seed's laws under stage-1 errors.
//!
//! `cargo run --release -p ascent --example guidance_laws`

#[path = "../tests/it/common/mod.rs"]
mod common;

use ascent::guidance::{
    FreeRange, GuidanceLaw, LinearTangentSettings, TangentEpoch, ThrottleLimits,
};
use ascent::targeting::solve_linear_tangent;
use ascent::{Mission, Scenario, Summary};
use common::*;

fn row(law: &str, s: &Summary, optimum: f64) {
    println!(
        "| {law} | {:.2} | {:+.2} % | {:.1} | {:.3} × {:.3} | {:.2e} | {:.4} | {:.1} |",
        s.delta_v_m_s,
        100.0 * (s.delta_v_m_s / optimum - 1.0),
        s.seco_mass_kg.unwrap_or(f64::NAN),
        s.periapsis_altitude_km,
        s.apoapsis_altitude_km.unwrap_or(f64::INFINITY),
        s.eccentricity,
        s.max_g,
        s.max_q_pa.unwrap_or(0.0),
    );
}

fn targeted(m: &Mission) -> Summary {
    let solved = solve_linear_tangent(m).expect("targeting converges");
    solved.flight.summary(&solved.mission)
}

fn main() {
    let seed = Scenario::seed().to_mission().unwrap();
    let peg = mission(SEED_PEG);
    println!(
        "| law | Δv (m/s) | above optimum | SECO mass (kg) | periapsis × apoapsis (km) | e | max g | max Q (Pa) |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let opt = OPTIMUM_NO_COAST_M_S;
    row("seed laws (`seed.toml`)", &fly(&seed), opt);
    row(
        "seed stage 1, linear tangent stage 2 (`seed-linear-tangent.toml`)",
        &targeted(&mission(SEED_LINEAR_TANGENT)),
        opt,
    );
    let mut both = seed.clone();
    let from_liftoff = GuidanceLaw::LinearTangent(LinearTangentSettings {
        epoch: TangentEpoch::Liftoff,
        coefficients: None,
        c_per_s: 0.0,
    });
    both.guidance.laws = vec![from_liftoff.clone(), from_liftoff];
    row(
        "one linear tangent from lift-off, both stages",
        &targeted(&both),
        opt,
    );
    row("PEG, both stages (`seed-peg.toml`)", &fly(&peg), opt);
    let mut upfg = peg.clone();
    for law in &mut upfg.guidance.laws {
        if let GuidanceLaw::Peg(s) = law {
            s.free_range = FreeRange::Upfg;
        }
    }
    row("PEG with UPFG's free-range rule", &fly(&upfg), opt);
    row(
        "PEG, 350 s coast before stage 2 (`seed-peg-coast.toml`)",
        &fly(&mission(SEED_PEG_COAST)),
        OPTIMUM_WITH_COAST_M_S,
    );
    let g_limited = mission(SEED_G_LIMIT);
    row(
        "seed laws within 1.2 g (`seed-g-limit.toml`)",
        &fly(&g_limited),
        opt,
    );
    let mut peg_g = peg.clone();
    peg_g.vehicle.stages[0].engine.min_throttle = 0.5;
    peg_g.guidance.throttle_limits = g_limited.guidance.throttle_limits;
    row("PEG within 1.2 g", &fly(&peg_g), opt);

    println!();
    println!(
        "| stage-1 error | PEG: periapsis × apoapsis (km) | seed laws: periapsis × apoapsis (km) |"
    );
    println!("|---|---|---|");
    let orbit = |s: &Summary| {
        format!(
            "{:.3} × {:.3}",
            s.periapsis_altitude_km,
            s.apoapsis_altitude_km.unwrap_or(f64::INFINITY)
        )
    };
    for d in DISPERSIONS {
        let p = fly(&d.apply(&peg));
        let s = fly(&d.apply(&seed));
        println!("| {} | {} | {} |", d.name, orbit(&p), orbit(&s));
    }

    println!();
    // PEG on stage 2 alone, after the seed's stage 1.
    let mut stage_2 = seed.clone();
    let GuidanceLaw::Peg(settings) = &peg.guidance.laws[1] else {
        unreachable!("seed-peg flies PEG on stage 2")
    };
    stage_2.guidance.laws[1] = GuidanceLaw::Peg(settings.clone());
    println!(
        "seed stage 1, PEG stage 2: Δv {:.3} m/s",
        fly(&stage_2).delta_v_m_s
    );
    // PEG to 250 km, against the optimum of the same staging there.
    for (name, toml, optimum) in [
        ("no coast", SEED_PEG, OPTIMUM_250_KM_NO_COAST_M_S),
        ("350 s coast", SEED_PEG_COAST, OPTIMUM_250_KM_WITH_COAST_M_S),
    ] {
        let s = fly(&to_altitude(toml, 250.0));
        println!(
            "PEG to 250 km, {name}: {}, Δv {:.2} m/s ({:+.2} % against {optimum})",
            orbit(&s),
            s.delta_v_m_s,
            100.0 * (s.delta_v_m_s / optimum - 1.0)
        );
    }
    // PEG from the seed's own lift-off (100 m rise, 4.35°) instead of 10 m and 30°.
    let seed_start = |toml: &str, engage_s: f64| {
        let text = toml
            .replace("pitch_deg = 30.0", "pitch_deg = 4.35")
            .replace("vertical_rise_m = 10.0", "vertical_rise_m = 100.0")
            .replace(
                "engage_time_s = 0.0",
                &format!("engage_time_s = {engage_s}"),
            );
        mission(&text)
    };
    for (name, toml) in [("no coast", SEED_PEG), ("350 s coast", SEED_PEG_COAST)] {
        println!(
            "PEG from the seed's lift-off, {name}: Δv {:.2} m/s",
            fly(&seed_start(toml, 0.0)).delta_v_m_s
        );
    }
    // PEG within a 250 Pa limit (engines throttleable to 20 %): engaged at the end of the
    // pitch-over, and engaged after max Q.
    let q_limit = ThrottleLimits {
        max_g_load: None,
        max_dynamic_pressure_pa: Some(250.0),
    };
    let throttleable = |mut m: Mission| {
        for stage in &mut m.vehicle.stages {
            stage.engine.min_throttle = 0.2;
        }
        m
    };
    let mut early = throttleable(peg.clone());
    early.guidance.throttle_limits = q_limit;
    println!("PEG (seed-peg) within 250 Pa: {}", fly(&early).message);
    let mut q_limited = throttleable(seed_start(SEED_PEG, 130.0));
    let unlimited = fly(&q_limited);
    q_limited.guidance.throttle_limits = q_limit;
    let s = fly(&q_limited);
    println!(
        "PEG engaged at 130 s: Δv {:.2} m/s, max Q {:.1} Pa; within 250 Pa: {}, Δv {:.2} m/s, max Q {:.1} Pa",
        unlimited.delta_v_m_s,
        unlimited.max_q_pa.unwrap_or(0.0),
        orbit(&s),
        s.delta_v_m_s,
        s.max_q_pa.unwrap_or(0.0)
    );
}
