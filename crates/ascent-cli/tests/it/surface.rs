//! Through the binary: a vehicle that cannot lift off ends as `no_liftoff` at t = 0, a start
//! on the surface going down ends as `impact` at t = 0, and neither writes a trajectory row
//! below the surface.

use std::path::Path;

use assert_cmd::Command;

const SEED: &str = include_str!("../../../../examples/seed.toml");
const ATMOS_09: &str = include_str!("../../../../examples/nesc-atmos-09.toml");

/// Runs `scenario` with `--json --out`; returns the summary and the trajectory's altitudes (m).
fn run(scenario: &str) -> (serde_json::Value, Vec<f64>) {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("scenario.toml");
    std::fs::write(&file, scenario).unwrap();
    let out_dir = dir.path().join("out");
    let out = Command::cargo_bin("ascent")
        .unwrap()
        .args(["run", "--scenario"])
        .arg(&file)
        .arg("--out")
        .arg(&out_dir)
        .arg("--json")
        .assert()
        .success();
    let summary: serde_json::Value = serde_json::from_slice(&out.get_output().stdout).unwrap();
    (summary, altitudes_m(&out_dir.join("trajectory.csv")))
}

fn altitudes_m(csv: &Path) -> Vec<f64> {
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let column = header.iter().position(|h| *h == "altitude_km").unwrap();
    lines
        .map(|l| l.split(',').nth(column).unwrap().parse::<f64>().unwrap() * 1e3)
        .collect()
}

/// The mission time at which the run ended (s).
fn last_time_s(summary: &serde_json::Value) -> f64 {
    summary["end_time_s"].as_f64().unwrap_or(f64::NAN)
}

#[test]
fn thrust_below_the_weight_is_no_liftoff_through_the_binary() {
    let text = SEED.replacen("thrust_n = 110100.0", "thrust_n = 1000.0", 1);
    let (summary, altitudes) = run(&text);
    assert_eq!(summary["outcome"], "no_liftoff", "{summary}");
    let message = summary["message"].as_str().unwrap();
    assert!(message.contains("6000.0 N"), "{message}");
    assert!(!altitudes.is_empty());
    assert!(altitudes.iter().all(|h| *h >= -1e-6), "{altitudes:?}");
    assert_eq!(last_time_s(&summary), 0.0, "{summary}");
}

#[test]
fn a_start_on_the_surface_going_down_is_an_impact_at_t_0_through_the_binary() {
    let text = ATMOS_09.replace(
        "velocity_ned_m_s = [0.0, 304.8, -304.8]",
        "velocity_ned_m_s = [0.0, 304.8, 100.0]",
    );
    let (summary, altitudes) = run(&text);
    assert_eq!(summary["outcome"], "impact", "{summary}");
    assert!(altitudes.iter().all(|h| *h >= -1e-6), "{altitudes:?}");
    assert_eq!(last_time_s(&summary), 0.0, "{summary}");
}
