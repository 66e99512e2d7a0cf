//! Condensed multiple shooting of the ascent on the mission's own equations of motion.
//!
//! Each burn is a stage at full thrust; its steering angle above the local horizon (in the
//! launch plane) is piecewise linear in stage time on `control_intervals` equal intervals, with
//! a value per node. Each burn is cut into `segments_per_stage` shooting segments; an optional
//! coast before the last stage is one more segment. Every segment is integrated by fixed-step
//! DOP853 (`ode::integrate_fixed`) through [`Mission::equations_of_motion`], one integration
//! per control interval so that no step straddles a kink of the steering; with a fixed number
//! of steps the end state is a smooth function of the unknowns, which finite differences need.
//! Mass is not integrated across segments: at full thrust it is the ignition mass less the
//! mass flow times the stage time.
//!
//! **Condensed.** The segments are flown one after the other from the pad, so the trajectory
//! is continuous by construction and the segments' start states are not unknowns: their
//! sensitivities are chained through the segments' transition matrices instead
//! ([`Transcription::jacobian`]). SLSQP then sees the controls, the last burn time and the
//! coast (43 unknowns on the seed with the default grid) and the three terminal equalities,
//! where uncondensed multiple shooting gave it 85 unknowns and 45 equalities: its dense
//! least-squares subproblem, 88 % of the solve before, costs a twentieth as much, while each
//! segment is still differenced only in its own inputs.
//!
//! Unknowns, scaled: the control nodes of every stage (rad, times 1/√N for N intervals; see
//! `control_scale`), the last stage's burn time (over its full-propellant burn time) and the
//! free coast (over [`COAST_SCALE_S`]). Constraints: at the end, the target's radius, zero
//! radial velocity and the circular speed (r over the equatorial radius R, v over the circular
//! speed at R).

use ode::{Direction, Method};

use super::{AscentOptions, OptimizeError};
use crate::dynamics::PoweredFlight;
use crate::flight::Flight;
use crate::guidance::pitch_table::launch_plane_direction;
use crate::guidance::{FlightContext, Guidance, Phase, Steering, Transition};
use crate::launch::LaunchFrame;
use crate::mission::Mission;
use crate::state::{self, STATE_DIM, State};

/// Scale of the free coast's unknown (s).
const COAST_SCALE_S: f64 = 1000.0;

/// Fixed DOP853 steps of a coast segment (a fixed count keeps its end smooth in its length).
const COAST_STEPS: usize = 40;

/// Longest step of the vertical rise (s).
const RISE_STEP_S: f64 = 4.0;

/// Terminal conditions: radius, radial velocity, speed.
const TERMINAL: usize = 3;

/// Forward-difference step on the scaled unknowns and start states.
const FD_STEP: f64 = 1e-7;

/// Thrust at an angle above the local horizon that is linear in time over one control interval.
struct LinearSteering {
    t0: f64,
    t1: f64,
    u0: f64,
    u1: f64,
}

impl Guidance for LinearSteering {
    fn phase(&self) -> Phase {
        Phase::PitchTable
    }
    fn start(&mut self, _: f64, _: &State, _: &FlightContext) -> Transition {
        Transition::Continue
    }
    fn steer(&self, t: f64, state: &State, ctx: &FlightContext) -> Steering {
        let chi = self.u0 + (self.u1 - self.u0) * (t - self.t0) / (self.t1 - self.t0);
        Steering::full_thrust(launch_plane_direction(chi, state, ctx))
    }
    fn events(&self) -> Vec<Direction> {
        Vec::new()
    }
    fn event_value(&self, _: usize, _: f64, _: &State, _: &FlightContext) -> f64 {
        0.0
    }
    fn on_event(&mut self, _: usize, _: f64, _: &State, _: &FlightContext) -> Transition {
        Transition::Continue
    }
}

/// The length of an arc: fixed, or a scaled unknown.
#[derive(Clone, Copy, Debug)]
enum Length {
    Fixed(f64),
    Free { var: usize, scale_s: f64 },
}

impl Length {
    fn value_s(&self, x: &[f64]) -> f64 {
        match *self {
            Length::Fixed(s) => s,
            Length::Free { var, scale_s } => x[var] * scale_s,
        }
    }

    fn var(&self) -> Option<usize> {
        match *self {
            Length::Fixed(_) => None,
            Length::Free { var, .. } => Some(var),
        }
    }
}

