//! One guidance cycle of PEG: the linear-tangent steering, time-to-go and predicted cutoff that
//! reach the cutoff target from the current state.
//!
//! The steering law and the targeting are those of Powered Explicit Guidance as the Space
//! Shuttle flew it, Unified Powered Flight Guidance (UPFG: Jaggers, "An explicit solution to
//! the exoatmospheric powered flight guidance and trajectory optimization problem for rocket
//! propelled vehicles", AIAA 77-1051, 1977; McHenry, Brand, Long, Cockrell & Thibodeau, "Space
//! Shuttle ascent guidance, navigation, and control", J. Astronautical Sciences 27(1), 1979),
//! which grew out of the Apollo LM's explicit ascent guidance:
//!
//! ```text
//! v_go                  velocity to be gained by thrust; L = |v_go| fixes the burns to cutoff
//!                       and t_go stage by stage (rocket equation; see `plan`)
//! L, J, S, Q            thrust integrals of those burns, τ the time from now
//! λ = v_go / L          thrust direction at τ = J/L
//! λ̇                     rate of the thrust vector
//! i_F(τ) = unit(λ + λ̇ (τ − J/L))         the vector linear-tangent law
//! (r_p, v_p)            predicted cutoff under i_F, gravity and the planned coasts
//! (r_d, v_d)            the target at r_p: radius, speed, flight-path angle, plane
//! ```
//!
//! Six conditions fix the six unknowns (v_go, λ̇): the velocity miss v_d − v_p (3), the
//! position miss along the vertical and out of the plane (2), and the free-range condition (1)
//! that closes the free place of the cutoff along the orbit ([`FreeRange`]).
//!
//! Where this differs from the Shuttle's flight code, and why:
//!
//! - **Prediction by integration.** UPFG approximates the gravity effect over t_go by a conic
//!   of an "equivalent" coasting state. From the pad, and with a planned coast inside t_go,
//!   that approximation is poor; here the predicted burns and coasts are integrated with the
//!   project's DOP853 at fixed steps, under the body's own gravity model. UPFG's bias terms
//!   (v_bias = v_go − v_thrust, r_bias likewise) are then no longer needed.
//! - **Newton's method.** UPFG's corrector, v_go ← v_go + (v_d − v_p) once per cycle,
//!   converges slowly where gravity losses are large (a longer burn loses more to gravity, so
//!   the miss shrinks by less than the correction) and not at all from a cold start on the pad.
//!   Here the six conditions are solved to tolerance every cycle by Newton's method: a
//!   finite-difference Jacobian on a cold start, Broyden updates after, carried from cycle to
//!   cycle. A cycle on the converged solution's path solves nothing ([`super::path`]); off
//!   it, the first guess is the last root re-expressed plus the correction the last cycles
//!   needed, extrapolated (`Corrections`), so that the first prediction usually meets the
//!   tolerances and verifies the solution (1.45 predictions a solve on `seed-6dof`, whose
//!   attitude lag and drag move it off the path by 0.03–0.1 m/s every cycle).
//! - **Free range by transversality** (the default). UPFG closes the free downrange
//!   component of r_go by asking λ̇ ⊥ λ, a convenient choice. The optimality condition of a
//!   free insertion point is instead transversality (Bryson & Ho, *Applied Optimal Control*,
//!   chapter 2): moving the cutoff along the orbit by dθ moves (r_d, v_d) by
//!   (n × r_d, n × v_d) dθ, and the costates (λ_r, λ_v) = (−ṗ, p) of the primer p must be
//!   orthogonal to that move: (n × r_d)·λ̇ = (n × v_d)·p(t_go). On a flat planet this is
//!   λ̇ ⊥ downrange and the converged steering is the exact minimum-propellant solution (the
//!   linear tangent law), which the tests check. On the seed case it gains 8.5 m/s over
//!   UPFG's rule without a coast; both are available.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use super::plan::{BurnPlan, Schedule};
use crate::body::Body;
use crate::state::{self, STATE_DIM, State};

/// Largest step of the predictor's fixed-step DOP853 (s), and the fewest steps of one leg.
/// A leg takes max(4, ⌈duration / 120 s⌉) steps: a fixed count over the usual burn lengths,
/// so that the prediction error varies smoothly with the time-to-go and a warm start still
/// converges in one prediction (1.05 per cycle on `seed-peg`, as at 40 s steps; 1.9 at one
/// step a leg). Four steps also keep the flat-planet optimum's time-to-go to 1e-7 s. On
/// `seed-peg`, `seed-peg-coast` and `atlas-v-core-peg` the flown orbit moves by under 1 cm and
/// the Δv by under 10⁻⁴ m/s against 40 s steps (`tests/it/peg_predictor.rs`).
const PREDICTOR_STEP_S: f64 = 120.0;
const PREDICTOR_MIN_STEPS: f64 = 4.0;

