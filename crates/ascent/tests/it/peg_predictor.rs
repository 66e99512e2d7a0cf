//! The PEG predictor's speed-ups keep the flown ascents: the orbit to 1 m and the Δv to
//! 0.01 m/s against the figures of the earlier predictor (fixed 40 s DOP853 steps), pinned here
//! as the code of commit 3838a65 computed them, and against the figures of commit b7e1fea,
//! which solved every guidance cycle (before cycles on the solution's path kept it; `peg::path`)
//! (both flown with the `fly_profile` example). Each figure of the ascent is a different
//! function of the steering flown, so a predictor that steered differently would move them.

use crate::common::*;

/// (scenario, SECO time s, Δv m/s, semi-major axis m, periapsis altitude m, apoapsis altitude m)
/// with the 40 s predictor.
const PINNED: [(&str, &str, f64, f64, f64, f64, f64); 3] = [
    (
        "seed-peg",
        include_str!("../../../../examples/seed-peg.toml"),
        530.092757786619,
        4142.945954560614,
        3_596_189.992_605_655_3,
        199_999.985_276_753_53,
        199_999.999_934_552_25,
    ),
    (
        "seed-peg-coast",
        include_str!("../../../../examples/seed-peg-coast.toml"),
        832.2111467010238,
        3838.2360109334763,
        3_596_190.000_108_233_6,
        199_999.999_725_631_43,
        200_000.000_490_838_2,
    ),
    (
        "atlas-v-core-peg",
        include_str!("../../../../examples/atlas-v-core-peg.toml"),
        915.2253633980644,
        9970.834987463815,
        6_570_999.996_341_989,
        199_999.992_688_592_53,
        199_999.999_995_385_3,
    ),
];

/// The same with every cycle solved (commit b7e1fea), and the rendezvous ascent to the ERV's
/// plane, whose target plane moves with the predicted cutoff time.
const EVERY_CYCLE: [(&str, &str, f64, f64, f64, f64, f64); 4] = [
    (
        "seed-peg",
        include_str!("../../../../examples/seed-peg.toml"),
        530.0927583578047,
        4142.945958319604,
        3_596_190.001_062_461,
        199_999.999_837_513_54,
        200_000.002_287_406_5,
    ),
    (
        "seed-peg-coast",
        include_str!("../../../../examples/seed-peg-coast.toml"),
        832.2111466821997,
        3838.2360108175935,
        3_596_189.999_882_557_5,
        199_999.999_537_737_58,
        200_000.000_227_374_95,
    ),
    (
        "atlas-v-core-peg",
        include_str!("../../../../examples/atlas-v-core-peg.toml"),
        915.2253554248824,
        9970.834915059833,
        6_570_999.996_148_008,
        199_999.992_447_231_9,
        199_999.999_848_786_73,
    ),
    (
        "erv-rendezvous",
        include_str!("../../../../examples/erv-rendezvous.toml"),
        534.5597777534348,
        4172.438619124177,
        3_596_190.000_050_755,
        199_999.998_235_704_37,
        200_000.001_865_803_74,
    ),
];

#[test]
fn peg_flies_the_same_orbit_and_delta_v_as_the_40_s_predictor() {
    check(&PINNED);
}

#[test]
fn peg_keeping_its_solution_on_the_path_flies_as_solving_every_cycle() {
    check(&EVERY_CYCLE);
}

fn check(pinned: &[(&str, &str, f64, f64, f64, f64, f64)]) {
    for &(name, toml, seco_s, dv, sma, peri, apo) in pinned {
        let s = fly(&mission(toml));
        let apoapsis_m = s.apoapsis_altitude_km.unwrap() * 1e3;
        let misses = [
            ("semi-major axis (m)", s.semi_major_axis_km * 1e3 - sma, 1.0),
            ("periapsis (m)", s.periapsis_altitude_km * 1e3 - peri, 1.0),
            ("apoapsis (m)", apoapsis_m - apo, 1.0),
            ("Δv (m/s)", s.delta_v_m_s - dv, 0.01),
            // A 0.01 m/s Δv at the cutoff's ~5 m/s² is 2 ms of burn.
            ("SECO time (s)", s.seco_time_s.unwrap() - seco_s, 0.01),
        ];
        for (what, miss, tolerance) in misses {
            assert!(
                miss.abs() < tolerance,
                "{name}: {what} moved by {miss:e} (tolerance {tolerance})"
            );
        }
    }
}