/// The burn of one stage on the control grid.
#[derive(Clone, Copy, Debug)]
struct Burn {
    /// Vertical flight (steering 90°) before the grid starts (s; stage 1 only).
    rise_s: f64,
    length: Length,
    /// Index of the first control node in the unknowns.
    controls: usize,
}

#[derive(Clone, Copy, Debug)]
enum SegmentKind {
    /// Control intervals `first..last` of stage `stage`'s burn.
    Burn {
        stage: usize,
        first: usize,
        last: usize,
    },
    /// The coast after separation, before stage `stage` ignites.
    Coast { stage: usize, length: Length },
}

/// The discretised problem: unknowns, their bounds, constraints and their Jacobian.
pub(crate) struct Transcription<'a> {
    mission: &'a Mission,
    frame: LaunchFrame,
    intervals: usize,
    steps_per_interval: usize,
    burns: Vec<Burn>,
    segments: Vec<SegmentKind>,
    /// The last stage's burn time, the objective.
    last_burn_var: usize,
    coast_var: Option<usize>,
    /// A control node's unknown is its angle (rad) times this, 1/√N for N intervals a stage.
    /// Near the optimum the Lagrangian's curvature in one node's angle is the Hamiltonian's
    /// H_uu times the node's share of the burn, ∝ 1/N; so scaled, it is of one order on every
    /// grid, as SLSQP's first Hessian (the identity) assumes. On the seed the solve takes 29
    /// iterations (32 with a free coast) with 10, 20 or 40 intervals; with the angles unscaled
    /// it took 100 (110) with 20.
    control_scale: f64,
    unknowns: usize,
    length_scale_m: f64,
    speed_scale_m_s: f64,
}

impl<'a> Transcription<'a> {
    pub(crate) fn new(
        mission: &'a Mission,
        options: &AscentOptions,
    ) -> Result<Self, OptimizeError> {
        let grid = options.grid;
        if grid.control_intervals == 0
            || grid.segments_per_stage == 0
            || grid.steps_per_interval == 0
            || !grid
                .control_intervals
                .is_multiple_of(grid.segments_per_stage)
        {
            return Err(OptimizeError::Option {
                option: "grid",
                reason: format!(
                    "needs control intervals that the segments divide, got {} intervals, {} \
                     segments, {} steps",
                    grid.control_intervals, grid.segments_per_stage, grid.steps_per_interval
                ),
            });
        }
        let stages = &mission.vehicle.stages;
        let n = stages.len();
        if options.allow_coast && n < 2 {
            return Err(OptimizeError::Option {
                option: "allow_coast",
                reason: "a coast before ignition needs at least two stages".to_string(),
            });
        }
        let rise_s = options.vertical_rise_s.unwrap_or(0.0);
        if !(rise_s.is_finite() && rise_s >= 0.0 && rise_s < stages[0].burn_time_s()) {
            return Err(OptimizeError::Option {
                option: "vertical_rise_s",
                reason: format!(
                    "must be in [0, {:.3}) s (stage 1's burn), got {rise_s}",
                    stages[0].burn_time_s()
                ),
            });
        }
        let nodes = grid.control_intervals + 1;
        let mut unknowns = n * nodes;
        let last_burn_var = unknowns;
        unknowns += 1;
        let coast_var = options.allow_coast.then(|| {
            unknowns += 1;
            unknowns - 1
        });
        let burns: Vec<Burn> = (0..n)
            .map(|k| Burn {
                rise_s: if k == 0 { rise_s } else { 0.0 },
                length: if k + 1 == n {
                    Length::Free {
                        var: last_burn_var,
                        scale_s: stages[k].burn_time_s(),
                    }
                } else {
                    Length::Fixed(stages[k].burn_time_s())
                },
                controls: k * nodes,
            })
            .collect();
        let mut segments = Vec::new();
        let per_segment = grid.control_intervals / grid.segments_per_stage;
        for (k, stage) in stages.iter().enumerate() {
            let coast = match coast_var {
                Some(var) if k + 1 == n => Some(Length::Free {
                    var,
                    scale_s: COAST_SCALE_S,
                }),
                _ if k > 0 && stage.ignition_delay_s > 0.0 => {
                    Some(Length::Fixed(stage.ignition_delay_s))
                }
                _ => None,
            };
            if let Some(length) = coast {
                segments.push(SegmentKind::Coast { stage: k, length });
            }
            for i in 0..grid.segments_per_stage {
                segments.push(SegmentKind::Burn {
                    stage: k,
                    first: i * per_segment,
                    last: (i + 1) * per_segment,
                });
            }
        }
        let length_scale_m = mission.environment.body.equatorial_radius_m;
        Ok(Transcription {
            mission,
            frame: mission.launch_frame(),
            intervals: grid.control_intervals,
            steps_per_interval: grid.steps_per_interval,
            burns,
            segments,
            last_burn_var,
            coast_var,
            control_scale: (grid.control_intervals as f64).sqrt().recip(),
            unknowns,
            length_scale_m,
            speed_scale_m_s: (mission.environment.body.gm_m3_s2 / length_scale_m).sqrt(),
        })
    }

