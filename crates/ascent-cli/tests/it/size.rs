//! `ascent size`, the engine and drag examples, and atmosphere tables read from CSV files.

use std::path::Path;

use crate::common::{ascent, example, json};

fn f(v: &serde_json::Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn size_reproduces_the_seed_section_ii() {
    // The seed: M0,2 42,982 kg, Mp,2 15,248 kg, 316 s; M0,1 99,958 kg, Mp,1 48,148 kg,
    // 332.7 s; 24.12 kg/s per engine. The seed rounds v_e to 4565 m/s and M0,2 to 42,982 kg
    // between steps, which moves the unrounded chain by up to 1.5 kg (1e-4 relative).
    let v = json(&["size"]);
    let s = v["stages"].as_array().unwrap();
    let near = |got: &serde_json::Value, want: f64| (f(got) - want).abs() <= 1e-4 * want;
    assert!(near(&s[1]["initial_mass_kg"], 42_982.0), "{}", s[1]);
    assert!(near(&s[1]["propellant_mass_kg"], 15_248.0), "{}", s[1]);
    assert!((f(&s[1]["burn_time_s"]) - 316.0).abs() < 0.5);
    assert!(near(&s[0]["initial_mass_kg"], 99_958.0), "{}", s[0]);
    assert!(near(&s[0]["propellant_mass_kg"], 48_148.0), "{}", s[0]);
    assert!((f(&s[0]["burn_time_s"]) - 332.7).abs() < 0.05);
    for (stage, engines) in s.iter().zip([6, 2]) {
        assert_eq!(stage["engines"], engines);
        assert!((f(&stage["mass_flow_per_engine_kg_s"]) - 24.12).abs() < 0.005);
    }
    assert_eq!(v["liftoff_mass_kg"], s[0]["initial_mass_kg"]);
    assert!(v["flight"].is_null());
}

#[test]
fn size_fly_targets_the_pitch_and_writes_a_scenario_that_flies_the_same() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sized.toml");
    let p = path.to_str().unwrap();
    let v = json(&["size", "--fly", "--write-scenario", p]);
    let flight = &v["flight"];
    assert_eq!(flight["reached_orbit"], true);
    let pitch = f(&flight["pitch_deg"]);
    assert!(pitch > 2.0 && pitch < 8.0);
    // The written scenario flies the same flight, at the targeted pitch.
    let run = json(&["run", "--scenario", p]);
    assert_eq!(run["pitch_deg"], flight["pitch_deg"]);
    assert_eq!(run["seco_mass_kg"], flight["seco_mass_kg"]);
    // The RL-10B-2 preset loses 699 Pa × 3.563 m² at the surface: the sized seed vehicle
    // leaves less propellant than the seed's vacuum-thrust engines at their best pitch
    // (32,687.7 kg), by about a hundred kilograms.
    let loss = 32_687.7 - f(&flight["seco_mass_kg"]);
    assert!(loss > 50.0 && loss < 200.0, "{loss}");
}

#[test]
fn the_optimal_split_is_lighter_than_the_seeds() {
    // With the structural ratios the seed's payload fractions imply, 2778/2222 m/s lifts off
    // lighter than 3000/2000 (a 1 m/s scan of the split agrees, see ascent::sizing's tests).
    let seed = json(&["size"]);
    let best = json(&["size", "--optimal-split"]);
    let s = best["stages"].as_array().unwrap();
    let (dv1, dv2) = (f(&s[0]["delta_v_m_s"]), f(&s[1]["delta_v_m_s"]));
    assert!((dv1 + dv2 - 5000.0).abs() < 1e-9);
    assert!((dv1 - 2778.0).abs() < 1.0, "{dv1}");
    let (m_seed, m_best) = (f(&seed["liftoff_mass_kg"]), f(&best["liftoff_mass_kg"]));
    assert!(
        m_best < m_seed && m_seed - m_best < 200.0,
        "{m_seed} {m_best}"
    );
}

#[test]
fn the_methalox_example_is_what_size_gives_and_reaches_orbit() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("methalox.toml");
    let args = [
        "size",
        "--engine",
        "methalox_25klbf",
        "--structural-ratio",
        "0.1549,0.1750",
        "--thrust-to-weight",
        "1.74,1.38",
        "--fly",
        "--name",
        "methalox",
        "--write-scenario",
        path.to_str().unwrap(),
    ];
    ascent().args(args).assert().success();
    let body = |text: &str| {
        let start = text.find("name = ").unwrap();
        text[start..].to_string()
    };
    let written = std::fs::read_to_string(&path).unwrap();
    let shipped = std::fs::read_to_string(example("methalox.toml")).unwrap();
    // The same scenario, except that the targeted pitch may differ in its last digits when the
    // arithmetic of a flight changes by an ulp: compare it to 1e-6° and the rest exactly.
    let pitch = |text: &str| -> f64 {
        let line = text
            .lines()
            .find(|l| l.starts_with("pitch_deg = "))
            .unwrap();
        line["pitch_deg = ".len()..].parse().unwrap()
    };
    assert!((pitch(&shipped) - pitch(&written)).abs() < 1e-6);
    let without_pitch = |text: &str| -> String {
        body(text)
            .lines()
            .filter(|l| !l.starts_with("pitch_deg = "))
            .collect::<Vec<_>>()
            .join("\n")
    };
    assert_eq!(without_pitch(&shipped), without_pitch(&written));
    let run = json(&["run", "--scenario", &example("methalox.toml")]);
    assert_eq!(run["reached_orbit"], true);
    assert!((f(&run["periapsis_altitude_km"]) - 200.0).abs() < 5.0);
    assert!((f(&run["apoapsis_altitude_km"]) - 200.0).abs() < 5.0);
}