/// Convergence of one cycle: velocity miss (m/s) and constrained position miss (m).
pub(super) const VELOCITY_TOLERANCE_M_S: f64 = 1e-5;
pub(super) const POSITION_TOLERANCE_M: f64 = 1e-3;

/// Newton steps in one cycle. Warm-started, none or one is needed; from a cold start
/// (engagement, ignition) about five.
const MAX_ITERATIONS: usize = 30;

/// Where powered flight must end.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CutoffTarget {
    /// Insertion into an orbit: radius, speed and flight-path angle at cutoff, in the plane of
    /// `plane_normal` (the angular-momentum direction); the cutoff's place in the plane is free.
    Insertion {
        radius_m: f64,
        speed_m_s: f64,
        flight_path_angle_rad: f64,
        plane_normal: Vector3<f64>,
    },
    /// A flat-planet cutoff (uniform gravity): `height_m` above `origin` along the fixed `up`
    /// axis, in the plane through `origin` spanned by `up` and `downrange`, with velocity
    /// `speed_m_s` along `downrange`; the downrange distance is free.
    Flat {
        origin: Vector3<f64>,
        up: Vector3<f64>,
        downrange: Vector3<f64>,
        height_m: f64,
        speed_m_s: f64,
    },
}

/// The cutoff conditions at a predicted cutoff position.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Conditions {
    position: Vector3<f64>,
    velocity: Vector3<f64>,
    /// The constrained directions of the cutoff position: vertical and out of plane.
    vertical: Vector3<f64>,
    normal: Vector3<f64>,
    /// How (r_d, v_d) move per metre of the free shift of the cutoff along its path.
    shift: (Vector3<f64>, Vector3<f64>),
}

impl CutoffTarget {
    /// How far a cutoff that meets this target can miss `other` at most: (velocity m/s,
    /// position m). Between insertions, a tilt |Δn̂| of the plane moves the cutoff position
    /// by at most R |Δn̂| and the velocity by V |Δn̂|, a change of radius, speed or flight-path
    /// angle by itself; between other targets, nothing if they are the same, else infinite.
    pub fn miss_against(&self, other: &CutoffTarget) -> (f64, f64) {
        match (*self, *other) {
            (
                CutoffTarget::Insertion {
                    radius_m: r1,
                    speed_m_s: v1,
                    flight_path_angle_rad: g1,
                    plane_normal: n1,
                },
                CutoffTarget::Insertion {
                    radius_m: r2,
                    speed_m_s: v2,
                    flight_path_angle_rad: g2,
                    plane_normal: n2,
                },
            ) => {
                let tilt = (n1.normalize() - n2.normalize()).norm();
                (
                    (v1 - v2).abs() + v1.max(v2) * (tilt + (g1 - g2).abs()),
                    (r1 - r2).abs() + r1.max(r2) * tilt,
                )
            }
            _ if self == other => (0.0, 0.0),
            _ => (f64::INFINITY, f64::INFINITY),
        }
    }

    fn conditions(&self, predicted: &Vector3<f64>) -> Conditions {
        match *self {
            CutoffTarget::Insertion {
                radius_m,
                speed_m_s,
                flight_path_angle_rad,
                plane_normal,
            } => {
                let n = plane_normal.normalize();
                let vertical = (predicted - predicted.dot(&n) * n).normalize();
                let horizontal = n.cross(&vertical);
                let (s, c) = flight_path_angle_rad.sin_cos();
                let velocity = speed_m_s * (c * horizontal + s * vertical);
                Conditions {
                    position: radius_m * vertical,
                    velocity,
                    vertical,
                    normal: n,
                    // A rotation dθ about n: dr = n × r_d dθ = R horizontal dθ, dv = n × v_d dθ.
                    shift: (horizontal, n.cross(&velocity) / radius_m),
                }
            }
            CutoffTarget::Flat {
                origin,
                up,
                downrange,
                height_m,
                speed_m_s,
            } => Conditions {
                position: origin + height_m * up + (predicted - origin).dot(&downrange) * downrange,
                velocity: speed_m_s * downrange,
                vertical: up,
                normal: downrange.cross(&up),
                shift: (downrange, Vector3::zeros()),
            },
        }
    }
}