    pub(crate) fn unknowns(&self) -> usize {
        self.unknowns
    }

    /// Equality constraints: the terminal conditions.
    pub(crate) fn constraints(&self) -> usize {
        TERMINAL
    }

    /// The objective's unknown (the last stage's scaled burn time).
    pub(crate) fn objective_var(&self) -> usize {
        self.last_burn_var
    }

    /// Bounds of the unknowns (scaled).
    pub(crate) fn bounds(&self) -> Vec<(f64, f64)> {
        let mut b = vec![(-2.0, 2.0); self.unknowns];
        for burn in &self.burns {
            for j in 0..=self.intervals {
                b[burn.controls + j] = (
                    -80f64.to_radians() * self.control_scale,
                    std::f64::consts::FRAC_PI_2 * self.control_scale,
                );
            }
        }
        b[self.last_burn_var] = (0.02, 1.0);
        if let Some(var) = self.coast_var {
            // Up to half the target orbit's period.
            let period = std::f64::consts::TAU
                * (self
                    .mission
                    .guidance
                    .target
                    .radius_m(&self.mission.environment.body)
                    .powi(3)
                    / self.mission.environment.body.gm_m3_s2)
                    .sqrt();
            b[var] = (0.0, 0.5 * period / COAST_SCALE_S);
        }
        b
    }

    /// Stage time of control node `j` of stage `k` (s).
    fn node_time_s(&self, k: usize, j: usize, x: &[f64]) -> f64 {
        let burn = &self.burns[k];
        let length = burn.length.value_s(x);
        burn.rise_s + j as f64 * (length - burn.rise_s) / self.intervals as f64
    }

    /// The stage's steering table: (stage time s, angle rad), with the vertical rise as a step.
    pub(crate) fn steering(&self, k: usize, x: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let burn = &self.burns[k];
        let mut times = Vec::new();
        let mut angles = Vec::new();
        if burn.rise_s > 0.0 {
            times.extend([0.0, burn.rise_s]);
            angles.extend([std::f64::consts::FRAC_PI_2; 2]);
        }
        for j in 0..=self.intervals {
            times.push(self.node_time_s(k, j, x));
            angles.push(x[burn.controls + j] / self.control_scale);
        }
        (times, angles)
    }

    pub(crate) fn last_burn_s(&self, x: &[f64]) -> f64 {
        self.burns[self.burns.len() - 1].length.value_s(x)
    }

    /// The coast before the last stage (s): the free one, or the scenario's.
    pub(crate) fn coast_s(&self, x: &[f64]) -> f64 {
        match self.coast_var {
            Some(var) => x[var] * COAST_SCALE_S,
            None => self
                .mission
                .vehicle
                .stages
                .last()
                .map_or(0.0, |s| s.ignition_delay_s),
        }
    }

