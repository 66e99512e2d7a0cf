//! `ascent montecarlo` end to end: the same files on one and two threads, shards merged into
//! the files of one campaign, the nominal reproduced by zero dispersions, and bad input
//! rejected with exit code 2 and nothing written.

use std::path::Path;

use crate::common::ascent;
use predicates::prelude::*;

const SEED: &str = include_str!("../../../../examples/seed.toml");

fn montecarlo(args: &[&str], out: &Path) {
    ascent()
        .arg("montecarlo")
        .args(args)
        .arg("--out")
        .arg(out)
        .assert()
        .success();
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The table of runs: header and rows.
fn table(dir: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let mut csv = csv::Reader::from_path(dir.join("runs.csv")).unwrap();
    let header = csv.headers().unwrap().iter().map(String::from).collect();
    let rows = csv
        .records()
        .map(|r| r.unwrap().iter().map(String::from).collect())
        .collect();
    (header, rows)
}

#[test]
fn one_and_two_threads_write_byte_identical_files() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("one"), tmp.path().join("two"));
    montecarlo(&["--runs", "120", "--seed", "4", "--threads", "1"], &a);
    montecarlo(&["--runs", "120", "--seed", "4", "--threads", "2"], &b);
    for file in ["runs.csv", "montecarlo.json", "scenario.toml"] {
        assert_eq!(read(&a.join(file)), read(&b.join(file)), "{file}");
    }
    let (header, rows) = table(&a);
    assert_eq!(rows.len(), 120);
    for column in [
        "run",
        "outcome",
        "reason",
        "stage1_thrust_n",
        "stage2_engine_out_s",
        "density_scale",
        "propellant_remaining_kg",
        "periapsis_altitude_km",
        "seco_mass_kg",
        "max_q_pa",
    ] {
        assert!(header.iter().any(|h| h == column), "no column {column}");
    }
    // Another seed is another population.
    let c = tmp.path().join("other");
    montecarlo(&["--runs", "120", "--seed", "5", "--threads", "2"], &c);
    assert_ne!(read(&a.join("runs.csv")), read(&c.join("runs.csv")));
}

#[test]
fn merged_shards_give_the_files_of_one_campaign() {
    let tmp = tempfile::tempdir().unwrap();
    let whole = tmp.path().join("whole");
    montecarlo(&["--runs", "100", "--seed", "8"], &whole);
    let mut shards = Vec::new();
    for k in [3, 1, 2] {
        let dir = tmp.path().join(format!("shard{k}"));
        montecarlo(
            &["--runs", "100", "--seed", "8", "--shard", &format!("{k}/3")],
            &dir,
        );
        shards.push(dir);
    }
    let (_, rows) = table(&shards[2]);
    assert_eq!(rows.len(), 33, "shard 2/3 holds runs 33..66");
    assert_eq!(rows[0][0], "33");

    let merged = tmp.path().join("merged");
    ascent()
        .args(["montecarlo", "merge"])
        .args(&shards)
        .arg("--out")
        .arg(&merged)
        .assert()
        .success()
        .stdout(predicate::str::contains("Merged 3 shard(s)."));
    for file in [
        "runs.csv",
        "montecarlo.json",
        "scenario.toml",
        "periapsis_apoapsis.svg",
        "success_rate.svg",
    ] {
        assert_eq!(read(&whole.join(file)), read(&merged.join(file)), "{file}");
    }

    // A missing shard is an error, and nothing is written.
    let partial = tmp.path().join("partial");
    ascent()
        .args(["montecarlo", "merge"])
        .args(&shards[..2])
        .arg("--out")
        .arg(&partial)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("shard 2/3 is missing"));
    assert!(!partial.exists());
    // So is a shard of another campaign.
    let other = tmp.path().join("other");
    montecarlo(&["--runs", "100", "--seed", "9", "--shard", "2/3"], &other);
    ascent()
        .args(["montecarlo", "merge"])
        .args([&shards[1], &other, &shards[0]])
        .assert()
        .code(2)
        .stderr(predicate::str::contains("seeds differ"));
}

