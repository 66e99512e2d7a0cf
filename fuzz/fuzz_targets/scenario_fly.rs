//! Parse → validate → fly on arbitrary bytes: every input must end in a typed error or a flight,
//! without a panic, within libFuzzer's time and memory limits.
#![no_main]

use libfuzzer_sys::fuzz_target;

/// Cap on the integrator's steps per segment, so that one execution is bounded whatever the
/// scenario asks for (the scenario's own cap applies when it is lower).
const MAX_STEPS: usize = 20_000;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(scenario) = ascent::Scenario::from_toml(text) else {
        return;
    };
    let Ok(mut mission) = scenario.to_mission() else {
        return;
    };
    mission.run.integrator.max_steps = mission.run.integrator.max_steps.min(MAX_STEPS);
    // Summary only: no samples, stop at cutoff.
    if let Ok(flight) = mission.fly(&ascent::FlyOptions::SUMMARY_ONLY) {
        let _ = flight.summary(&mission);
    }
});
