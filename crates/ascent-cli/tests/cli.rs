//! The `ascent` binary: outputs, and bad input rejected with exit code 2 and nothing written.

use std::path::Path;

use assert_cmd::Command;
use predicates::prelude::*;

const SEED: &str = include_str!("../../../examples/seed.toml");

fn ascent() -> Command {
    Command::cargo_bin("ascent").unwrap()
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = ascent().args(args).arg("--json").assert().success();
    serde_json::from_slice(&out.get_output().stdout).unwrap()
}

#[test]
fn no_arguments_runs_the_seed_and_prints_the_summary() {
    ascent()
        .assert()
        .success()
        .stdout(predicate::str::contains(
            "orbit reached: cutoff at t = 546.175 s",
        ))
        .stdout(predicate::str::contains(
            "periapsis altitude      196.897 km",
        ))
        .stdout(predicate::str::contains(
            "apoapsis altitude       203.103 km",
        ))
        .stdout(predicate::str::contains(
            "burnout mass            32684.019 kg",
        ))
        .stdout(predicate::str::contains(
            "delta-v used            4250.028 m/s",
        ))
        .stdout(predicate::str::contains(
            "required speed          3450.993 m/s",
        ))
        .stdout(predicate::str::contains(
            "MECO altitude           133.109 km",
        ))
        .stdout(predicate::str::contains(
            "max dynamic pressure    294.34 Pa",
        ));
}

const REQUIRED_KEYS: [&str; 23] = [
    "outcome",
    "reached_orbit",
    "pitch_deg",
    "target_altitude_km",
    "pitchover_time_s",
    "gravity_turn_time_s",
    "meco_time_s",
    "meco_altitude_km",
    "meco_speed_m_s",
    "seco_time_s",
    "seco_mass_kg",
    "seco_altitude_km",
    "seco_speed_m_s",
    "required_speed_m_s",
    "delta_v_m_s",
    "periapsis_altitude_km",
    "apoapsis_altitude_km",
    "eccentricity",
    "max_g",
    "max_q_pa",
    "max_q_altitude_km",
    "max_q_time_s",
    "rhs_evaluations",
];

#[test]
fn json_summary_has_every_key() {
    let v = json(&["run"]);
    for key in REQUIRED_KEYS {
        assert!(v.get(key).is_some(), "missing key {key}");
    }
    assert_eq!(v["outcome"], "orbit");
    assert_eq!(v["reached_orbit"], true);
    assert_eq!(v["pitch_deg"], 4.35);
    assert!((v["seco_time_s"].as_f64().unwrap() - 546.175).abs() < 0.01);
    assert!(v["rhs_evaluations"].as_u64().unwrap() > 100);
}

#[test]
fn overrides_change_the_flight() {
    let v = json(&["run", "--pitch-deg", "3.5"]);
    assert_eq!(v["outcome"], "propellant_exhausted");
    assert_eq!(v["reached_orbit"], false);
    assert!(
        v["message"]
            .as_str()
            .unwrap()
            .starts_with("stage 2 propellant exhausted at t = 648.700 s")
    );
    let v = json(&["run", "--target-altitude-km", "150", "--pitch-deg", "4.6"]);
    assert_eq!(v["target_altitude_km"], 150.0);
    assert_eq!(v["reached_orbit"], true);
    assert!((v["periapsis_altitude_km"].as_f64().unwrap() - 147.496).abs() < 0.01);
}

#[test]
fn scenario_command_prints_the_built_in_scenario() {
    ascent().arg("scenario").assert().success().stdout(SEED);
}

#[test]
fn the_example_file_flies_like_the_built_in_scenario() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/seed.toml");
    let mut a = json(&["run", "--scenario", path]);
    let mut b = json(&["run"]);
    for v in [&mut a, &mut b] {
        v.as_object_mut().unwrap().remove("scenario");
    }
    assert_eq!(a, b);
}

fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut r = csv::Reader::from_path(path).unwrap();
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|x| x.unwrap().iter().map(String::from).collect())
        .collect();
    (header, rows)
}

