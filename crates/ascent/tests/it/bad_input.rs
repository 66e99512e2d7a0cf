//! Bad input through the library: every refusal is a typed error naming the key, never a
//! panic, and the ranges' edges sit where the reasons put them.

use ascent::optimize::{AscentOptions, Grid, OptimizeError, optimal_ascent};
use ascent::scenario::{LIMITS, MAX_OUTPUT_ROWS, SEED_SCENARIO_TOML};
use ascent::{Scenario, ScenarioError};

const NESC_09: &str = include_str!("../../../../examples/nesc-atmos-09.toml");

fn seed_with(from: &str, to: &str) -> Result<ascent::Mission, ScenarioError> {
    assert!(SEED_SCENARIO_TOML.contains(from), "`{from}` does not apply");
    Scenario::from_toml(&SEED_SCENARIO_TOML.replacen(from, to, 1))?.to_mission()
}

fn key_of(err: ScenarioError) -> String {
    match err {
        ScenarioError::Invalid { key, .. } => key,
        other => panic!("not a range error: {other}"),
    }
}

#[test]
fn an_unpowered_vehicle_has_nothing_to_optimise() {
    let mission = Scenario::from_toml(NESC_09).unwrap().to_mission().unwrap();
    assert!(mission.vehicle.stages.is_empty());
    let err = optimal_ascent(&mission, &AscentOptions::default()).unwrap_err();
    assert_eq!(err, OptimizeError::Unpowered);
    assert!(err.to_string().contains("nothing to optimise"), "{err}");
}

#[test]
fn the_optimisers_grid_is_bounded_before_anything_is_allocated() {
    let mission = Scenario::seed().to_mission().unwrap();
    for (grid, option) in [
        (
            Grid {
                control_intervals: 100_000,
                ..Grid::DEFAULT
            },
            "control_intervals",
        ),
        (
            Grid {
                segments_per_stage: usize::MAX,
                ..Grid::DEFAULT
            },
            "segments_per_stage",
        ),
        (
            Grid {
                steps_per_interval: 0,
                ..Grid::DEFAULT
            },
            "steps_per_interval",
        ),
    ] {
        let options = AscentOptions {
            grid,
            ..AscentOptions::default()
        };
        match optimal_ascent(&mission, &options) {
            Err(OptimizeError::Option { option: o, .. }) => assert_eq!(o, option),
            other => panic!("{option}: {:?}", other.map(|_| ())),
        }
    }
}

#[test]
fn the_row_limit_is_the_output_grid_over_the_longest_flight() {
    // The seed burns 332.7 + 316 s and coasts to 6500 s: at most 6500 s / step rows, so the
    // limit of 10⁶ rows falls at a step of 6.5 ms (6.51 ms: 998,464 rows).
    assert_eq!(MAX_OUTPUT_ROWS, 1e6);
    assert!(seed_with("step_s = 1.0", "step_s = 0.00651").is_ok());
    let err = seed_with("step_s = 1.0", "step_s = 0.0064").unwrap_err();
    let text = err.to_string();
    assert!(text.contains("1015625 trajectory rows"), "{text}");
    assert_eq!(key_of(err), "output.step_s");
    // An [end] time shortens the flight: 64 s at 65 µs is 984,616 rows.
    let ended = SEED_SCENARIO_TOML
        .replacen("step_s = 1.0", "step_s = 0.000065", 1)
        .replacen("[constants]", "[end]\ntime_s = 64.0\n\n[constants]", 1);
    let ended = Scenario::from_toml(&ended).unwrap().to_mission();
    assert!(ended.is_ok(), "{ended:?}");
    // A throttleable stage may burn longer: stage 2's 316 s at 10 % throttle is 3160 s,
    // which with stage 1 and no coast (coast_until_s = 0) gives 3492.7 s.
    let slow = seed_with(
        "isp_s = 465.5\n\n[stage.guidance]\nlaw = \"seed_explicit\"",
        "isp_s = 465.5\nmin_throttle = 0.1\n\n[stage.guidance]\nlaw = \"seed_explicit\"",
    );
    assert!(slow.is_ok(), "{slow:?}");
    let text = SEED_SCENARIO_TOML
        .replacen(
            "isp_s = 465.5\n\n[stage.guidance]\nlaw = \"seed_explicit\"",
            "isp_s = 465.5\nmin_throttle = 0.1\n\n[stage.guidance]\nlaw = \"seed_explicit\"",
            1,
        )
        .replacen("step_s = 1.0", "step_s = 0.0034", 1)
        .replacen("coast_until_s = 6500.0", "coast_until_s = 0.0", 1);
    let err = Scenario::from_toml(&text)
        .unwrap()
        .to_mission()
        .unwrap_err();
    assert!(err.to_string().contains("up to 3492."), "{err}");
}

