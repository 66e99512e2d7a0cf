//! The path a converged PEG solution flies as guidance's own model sees it, and the test that
//! lets a cycle keep that solution instead of solving again.
//!
//! A converged solution is a fixed steering function of time. Flown from the state it was
//! solved at under the dynamics the predictor integrates (gravity, the current burn's thrust
//! along the steering, its mass flow), the vehicle follows one path; if at a later cycle the
//! flight is on that path, solving again from there poses the same problem and has the same
//! solution, up to the predictor's own discretisation error. [`Path`] carries the model's state
//! along the path from cycle to cycle (classical Runge–Kutta of order 4 at steps of at most
//! `REFERENCE_STEP_S`), and [`Path::check`] bounds the miss that flying the kept solution on
//! from the flight's actual state adds to its converged miss, to first order in the deviation
//! (δr, δv, δm) from the path, with t_go the time to go (module documentation of
//! [`super::solver`] for the miss):
//!
//! ```text
//! δv_e = |δv| + v_e |δm| / m         a mass deviation moves the cutoff by that Δv (v_e ln(m₀/m))
//! e_r  = |δr| + t_go δv_e            position at cutoff (a short arc: Φ ≈ [[I, t_go], [0, I]])
//! e_v  = δv_e + 3 (μ/|r|³) t_go e_r  velocity at cutoff: the gravity gradient (at most 2μ/|r|³
//!                                    radially, 3 to cover J2) on the position miss over t_go
//! ```
//!
//! The solution is kept when its own converged miss, plus (e_v, e_r), plus how far the target
//! it was solved for is from the one a cycle would solve for now (a plane that moves with the
//! cutoff time: the first solution from the pad aims at the plane of now), still meets the
//! cycle's tolerances: the kept solution is then a converged solution from the current state,
//! so the invariant "only a converged solution is flown" holds. A flight whose truth differs
//! from the model (drag, an ambient-pressure loss, a vehicle guidance does not know, a rigid
//! body's attitude lag) leaves the path by far more in one cycle and is solved every cycle
//! (from a first guess that extrapolates the last cycles' corrections: [`super::solver`]).
//! When a cycle must solve whatever the path says (a stage's first cycle, the refresh schedule,
//! UPFG's rule) is the law's decision ([`super::Peg`]).

use nalgebra::Vector3;

use super::plan::Burn;
use super::solver::{self, CutoffTarget, PegSolution};
use crate::body::Body;
use crate::state::State;

/// Largest step of the path's Runge–Kutta propagation (s). Over one second the powered
/// dynamics change on scales of minutes (τ = m/ṁ, the orbital rate), so the step's error,
/// O((h/T)⁵) of the thrust acceleration, is about 2·10⁻¹¹ m/s per cycle, 10⁵ times below
/// what the on-path bounds resolve (`tests::the_path_propagates_as_the_adaptive_integrator_does`).
const REFERENCE_STEP_S: f64 = 1.0;

/// The model's state along a kept solution, at the last cycle that was on its path.
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    /// The model's state at `time_s`.
    state: State,
    /// Mission time of `state` (s).
    time_s: f64,
    /// The burn flown, as the solution's plan had it (its thrust, exhaust velocity, limit).
    burn: Burn,
    /// The rated thrust (N) and exhaust velocity (m/s) of the stage in the vehicle guidance
    /// plans with, at the solve: a change (an engine out) is a new problem.
    rated: (f64, f64),
    /// Time to go of the solution when it was solved (s).
    solved_time_to_go_s: f64,
    /// How far the solution's cutoff may miss the target a cycle would solve for now, which
    /// is the target at the solution's own predicted cutoff time ([`CutoffTarget::miss_against`]
    /// of the target it was solved for): (velocity m/s, position m).
    target_miss: (f64, f64),
}