/// How the free place of the cutoff along the orbit closes the steering: the sixth condition
/// on (v_go, λ̇).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FreeRange {
    /// (n × r_d)·λ̇ = (n × v_d)·p(t_go): the optimality condition of a free insertion point.
    Transversality,
    /// λ̇ · λ = 0: the Shuttle's UPFG.
    Upfg,
}

/// The steering of one cycle, valid from its epoch until the next cycle.
#[derive(Clone, Debug, PartialEq)]
pub struct PegSolution {
    /// Mission time of the state it was solved from (s).
    pub epoch_s: f64,
    /// Mass at the epoch (kg).
    pub epoch_mass_kg: f64,
    /// Thrust direction at τ = `t_lambda_s` (unit, PCI).
    pub lambda: Vector3<f64>,
    /// Rate of the thrust vector (1/s).
    pub lambda_dot: Vector3<f64>,
    /// J/L, from the epoch (s).
    pub t_lambda_s: f64,
    pub time_to_go_s: f64,
    /// Thrust Δv to cutoff, L = |v_go| (m/s).
    pub delta_v_to_go_m_s: f64,
    /// Velocity to be gained by thrust, v_go = L λ (m/s).
    pub velocity_to_go: Vector3<f64>,
    /// The state at cutoff under this steering.
    pub predicted_cutoff: State,
    /// Whether the remaining stages hold the Δv to go.
    pub feasible: bool,
    /// Whether the corrector met its tolerances.
    pub converged: bool,
    /// Predictions flown in this cycle.
    pub predictions: usize,
    /// Norm of the six conditions' miss at this solution (m/s; module documentation).
    pub miss_m_s: f64,
    /// Jacobian of the miss in the scaled unknowns, for the next cycle's Newton steps.
    jacobian: Matrix6<f64>,
    /// The miss of the six conditions at this solution, in the scaled unknowns, and the scale
    /// of λ̇ in them (m): what [`PegSolution::refinement`] removes.
    miss: Vector6<f64>,
    rate_scale_m: f64,
    /// How far the last cycles' roots were from their warm guesses, for the next cycle's
    /// first guess ([`Corrections`]).
    corrections: Corrections,
    /// The miss against each tolerance: velocity |v_d − v_p| (m/s), constrained position (m),
    /// free-range condition (m/s).
    residual: (f64, f64, f64),
}

impl PegSolution {
    /// The same steering seen from a later burn of the plan: `flown_m_s` of its Δv to go have
    /// been flown since its epoch and the burn goes on from `mass_kg`, so that the next cycle
    /// warm-starts from it as from a solution of its own stage (UPFG's state persistence
    /// across staging).
    pub fn rebased(&self, flown_m_s: f64, mass_kg: f64) -> PegSolution {
        PegSolution {
            epoch_mass_kg: mass_kg,
            delta_v_to_go_m_s: (self.delta_v_to_go_m_s - flown_m_s).max(0.0),
            // The next burn's flight leaves the path its own way.
            corrections: Corrections::default(),
            ..self.clone()
        }
    }

    /// The same steering with no corrections of earlier cycles to go on: the next solve is not
    /// the next cycle's (a kept cycle, an unconverged one, a re-targeting in between).
    pub(super) fn forget_corrections(&mut self) {
        self.corrections.forget();
    }

    /// The Newton step the Jacobian says is left from this converged steering to the exact
    /// root, (δv_go m/s, δλ̇ 1/s): within the tolerances, so never flown (the flown steering
    /// is the verified one), but the root the next cycle's warm start and correction are
    /// taken from, free of where in the tolerance this solve stopped. Zero if it did not
    /// converge.
    fn refinement(&self) -> Vector6<f64> {
        let step = self
            .jacobian
            .lu()
            .solve(&(-self.miss))
            .filter(|d| self.converged && d.iter().all(|v| v.is_finite()));
        let mut step = step.unwrap_or_else(Vector6::zeros);
        step.fixed_rows_mut::<3>(3).unscale_mut(self.rate_scale_m);
        step
    }

    /// The miss of the three convergence tests at this solution: the velocity miss (m/s), the
    /// vertical and out-of-plane position miss (m), the free-range condition (m/s).
    pub fn residual(&self) -> (f64, f64, f64) {
        self.residual
    }