#[test]
fn the_break_up_rate_bounds_a_bodys_rotation() {
    // √(μ/R³) for the seed's Mars: μ = 4.28283e13 m³/s², R = 3396.19 km.
    let breakup = (4.28283e13f64 / 3396.19e3f64.powi(3)).sqrt();
    assert!((breakup - 1.0456e-3).abs() < 1e-7, "{breakup}");
    let rate = |w: f64| {
        seed_with(
            "preset = \"mars_seed\"",
            &format!("preset = \"mars_seed\"\nrotation_rate_rad_s = {w:e}"),
        )
    };
    assert!(rate(0.999 * breakup).is_ok());
    assert!(rate(-0.999 * breakup).is_ok());
    assert_eq!(
        key_of(rate(1.001 * breakup).unwrap_err()),
        "body.rotation_rate_rad_s"
    );
    assert_eq!(
        key_of(rate(-1.001 * breakup).unwrap_err()),
        "body.rotation_rate_rad_s"
    );
    // The same as a period: 2π / ω.
    let period = |p: f64| {
        seed_with(
            "preset = \"mars_seed\"",
            &format!("preset = \"mars_seed\"\nrotation_period_s = {p:e}"),
        )
    };
    assert!(period(std::f64::consts::TAU / breakup * 1.001).is_ok());
    let err = period(std::f64::consts::TAU / breakup * 0.999).unwrap_err();
    assert_eq!(key_of(err), "body.rotation_period_s");
    assert_eq!(key_of(period(0.0).unwrap_err()), "body.rotation_period_s");
}

#[test]
fn a_value_is_refused_whether_or_not_the_flight_uses_it() {
    // The seed flies with `drag = false`.
    for bad in ["nan", "inf", "-1.0", "0.0"] {
        let err = seed_with(
            "reference_area_m2 = 20.0",
            &format!("reference_area_m2 = {bad}"),
        )
        .unwrap_err();
        assert_eq!(key_of(err), "aerodynamics.reference_area_m2", "{bad}");
    }
}

/// The shipped examples, whose keys between them write most of the table's.
const EXAMPLES: [&str; 9] = [
    SEED_SCENARIO_TOML,
    include_str!("../../../../examples/seed-peg.toml"),
    include_str!("../../../../examples/seed-g-limit.toml"),
    include_str!("../../../../examples/seed-linear-tangent.toml"),
    include_str!("../../../../examples/seed-drag.toml"),
    include_str!("../../../../examples/methalox.toml"),
    include_str!("../../../../examples/jezero-25deg.toml"),
    include_str!("../../../../examples/nesc-atmos-01.toml"),
    NESC_09,
];

#[test]
fn every_limited_key_the_examples_write_is_refused_past_either_end() {
    // Each key an example writes as `name = number` is set to just past each end of its
    // range: the error names that key.
    let mut tried = std::collections::BTreeSet::new();
    for example in EXAMPLES {
        for limit in LIMITS {
            let name = limit.key.rsplit('.').next().unwrap();
            let name = name.split(' ').next().unwrap();
            // The key's line in the key's own table (`altitude_m` is in `[launch]` and in
            // `[initial_state]`, with different ranges).
            let section = limit.key.split(['.', '[']).next().unwrap();
            let mut table = "";
            let Some(line) = example.lines().find(|l| {
                if l.starts_with('[') {
                    table = l.trim_matches(|c| c == '[' || c == ']');
                }
                table.split('.').next() == Some(section) && l.starts_with(&format!("{name} = "))
            }) else {
                continue;
            };
            let value = line.split_once('=').unwrap().1.split('#').next().unwrap();
            if value.trim().parse::<f64>().is_err() {
                continue; // an array or a string
            }
            let r = limit.range;
            for past in [
                r.low - r.low.abs().max(1.0) * 1e-6,
                r.high + r.high.abs().max(1.0) * 1e-6,
            ] {
                let edited = line.replacen(value.trim(), &format!("{past:e}"), 1);
                let text = example.replacen(line, &edited, 1);
                let Ok(scenario) = Scenario::from_toml(&text) else {
                    continue; // an integer key set to a float: a parse error, also refused
                };
                let err = scenario.to_mission().unwrap_err();
                let key = key_of(err);
                assert!(key.ends_with(name), "{}: {past:e} named `{key}`", limit.key);
            }
            tried.insert(limit.key);
        }
    }
    // Masses, thrusts, Isp, pitch, PEG's cycle and freeze, the throttle limits, the initial
    // state's place, tolerances, the output grid, the end conditions, g₀ …
    assert!(tried.len() >= 25, "{} keys: {tried:?}", tried.len());
}

#[test]
fn the_notes_list_every_range_of_the_table() {
    let notes = include_str!("../../../../docs/validation.md");
    for limit in LIMITS {
        let row = format!("| `{}` | {} |", limit.key, limit.range);
        assert!(notes.contains(&row), "docs/validation.md lacks {row}");
    }
}

#[test]
fn a_scenario_has_at_most_a_hundred_stages() {
    // The seed's stage 2 repeated: 100 stages validate (each stage's mass is that of the
    // seed's stage 2 plus everything above), 101 are refused before anything is built.
    let start = SEED_SCENARIO_TOML
        .find("[[stage]]\nname = \"stage 2\"")
        .unwrap();
    let end = SEED_SCENARIO_TOML.find("[integrator]").unwrap();
    let stage_2 = &SEED_SCENARIO_TOML[start..end];
    let with = |n: usize| {
        let text = format!(
            "{}{}{}",
            &SEED_SCENARIO_TOML[..start],
            stage_2.repeat(n - 1),
            &SEED_SCENARIO_TOML[end..]
        );
        Scenario::from_toml(&text).unwrap().to_mission()
    };
    assert_eq!(ascent::scenario::MAX_STAGES, 100);
    let err = with(101).unwrap_err();
    assert_eq!(key_of(err.clone()), "stage");
    assert!(err.to_string().contains("101 stages"), "{err}");
    // 100 stages pass the count (and are refused for their masses: stage 2's 42,982 kg as
    // `initial_mass_kg` leaves no dry mass under another copy).
    let err = with(100).unwrap_err().to_string();
    assert!(!err.contains("stages, more than"), "{err}");
}
