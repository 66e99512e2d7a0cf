//! The human-readable run summary: titled sections of (label, value, unit) rows rendered by
//! one function, each section and row only where it applies to the flight (no orbit at cutoff
//! for a flight without one, no g-load without thrust, no inclination where it is undefined).
//! Numbers are fixed-point, in exponent form when huge ([`Fixed`]).

use std::fmt::Write;

use ascent::display::Fixed;
use ascent::{Flight, Mission, Outcome, Summary};

/// Width of the label column.
const LABEL_WIDTH: usize = 24;

/// One line of a section: a label, its value and the value's unit (empty for none).
struct Row {
    label: &'static str,
    value: String,
    unit: &'static str,
}

impl Row {
    /// A number to `decimals` places.
    fn number(label: &'static str, x: f64, decimals: usize, unit: &'static str) -> Row {
        Row {
            label,
            value: Fixed(x, decimals).to_string(),
            unit,
        }
    }

    /// A figure the flight may not have: "—" when it has not.
    fn optional(label: &'static str, x: Option<f64>, decimals: usize, unit: &'static str) -> Row {
        match x {
            Some(v) => Row::number(label, v, decimals, unit),
            None => Row::text(label, "—".to_string()),
        }
    }

    /// A value written out whole (several numbers, or words).
    fn text(label: &'static str, value: String) -> Row {
        Row {
            label,
            value,
            unit: "",
        }
    }
}

/// A titled block of rows.
struct Section {
    title: &'static str,
    rows: Vec<Row>,
}

/// Renders the sections, each followed by a blank line.
fn render(out: &mut String, sections: &[Section]) {
    for section in sections {
        let _ = writeln!(out, "{}", section.title);
        for row in &section.rows {
            // A row without a label (a line of the timeline) starts at the indent.
            let _ = if row.label.is_empty() {
                write!(out, "  {}", row.value)
            } else {
                write!(out, "  {:<LABEL_WIDTH$}{}", row.label, row.value)
            };
            if !row.unit.is_empty() {
                let _ = write!(out, " {}", row.unit);
            }
            let _ = writeln!(out);
        }
        let _ = writeln!(out);
    }
}

/// "q Pa at h km, t s" of a located maximum of dynamic pressure.
fn peak_q(q: Option<f64>, h: Option<f64>, t: Option<f64>) -> Option<String> {
    match (q, h, t) {
        (Some(q), Some(h), Some(t)) => Some(format!(
            "{} Pa at {} km, {} s",
            Fixed(q, 2),
            Fixed(h, 3),
            Fixed(t, 3)
        )),
        _ => None,
    }
}

/// The orbit at the end of powered flight, when there is one (a cutoff or a burnout).
fn orbit_section(s: &Summary) -> Option<Section> {
    s.seco_time_s?;
    let mut rows = vec![
        Row::text("eccentricity", format!("{:.6e}", s.eccentricity)),
        Row::number("periapsis altitude", s.periapsis_altitude_km, 3, "km"),
        Row::optional("apoapsis altitude", s.apoapsis_altitude_km, 3, "km"),
        Row::optional("burnout mass", s.seco_mass_kg, 3, "kg"),
        Row::optional("cutoff time", s.seco_time_s, 3, "s"),
        Row::number("delta-v used", s.delta_v_m_s, 3, "m/s"),
        Row::optional("cutoff altitude", s.seco_altitude_km, 3, "km"),
        Row::optional("speed at cutoff", s.seco_speed_m_s, 3, "m/s"),
        Row::optional(
            "required speed",
            Some(s.required_speed_m_s).filter(|v| v.is_finite()),
            3,
            "m/s",
        ),
    ];
    // Undefined for a cutoff with no horizontal velocity (a vertical flight).
    if s.inclination_deg.is_finite() {
        rows.push(Row::number("inclination", s.inclination_deg, 4, "deg"));
    }
    Some(Section {
        title: "Orbit at cutoff",
        rows,
    })
}