    /// Thrust direction at mission time `t`: unit(λ + λ̇ (t − epoch − J/L)).
    pub fn direction(&self, t: f64) -> Vector3<f64> {
        (self.lambda + self.lambda_dot * (t - self.epoch_s - self.t_lambda_s)).normalize()
    }

    /// Angle of the thrust above the local horizontal at mission time `t` and position `r`.
    pub fn pitch_above_horizon_rad(&self, t: f64, r: &Vector3<f64>) -> f64 {
        self.direction(t)
            .dot(&r.normalize())
            .clamp(-1.0, 1.0)
            .asin()
    }
}

/// Cycles of correction history a first guess is extrapolated from.
const CORRECTION_HISTORY: usize = 5;

/// The corrections of the last solves on consecutive cycles: how far each cycle's root was
/// from its warm guess, in physical units (δv_go m/s, δλ̇ 1/s). Both the root and the last
/// root the warm guess is re-expressed from are refined to the exact root by their solve's
/// last Jacobian ([`PegSolution::refinement`], taken by the next solve and only when it
/// follows on the next cycle: a solve after a gap costs nothing more), so that where in the
/// tolerances each solve stopped does not enter the extrapolation.
///
/// On the converged solution's path the warm guess is the root ([`super::path`]). A flight
/// that leaves the path by the same unmodelled force every cycle (drag, an ambient-pressure
/// loss, a rigid body's attitude lag) needs about the same correction every cycle, changing
/// smoothly from cycle to cycle: on `seed-6dof` 0.03–0.1 m/s, changing by 10⁻⁴ m/s a cycle.
/// Extrapolated by a least-squares quadratic in the cycle's time over the last five, the next
/// correction is predicted to about 5·10⁻⁶ m/s, so the first trial of a cycle usually meets
/// the tolerances and verifies convergence in one prediction; when it does not, the Newton
/// step from there has a miss of that size to remove, which one step does.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Corrections {
    /// Whether the next solve goes on from the solve that made this history (false: no
    /// solve, or one that the next solve does not follow on the next cycle). When it does and
    /// the history holds corrections, the latest is that solve's own.
    anchored: bool,
    /// Mission times of the corrections, oldest first (s).
    epochs_s: [f64; CORRECTION_HISTORY],
    values: [Vector6<f64>; CORRECTION_HISTORY],
    len: usize,
}

impl Default for Corrections {
    fn default() -> Corrections {
        Corrections {
            anchored: false,
            epochs_s: [0.0; CORRECTION_HISTORY],
            values: [Vector6::zeros(); CORRECTION_HISTORY],
            len: 0,
        }
    }
}

impl Corrections {
    /// A history that starts at a solve, with no correction yet: its own correction is from a
    /// warm guess that was not refined, or it had none.
    fn anchored() -> Corrections {
        Corrections {
            anchored: true,
            ..Corrections::default()
        }
    }

    /// Whether the next solve follows on from the solve that made this history.
    fn is_anchored(&self) -> bool {
        self.anchored
    }

    fn forget(&mut self) {
        self.anchored = false;
        self.len = 0;
    }

    /// The history with its latest correction (the anchoring solve's own) moved by `by`.
    fn with_anchor_refined(&self, by: &Vector6<f64>) -> Corrections {
        let mut moved = *self;
        if moved.anchored && moved.len > 0 {
            moved.values[moved.len - 1] += by;
        }
        moved
    }

    /// Whether a solve at `t` goes on at the history's own spacing: only corrections of
    /// consecutive cycles, each over one cycle's deviation, are alike.
    fn spaced_for(&self, t: f64) -> bool {
        let n = self.len;
        if n == 0 || t <= self.epochs_s[n - 1] {
            return false;
        }
        if n == 1 {
            return true;
        }
        let h = self.epochs_s[n - 1] - self.epochs_s[n - 2];
        ((t - self.epochs_s[n - 1]) - h).abs() <= 1e-9 * h.max(1.0)
    }

