//! The flight loop across guidance cycles: a PEG cycle that only changes the steering (a quiet
//! cycle) ends the integrator's call, so that a step lands on it, but not the recorder's span.
//! The trajectory then has rows on the output grid and at events only, and the located maximum
//! of dynamic pressure is the flight's, found on the dense output across the cycles.

use ascent::guidance::Phase;

use crate::common::*;

const SEED_PEG: &str = include_str!("../../../../examples/seed-peg.toml");

/// `examples/seed-peg.toml` with PEG engaging at `engage_s` (its cycles at that time plus whole
/// seconds, on the 1 s output grid when `engage_s` is whole).
fn seed_peg_engaging_at(engage_s: f64) -> ascent::Mission {
    let toml = SEED_PEG.replacen(
        "engage_time_s = 0.0",
        &format!("engage_time_s = {engage_s:?}"),
        1,
    );
    assert_ne!(toml, SEED_PEG, "the example's engage_time_s line moved");
    mission(&toml)
}

#[test]
fn quiet_cycles_add_no_trajectory_rows() {
    // PEG engages when the lift-off program reaches its gravity turn (4.69 s): every cycle is
    // off the 1 s grid, and only the cycles that log something (engagement, terminal freeze,
    // cutoff) are events.
    let m = mission(SEED_PEG);
    let flight = m.fly(&m.full_run()).unwrap();
    let step_s = m.run.output_step_s;
    assert_eq!(step_s, 1.0);
    let events: Vec<f64> = flight.events.iter().map(|e| e.sample.time_s).collect();
    let guided = flight
        .samples
        .iter()
        .filter(|s| s.phase == Phase::ExplicitGuidance)
        .count();
    // About 510 s under explicit guidance, so about 510 grid rows.
    assert!((500..=520).contains(&guided), "{guided} rows under PEG");
    for s in &flight.samples {
        let on_grid = (s.time_s / step_s).round() * step_s == s.time_s;
        assert!(
            on_grid || events.contains(&s.time_s),
            "a row at {} s, neither on the grid nor an event",
            s.time_s
        );
    }
}

#[test]
fn cycles_on_the_grid_have_one_row_each() {
    // Engaged at 10 s, stage 1's cycles fall on the 1 s grid: each grid instant has exactly
    // one row (the cycle's, as the law before it flew it), none twice, none missing.
    let m = seed_peg_engaging_at(10.0);
    let flight = m.fly(&m.full_run()).unwrap();
    let meco_s = flight.meco.as_ref().unwrap().time_s;
    let times: Vec<f64> = flight
        .samples
        .iter()
        .filter(|s| s.stage == 1 && s.phase == Phase::ExplicitGuidance && s.time_s > 10.0)
        .map(|s| s.time_s)
        .collect();
    let expected: Vec<f64> = (11..).map(f64::from).take_while(|&t| t < meco_s).collect();
    assert_eq!(
        times[..times.len() - 1],
        expected[..],
        "stage 1's rows under PEG"
    );
    // The last row is MECO's, at the located burnout.
    assert_eq!(*times.last().unwrap(), meco_s);
}

#[test]
fn max_q_is_located_across_cycles() {
    // Max Q (115 s) is under PEG, among its one-second cycles. Against the dynamic pressure
    // sampled every 10 ms on the dense output: the located maximum is at least the sampled one
    // and exceeds it by no more than the parabola's drop over 5 ms (½ |q''| δ², with
    // |q''| < 1 Pa/s²: 1.3e-5 Pa), at a time within one sampling interval.
    let m = mission(SEED_PEG);
    let located = m.fly(&ascent::FlyOptions::SUMMARY_ONLY).unwrap();
    let q = located.max_q.as_ref().unwrap();
    let sampled = m
        .fly(&ascent::FlyOptions {
            record_step_s: Some(0.01),
            coast_until_s: None,
        })
        .unwrap();
    let best = sampled
        .samples
        .iter()
        .max_by(|a, b| a.dynamic_pressure_pa.total_cmp(&b.dynamic_pressure_pa))
        .unwrap();
    assert!(
        (100.0..130.0).contains(&q.time_s) && q.phase == Phase::ExplicitGuidance,
        "max Q at {} s in {:?}",
        q.time_s,
        q.phase
    );
    let excess = q.dynamic_pressure_pa - best.dynamic_pressure_pa;
    assert!(
        (0.0..1.3e-5).contains(&excess),
        "located {} Pa, sampled {} Pa",
        q.dynamic_pressure_pa,
        best.dynamic_pressure_pa
    );
    assert!((q.time_s - best.time_s).abs() <= 0.01);
}
