//! The ground track figure of an inclined ascent: its points are the flight's geodetic
//! latitudes and planet-fixed longitudes, its markers sit at the events' states, and the coast
//! reaches the latitude the orbit's inclination allows.

use ascent::{EventKind, Scenario};
use ascent_cli::figures::{COAST, LIFTOFF, SECO, run_figures};
use ascent_cli::plot::SeriesData;

#[test]
fn jezero_ground_track_reaches_the_inclination_and_marks_the_events() {
    let scenario =
        Scenario::from_toml(include_str!("../../../../examples/jezero-25deg.toml")).unwrap();
    let mission = scenario
        .to_mission()
        .unwrap()
        .with_resolved_azimuth()
        .unwrap();
    let flight = mission.fly(&mission.full_run()).unwrap();
    let figures = run_figures(&mission, &flight);
    let chart = figures
        .iter()
        .find(|f| f.name == "ground_track")
        .expect("a ground_track figure")
        .figure
        .chart();
    // Lift-off at Jezero, SECO at the cutoff state.
    let start = chart.marker_named(LIFTOFF).unwrap();
    assert!((start.x - 77.5).abs() < 1e-9 && (start.y - 18.4).abs() < 1e-9);
    let seco = flight.seco.as_ref().unwrap();
    let m = chart.marker_named(SECO).unwrap();
    assert!((m.x - seco.longitude_rad.to_degrees()).abs() < 1e-12);
    assert!((m.y - seco.latitude_rad.to_degrees()).abs() < 1e-12);
    let coast = match &chart.series_named(COAST).unwrap().data {
        SeriesData::Line { points, .. } => points.clone(),
        other => panic!("coast is not a line: {other:?}"),
    };
    // The line is broken (NaN) where the longitude wraps, never drawn across the map.
    for w in coast.windows(2) {
        if w[0].0.is_finite() && w[1].0.is_finite() {
            assert!((w[1].0 - w[0].0).abs() < 180.0, "{w:?}");
        }
    }
    assert!(coast.iter().any(|p| p.0.is_nan()), "one orbit wraps once");
    // The orbit's geocentric latitude peaks at the inclination, 25°; the geodetic latitude of a
    // point 200 km up is a little more (at most f·sin 2φ·(R/r) ≈ 0.26° on Mars).
    let top = coast
        .iter()
        .filter(|p| p.1.is_finite())
        .map(|p| p.1)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(top > 25.0 && top < 25.3, "{top}");
    // Every plotted point is a recorded sample's.
    let samples: Vec<(f64, f64)> = flight
        .samples
        .iter()
        .map(|s| (s.longitude_rad.to_degrees(), s.latitude_rad.to_degrees()))
        .collect();
    assert!(
        coast
            .iter()
            .filter(|p| p.0.is_finite())
            .all(|p| samples.contains(p))
    );
    assert!(flight.event(EventKind::Cutoff).is_some());
}

#[test]
fn an_unpowered_flight_is_plotted_whole_and_without_a_target() {
    // NASA's Atmos_09: 30 s of a ballistic sphere. Every figure's time or range window covers
    // the whole flight, and no figure draws a target orbit the vehicle does not have.
    let scenario =
        Scenario::from_toml(include_str!("../../../../examples/nesc-atmos-09.toml")).unwrap();
    let mission = scenario.to_mission().unwrap();
    let flight = mission.fly(&mission.full_run()).unwrap();
    let figures = run_figures(&mission, &flight);
    let chart = |name: &str| {
        figures
            .iter()
            .find(|f| f.name == name)
            .unwrap()
            .figure
            .chart()
    };
    let last = flight.samples.last().unwrap();
    let coast = chart("altitude_downrange")
        .series_named(COAST)
        .unwrap()
        .points();
    let far = coast.iter().map(|p| p.0).fold(0.0, f64::max);
    assert!((far - last.downrange_m / 1e3).abs() < 1e-12, "{far}");
    assert!(
        chart("trajectory_inertial")
            .series_named("target orbit")
            .is_none()
    );
    let speed = chart("speed");
    assert!(speed.series.iter().all(|s| !s.label.contains("target")));
    let inertial = speed.series_named("inertial speed").unwrap().points();
    assert_eq!(inertial.last().unwrap().0, 30.0);
}