    /// The correction predicted for a solve at `t`: the least-squares polynomial of degree
    /// min(2, n − 1) through the last n corrections, at `t`; zero without a history that `t`
    /// goes on.
    fn predict(&self, t: f64) -> Vector6<f64> {
        if !self.is_anchored() || !self.spaced_for(t) {
            return Vector6::zeros();
        }
        let n = self.len;
        let degree = (n - 1).min(2);
        let h = t - self.epochs_s[n - 1];
        // Normal equations of the fit in τ = (epoch − t)/h; the value at τ = 0 is its first
        // coefficient (the identity's rows beyond the degree keep them invertible).
        let mut normal = Matrix3::<f64>::identity();
        for i in 0..=degree {
            for j in 0..=degree {
                normal[(i, j)] = (0..n)
                    .map(|k| ((self.epochs_s[k] - t) / h).powi((i + j) as i32))
                    .sum::<f64>();
            }
        }
        let Some(inverse) = normal.try_inverse() else {
            return Vector6::zeros();
        };
        (0..n)
            .map(|k| {
                let tau = (self.epochs_s[k] - t) / h;
                let weight: f64 = (0..=degree)
                    .map(|j| inverse[(0, j)] * tau.powi(j as i32))
                    .sum();
                self.values[k] * weight
            })
            .sum()
    }

    /// The history with the correction of a solve at `t` appended (the oldest dropped) and
    /// anchored there; a fresh one if `t` does not keep its spacing.
    fn pushed(&self, t: f64, correction: Vector6<f64>) -> Corrections {
        let mut next = if self.len == 0 || self.spaced_for(t) {
            *self
        } else {
            Corrections::default()
        };
        if next.len == CORRECTION_HISTORY {
            next.epochs_s.copy_within(1.., 0);
            next.values.copy_within(1.., 0);
            next.len -= 1;
        }
        next.epochs_s[next.len] = t;
        next.values[next.len] = correction;
        next.len += 1;
        next.anchored = true;
        next
    }
}

/// Integrates the predicted flight of a schedule under a steering from `state`: gravity
/// always, full thrust along the steering in each burn (within its acceleration limit), each
/// stage starting at its own ignition mass. Fixed-step DOP853, never straddling a burn's ends
/// or the moment its acceleration limit takes over.
fn predict(
    body: &Body,
    schedule: &Schedule,
    state: &State,
    direction: impl Fn(f64) -> Vector3<f64>,
) -> State {
    let mut y = state.to_vector();
    // (thrust, exhaust velocity, acceleration limit, floor thrust) of a powered leg.
    let leg =
        |y: &mut [f64; STATE_DIM], t0: f64, duration: f64, thrust: Option<(f64, f64, f64, f64)>| {
            if duration <= 0.0 {
                return;
            }
            let rhs = |tau: f64, y: &[f64; STATE_DIM], dy: &mut [f64; STATE_DIM]| {
                let s = State::from_vector(y);
                let mut a = body.gravity(&s.r);
                let mut mdot = 0.0;
                if let Some((f, ve, a_max, f_min)) = thrust {
                    let f = f.min(a_max * s.m).max(f_min);
                    a += f / s.m * direction(tau);
                    mdot = f / ve;
                }
                *dy = [s.v.x, s.v.y, s.v.z, a.x, a.y, a.z, -mdot];
            };
            let steps = (duration / PREDICTOR_STEP_S)
                .ceil()
                .max(PREDICTOR_MIN_STEPS) as usize;
            *y = ode::integrate_fixed(&rhs, ode::Method::Dop853, t0, *y, t0 + duration, steps);
        };
    let mut t = 0.0;
    for b in &schedule.burns {
        leg(&mut y, t, b.start_s - t, None);
        state::set_mass_kg(&mut y, b.burn.initial_mass_kg);
        let thrust = (
            b.burn.thrust_n,
            b.burn.exhaust_velocity_m_s,
            b.burn.max_acceleration_m_s2,
            b.burn.min_thrust_n,
        );
        // Full thrust, held at a_max, at the floor: each leg smooth.
        let full = b.burn.throttle_time_s().min(b.duration_s);
        let held = b.burn.floor_time_s().min(b.duration_s);
        leg(&mut y, b.start_s, full, Some(thrust));
        leg(&mut y, b.start_s + full, held - full, Some(thrust));
        leg(&mut y, b.start_s + held, b.duration_s - held, Some(thrust));
        t = b.start_s + b.duration_s;
    }
    State::from_vector(&y)
}

/// One cycle's problem: the miss of the predicted cutoff as a function of the unknowns
/// x = (v_go, λ̇ · k) with k = |K| / t_go (m), which makes both halves velocities (m/s) that
/// move the miss alike.
struct Cycle<'a> {
    body: &'a Body,
    target: &'a CutoffTarget,
    plan: &'a BurnPlan,
    state: &'a State,
    free_range: FreeRange,
    /// The scale k of λ̇ in x (m).
    rate_scale_m: f64,
    predictions: usize,
}