/// The powered ascent: launch, guidance events, MECO and the peaks.
fn ascent_section(s: &Summary) -> Section {
    let mut rows = vec![launch_site_row(s)];
    if let Some(a) = s.analytic_azimuth_deg {
        rows.push(Row::text(
            "azimuth refined from",
            format!("{} deg (spherical trigonometry with rotation)", Fixed(a, 4)),
        ));
    }
    if let Some(p) = s.pitch_deg {
        rows.extend([
            Row::number("pitch-over angle", p, 4, "deg from vertical"),
            Row::optional("pitch-over starts", s.pitchover_time_s, 3, "s"),
            Row::optional("gravity turn starts", s.gravity_turn_time_s, 3, "s"),
        ]);
    }
    rows.extend([
        Row::optional("MECO time", s.meco_time_s, 3, "s"),
        Row::optional("MECO altitude", s.meco_altitude_km, 3, "km"),
        Row::optional("MECO speed", s.meco_speed_m_s, 3, "m/s"),
        Row::text(
            "max g-load",
            format!("{} at {} s", Fixed(s.max_g, 4), Fixed(s.max_g_time_s, 3)),
        ),
        Row::text(
            "max dynamic pressure",
            peak_q(s.max_q_pa, s.max_q_altitude_km, s.max_q_time_s)
                .unwrap_or_else(|| "— (no atmosphere)".to_string()),
        ),
    ]);
    if let (Some(d), Some(h), Some(t)) = (s.max_drag_n, s.max_drag_altitude_km, s.max_drag_time_s) {
        rows.push(Row::text(
            "max drag",
            format!("{} N at {} km, {} s", Fixed(d, 1), Fixed(h, 3), Fixed(t, 3)),
        ));
    }
    if let Some(r) = s.max_drag_to_thrust {
        rows.push(Row::number("max drag / thrust", r, 5, ""));
    }
    if let (Some(m), Some(h)) = (s.max_mach, s.max_mach_altitude_km) {
        rows.push(Row::text(
            "max Mach",
            format!("{} at {} km", Fixed(m, 3), Fixed(h, 3)),
        ));
    }
    if s.max_drag_n.is_some() {
        rows.push(Row::number("drag loss", s.drag_loss_m_s, 3, "m/s"));
    }
    // After a failed ascent the fall may reach a far higher Q: a figure of its own.
    if s.outcome != Outcome::Orbit
        && let Some(q) = peak_q(
            s.unpowered_max_q_pa,
            s.unpowered_max_q_altitude_km,
            s.unpowered_max_q_time_s,
        )
    {
        rows.push(Row::text("max Q after the ascent", q));
    }
    Section {
        title: "Ascent",
        rows,
    }
}

/// A vehicle that never left the pad: where it stood (the message gives thrust and weight).
fn pad_section(s: &Summary) -> Section {
    Section {
        title: "On the pad",
        rows: vec![launch_site_row(s)],
    }
}

/// The launch site and the azimuth flown.
fn launch_site_row(s: &Summary) -> Row {
    Row::text(
        "launch site",
        format!(
            "{} deg, {} deg, azimuth {} deg",
            Fixed(s.launch_latitude_deg, 4),
            Fixed(s.launch_longitude_deg, 4),
            Fixed(s.launch_azimuth_deg, 4)
        ),
    )
}

/// The flight of a vehicle without stages: where it started and ended, its max Q.
fn unpowered_section(s: &Summary) -> Section {
    Section {
        title: "Unpowered flight",
        rows: vec![
            Row::text(
                "start",
                format!(
                    "{} deg, {} deg",
                    Fixed(s.launch_latitude_deg, 4),
                    Fixed(s.launch_longitude_deg, 4)
                ),
            ),
            Row::number("end time", s.end_time_s, 3, "s"),
            Row::number("end altitude", s.end_altitude_km, 3, "km"),
            Row::text(
                "end position",
                format!(
                    "{} deg, {} deg",
                    Fixed(s.end_latitude_deg, 4),
                    Fixed(s.end_longitude_deg, 4)
                ),
            ),
            Row::number(
                "end speed",
                s.end_relative_speed_m_s,
                3,
                "m/s relative to the planet",
            ),
            Row::text(
                "max dynamic pressure",
                peak_q(
                    s.unpowered_max_q_pa,
                    s.unpowered_max_q_altitude_km,
                    s.unpowered_max_q_time_s,
                )
                .unwrap_or_else(|| "— (no atmosphere)".to_string()),
            ),
        ],
    }
}

/// The timeline, one event a line.
fn events_section(flight: &Flight) -> Section {
    let rows = flight
        .events
        .iter()
        .map(|e| {
            let s = &e.sample;
            Row::text(
                "",
                format!(
                    "{:>9} s  {:<28} {:>9} km {:>9} m/s {:>11} kg",
                    Fixed(s.time_s, 3),
                    e.label,
                    Fixed(s.altitude_m / 1e3, 3),
                    Fixed(s.inertial_speed_m_s, 3),
                    Fixed(s.state.m, 3)
                ),
            )
        })
        .collect();
    Section {
        title: "Events",
        rows,
    }
}