impl Path {
    /// The path of `solution`, solved at mission time `t` from `state` for `solved_for`,
    /// flying `burn` of a vehicle whose burning stage is rated (`thrust_n`,
    /// `exhaust_velocity_m_s`); `next_target`, the target the next cycle would solve for
    /// (the target at the solution's predicted cutoff: the same, but for a plane that moves).
    pub fn new(
        solution: &PegSolution,
        t: f64,
        state: &State,
        burn: Burn,
        rated: (f64, f64),
        solved_for: &CutoffTarget,
        next_target: &CutoffTarget,
    ) -> Path {
        Path {
            state: *state,
            time_s: t,
            burn,
            rated,
            solved_time_to_go_s: solution.time_to_go_s,
            target_miss: solved_for.miss_against(next_target),
        }
    }

    /// The time to go of the solution when it was solved (s).
    pub fn solved_time_to_go_s(&self) -> f64 {
        self.solved_time_to_go_s
    }

    /// Whether the stage guidance plans with is still rated as at the solve.
    pub fn same_stage(&self, rated: (f64, f64)) -> bool {
        self.rated == rated
    }

    /// Carries the path to the cycle at mission time `t` and tests the flight's `state`
    /// against it, flying `solution` with `time_to_go_s` left (module documentation): whether
    /// the kept solution still meets the tolerances from there. On the path, the path is moved
    /// on to `t`.
    pub fn check(
        &mut self,
        body: &Body,
        solution: &PegSolution,
        t: f64,
        state: &State,
        time_to_go_s: f64,
    ) -> bool {
        let predicted = self.propagate(body, solution, t);
        let ve = self.burn.exhaust_velocity_m_s;
        let dv_e = (state.v - predicted.v).norm() + ve * (state.m - predicted.m).abs() / state.m;
        let e_r = (state.r - predicted.r).norm() + time_to_go_s * dv_e;
        let r2 = state.r.norm_squared();
        let gradient = 3.0 * body.gm_m3_s2 / (r2 * r2.sqrt());
        let e_v = dv_e + gradient * time_to_go_s * e_r;
        let (miss_v, miss_r, miss_free) = solution.residual();
        let (miss_v, miss_r) = (miss_v + self.target_miss.0, miss_r + self.target_miss.1);
        let on = miss_v + e_v < solver::VELOCITY_TOLERANCE_M_S
            && miss_free + e_v < solver::VELOCITY_TOLERANCE_M_S
            && miss_r + e_r < solver::POSITION_TOLERANCE_M;
        if on {
            self.state = predicted;
            self.time_s = t;
        }
        on
    }

    /// The model's state at `t`, from the path's last state (RK4, `REFERENCE_STEP_S` at most).
    fn propagate(&self, body: &Body, solution: &PegSolution, t: f64) -> State {
        let span = t - self.time_s;
        let steps = (span / REFERENCE_STEP_S).ceil().max(1.0);
        let h = span / steps;
        let mut s = self.state;
        for i in 0..steps as usize {
            s = rk4_step(
                body,
                &self.burn,
                solution,
                self.time_s + i as f64 * h,
                &s,
                h,
            );
        }
        s
    }
}

/// (ṙ, v̇, ṁ) under gravity and the burn's thrust along the solution's steering at mission time
/// `t`: the predictor's dynamics (the thrust within the acceleration limit, above the floor).
fn derivative(
    body: &Body,
    burn: &Burn,
    solution: &PegSolution,
    t: f64,
    s: &State,
) -> (Vector3<f64>, Vector3<f64>, f64) {
    let f = burn
        .thrust_n
        .min(burn.max_acceleration_m_s2 * s.m)
        .max(burn.min_thrust_n);
    let a = body.gravity(&s.r) + f / s.m * solution.direction(t);
    (s.v, a, -f / burn.exhaust_velocity_m_s)
}