/// The steering an x stands for, and its miss.
struct Trial {
    lambda: Vector3<f64>,
    lambda_dot: Vector3<f64>,
    t_lambda_s: f64,
    schedule: Schedule,
    predicted: State,
    /// (v_d − v_p, the vertical and out-of-plane position miss over t_go, the free-range
    /// condition): zero at the solution (m/s).
    miss: Vector6<f64>,
    /// The miss against each tolerance ([`PegSolution::residual`]).
    residual: (f64, f64, f64),
    converged: bool,
}

impl Cycle<'_> {
    fn unknowns(&self, v_go: &Vector3<f64>, lambda_dot: &Vector3<f64>) -> Vector6<f64> {
        let rate = lambda_dot * self.rate_scale_m;
        Vector6::new(v_go.x, v_go.y, v_go.z, rate.x, rate.y, rate.z)
    }

    fn trial(&mut self, x: &Vector6<f64>) -> Trial {
        self.predictions += 1;
        let v_go = Vector3::new(x[0], x[1], x[2]);
        let lambda_dot = Vector3::new(x[3], x[4], x[5]) / self.rate_scale_m;
        let schedule = self.plan.schedule(v_go.norm());
        let ints = schedule.thrust_integrals();
        let lambda = v_go.normalize();
        let t_lambda = ints.j / ints.l;
        let predicted = predict(self.body, &schedule, self.state, |tau| {
            (lambda + lambda_dot * (tau - t_lambda)).normalize()
        });
        // The primer (unnormalised thrust vector) and its rate at cutoff.
        let p_f = lambda + lambda_dot * (schedule.time_to_go_s - t_lambda);
        let c = self.target.conditions(&predicted.r);
        let dv = c.velocity - predicted.v;
        let dr = c.position - predicted.r;
        let t_go = schedule.time_to_go_s.max(1.0);
        let free_condition = match self.free_range {
            // λ_r·δr_d + λ_v·δv_d = 0 with λ_v = p, λ_r = −ṗ = −λ̇.
            FreeRange::Transversality => lambda_dot.dot(&c.shift.0) - p_f.dot(&c.shift.1),
            FreeRange::Upfg => lambda_dot.dot(&lambda),
        };
        let miss = Vector6::new(
            dv.x,
            dv.y,
            dv.z,
            dr.dot(&c.vertical) / t_go,
            dr.dot(&c.normal) / t_go,
            -free_condition * self.rate_scale_m,
        );
        let residual = (
            dv.norm(),
            dr.dot(&c.vertical).hypot(dr.dot(&c.normal)),
            miss[5].abs(),
        );
        let converged = residual.0 < VELOCITY_TOLERANCE_M_S
            && residual.1 < POSITION_TOLERANCE_M
            && residual.2 < VELOCITY_TOLERANCE_M_S;
        Trial {
            lambda,
            lambda_dot,
            t_lambda_s: t_lambda,
            schedule,
            predicted,
            miss,
            residual,
            converged,
        }
    }

    /// ∂miss/∂x by forward differences.
    fn jacobian(&mut self, x: &Vector6<f64>, miss: &Vector6<f64>) -> Matrix6<f64> {
        let mut jac = Matrix6::zeros();
        for i in 0..6 {
            let mut xi = *x;
            xi[i] += JACOBIAN_STEP_M_S;
            let column = (self.trial(&xi).miss - miss) / JACOBIAN_STEP_M_S;
            jac.set_column(i, &column);
        }
        jac
    }
}

/// Step of the finite-difference Jacobian in the scaled unknowns (m/s).
const JACOBIAN_STEP_M_S: f64 = 1e-3;

/// Halvings of a Newton step that does not reduce the miss.
const BACKTRACKS: usize = 5;

/// Fractions of the gravity term g t_go in the cold first guess, tried in turn until one
/// converges: the whole of it suits a short burn; over a long one from the pad, where the
/// centrifugal relief grows as the speed does, it overestimates the vertical Δv.
const COLD_GRAVITY_FRACTIONS: [f64; 4] = [1.0, 0.5, 0.25, 0.0];

/// The size of a miss, infinite when a trial went non-finite (a step into a burn that leaves
/// no mass), so that such a step is never taken.
fn size(miss: &Vector6<f64>) -> f64 {
    let n = miss.norm();
    if n.is_finite() { n } else { f64::INFINITY }
}

