//! `ascent target` and `ascent sweep` through the binary.

use crate::common::{ascent, json};
use predicates::prelude::*;

#[test]
fn target_finds_the_reference_pitch_and_writes_the_solved_scenario() {
    // The reference optimum of the seed guidance: 4.333° ± 0.003°, SECO mass
    // 32,687.7 ± 0.5 kg, Δv 4249.5 ± 0.5 m/s.
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("solved.toml");
    let v = json(&["target", "--write", file.to_str().unwrap()]);
    let pitch = v["pitch_deg"].as_f64().unwrap();
    assert!((pitch - 4.333).abs() < 0.003, "{pitch}");
    assert!((v["seco_mass_kg"].as_f64().unwrap() - 32_687.7).abs() < 0.5);
    assert!((v["delta_v_m_s"].as_f64().unwrap() - 4249.5).abs() < 0.5);
    assert_eq!(v["reached_orbit"], true);
    for key in [
        "periapsis_altitude_km",
        "apoapsis_altitude_km",
        "solve_time_s",
    ] {
        assert!(v[key].is_f64(), "{key}");
    }
    assert!(v["flights"].as_u64().unwrap() > 10);
    // The written scenario flies to the same SECO mass.
    let again = json(&["run", "--scenario", file.to_str().unwrap()]);
    let mass = |x: &serde_json::Value| x["seco_mass_kg"].as_f64().unwrap();
    assert!((mass(&again) - mass(&v)).abs() < 1e-6);
}

#[test]
fn target_under_a_periapsis_constraint_ends_on_its_edge() {
    let v = json(&["target", "--min-periapsis-km", "197.5"]);
    assert!((v["periapsis_altitude_km"].as_f64().unwrap() - 197.5).abs() < 1e-6);
    // The pitch reported is the constraint's edge: where the SECO mass peaks inside the
    // feasible range, the search's interior optimum and the edge lie within an ulp or so of
    // each other, and which of the two has the larger mass in the last digit turns on the
    // rounding of the flights. "On the edge" is a few ulp, not a bit pattern.
    let edge = v["feasible_pitch_max_deg"].as_f64().unwrap();
    let pitch = v["pitch_deg"].as_f64().unwrap();
    assert!(
        (pitch - edge).abs() <= 4.0 * f64::EPSILON * edge,
        "pitch {pitch} vs the edge {edge}"
    );
}

#[test]
fn target_rejects_bad_ranges_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("solved.toml");
    for range in ["8:2", "0:5", "abc", "3:95"] {
        ascent()
            .args(["target", "--pitch-range-deg", range, "--write"])
            .arg(&file)
            .assert()
            .code(2)
            .stderr(predicate::str::contains("--pitch-range-deg"));
    }
    ascent()
        .args(["target", "--min-periapsis-km", "NaN", "--write"])
        .arg(&file)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("--min-periapsis-km"));
    // No orbit in the range is not bad input, but it writes nothing either.
    ascent()
        .args(["target", "--pitch-range-deg", "7:9", "--write"])
        .arg(&file)
        .assert()
        .code(1)
        .stderr(predicate::str::contains("reaches orbit"));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

fn sweep_rows(args: &[&str]) -> Vec<csv::StringRecord> {
    let out = ascent().arg("sweep").args(args).assert().success();
    let mut reader = csv::Reader::from_reader(out.get_output().stdout.as_slice());
    let header = reader.headers().unwrap().clone();
    // The columns are the JSON summary's keys, in its order.
    let run = ascent().args(["run", "--json"]).assert().success();
    let text = String::from_utf8(run.get_output().stdout.clone()).unwrap();
    let mut keys: Vec<(usize, &str)> = header
        .iter()
        .map(|k| (text.find(&format!("\"{k}\":")).expect(k), k))
        .collect();
    keys.sort();
    assert!(keys.iter().map(|k| k.1).eq(header.iter()));
    let summary: serde_json::Value = serde_json::from_str(&text).unwrap();
    assert_eq!(summary.as_object().unwrap().len(), header.len());
    reader.records().map(|r| r.unwrap()).collect()
}

#[test]
fn sweep_rows_are_the_single_runs_in_order_with_failures_as_rows() {
    // 3.5° and 6.0° do not reach orbit (the seed's limits); each row equals `ascent run` at
    // its pitch, flown serially.
    let rows = sweep_rows(&["--pitch-deg", "3.5:6.0:0.5", "--quiet"]);
    assert_eq!(rows.len(), 6);
    for (row, pitch) in rows.iter().zip(["3.5", "4.0", "4.5", "5.0", "5.5", "6.0"]) {
        assert_eq!(&row[4], pitch);
        let single = json(&["run", "--pitch-deg", pitch]);
        assert_eq!(row[2], single["reached_orbit"].to_string());
        let mass: f64 = row[13].parse().unwrap();
        assert!((mass - single["seco_mass_kg"].as_f64().unwrap()).abs() < 1e-6);
    }
    assert_eq!(&rows[0][1], "propellant_exhausted");
    assert_eq!(&rows[5][1], "propellant_exhausted");
    assert_eq!(&rows[2][1], "orbit");
}

#[test]
fn sweep_over_altitude_and_pitch_is_a_grid() {
    let rows = sweep_rows(&[
        "--pitch-deg",
        "4.0:4.5:0.25",
        "--target-altitude-km",
        "150:250:50",
    ]);
    assert_eq!(rows.len(), 9);
    let cells: Vec<(&str, &str)> = rows.iter().map(|r| (&r[4], &r[5])).collect();
    assert_eq!(cells[0], ("4.0", "150.0"));
    assert_eq!(cells[1], ("4.25", "150.0"));
    assert_eq!(cells[8], ("4.5", "250.0"));
}

#[test]
fn sweep_plots_mass_and_orbit_to_png_or_svg() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["sweep.png", "sweep.svg"] {
        let file = dir.path().join(name);
        ascent()
            .args(["sweep", "--pitch-deg", "3.5:6.0:0.25", "--quiet", "--plot"])
            .arg(&file)
            .assert()
            .success();
        let bytes = std::fs::read(&file).unwrap();
        if name.ends_with("png") {
            assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n"));
        } else {
            let svg = String::from_utf8(bytes).unwrap();
            for text in [
                "SECO mass (kg)",
                "no orbit",
                "periapsis",
                "Pitch-over angle",
            ] {
                assert!(svg.contains(text), "{text}");
            }
        }
    }
}

#[test]
fn sweep_rejects_bad_values_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("sweep.csv");
    for (flag, value) in [
        ("--pitch-deg", "6:3:0.1"),
        ("--pitch-deg", "3:6:0"),
        ("--pitch-deg", "3:x:1"),
        ("--pitch-deg", "0:5:1"),
        ("--target-altitude-km", "-10:10:10"),
    ] {
        ascent()
            .args(["sweep", flag, value, "--out"])
            .arg(&file)
            .arg("--plot")
            .arg(dir.path().join("sweep.png"))
            .assert()
            .code(2)
            .stderr(predicate::str::contains(flag));
    }
    ascent().args(["sweep"]).assert().code(2);
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}