#[test]
fn out_directory_gets_the_summary_and_the_trajectory() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let printed = json(&["run", "--out", out.to_str().unwrap()]);
    let written: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(printed, written);
    let scenario = std::fs::read_to_string(out.join("scenario.toml")).unwrap();
    assert!(scenario.contains("pitch_deg = 4.35"));

    let (header, rows) = read_csv(&out.join("trajectory.csv"));
    assert_eq!(header[0], "time_s");
    for unitless in ["stage", "phase", "event", "g_load", "mach"] {
        assert!(header.iter().any(|h| h == unitless));
    }
    for h in header
        .iter()
        .filter(|h| !["stage", "phase", "event", "g_load", "mach"].contains(&h.as_str()))
    {
        assert!(
            ["_s", "_m", "_kg", "_km", "_m_s", "_deg", "_pa", "_n"]
                .iter()
                .any(|u| h.ends_with(u)),
            "column {h} has no unit"
        );
    }
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let num = |row: &Vec<String>, name: &str| row[col(name)].parse::<f64>().unwrap();
    // On the pad: the seed's r0 = (0, R, 0), v0 = (ωR, 0, 0).
    let first = &rows[0];
    assert_eq!(num(first, "time_s"), 0.0);
    assert!(num(first, "x_m").abs() < 1e-3);
    assert!((num(first, "y_m") - 3_396_190.0).abs() < 1e-3);
    assert!((num(first, "vx_m_s") - 240.954).abs() < 1e-3);
    assert!(num(first, "vy_m_s").abs() < 1e-6);
    // The SECO row carries the summary's figures, exactly.
    let seco = rows.iter().find(|r| r[col("event")] == "cutoff").unwrap();
    let seco_t = written["seco_time_s"].as_f64().unwrap();
    assert!((num(seco, "time_s") - seco_t).abs() < 1e-6);
    let seco_m = written["seco_mass_kg"].as_f64().unwrap();
    assert!((num(seco, "mass_kg") - seco_m).abs() < 1e-5);
    let last = rows.last().unwrap();
    assert_eq!(num(last, "time_s"), 6500.0);
    assert_eq!(last[col("phase")], "coast");
    assert!(rows.iter().any(|r| r[col("event")] == "max_q"));

    let (header, events) = read_csv(&out.join("events.csv"));
    assert_eq!(header[..3], ["time_s", "event", "label"]);
    assert!(
        events
            .iter()
            .any(|e| e[1] == "burnout" && e[2].starts_with("MECO"))
    );
}

/// A scenario file that differs from the seed by one edit, and what the error must name.
struct BadInput {
    what: &'static str,
    from: &'static str,
    to: &'static str,
    names: &'static str,
}

const BAD_INPUTS: [BadInput; 16] = [
    BadInput {
        what: "unknown key",
        from: "pitch_deg = 4.35",
        to: "pitch_deg = 4.35\npitch_angle = 4.35",
        names: "pitch_angle",
    },
    BadInput {
        what: "missing key",
        from: "isp_s = 465.5\n\n[stage.guidance]\nlaw = \"seed_gravity_turn\"",
        to: "\n[stage.guidance]\nlaw = \"seed_gravity_turn\"",
        names: "isp_s",
    },
    BadInput {
        what: "wrong type",
        from: "altitude_km = 200.0",
        to: "altitude_km = \"high\"",
        names: "altitude_km",
    },
    BadInput {
        what: "NaN",
        from: "thrust_n = 110100.0",
        to: "thrust_n = nan",
        names: "stage[1].engine.thrust_n",
    },
    BadInput {
        what: "infinite",
        from: "payload_mass_kg = 24500.0",
        to: "payload_mass_kg = inf",
        names: "vehicle.payload_mass_kg",
    },
    BadInput {
        what: "negative mass",
        from: "initial_mass_kg = 42982.0",
        to: "initial_mass_kg = -42982.0",
        names: "stage[2].initial_mass_kg",
    },
    BadInput {
        what: "zero mass",
        from: "initial_mass_kg = 99958.0",
        to: "initial_mass_kg = 0.0",
        names: "stage[1].initial_mass_kg",
    },
    BadInput {
        what: "dry mass not below wet mass",
        from: "initial_mass_kg = 42982.0",
        to: "initial_mass_kg = 30000.0",
        names: "stage[2].initial_mass_kg",
    },
    BadInput {
        what: "Isp not positive",
        from: "isp_s = 465.5",
        to: "isp_s = 0.0",
        names: "stage[1].engine.isp_s",
    },
    BadInput {
        what: "thrust not positive",
        from: "thrust_n = 110100.0",
        to: "thrust_n = -1.0",
        names: "stage[1].engine.thrust_n",
    },
    BadInput {
        what: "pitch at 0",
        from: "pitch_deg = 4.35",
        to: "pitch_deg = 0.0",
        names: "stage[1].guidance.pitch_deg",
    },
    BadInput {
        what: "pitch at 90",
        from: "pitch_deg = 4.35",
        to: "pitch_deg = 90.0",
        names: "stage[1].guidance.pitch_deg",
    },
    BadInput {
        what: "target below the surface",
        from: "altitude_km = 200.0",
        to: "altitude_km = -10.0",
        names: "target.altitude_km",
    },
    BadInput {
        what: "rtol zero",
        from: "rtol = 1e-10",
        to: "rtol = 0.0",
        names: "integrator.rtol",
    },
    BadInput {
        what: "atol one",
        from: "atol = 1e-10",
        to: "atol = 1.0",
        names: "integrator.atol",
    },
    BadInput {
        what: "no propellant given",
        from: "burn_time_s = 316.0",
        to: "",
        names: "stage[2]",
    },
];