/// The first v_go and λ̇ of a cycle from the last cycle: the same steering function of time
/// (which the flight has been following), moved by `refinement` ([`PegSolution::refinement`];
/// zero: the flown steering), re-expressed about this cycle's J/L, with the Δv to go less the
/// thrust Δv flown since, v_e ln(m_then / m_now).
fn warm_guess(
    plan: &BurnPlan,
    t: f64,
    state: &State,
    p: &PegSolution,
    refinement: &Vector6<f64>,
) -> (Vector3<f64>, Vector3<f64>) {
    // From the root `refinement` (of the same J/L: a change of L by a refinement within the
    // tolerances moves J/L by far less than a step) away from the flown steering.
    let v_go = p.velocity_to_go + refinement.fixed_rows::<3>(0);
    let lambda_dot = p.lambda_dot + refinement.fixed_rows::<3>(3);
    let flown = plan.burns[0].exhaust_velocity_m_s * (p.epoch_mass_kg / state.m).ln();
    let refined_m_s = v_go.norm() - p.velocity_to_go.norm();
    let l = (p.delta_v_to_go_m_s + refined_m_s - flown).max(0.0);
    let ints = plan.schedule(l).thrust_integrals();
    let t_lambda = if ints.l > 0.0 { ints.j / ints.l } else { 0.0 };
    let primer = v_go.normalize() + lambda_dot * (t + t_lambda - p.epoch_s - p.t_lambda_s);
    let norm = primer.norm();
    (l * primer / norm, lambda_dot / norm)
}

/// The first v_go of a cycle from nothing: the velocity to the target's at the current place
/// plus a fraction of what gravity takes during the burn (f g t_go), and no rate.
fn cold_guess(
    body: &Body,
    target: &CutoffTarget,
    plan: &BurnPlan,
    state: &State,
    gravity_fraction: f64,
) -> (Vector3<f64>, Vector3<f64>) {
    let c = target.conditions(&state.r);
    let g = body.gravity(&state.r) * gravity_fraction;
    let mut v_go = c.velocity - state.v;
    for _ in 0..5 {
        let t_go = plan.schedule(v_go.norm()).time_to_go_s;
        v_go = c.velocity - state.v - g * t_go;
    }
    (v_go, Vector3::zeros())
}

/// Solves one guidance cycle at mission time `t` and `state` by Newton's method on the six
/// conditions (module documentation). `previous`, the last cycle's solution (in this stage or
/// handed over by the previous one), gives the warm start, the Jacobian and the corrections of
/// the last cycles, from which the first guess is the warm guess plus the correction predicted
/// for this cycle (`Corrections`); without it, or if the warm start does not converge, cold
/// starts are tried in turn (`COLD_GRAVITY_FRACTIONS`). The result is the first converged
/// solution, or the attempt with the smallest miss, marked unconverged; `predictions` counts
/// every attempt's.
pub fn solve(
    body: &Body,
    target: &CutoffTarget,
    plan: &BurnPlan,
    free_range: FreeRange,
    t: f64,
    state: &State,
    previous: Option<&PegSolution>,
) -> PegSolution {
    let mut predictions = 0;
    let mut best: Option<PegSolution> = None;
    // Following on from the last cycle's solve: its root and its correction refined, the
    // warm guess from the root.
    let (refinement, history) = match previous {
        Some(p) if p.corrections.is_anchored() => {
            let r = p.refinement();
            (r, Some(p.corrections.with_anchor_refined(&r)))
        }
        _ => (Vector6::zeros(), None),
    };
    let base = previous.map(|p| warm_guess(plan, t, state, p, &refinement));
    let warm = previous.zip(base).map(|(p, (v_go, lambda_dot))| {
        let c = history.map_or_else(Vector6::zeros, |h| h.predict(t));
        (
            (
                v_go + c.fixed_rows::<3>(0),
                lambda_dot + c.fixed_rows::<3>(3),
            ),
            Some((p.jacobian, t - p.epoch_s > STALE_AFTER * p.time_to_go_s)),
        )
    });
    let cold = COLD_GRAVITY_FRACTIONS
        .iter()
        .map(|&f| (cold_guess(body, target, plan, state, f), None));
    for (k, ((v_go, lambda_dot), jacobian)) in warm.into_iter().chain(cold).enumerate() {
        let mut attempt = newton(
            body, target, plan, free_range, t, state, v_go, lambda_dot, jacobian,
        );
        predictions += attempt.predictions;
        let better = best.as_ref().is_none_or(|b| attempt.miss_m_s < b.miss_m_s);
        let converged = attempt.converged;
        if converged {
            attempt.corrections = match (k, history, base) {
                // The root's distance from the refined warm guess (not from the first guess):
                // this cycle's correction.
                (0, Some(h), Some((v_go, lambda_dot))) => {
                    let correction = Vector6::from_iterator(
                        (attempt.velocity_to_go - v_go)
                            .iter()
                            .chain((attempt.lambda_dot - lambda_dot).iter())
                            .copied(),
                    );
                    h.pushed(t, correction)
                }
                _ => Corrections::anchored(),
            };
        }
        if converged || better {
            best = Some(attempt);
        }
        if converged {
            break;
        }
    }
    let mut solution = best.expect("at least one attempt");
    solution.predictions = predictions;
    solution
}