#[test]
fn the_drag_example_reports_drag_and_the_seed_does_not() {
    let drag = json(&["run", "--scenario", &example("seed-drag.toml")]);
    assert_eq!(drag["reached_orbit"], true);
    for key in ["max_drag_n", "max_mach", "max_drag_to_thrust"] {
        assert!(f(&drag[key]) > 0.0, "{key}");
    }
    assert!(f(&drag["drag_loss_m_s"]) > 10.0);
    let seed = json(&["run"]);
    for key in ["max_drag_n", "max_mach", "max_drag_to_thrust"] {
        assert!(seed[key].is_null(), "{key}");
    }
    assert_eq!(seed["drag_loss_m_s"], 0.0);
}

fn assert_rejected(args: &[&str], names: &str, written: &Path) {
    let assert = ascent().args(args).assert();
    let output = assert.get_output();
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{args:?}: {stderr}");
    assert!(
        stderr.contains(names),
        "{args:?}: error does not name `{names}`: {stderr}"
    );
    assert!(output.stdout.is_empty(), "{args:?} printed to stdout");
    assert!(!written.exists(), "{args:?} wrote {}", written.display());
}

#[test]
fn bad_size_arguments_are_rejected_by_name_with_nothing_written() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out.toml");
    let o = out.to_str().unwrap();
    let cases: [(&[&str], &str); 9] = [
        (&["--delta-v-m-s", "3000,2000,1000"], "--payload-fraction"),
        (&["--structural-ratio", "1.5"], "--structural-ratio"),
        (&["--payload-fraction", "0.4,0.5,0.6"], "--payload-fraction"),
        (&["--engine", "f1"], "--engine"),
        (&["--engines", "0"], "--engines"),
        (&["--payload-kg", "nan"], "--payload-kg"),
        (&["--delta-v-m-s", "-3000,2000"], "--delta-v-m-s"),
        (&["--structural-ratio", "0.7", "--fly"], "stage 2"),
        (
            &["--fly", "--pitch-bracket-deg", "8,2"],
            "--pitch-bracket-deg",
        ),
    ];
    for (extra, names) in cases {
        let mut args = vec!["size", "--write-scenario", o];
        args.extend_from_slice(extra);
        assert_rejected(&args, names, &out);
    }
}

const PROFILE: &str = "# altitude, temperature, pressure, density\n\
    altitude_km,temperature_k,pressure_pa,density_kg_m3\n\
    0,214,610,0.0150\n10,200,250,0.0065\n40,170,20,0.0006\n100,140,0.05,0.000002\n";

#[test]
fn an_atmosphere_table_file_is_read_beside_the_scenario_and_put_inline() {
    let dir = tempfile::tempdir().unwrap();
    let seed = std::fs::read_to_string(example("seed-drag.toml")).unwrap();
    let text = seed.replace(
        "model = \"mars_glenn\"          # NASA Glenn Mars model: density for drag and dynamic pressure\nvacuum_above_km = 100.0",
        "model = \"table\"\n[atmosphere.table]\nfile = \"profile.csv\"",
    );
    assert_ne!(text, seed);
    let scenario = dir.path().join("table.toml");
    std::fs::write(&scenario, &text).unwrap();
    let s = scenario.to_str().unwrap();
    let out = dir.path().join("run");
    // Without the file: exit 2, naming the key, nothing written.
    assert_rejected(
        &["run", "--scenario", s, "--out", out.to_str().unwrap()],
        "atmosphere.table.file",
        &out,
    );
    std::fs::write(dir.path().join("profile.csv"), PROFILE).unwrap();
    let v = json(&["run", "--scenario", s, "--out", out.to_str().unwrap()]);
    assert_eq!(v["reached_orbit"], true);
    assert!(f(&v["max_drag_n"]) > 0.0);
    // The scenario as flown carries the rows, and flies the same without the file.
    let flown = std::fs::read_to_string(out.join("scenario.toml")).unwrap();
    assert!(
        flown.contains("density_kg_m3 = [") && !flown.contains("profile.csv"),
        "{flown}"
    );
    let again = dir.path().join("again");
    std::fs::create_dir(&again).unwrap();
    let inline = again.join("flown.toml");
    std::fs::write(&inline, flown).unwrap();
    let w = json(&["run", "--scenario", inline.to_str().unwrap()]);
    assert_eq!(w["seco_mass_kg"], v["seco_mass_kg"]);
    // A bad row names the file's key and the line.
    std::fs::write(
        dir.path().join("profile.csv"),
        PROFILE.replace("0.0065", "dense"),
    )
    .unwrap();
    let bad = dir.path().join("bad");
    assert_rejected(
        &["run", "--scenario", s, "--out", bad.to_str().unwrap()],
        "line 4",
        &bad,
    );
}