#[test]
fn zero_dispersions_reproduce_the_nominal_run() {
    // Every dispersion zero: each row's summary columns are the numbers of `ascent run`.
    let tmp = tempfile::tempdir().unwrap();
    let scenario = tmp.path().join("zero.toml");
    std::fs::write(
        &scenario,
        format!(
            "{SEED}\n[[dispersions.stage]]\ndry_mass_kg = {{ sigma = 0.0 }}\n\
             engine_out = {{ probability = 0.0, window_s = [0.0, 100.0] }}\n\
             [dispersions.stage.engine]\nthrust_n = {{ sigma = 0.0 }}\n\
             [dispersions.stage.guidance]\npitch_deg = {{ uniform = [0.0, 0.0] }}\n\
             [[dispersions.stage]]\npropellant_mass_kg = {{ offset = 0.0 }}\n\
             [dispersions.atmosphere]\ndensity_scale = {{ sigma = 0.0 }}\n"
        ),
    )
    .unwrap();
    let out = tmp.path().join("mc");
    montecarlo(
        &[
            "--runs",
            "4",
            "--seed",
            "1",
            "--scenario",
            scenario.to_str().unwrap(),
        ],
        &out,
    );
    let run = ascent()
        .args(["run", "--json", "--scenario"])
        .arg(&scenario)
        .assert()
        .success();
    let nominal: serde_json::Value = serde_json::from_slice(&run.get_output().stdout).unwrap();
    let (header, rows) = table(&out);
    let at = |name: &str| header.iter().position(|h| h == name).unwrap();
    for row in &rows {
        assert_eq!(row[at("outcome")], "orbit");
        assert_eq!(row[at("reason")], nominal["message"].as_str().unwrap());
        for key in [
            "seco_time_s",
            "seco_mass_kg",
            "periapsis_altitude_km",
            "apoapsis_altitude_km",
            "delta_v_m_s",
            "max_g",
            "max_q_pa",
            "meco_altitude_km",
        ] {
            let got: f64 = row[at(key)].parse().unwrap();
            assert_eq!(got, nominal[key].as_f64().unwrap(), "{key}");
        }
        assert_eq!(row[at("stage1_thrust_n")], "110100");
        assert_eq!(row[at("stage1_engine_out_s")], "");
    }
    let report: serde_json::Value =
        serde_json::from_slice(&read(&out.join("montecarlo.json"))).unwrap();
    let s = &report["statistics"];
    assert_eq!(s["success"]["successes"], 4);
    assert_eq!(s["seco_mass_kg"]["std_dev"], 0.0);
    assert_eq!(s["seco_mass_kg"]["mean"], nominal["seco_mass_kg"]);
}

#[test]
fn bad_input_exits_2_and_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let bad = tmp.path().join("bad.toml");
    std::fs::write(
        &bad,
        format!("{SEED}\n[[dispersions.stage]]\n[dispersions.stage.engine]\nisp_s = {{ sigma = -1.0 }}\n"),
    )
    .unwrap();
    let plain = tmp.path().join("plain.toml");
    std::fs::write(&plain, SEED).unwrap();
    let cases: [(Vec<&str>, &str); 6] = [
        (vec!["--runs", "0", "--seed", "1"], "--runs"),
        (
            vec!["--runs", "5", "--seed", "1", "--shard", "4/3"],
            "--shard",
        ),
        (
            vec!["--runs", "2", "--seed", "1", "--shard", "1/3"],
            "--shard",
        ),
        (vec!["--runs", "5"], "--seed"),
        (
            vec![
                "--runs",
                "5",
                "--seed",
                "1",
                "--scenario",
                bad.to_str().unwrap(),
            ],
            "`dispersions.stage[1].engine.isp_s.sigma`: must be >= 0",
        ),
        (
            vec![
                "--runs",
                "5",
                "--seed",
                "1",
                "--scenario",
                plain.to_str().unwrap(),
            ],
            "the scenario disperses nothing",
        ),
    ];
    for (args, message) in cases {
        let out = tmp.path().join("out");
        ascent()
            .arg("montecarlo")
            .args(&args)
            .arg("--out")
            .arg(&out)
            .assert()
            .code(2)
            .stderr(predicate::str::contains(message));
        assert!(!out.exists(), "{args:?} wrote {}", out.display());
    }
    // The single run validates the dispersions too.
    ascent()
        .args(["run", "--scenario"])
        .arg(&bad)
        .assert()
        .code(2)
        .stderr(predicate::str::contains("isp_s.sigma"));
}