/// The part of its time to go after which a solution's Jacobian is stale: the miss's
/// sensitivities scale with the time to go, and a Newton step with a Jacobian from a solve a
/// quarter of the time to go ago overshoots (on `seed-peg`, the refresh once t_go has halved
/// after cycles that kept the solution: one prediction more, then a fresh Jacobian anyway).
const STALE_AFTER: f64 = 0.25;

/// Newton's method on the six conditions from one first guess; `jacobian`, a carried one
/// (Broyden-updated from the last cycle) and whether it is stale (`STALE_AFTER`: replaced by a
/// fresh one if a step is needed), or `None` for a fresh finite-difference one.
#[allow(clippy::too_many_arguments)]
fn newton(
    body: &Body,
    target: &CutoffTarget,
    plan: &BurnPlan,
    free_range: FreeRange,
    t: f64,
    state: &State,
    v_go: Vector3<f64>,
    lambda_dot: Vector3<f64>,
    jacobian: Option<(Matrix6<f64>, bool)>,
) -> PegSolution {
    let schedule = plan.schedule(v_go.norm());
    let ints = schedule.thrust_integrals();
    let k = (ints.q - ints.s * ints.j / ints.l).abs();
    let mut cycle = Cycle {
        body,
        target,
        plan,
        state,
        free_range,
        rate_scale_m: (k / schedule.time_to_go_s.max(1.0)).max(1.0),
        predictions: 0,
    };
    let mut x = cycle.unknowns(&v_go, &lambda_dot);
    let mut trial = cycle.trial(&x);
    let mut fresh = jacobian.is_none();
    let mut jacobian = match jacobian {
        Some((j, stale)) if !stale || trial.converged => j,
        _ => {
            fresh = true;
            cycle.jacobian(&x, &trial.miss)
        }
    };
    for _ in 0..MAX_ITERATIONS {
        if trial.converged || !size(&trial.miss).is_finite() {
            break;
        }
        let Some(mut step) = jacobian.lu().solve(&(-trial.miss)) else {
            if fresh {
                break;
            }
            jacobian = cycle.jacobian(&x, &trial.miss);
            fresh = true;
            continue;
        };
        let mut next = cycle.trial(&(x + step));
        if size(&next.miss) >= size(&trial.miss) {
            if !fresh {
                // The carried Jacobian has gone stale: take a fresh one and retry from here.
                jacobian = cycle.jacobian(&x, &trial.miss);
                fresh = true;
                continue;
            }
            // Far from the solution even a fresh Newton step may overshoot: shorten it.
            for _ in 0..BACKTRACKS {
                if size(&next.miss) < size(&trial.miss) {
                    break;
                }
                step /= 2.0;
                next = cycle.trial(&(x + step));
            }
            if !size(&next.miss).is_finite() {
                break;
            }
        }
        // Broyden's update: J s = Δmiss along the step taken.
        let dm = next.miss - trial.miss;
        jacobian += (dm - jacobian * step) * step.transpose() / step.norm_squared();
        fresh = false;
        x += step;
        trial = next;
    }
    PegSolution {
        epoch_s: t,
        epoch_mass_kg: state.m,
        lambda: trial.lambda,
        lambda_dot: trial.lambda_dot,
        t_lambda_s: trial.t_lambda_s,
        time_to_go_s: trial.schedule.time_to_go_s,
        delta_v_to_go_m_s: trial.schedule.delta_v_m_s,
        velocity_to_go: Vector3::new(x[0], x[1], x[2]),
        predicted_cutoff: trial.predicted,
        feasible: trial.schedule.feasible,
        converged: trial.converged,
        predictions: cycle.predictions,
        miss_m_s: size(&trial.miss),
        jacobian,
        miss: trial.miss,
        rate_scale_m: cycle.rate_scale_m,
        corrections: Corrections::default(),
        residual: trial.residual,
    }
}