    fn context(&self, stage_index: usize) -> FlightContext<'_> {
        let m = self.mission;
        FlightContext {
            body: &m.environment.body,
            launch: &self.frame,
            target: &m.guidance.target,
            vehicle: &m.vehicle,
            stage_index,
            ignition_time_s: 0.0,
        }
    }

    /// Segment `i`'s start state (SI): the position and velocity `rv` (the pad's for the first
    /// segment, else the previous segment's end) with the mass at full thrust from `x`.
    fn start_state(&self, i: usize, rv: &[f64; STATE_DIM], x: &[f64]) -> [f64; STATE_DIM] {
        let vehicle = &self.mission.vehicle;
        let mass = match self.segments[i] {
            SegmentKind::Burn { stage, first, .. } => {
                let t = if first == 0 {
                    0.0
                } else {
                    self.node_time_s(stage, first, x)
                };
                vehicle.ignition_mass_kg(stage) - vehicle.stages[stage].mass_flow_kg_s() * t
            }
            SegmentKind::Coast { stage, .. } => vehicle.ignition_mass_kg(stage),
        };
        let mut y = *rv;
        state::set_mass_kg(&mut y, mass);
        y
    }

    /// The pad's state.
    fn pad(&self) -> [f64; STATE_DIM] {
        self.mission.initial_state(&self.frame).to_vector()
    }

    /// Integrates segment `i` from its start state `y` (SI); returns the end state.
    fn propagate(&self, i: usize, mut y: [f64; STATE_DIM], x: &[f64]) -> [f64; STATE_DIM] {
        match self.segments[i] {
            SegmentKind::Coast { length, .. } => {
                let eom = self.mission.equations_of_motion(None);
                ode::integrate_fixed(&eom, Method::Dop853, 0.0, y, length.value_s(x), COAST_STEPS)
            }
            SegmentKind::Burn { stage, first, last } => {
                let burn = &self.burns[stage];
                let ctx = self.context(stage);
                let mut piece = |t0: f64, t1: f64, u0: f64, u1: f64, steps: usize| {
                    let law = LinearSteering { t0, t1, u0, u1 };
                    let eom = self.mission.equations_of_motion(Some(PoweredFlight {
                        guidance: &law,
                        ctx,
                        ambient: &self.mission.environment.atmosphere,
                    }));
                    y = ode::integrate_fixed(&eom, Method::Dop853, t0, y, t1, steps);
                };
                if first == 0 && burn.rise_s > 0.0 {
                    let up = std::f64::consts::FRAC_PI_2;
                    let steps = (burn.rise_s / RISE_STEP_S).ceil() as usize;
                    piece(0.0, burn.rise_s, up, up, steps.max(1));
                }
                for j in first..last {
                    piece(
                        self.node_time_s(stage, j, x),
                        self.node_time_s(stage, j + 1, x),
                        x[burn.controls + j] / self.control_scale,
                        x[burn.controls + j + 1] / self.control_scale,
                        self.steps_per_interval,
                    );
                }
                y
            }
        }
    }

    /// The start state of every segment at `x` and the end state of the last (SI): the
    /// segments flown one after the other from the pad.
    fn trajectory(&self, x: &[f64]) -> Vec<[f64; STATE_DIM]> {
        let mut states = Vec::with_capacity(self.segments.len() + 1);
        let mut y = self.pad();
        for i in 0..self.segments.len() {
            let start = self.start_state(i, &y, x);
            states.push(start);
            y = self.propagate(i, start, x);
        }
        states.push(y);
        states
    }

    /// Mission time of stage `k`'s ignition at `x` (s): the burns before it and the coast.
    fn ignition_time_s(&self, k: usize, x: &[f64]) -> f64 {
        let coast_before = |stage: usize| {
            self.segments.iter().find_map(|seg| match *seg {
                SegmentKind::Coast { stage: s, length } if s == stage => Some(length.value_s(x)),
                _ => None,
            })
        };
        (0..k)
            .map(|j| self.burns[j].length.value_s(x) + coast_before(j + 1).unwrap_or(0.0))
            .sum()
    }

    /// The optimiser's own trajectory: (mission time s, state) at the start of every shooting
    /// segment and at cutoff, as the transcription has them at `x`.
    pub(crate) fn nodes(&self, x: &[f64]) -> Vec<(f64, State)> {
        let states = self.trajectory(x);
        let mut nodes: Vec<(f64, State)> = self
            .segments
            .iter()
            .zip(&states)
            .map(|(seg, y)| {
                let t = match *seg {
                    SegmentKind::Burn { stage, first, .. } => {
                        let since = if first == 0 {
                            0.0
                        } else {
                            self.node_time_s(stage, first, x)
                        };
                        self.ignition_time_s(stage, x) + since
                    }
                    SegmentKind::Coast { stage, length } => {
                        self.ignition_time_s(stage, x) - length.value_s(x)
                    }
                };
                (t, State::from_vector(y))
            })
            .collect();
        let cutoff = self.ignition_time_s(self.burns.len() - 1, x) + self.last_burn_s(x);
        let end = states.last().expect("the end state");
        nodes.push((cutoff, State::from_vector(end)));
        nodes
    }

    /// The terminal conditions at cutoff state `end`: the target's radius, zero radial
    /// velocity and the circular speed, scaled.
    fn terminal(&self, end: &[f64; STATE_DIM]) -> [f64; TERMINAL] {
        let s = State::from_vector(end);
        let (l, v) = (self.length_scale_m, self.speed_scale_m_s);
        let body = &self.mission.environment.body;
        let target = &self.mission.guidance.target;
        let r = s.r.norm();
        [
            (r - target.radius_m(body)) / l,
            s.v.dot(&s.r) / r / v,
            (s.v.norm() - target.insertion_speed_m_s(body)) / v,
        ]
    }

    /// The scale of state component `c` (position, velocity; m, m/s).
    fn state_scale(&self, c: usize) -> f64 {
        if c < 3 {
            self.length_scale_m
        } else {
            self.speed_scale_m_s
        }
    }

    /// Every equality constraint at `x` (zero when met).
    pub(crate) fn values(&self, x: &[f64]) -> Vec<f64> {
        let end = self.trajectory(x).pop().expect("the end state");
        self.terminal(&end).to_vec()
    }

    /// The unknowns segment `i`'s end state depends on besides its start state.
    fn dependencies(&self, i: usize) -> Vec<usize> {
        match self.segments[i] {
            SegmentKind::Burn { stage, first, last } => {
                let burn = &self.burns[stage];
                let mut deps: Vec<usize> = (burn.controls + first..=burn.controls + last).collect();
                deps.extend(burn.length.var());
                deps
            }
            SegmentKind::Coast { length, .. } => length.var().into_iter().collect(),
        }
    }

    /// Constraint values and their Jacobian (rows of constraints, columns of unknowns),
    /// condensed segment by segment. Each segment's end is differenced forward in its start
    /// position and velocity (the 6 × 6 transition matrix Φᵢ) and in the unknowns it depends
    /// on (Bᵢ); the sensitivity of the next start to the unknowns is then Sᵢ₊₁ = Φᵢ Sᵢ + Bᵢ
    /// (S₀ = 0: the pad is fixed), and the last segment's, taken through the terminal
    /// conditions, is the Jacobian. So each segment is integrated again only for its own
    /// inputs, as in multiple shooting, and the solver sees the controls alone.
    pub(crate) fn jacobian(&self, x: &[f64]) -> (Vec<f64>, Vec<Vec<f64>>) {
        let n = self.unknowns;
        let last = self.segments.len() - 1;
        // Sensitivity of the current start's scaled position and velocity to the unknowns.
        let mut s = vec![[0.0; 6]; n];
        let mut xp = x.to_vec();
        let mut y = self.pad();
        let mut values = Vec::new();
        let mut jac = Vec::new();
        for i in 0..=last {
            // The segment's outputs: the next start (scaled), or the terminal conditions.
            let outputs = |end: &[f64; STATE_DIM]| -> Vec<f64> {
                if i == last {
                    self.terminal(end).to_vec()
                } else {
                    (0..6).map(|c| end[c] / self.state_scale(c)).collect()
                }
            };
            let start = self.start_state(i, &y, x);
            let end = self.propagate(i, start, x);
            let base = outputs(&end);
            let mut next = vec![vec![0.0; n]; base.len()];
            // Φᵢ Sᵢ: the start's own sensitivity carried through the segment (none at the pad).
            if i > 0 {
                for c in 0..6 {
                    let mut yp = start;
                    yp[c] += FD_STEP * self.state_scale(c);
                    let out = outputs(&self.propagate(i, yp, x));
                    for (row, (o, b)) in next.iter_mut().zip(out.iter().zip(&base)) {
                        let phi = (o - b) / FD_STEP;
                        for (r, sens) in row.iter_mut().zip(&s) {
                            *r += phi * sens[c];
                        }
                    }
                }
            }
            // + Bᵢ: the segment's own unknowns.
            for d in self.dependencies(i) {
                xp[d] = x[d] + FD_STEP;
                let out = outputs(&self.propagate(i, self.start_state(i, &y, &xp), &xp));
                xp[d] = x[d];
                for (row, (o, b)) in next.iter_mut().zip(out.iter().zip(&base)) {
                    row[d] += (o - b) / FD_STEP;
                }
            }
            if i == last {
                values = base;
                jac = next;
            } else {
                for (d, sens) in s.iter_mut().enumerate() {
                    for (c, v) in sens.iter_mut().enumerate() {
                        *v = next[c][d];
                    }
                }
                y = end;
            }
        }
        (values, jac)
    }

    /// The initial guess: the steering `flight` flew, on the grid, its last burn time and
    /// `coast_guess_s` for a free coast.
    pub(crate) fn guess(&self, flight: &Flight, coast_guess_s: f64) -> Vec<f64> {
        let mut x = vec![0.0; self.unknowns];
        let n = self.burns.len();
        let last_ignition_s = flight
            .samples
            .iter()
            .find(|s| s.stage == n && s.steering_angle_rad.is_some())
            .map(|s| s.time_s);
        let last_burn_s = match (&flight.seco, last_ignition_s, flight.outcome) {
            (Some(seco), Some(ignition), crate::flight::Outcome::Orbit) => seco.time_s - ignition,
            _ => 0.95 * self.mission.vehicle.stages[n - 1].burn_time_s(),
        };
        if let Length::Free { var, scale_s } = self.burns[n - 1].length {
            x[var] = (last_burn_s / scale_s).clamp(0.05, 1.0);
        }
        if let Some(var) = self.coast_var {
            x[var] = coast_guess_s / COAST_SCALE_S;
        }
        for (k, burn) in self.burns.iter().enumerate() {
            let history: Vec<(f64, f64)> = flight
                .samples
                .iter()
                .filter(|s| s.stage == k + 1)
                .filter_map(|s| s.steering_angle_rad.map(|a| (s.time_s, a)))
                .collect();
            let ignition = history.first().map_or(0.0, |h| h.0);
            for j in 0..=self.intervals {
                let t = ignition + self.node_time_s(k, j, &x);
                x[burn.controls + j] = interpolate(&history, t).unwrap_or(0.0) * self.control_scale;
            }
        }
        x
    }
}

