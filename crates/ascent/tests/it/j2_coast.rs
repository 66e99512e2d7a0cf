//! A coast around the oblate Mars: J2 turns the orbit's node at the analytic secular rate.
//!
//! First-order secular theory (Vallado, *Fundamentals of Astrodynamics and Applications*, 4th
//! ed., eq. 9-41): dΩ/dt = −(3/2) n J2 (R/p)² cos i, with n = √(μ/a³) and p = a (1 − e²) the
//! mean elements. The flight's osculating node, sampled every 20 s over 10 orbits, is fitted by
//! a straight line (the short-period terms, twice per orbit, average out over whole orbits); its
//! slope must match the formula within 1 %. It is 0.58 % off, and an independent SciPy DOP853
//! integration of the same orbit (`validation/j2_node_rate.py`) finds the same slope to 1e-6:
//! the 0.58 % is the first-order theory with averaged osculating elements, not the integration.

use ascent::Scenario;
use ascent::orbit::Orbit;

#[test]
fn j2_regresses_the_node_at_the_analytic_rate() {
    let body = ascent::body::Body::mars();
    let (altitude, inclination) = (200e3_f64, 25f64.to_radians());
    let r0 = body.equatorial_radius_m + altitude;
    let v0 = (body.gm_m3_s2 / r0).sqrt();
    let period = 2.0 * std::f64::consts::PI * (r0.powi(3) / body.gm_m3_s2).sqrt();
    // Circular, starting at the ascending node on the PCI x axis.
    let text = format!(
        r#"
        name = "j2 coast"
        [body]
        preset = "mars"
        gravity = "j2"
        [atmosphere]
        model = "vacuum"
        [initial_state]
        position_m = [{r0}, 0.0, 0.0]
        velocity_m_s = [0.0, {vy}, {vz}]
        [vehicle]
        payload_mass_kg = 1000.0
        [integrator]
        rtol = 1e-11
        atol = 1e-9
        [output]
        step_s = 20.0
        [end]
        time_s = {t_end}
        "#,
        vy = v0 * inclination.cos(),
        vz = v0 * inclination.sin(),
        t_end = 10.0 * period,
    );
    let mission = Scenario::from_toml(&text).unwrap().to_mission().unwrap();
    let flight = mission.fly(&mission.full_run()).unwrap();
    let mu = body.gm_m3_s2;
    let orbits: Vec<(f64, Orbit)> = flight
        .samples
        .iter()
        .map(|s| (s.time_s, Orbit::from_state(mu, &s.state.r, &s.state.v)))
        .collect();
    assert!(orbits.last().unwrap().0 >= 10.0 * period - 1e-6);
    // Unwrapped node against time, and its least-squares slope.
    let mut nodes = Vec::with_capacity(orbits.len());
    let mut previous = 0.0;
    for (t, o) in &orbits {
        let mut node = o.ascending_node_rad.unwrap();
        while node - previous > std::f64::consts::PI {
            node -= std::f64::consts::TAU;
        }
        while node - previous < -std::f64::consts::PI {
            node += std::f64::consts::TAU;
        }
        previous = node;
        nodes.push((*t, node));
    }
    let n = nodes.len() as f64;
    let (mt, mn) = (
        nodes.iter().map(|x| x.0).sum::<f64>() / n,
        nodes.iter().map(|x| x.1).sum::<f64>() / n,
    );
    let slope = nodes.iter().map(|(t, w)| (t - mt) * (w - mn)).sum::<f64>()
        / nodes.iter().map(|(t, _)| (t - mt).powi(2)).sum::<f64>();
    // Mean elements as the averages of the osculating ones over the run.
    let mean = |f: fn(&Orbit) -> f64| orbits.iter().map(|(_, o)| f(o)).sum::<f64>() / n;
    let (a, e, i) = (
        mean(|o| o.semi_major_axis_m),
        mean(|o| o.eccentricity),
        mean(|o| o.inclination_rad),
    );
    let p = a * (1.0 - e * e);
    let rate =
        -1.5 * (mu / a.powi(3)).sqrt() * body.j2 * (body.equatorial_radius_m / p).powi(2) * i.cos();
    let relative = slope / rate - 1.0;
    assert!(
        relative.abs() < 0.01,
        "node rate {:.6e} rad/s vs analytic {rate:.6e} ({:+.3} %)",
        slope,
        100.0 * relative
    );
    // The independent integration's slope.
    let scipy = -2.293576403672899e-06;
    assert!(
        (slope / scipy - 1.0).abs() < 1e-6,
        "{slope:e} vs SciPy {scipy:e}"
    );
    // About −0.86° per orbit: 10 orbits move the node by more than 8°.
    assert!((slope * 10.0 * period).to_degrees() < -8.0);
}