fn assert_rejected(args: &[&str], names: &str, out: &Path) {
    let assert = ascent().args(args).arg("--out").arg(out).assert();
    let output = assert.get_output();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(
        stderr.contains(names),
        "{args:?}: error does not name `{names}`: {stderr}"
    );
    assert!(output.stdout.is_empty(), "{args:?} printed to stdout");
    assert!(!out.exists(), "{args:?} wrote {}", out.display());
}

#[test]
fn every_bad_scenario_is_rejected_by_name_with_nothing_written() {
    let dir = tempfile::tempdir().unwrap();
    for bad in &BAD_INPUTS {
        assert!(SEED.contains(bad.from), "{}: edit does not apply", bad.what);
        let path = dir.path().join("bad.toml");
        std::fs::write(&path, SEED.replacen(bad.from, bad.to, 1)).unwrap();
        let out = dir.path().join("out");
        assert_rejected(
            &["run", "--scenario", path.to_str().unwrap()],
            bad.names,
            &out,
        );
    }
}

#[test]
fn bad_command_line_values_are_rejected() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    assert_rejected(&["run", "--pitch-deg", "95"], "pitch_deg", &out);
    assert_rejected(&["run", "--pitch-deg", "-1"], "pitch_deg", &out);
    assert_rejected(
        &["run", "--target-altitude-km", "0"],
        "target.altitude_km",
        &out,
    );
    assert_rejected(
        &["run", "--scenario", "/nonexistent/scenario.toml"],
        "cannot read scenario file",
        &out,
    );
    let not_toml = dir.path().join("garbage.toml");
    std::fs::write(&not_toml, "this is [not toml").unwrap();
    assert_rejected(
        &["run", "--scenario", not_toml.to_str().unwrap()],
        "TOML",
        &out,
    );
    ascent().args(["run", "--bogus"]).assert().code(2);
}