/// Linear interpolation in a time-ordered history, held at its ends.
fn interpolate(history: &[(f64, f64)], t: f64) -> Option<f64> {
    let (first, last) = (history.first()?, history.last()?);
    if t <= first.0 {
        return Some(first.1);
    }
    if t >= last.0 {
        return Some(last.1);
    }
    let k = history.partition_point(|h| h.0 <= t);
    let ((t0, a0), (t1, a1)) = (history[k - 1], history[k]);
    Some(if t1 > t0 {
        a0 + (a1 - a0) * (t - t0) / (t1 - t0)
    } else {
        a1
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scenario;
    use crate::mission::FlyOptions;
    use crate::optimize::Grid;

    /// The condensed Jacobian (segment transition matrices chained, forward differences)
    /// against central differences of the whole trajectory flown from the pad, column by
    /// column (relative to the column's largest entry), at the first guess of the seed with a
    /// free coast and a vertical rise: the two agree to the forward difference's own
    /// truncation error.
    #[test]
    fn the_condensed_jacobian_is_the_whole_trajectorys_derivative() {
        let mission = Scenario::seed().to_mission().unwrap();
        let options = AscentOptions {
            allow_coast: true,
            vertical_rise_s: Some(5.0),
            grid: Grid {
                control_intervals: 6,
                segments_per_stage: 3,
                steps_per_interval: 2,
            },
        };
        let tr = Transcription::new(&mission, &options).unwrap();
        let flight = mission
            .fly(&FlyOptions {
                record_step_s: Some(1.0),
                coast_until_s: None,
            })
            .unwrap();
        let x = tr.guess(&flight, 200.0);
        let (values, jac) = tr.jacobian(&x);
        assert_eq!(values, tr.values(&x));
        assert_eq!((jac.len(), jac[0].len()), (3, tr.unknowns()));
        let h = 1e-5;
        let mut worst = 0.0f64;
        for d in 0..tr.unknowns() {
            let (mut up, mut down) = (x.clone(), x.clone());
            up[d] += h;
            down[d] -= h;
            let (cu, cd) = (tr.values(&up), tr.values(&down));
            for (r, row) in jac.iter().enumerate() {
                let central = (cu[r] - cd[r]) / (2.0 * h);
                let scale = jac.iter().map(|row| row[d].abs()).fold(1e-3, f64::max);
                worst = worst.max((row[d] - central).abs() / scale);
            }
        }
        // 1.6e-7 measured (a 0.1 % error in the transition matrices shows as 6e-3).
        assert!(worst < 1e-6, "{worst}");
    }
}
