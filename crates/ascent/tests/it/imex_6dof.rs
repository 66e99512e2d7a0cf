//! The rigid-body seed ascent (`examples/seed-6dof.toml`) under the additive method
//! ARK4(3)6L[2]SA (`ode::Method::Ark436`: explicit in everything but the gimbal actuator's rows,
//! ESDIRK in those), against a second integrator: DOPRI5 at 1e-9, whose step the actuator's
//! 0.05 s lag bounds by stability (so its error is far below its tolerance).

use ascent::{Mission, Scenario};

const SEED_6DOF: &str = include_str!("../../../../examples/seed-6dof.toml");

/// The example with its `[integrator]` method and tolerances replaced.
fn seed_6dof_with(method: &str, tol: &str) -> Mission {
    let start = SEED_6DOF.find("\n[integrator]\n").unwrap();
    let end = SEED_6DOF[start + 1..].find("\n[").unwrap() + start + 1;
    let text = format!(
        "{}\n[integrator]\nmethod = \"{method}\"\nrtol = {tol}\natol = {tol}\n{}",
        &SEED_6DOF[..start],
        &SEED_6DOF[end..]
    );
    Scenario::from_toml(&text).unwrap().to_mission().unwrap()
}

/// (Δv used, periapsis, apoapsis, SECO time, evaluations).
fn fly(mission: &Mission) -> (f64, f64, f64, f64, u64) {
    let f = mission.fly(&ascent::FlyOptions::SUMMARY_ONLY).unwrap();
    assert_eq!(f.outcome, ascent::Outcome::Orbit, "{}", f.message);
    let s = f.summary(mission);
    (
        s.delta_v_m_s,
        s.periapsis_altitude_km,
        s.apoapsis_altitude_km.unwrap(),
        s.seco_time_s.unwrap(),
        f.stats.evaluations,
    )
}

#[test]
fn the_rigid_body_under_ark436_flies_the_ascent_of_a_tight_explicit_reference() {
    let reference = fly(&seed_6dof_with("dp5", "1e-9"));
    let ark = fly(&seed_6dof_with("ark436", "1e-7"));
    let example = fly(&seed_6dof_with("dp5", "1e-6"));
    eprintln!("DP5 1e-9: {reference:?}\nARK436 1e-7: {ark:?}\nDP5 1e-6: {example:?}");
    // The orbit of this near-circular cutoff is sensitive (its apoapsis moves by 10 m between
    // DP5 at 1e-6 and 1e-9, and by 5 m among tight runs of either method): 5 m of apoapsis,
    // 2 m of periapsis, 3e-4 m/s of Δv and 1e-4 s of cutoff time.
    assert!(
        (ark.0 - reference.0).abs() < 3e-4,
        "Δv {} vs {}",
        ark.0,
        reference.0
    );
    assert!(
        (ark.1 - reference.1).abs() < 0.002,
        "periapsis {} vs {}",
        ark.1,
        reference.1
    );
    assert!(
        (ark.2 - reference.2).abs() < 0.005,
        "apoapsis {} vs {}",
        ark.2,
        reference.2
    );
    assert!(
        (ark.3 - reference.3).abs() < 1e-4,
        "SECO {} vs {}",
        ark.3,
        reference.3
    );
    // Fewer evaluations than the example's DP5 at 1e-6, which is bound by stability.
    assert!(
        4 * ark.4 < 3 * example.4,
        "{} vs {} evaluations",
        ark.4,
        example.4
    );
}