fn example(name: &str) -> String {
    format!("{}/../../examples/{name}", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn every_guidance_example_flies_with_the_core_keys() {
    // (file, the largest miss of 200 km in periapsis or apoapsis, the largest g-load)
    let cases = [
        ("seed-peg.toml", 0.001, 1.301),
        ("seed-peg-coast.toml", 0.001, 1.301),
        ("seed-linear-tangent.toml", 0.001, 1.301),
        ("seed-g-limit.toml", 3.2, 1.2 + 1e-9),
    ];
    for (file, miss_km, max_g) in cases {
        let v = json(&["run", "--scenario", &example(file)]);
        for key in REQUIRED_KEYS {
            assert!(v.get(key).is_some(), "{file}: missing key {key}");
        }
        assert_eq!(v["outcome"], "orbit", "{file}");
        for key in ["periapsis_altitude_km", "apoapsis_altitude_km"] {
            let alt = v[key].as_f64().unwrap();
            assert!((alt - 200.0).abs() < miss_km, "{file}: {key} {alt}");
        }
        assert!(v["max_g"].as_f64().unwrap() <= max_g, "{file}");
    }
}

#[test]
fn a_targeted_run_writes_the_solved_coefficients_and_refights_without_targeting() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    ascent()
        .args(["run", "--scenario", &example("seed-linear-tangent.toml")])
        .args(["--out", out.to_str().unwrap()])
        .assert()
        .success()
        .stdout(predicate::str::contains(
            "linear tangent solved by targeting: a = ",
        ));
    let written = std::fs::read_to_string(out.join("scenario.toml")).unwrap();
    assert!(written.contains("b_per_s = "), "{written}");
    let first: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    // The written scenario has its coefficients: no targeting, the same flight.
    let again = ascent()
        .args([
            "run",
            "--scenario",
            out.join("scenario.toml").to_str().unwrap(),
        ])
        .assert()
        .success();
    assert!(!String::from_utf8_lossy(&again.get_output().stdout).contains("targeting"));
    let second = json(&[
        "run",
        "--scenario",
        out.join("scenario.toml").to_str().unwrap(),
    ]);
    assert_eq!(first["seco_mass_kg"], second["seco_mass_kg"]);
    assert_eq!(first["delta_v_m_s"], second["delta_v_m_s"]);
}

#[test]
fn every_bad_guidance_or_limit_key_is_rejected_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let peg = std::fs::read_to_string(example("seed-peg.toml")).unwrap();
    let lt = std::fs::read_to_string(example("seed-linear-tangent.toml")).unwrap();
    let g = std::fs::read_to_string(example("seed-g-limit.toml")).unwrap();
    let stage_2_peg = "law = \"peg\"                   # the same PEG";
    let limit = "max_g_load = 1.2              #";
    let cases: [(&str, &str, &str, &str); 11] = [
        (
            &peg,
            "pitch_deg = 30.0",
            "pitch_deg = 95.0",
            "stage[1].guidance.pitch_deg",
        ),
        (
            &peg,
            "cycle_s = 1.0",
            "cycle_s = 0.0",
            "stage[1].guidance.cycle_s",
        ),
        (
            &peg,
            "terminal_freeze_s = 10.0",
            "terminal_freeze_s = -1.0",
            "stage[1].guidance.terminal_freeze_s",
        ),
        (
            &peg,
            "vertical_rise_m = 10.0",
            "vertical_rise_m = nan",
            "stage[1].guidance.vertical_rise_m",
        ),
        (
            &peg,
            "engage_time_s = 0.0",
            "engage_time_s = -5.0",
            "stage[1].guidance.engage_time_s",
        ),
        (
            &peg,
            "free_range = \"transversality\"",
            "free_range = \"sideways\"",
            "sideways",
        ),
        (
            &peg,
            stage_2_peg,
            "law = \"peg\"\npitch_deg = 5.0 #",
            "stage[2].guidance.pitch_deg",
        ),
        (
            &lt,
            "epoch = \"ignition\"",
            "epoch = \"ignition\"\na = 0.1",
            "stage[2].guidance.b_per_s",
        ),
        (&lt, "epoch = \"ignition\"", "epoch = \"launch\"", "launch"),
        (
            &g,
            limit,
            "max_g_load = -1.2 #",
            "throttle_limits.max_g_load",
        ),
        (&g, limit, "max_g = 1.2 #", "max_g"),
    ];
    for (text, from, to, names) in cases {
        assert!(text.contains(from), "{from}: edit does not apply");
        let path = dir.path().join("bad.toml");
        std::fs::write(&path, text.replacen(from, to, 1)).unwrap();
        let out = dir.path().join("out");
        assert_rejected(&["run", "--scenario", path.to_str().unwrap()], names, &out);
    }
}
/// Edits of the 3-D example scenarios, and the key each error must name.
const BAD_3D_INPUTS: [(&str, &str, &str, &str); 13] = [
    (
        "jezero-25deg",
        "preset = \"mars\"",
        "preset = \"venus\"",
        "body.preset",
    ),
    (
        "jezero-25deg",
        "preset = \"mars\"",
        "preset = \"mars\"\ngravity = \"j4\"",
        "body.gravity",
    ),
    (
        "jezero-25deg",
        "preset = \"mars\"",
        "preset = \"mars\"\nflattening = 0.7",
        "body.flattening",
    ),
    (
        "jezero-25deg",
        "latitude_deg = 18.4",
        "latitude_deg = 95.0",
        "launch.latitude_deg",
    ),
    (
        "jezero-25deg",
        "inclination_deg = 25.0",
        "inclination_deg = 25.0\nascending_node_deg = 40.0",
        "target.ascending_node_deg",
    ),
    (
        "jezero-25deg",
        "inclination_deg = 25.0",
        "inclination_deg = 10.0",
        "target.inclination_deg",
    ),
    (
        "jezero-25deg",
        "azimuth_branch = \"northbound\"",
        "azimuth_branch = \"up\"",
        "launch.azimuth_branch",
    ),
    (
        "jezero-25deg",
        "refine_azimuth = true",
        "refine_azimuth = true\nazimuth_deg = 70.0",
        "launch.azimuth_deg",
    ),
    (
        "nesc-atmos-09",
        "time_s = 30.0",
        "time_s = 0.0",
        "end.time_s",
    ),
    (
        "nesc-atmos-09",
        "altitude_m = 0.0",
        "altitude_m = 0.0\nposition_m = [7e6, 0.0, 0.0]",
        "initial_state",
    ),
    (
        "nesc-atmos-09",
        "velocity_ned_m_s = [0.0, 304.8, -304.8]",
        "velocity_ned_m_s = [0.0, nan, 0.0]",
        "initial_state.velocity_ned_m_s[2]",
    ),
    (
        "nesc-atmos-09",
        "[initial_state]",
        "[target]\naltitude_km = 100.0\n\n[initial_state]",
        "target",
    ),
    (
        "nesc-atmos-09",
        "model = \"us76\"",
        "model = \"us62\"",
        "atmosphere.model",
    ),
];

