//! `ascent optimize` through the binary, and its outputs flown back through `ascent run`.

use crate::common::{ascent, json_of};
use ascent::Scenario;
use ascent::scenario::GuidanceSpec;
use predicates::prelude::*;

#[test]
fn optimize_with_coast_reports_the_verified_optimum_and_its_files_fly_again() {
    // The reference: 3821.9 m/s ± 0.25 %, final mass 35,898 kg, coast about 350 s. A coarse
    // grid (10 intervals in 2 segments per stage) keeps the test short.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("opt");
    let v = json_of(
        &ascent()
            .args([
                "optimize",
                "--allow-coast",
                "--json",
                "--control-intervals",
                "10",
            ])
            .args(["--segments", "2", "--out"])
            .arg(&out)
            .assert()
            .success(),
    );
    let f = |k: &str| v[k].as_f64().unwrap_or_else(|| panic!("{k}: {}", v[k]));
    assert_eq!(v["reached_orbit"], true);
    assert!((f("delta_v_m_s") - 3821.9).abs() < 0.0025 * 3821.9);
    assert!((f("seco_mass_kg") - 35_898.0).abs() < 0.0025 * 35_898.0);
    assert!((330.0..370.0).contains(&f("coast_duration_s")));
    assert!((f("periapsis_altitude_km") - 200.0).abs() < 1.0);
    assert!((f("apoapsis_altitude_km") - 200.0).abs() < 1.0);
    assert!(f("orbit_speed_error_m_s").abs() < 1.0);
    assert!(f("budget_residual_m_s").abs() < 1e-4);
    let closes = f("delta_v_m_s")
        - (f("seco_speed_m_s") - f("rotation_gain_m_s"))
        - f("gravity_loss_m_s")
        - f("steering_loss_m_s")
        - f("drag_loss_m_s");
    assert!(closes.abs() < 1e-4, "{closes}");
    assert!(f("guidance_delta_v_m_s") > f("delta_v_m_s") + 400.0);
    for key in [
        "solve_time_s",
        "max_constraint_violation",
        "predicted_final_mass_kg",
    ] {
        assert!(v[key].is_f64(), "{key}");
    }
    for file in [
        "summary.json",
        "steering.csv",
        "trajectory.csv",
        "events.csv",
        "scenario.toml",
    ] {
        assert!(out.join(file).is_file(), "{file}");
    }

    // The solved scenario (inline pitch tables, the coast as stage 2's ignition delay) flies to
    // the same orbit with the same mass.
    let again = json_of(
        &ascent()
            .args(["run", "--json", "--scenario"])
            .arg(out.join("scenario.toml"))
            .assert()
            .success(),
    );
    let g = |k: &str| again[k].as_f64().unwrap();
    assert!((g("seco_mass_kg") - f("seco_mass_kg")).abs() < 1e-3);
    assert!((g("periapsis_altitude_km") - f("periapsis_altitude_km")).abs() < 1e-3);

    // So does a scenario whose tables are read from steering.csv (one file, a `stage` column).
    let mut scenario =
        Scenario::from_toml(&std::fs::read_to_string(out.join("scenario.toml")).unwrap()).unwrap();
    for stage in &mut scenario.stages {
        stage.guidance = GuidanceSpec::PitchTable {
            time_s: Vec::new(),
            steering_angle_deg: Vec::new(),
            file: Some("steering.csv".to_string()),
        };
    }
    std::fs::write(out.join("from_file.toml"), scenario.to_toml()).unwrap();
    let from_file = json_of(
        &ascent()
            .args(["run", "--json", "--scenario"])
            .arg(out.join("from_file.toml"))
            .assert()
            .success(),
    );
    assert!((from_file["seco_mass_kg"].as_f64().unwrap() - f("seco_mass_kg")).abs() < 1e-3);
}

#[test]
fn optimize_rejects_bad_options_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("opt");
    for (args, names) in [
        (vec!["--vertical-rise-s", "-1"], "--vertical-rise-s"),
        (vec!["--vertical-rise-s", "NaN"], "--vertical-rise-s"),
        (vec!["--segments", "3"], "--segments"),
        (vec!["--control-intervals", "0"], "--control-intervals"),
    ] {
        ascent()
            .arg("optimize")
            .args(&args)
            .arg("--out")
            .arg(&out)
            .assert()
            .code(2)
            .stderr(predicate::str::contains(names));
    }
    assert!(!out.exists());
}

#[test]
fn a_bad_steering_file_is_rejected_by_key() {
    let dir = tempfile::tempdir().unwrap();
    let text = ascent::scenario::SEED_SCENARIO_TOML.replace(
        "law = \"seed_explicit\"\nterminal_freeze_s = 30.0",
        "law = \"pitch_table\"\nfile = \"steering.csv\"",
    );
    let path = dir.path().join("s.toml");
    std::fs::write(&path, text).unwrap();
    for csv in [
        None,
        Some("time_s,angle\n0,1\n"),
        Some("time_s,steering_angle_deg\n0,x\n"),
    ] {
        if let Some(c) = csv {
            std::fs::write(dir.path().join("steering.csv"), c).unwrap();
        }
        ascent()
            .args(["run", "--scenario"])
            .arg(&path)
            .assert()
            .code(2)
            .stderr(predicate::str::contains("stage[2].guidance.file"));
    }
}