/// The summary as the terminal shows it: the outcome, the orbit at cutoff and the ascent (or,
/// for a vehicle without stages, its unpowered flight), the events, the integrator's work.
pub fn summary(mission: &Mission, flight: &Flight, s: &Summary) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "ascent: {} ({})", mission.name, s.outcome.name());
    let _ = writeln!(out, "{}", s.message);
    let _ = writeln!(out);
    let mut sections: Vec<Section> = orbit_section(s).into_iter().collect();
    sections.push(if mission.vehicle.stages.is_empty() {
        unpowered_section(s)
    } else if s.outcome == Outcome::NoLiftoff {
        pad_section(s)
    } else {
        ascent_section(s)
    });
    sections.push(events_section(flight));
    render(&mut out, &sections);
    let _ = writeln!(
        out,
        "Integrator: {} right-hand-side evaluations, {} steps accepted, {} rejected",
        s.rhs_evaluations, s.accepted_steps, s.rejected_steps
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use ascent::FlyOptions;
    use ascent::Scenario;
    use ascent::scenario::SEED_SCENARIO_TOML;

    fn text_of(scenario: &Scenario) -> String {
        let mission = scenario.to_mission().unwrap();
        let flight = mission.fly(&mission.full_run()).unwrap();
        summary(&mission, &flight, &flight.summary(&mission))
    }

    /// The longest run of digits in a text.
    fn longest_digit_run(text: &str) -> usize {
        text.split(|c: char| !c.is_ascii_digit())
            .map(str::len)
            .max()
            .unwrap_or(0)
    }

    #[test]
    fn the_seed_summary_keeps_its_lines() {
        let text = text_of(&Scenario::seed());
        for line in [
            "Orbit at cutoff\n  eccentricity            8.629557e-4\n",
            "  periapsis altitude      196.897 km\n",
            "  inclination             0.0000 deg\n",
            "  pitch-over angle        4.3500 deg from vertical\n",
            "  max g-load              1.3003 at 332.700 s\n",
            "  max dynamic pressure    294.34 Pa at 16.843 km, 105.446 s\n",
            "      0.000 s  lift-off                         0.000 km   240.954 m/s   99958.000 kg\n",
        ] {
            assert!(text.contains(line), "{line:?} missing from\n{text}");
        }
        assert!(!text.contains("max Q after the ascent"));
    }

    #[test]
    fn a_vehicle_that_cannot_lift_off_prints_no_ascent() {
        // Stage 1 at 1 kN a engine: thrust-to-weight 0.016 on the pad.
        let toml = SEED_SCENARIO_TOML.replacen("thrust_n = 110100.0", "thrust_n = 1000.0", 1);
        let text = text_of(&Scenario::from_toml(&toml).unwrap());
        assert!(text.contains("ascent: seed (no_liftoff)"), "{text}");
        assert!(text.contains("ignition on the pad (no lift-off)"), "{text}");
        for absent in [
            "Orbit at cutoff",
            "MECO",
            "g-load",
            "dynamic pressure",
            "  lift-off",
        ] {
            assert!(!text.contains(absent), "{absent:?} in\n{text}");
        }
    }

    #[test]
    fn an_unpowered_run_prints_what_applies_to_it() {
        // NASA Atmos_09: a sphere fired at 45°, no stages.
        let scenario =
            Scenario::from_toml(include_str!("../../../examples/nesc-atmos-09.toml")).unwrap();
        let text = text_of(&scenario);
        for absent in [
            "Orbit at cutoff",
            "periapsis",
            "g-load",
            "NaN",
            "MECO",
            "inclination",
        ] {
            assert!(!text.contains(absent), "{absent:?} in\n{text}");
        }
        assert!(text.contains("Unpowered flight\n"), "{text}");
        assert!(
            text.contains("  end time                30.000 s\n"),
            "{text}"
        );
        // Its max Q, at the muzzle: ½ ρ₀ |v|² with the US 1976 sea-level density.
        let q0 = 0.5 * 1.225 * 431.052_293_690_768_4_f64.powi(2);
        let line = text
            .lines()
            .find(|l| l.starts_with("  max dynamic pressure"))
            .unwrap();
        let q: f64 = line.split_whitespace().nth(3).unwrap().parse().unwrap();
        assert!((q - q0).abs() < 0.01 * q0, "{line} vs {q0}");
    }

    #[test]
    fn a_failed_ascent_names_the_peak_of_its_fall() {
        let mut scenario = Scenario::seed();
        scenario.set_pitch_deg(3.5).unwrap();
        let text = text_of(&scenario);
        assert!(
            text.contains("  max dynamic pressure    271.16 Pa"),
            "{text}"
        );
        assert!(text.contains("  max Q after the ascent  82"), "{text}");
    }

    #[test]
    fn an_undefined_inclination_is_left_out() {
        // A cutoff without horizontal velocity (a vertical flight) has no orbital plane.
        let mission = Scenario::seed().to_mission().unwrap();
        let flight = mission.fly(&FlyOptions::SUMMARY_ONLY).unwrap();
        let mut s = flight.summary(&mission);
        s.inclination_deg = f64::NAN;
        let text = summary(&mission, &flight, &s);
        assert!(text.contains("Orbit at cutoff"), "{text}");
        assert!(
            !text.contains("inclination") && !text.contains("NaN"),
            "{text}"
        );
    }

    #[test]
    fn huge_numbers_are_written_with_an_exponent() {
        let mission = Scenario::seed().to_mission().unwrap();
        let mut flight = mission.fly(&FlyOptions::SUMMARY_ONLY).unwrap();
        let mut s = flight.summary(&mission);
        s.launch_longitude_deg = 1e308;
        flight.events[0].sample.state.m = -1e300;
        let text = summary(&mission, &flight, &s);
        assert!(text.contains("1.000000e308 deg"), "{text}");
        assert!(text.contains("-1.000000e300 kg"), "{text}");
        assert!(longest_digit_run(&text) < 12, "{text}");
    }
}