/// One step of the classical Runge–Kutta method of order 4 (Hairer, Nørsett & Wanner, *Solving
/// Ordinary Differential Equations I*, table II.1.1).
fn rk4_step(body: &Body, burn: &Burn, solution: &PegSolution, t: f64, s: &State, h: f64) -> State {
    let at = |k: &(Vector3<f64>, Vector3<f64>, f64), c: f64| State {
        r: s.r + c * k.0,
        v: s.v + c * k.1,
        m: s.m + c * k.2,
    };
    let k1 = derivative(body, burn, solution, t, s);
    let k2 = derivative(body, burn, solution, t + 0.5 * h, &at(&k1, 0.5 * h));
    let k3 = derivative(body, burn, solution, t + 0.5 * h, &at(&k2, 0.5 * h));
    let k4 = derivative(body, burn, solution, t + h, &at(&k3, h));
    let w = h / 6.0;
    State {
        r: s.r + w * (k1.0 + 2.0 * (k2.0 + k3.0) + k4.0),
        v: s.v + w * (k1.1 + 2.0 * (k2.1 + k3.1) + k4.1),
        m: s.m + w * (k1.2 + 2.0 * (k2.2 + k3.2) + k4.2),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::guidance::peg::plan::BurnPlan;
    use crate::guidance::peg::solver::{self, FreeRange};
    use crate::{FlyOptions, Scenario};

    #[test]
    fn the_path_propagates_as_the_adaptive_integrator_does() {
        // Stage 2 of `seed-peg` from its MECO under its first solution: the path carried
        // cycle by cycle (100 RK4 steps of 1 s) against one adaptive DOP853 integration of the
        // same dynamics at 1e-13. The on-path bounds are 1e-3 m of t_go δv over up to 500 s to
        // go, 2e-6 m/s: the path must stay far closer than that (measured: 1.7e-9 m/s and
        // 3.5e-7 m after 100 s).
        let text = include_str!("../../../../../examples/seed-peg.toml");
        let m = Scenario::from_toml(text).unwrap().to_mission().unwrap();
        let flight = m.fly(&FlyOptions::SUMMARY_ONLY).unwrap();
        let meco = flight.meco.as_ref().unwrap();
        let (t0, body) = (meco.time_s, &m.environment.body);
        let state = State {
            m: m.vehicle.ignition_mass_kg(1),
            ..meco.state
        };
        let plan = BurnPlan::from_vehicle(&m.vehicle, 1, state.m);
        let target =
            super::super::abort::insertion_target(body, &m.guidance.target, &m.launch_frame(), t0);
        let solution = solver::solve(
            body,
            &target,
            &plan,
            FreeRange::Transversality,
            t0,
            &state,
            None,
        );
        assert!(solution.converged);
        let burn = plan.burns[0];
        let mut path = Path::new(&solution, t0, &state, burn, (0.0, 0.0), &target, &target);
        for k in 1..=100 {
            path.state = path.propagate(body, &solution, t0 + k as f64);
            path.time_s = t0 + k as f64;
        }
        let rhs = |t: f64, y: &[f64; 7], dy: &mut [f64; 7]| {
            let (dr, dv, dm) = derivative(body, &burn, &solution, t, &State::from_vector(y));
            *dy = [dr.x, dr.y, dr.z, dv.x, dv.y, dv.z, dm];
        };
        let options = ode::Options {
            rtol: 1e-13,
            atol: 1e-13,
            ..ode::Options::default()
        };
        let y = ode::integrate(
            &rhs,
            t0,
            state.to_vector(),
            t0 + 100.0,
            &[],
            &options,
            &mut |_| {},
        )
        .unwrap()
        .y;
        let truth = State::from_vector(&y);
        let (dr, dv) = (
            (path.state.r - truth.r).norm(),
            (path.state.v - truth.v).norm(),
        );
        assert!(dr < 1e-6, "position {dr:e} m");
        assert!(dv < 1e-8, "velocity {dv:e} m/s");
        assert!((path.state.m - truth.m).abs() < 1e-9);
    }
}
