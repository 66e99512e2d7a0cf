//! The seed scenario pinned to 1e-9 relative.
//!
//! `seed_reference.rs` checks the seed case against independent references at the tolerances
//! those references support (0.01 s, 0.1 kg). This file guards the engine itself: the figures
//! below are the ones the engine computed for the built-in seed scenario (DOP853, rtol 1e-10)
//! before it was generalised to oblate, inclined, 3-D flight (commit b79e210, which agrees with
//! the independent references above). The seed flies on a sphere from the equator due east, so
//! the generalisation must leave every figure where it was: each is checked to 1e-9 relative
//! (angles and near-zero components against the scale of their vector).

use ascent::Scenario;
use ascent::atmosphere::Atmosphere;

const REL: f64 = 1e-9;

fn assert_rel(name: &str, got: f64, want: f64, scale: f64) {
    let tol = REL * scale.abs().max(want.abs());
    assert!(
        (got - want).abs() <= tol,
        "{name}: got {got:e}, pinned {want:e} (off by {:.3e}, allowed {tol:.1e})",
        got - want
    );
}

#[test]
fn seed_summary_is_pinned_to_1e_9() {
    let mission = Scenario::seed().to_mission().unwrap();
    let flight = mission.fly(&mission.full_run()).unwrap();
    let s = flight.summary(&mission);
    let pinned: [(&str, Option<f64>, f64); 28] = [
        ("pitchover_time_s", s.pitchover_time_s, 8.249002177321708),
        (
            "gravity_turn_time_s",
            s.gravity_turn_time_s,
            15.119607426127754,
        ),
        ("meco_time_s", s.meco_time_s, 332.7000000000001),
        ("meco_altitude_km", s.meco_altitude_km, 133.10858964893316),
        ("meco_speed_m_s", s.meco_speed_m_s, 2480.7846646668168),
        ("meco_mass_kg", s.meco_mass_kg, 51809.828808640574),
        ("seco_time_s", s.seco_time_s, 546.1746589221958),
        ("seco_mass_kg", s.seco_mass_kg, 32684.019414083814),
        ("seco_altitude_km", s.seco_altitude_km, 200.91844183208187),
        ("seco_speed_m_s", s.seco_speed_m_s, 3450.111952915439),
        (
            "required_speed_m_s",
            Some(s.required_speed_m_s),
            3450.9931999914065,
        ),
        ("delta_v_m_s", Some(s.delta_v_m_s), 4250.027663911379),
        (
            "gravity_loss_m_s",
            Some(s.gravity_loss_m_s),
            563.5221031979232,
        ),
        (
            "steering_loss_m_s",
            Some(s.steering_loss_m_s),
            477.3476625762882,
        ),
        (
            "rotation_gain_m_s",
            Some(s.rotation_gain_m_s),
            240.95405497278952,
        ),
        (
            "periapsis_altitude_km",
            Some(s.periapsis_altitude_km),
            196.89664719398598,
        ),
        (
            "apoapsis_altitude_km",
            s.apoapsis_altitude_km,
            203.10335275916756,
        ),
        ("eccentricity", Some(s.eccentricity), 0.000862955734433148),
        (
            "semi_major_axis_km",
            Some(s.semi_major_axis_km),
            3596.1899999765756,
        ),
        ("max_g", Some(s.max_g), 1.3002729358971299),
        ("max_g_time_s", Some(s.max_g_time_s), 332.7000000000001),
        // Max Q against the air at the vehicle, v − ω × r (re-pinned when dynamic pressure
        // moved off the seed's surface-point velocity; seed_reference.rs checks it against the
        // independent SciPy reference to 0.01 Pa).
        ("max_q_pa", s.max_q_pa, 294.34213328806004),
        ("max_q_altitude_km", s.max_q_altitude_km, 16.842767547178546),
        ("max_q_time_s", s.max_q_time_s, 105.44567509887625),
        ("drag_loss_m_s", Some(s.drag_loss_m_s), 0.0),
        ("inclination_deg", Some(s.inclination_deg), 0.0),
        ("pitch_deg", s.pitch_deg, 4.35),
        ("target_altitude_km", Some(s.target_altitude_km), 200.0),
    ];
    for (name, got, want) in pinned {
        let got = got.unwrap_or_else(|| panic!("{name} missing"));
        // Zero figures are pinned against the scale of their kind (1 m/s, 1 degree).
        assert_rel(name, got, want, 1.0);
    }
    assert!(s.reached_orbit);
}

#[test]
fn seed_trajectory_is_pinned_to_1e_9() {
    let mission = Scenario::seed().to_mission().unwrap();
    let flight = mission.fly(&mission.full_run()).unwrap();
    let at = |t: f64| {
        flight
            .samples
            .iter()
            .find(|s| s.time_s == t)
            .unwrap_or_else(|| panic!("no sample at {t} s"))
    };
    // PCI state at 100 s (stage 1, gravity turn) and at the end of the 6500 s coast.
    let cases = [
        (
            100.0,
            [
                3411228.3830727534,
                31151.319004147845,
                4.457688810926747e-13,
            ],
            [293.9666398059589, 462.3070482093585, 1.403782846567155e-14],
            85486.05194128062,
        ),
        (
            6500.0,
            [
                3432171.809538557,
                -1070906.9124959793,
                -6.681921807219504e-11,
            ],
            [1030.8815679628756, 3294.2536228267045, 1.93377051737528e-13],
            32684.019414083814,
        ),
    ];
    for (t, r, v, m) in cases {
        let s = at(t);
        let (rn, vn) = (s.state.r.norm(), s.state.v.norm());
        for i in 0..3 {
            assert_rel(&format!("r[{i}] at {t} s"), s.state.r[i], r[i], rn);
            assert_rel(&format!("v[{i}] at {t} s"), s.state.v[i], v[i], vn);
        }
        assert_rel(&format!("mass at {t} s"), s.state.m, m, m);
    }
    let end = at(6500.0);
    assert_rel("final altitude", end.altitude_m, 199174.36893715197, 0.0);
    assert_rel("final downrange", end.downrange_m, -2593371.176573261, 0.0);
    // The air-relative figures, |v − ω × r| and ½ ρ |v − ω × r|², follow from the pinned state:
    // computed here from the pinned vectors, and pinned themselves.
    let omega = 2.0 * std::f64::consts::PI / 88_560.0;
    let air_speed = |r: [f64; 3], v: [f64; 3]| {
        // ω × r with ω = ω ẑ (PCI).
        let (ax, ay) = (v[0] + omega * r[1], v[1] - omega * r[0]);
        (ax * ax + ay * ay + v[2] * v[2]).sqrt()
    };
    let (r_end, v_end) = (cases[1].1, cases[1].2);
    assert_rel(
        "final air speed from the pinned state",
        end.air_speed_m_s,
        air_speed(r_end, v_end),
        0.0,
    );
    assert_rel("final air speed", end.air_speed_m_s, 3196.700535775562, 0.0);
    let s100 = at(100.0);
    let (r100, v100) = (cases[0].1, cases[0].2);
    let rho = mission
        .environment
        .atmosphere
        .density_kg_m3(s100.altitude_m);
    assert_rel(
        "dynamic pressure at 100 s from the pinned state",
        s100.dynamic_pressure_pa,
        0.5 * rho * air_speed(r100, v100).powi(2),
        0.0,
    );
    assert_rel(
        "dynamic pressure at 100 s",
        s100.dynamic_pressure_pa,
        292.7093029563273,
        0.0,
    );
}