#[test]
fn every_bad_3d_scenario_is_rejected_by_name_with_nothing_written() {
    let dir = tempfile::tempdir().unwrap();
    for (example, from, to, names) in BAD_3D_INPUTS {
        let path = format!(
            "{}/../../examples/{example}.toml",
            env!("CARGO_MANIFEST_DIR")
        );
        let text = std::fs::read_to_string(path).unwrap();
        assert!(text.contains(from), "{example}: `{from}` does not apply");
        let bad = dir.path().join("bad.toml");
        std::fs::write(&bad, text.replacen(from, to, 1)).unwrap();
        let out = dir.path().join("out");
        assert_rejected(&["run", "--scenario", bad.to_str().unwrap()], names, &out);
    }
}

#[test]
fn a_check_case_runs_through_the_binary_with_geodetic_columns() {
    // The dropped sphere of NASA's Atmos_01: at 30 s the ensemble of six simulators has it at
    // 4754.546 m and 292.698 m/s relative to the Earth (the library test checks every 5 s).
    let dir = tempfile::tempdir().unwrap();
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../examples/nesc-atmos-01.toml"
    );
    let out = dir.path().join("run");
    let v = json(&["run", "--scenario", path, "--out", out.to_str().unwrap()]);
    assert_eq!(v["outcome"], "end_condition");
    assert!((v["end_altitude_km"].as_f64().unwrap() - 4.754546).abs() < 1e-5);
    assert!((v["end_relative_speed_m_s"].as_f64().unwrap() - 292.698).abs() < 1e-3);
    assert!(v["target_altitude_km"].is_null() && v["seco_time_s"].is_null());
    let (header, rows) = read_csv(&out.join("trajectory.csv"));
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let last = rows.last().unwrap();
    assert_eq!(last[col("time_s")], "30.000000");
    let down: f64 = last[col("down_velocity_m_s")].parse().unwrap();
    assert!((down - 292.6973).abs() < 1e-3, "{down}");
    let lon: f64 = last[col("longitude_deg")].parse().unwrap();
    assert!((lon - 5.744e-5).abs() < 2e-7, "{lon}");
}
