//! Powered Explicit Guidance (PEG): closed-loop linear-tangent guidance across the remaining
//! stages, in the family of the Space Shuttle's UPFG and the Apollo LM's explicit ascent
//! guidance. The equations and their sources are in [`solver`]; the burns it plans over are in
//! [`plan`].
//!
//! How the law flies:
//!
//! - **From the pad** (stage 1 with a [`LiftoffProgram`]): the seed's open-loop start, a
//!   vertical rise, a pitch-over held at a fixed angle from the launch vertical, then a gravity
//!   turn, until PEG engages at `engage_time_s` (or at the end of the pitch-over, if later).
//!   The open-loop start gets the vehicle off the pad and away from the vertical, where the
//!   explicit solution is ill-conditioned; after it PEG steers all the way to cutoff.
//! - **Every guidance cycle** (a time event, every `cycle_s`), PEG solves its steering from the
//!   current state: thrust direction unit(λ + λ̇ (t − t_λ)), time-to-go and the predicted
//!   cutoff, over every burn still to fly — the rest of this stage, the planned coast before the
//!   next stage's ignition (`ignition_delay_s`), and each later stage at its own thrust, Isp and
//!   mass. Between cycles the steering is that fixed function of time, so the dynamics are smooth
//!   and the flight does not depend on where the integrator's steps fall.
//! - **A cycle on the solution's path keeps it** (fewer corrector iterations once converged:
//!   none). A converged solution is a fixed steering function of time; when the flight at a
//!   cycle is where guidance's own model says that steering takes it ([`path`]: the model's
//!   state carried from cycle to cycle by RK4, the deviation bounded against the corrector's
//!   tolerances together with the solution's own miss), solving again would pose the same
//!   problem, so the cycle keeps the solution and predicts nothing. It solves instead when the
//!   flight is off the path (drag, an ambient-pressure loss, a vehicle guidance does not know,
//!   a rigid body's attitude lag: such flights solve every cycle, each solve starting from the
//!   last root plus the correction the last cycles needed, extrapolated, so that its first
//!   prediction usually verifies it: [`solver`]), when
//!   the plan's stage has changed (an engine out), on the first cycle of a stage, after a
//!   re-targeting, under UPFG's free-range rule (a condition of the steering's expression at
//!   the epoch, not of the path), and on a schedule that keeps the end as exact as a solve
//!   every cycle: once the time-to-go has halved since the last solve (the predictor's
//!   discretisation error shrinks with it) and on the cycles before the terminal freeze, so
//!   that the freeze starts on the same cycle's fresh solution. On `seed-peg` 9 of 518 cycles
//!   solve (0.08 predictions a cycle, against 1.05 solving every cycle); the kept solution is
//!   a converged solution from the current state, so only converged solutions are flown still.
//! - **Terminal freeze**: once the time-to-go is below `terminal_freeze_s`, the steering of the
//!   last cycle is held (re-solving on a vanishing time-to-go is ill-conditioned). The
//!   time-to-go is the guidance's own: under a g-load limit the plan's burns are flown at the
//!   throttled acceleration ([`plan`]), so the freeze lasts what it says whatever the throttle.
//! - **Only converged solutions are flown.** A cycle whose Newton iteration does not meet its
//!   tolerances keeps the last converged steering (before any, from the pad: the lift-off
//!   program, retried every cycle) and says so in the flight's event log; it never freezes or
//!   cuts off on an unconverged iterate. After `MAX_UNCONVERGED_CYCLES` such cycles in a row
//!   the law fails ([`Transition::Fail`]): the flight ends as `guidance_failed`.
//! - **Out of reach**: when the converged steering needs more Δv than the remaining stages
//!   hold (the plan continues the last burn past depletion; [`plan`]), the law says so with
//!   the shortfall and flies that steering to depletion. With an abort-to-orbit mode
//!   ([`PegSettings::abort_to_orbit`]) it re-targets instead, to the highest orbit of the
//!   mode's family it can still reach ([`abort`]), and flies to that from then on (the next
//!   stage's law too).
//! - **Across staging** the law hands its last converged solution to the next stage's
//!   ([`Guidance::handover`]), which starts from it instead of cold: UPFG's state persistence,
//!   which PEGAS's notes call crucial. A cold start at a stage's ignition far from the
//!   solution is where the Newton iteration is least sure to converge.
//! - **Cutoff** on its own velocity-to-go: when the thrust Δv flown since the last solution,
//!   v_e ln(m_then / m), reaches the Δv to go it predicted. This is a smooth function of the
//!   mass and is located exactly; it holds under throttling too, since ∫F/m dt = v_e ln(m₀/m)
//!   whatever the thrust.
//!
//! PEG flies to the plane of the target: the plane normal is one input of
//! [`solver::CutoffTarget`], the target's plane when it has one
//! ([`crate::target_vehicle::TargetPlane`]: an inclination and node, the plane of an
//! inclination through the pad, or a target vehicle's), else the launch plane.

pub mod abort;
pub mod path;
pub mod plan;
pub mod solver;

use ode::Direction;

use super::liftoff::RampedLiftoff;
use super::seed::SeedGravityTurn;
use super::{FlightContext, Guidance, Handover, Phase, PlannedThrottle, Steering, Transition};
use crate::orbit::TargetOrbit;
use crate::state::State;
use crate::vehicle::Vehicle;
use abort::CycleInputs;
pub use abort::{AbortOrbit, AbortToOrbit};
use path::Path;
use plan::BurnPlan;
pub use solver::{CutoffTarget, FreeRange, PegSolution};

/// How stage 1 leaves the pad before PEG engages: the seed's vertical rise, pitch-over and
/// gravity turn ([`SeedGravityTurn`]) or, with any of a vertical speed, a pitch rate or a
/// heading, the field's program ([`RampedLiftoff`]).
#[derive(Clone, Debug, PartialEq)]
pub struct LiftoffProgram {
    /// Pitch-over angle from the launch vertical (rad).
    pub pitch_rad: f64,
    /// Height at which the pitch-over starts (m); infinite: never (a vertical speed ends the
    /// vertical phase).
    pub vertical_rise_m: f64,
    /// Mission time at which PEG takes over (s); at the end of the pitch-over if that is later.
    pub engage_time_s: f64,
    /// Vertical speed at which the pitch-over starts, if it comes before the height (m/s).
    pub vertical_speed_m_s: Option<f64>,
    /// Rate of the pitch-over to its angle (rad/s); `None`: at once.
    pub pitch_rate_rad_s: Option<f64>,
    /// Azimuth the pitch-over is flown in, from north (rad); `None`: the launch azimuth.
    pub heading_rad: Option<f64>,
}

impl LiftoffProgram {
    /// Whether the program is the seed's (no vertical speed, rate or heading).
    pub fn is_seed(&self) -> bool {
        self.vertical_speed_m_s.is_none()
            && self.pitch_rate_rad_s.is_none()
            && self.heading_rad.is_none()
    }

    /// The program as a law: the seed's, or the field's.
    fn build(&self) -> Start {
        if self.is_seed() {
            Start::Seed(SeedGravityTurn::new(self.pitch_rad, self.vertical_rise_m))
        } else {
            Start::Ramped(RampedLiftoff::new(
                self.pitch_rad,
                self.vertical_rise_m,
                self.vertical_speed_m_s,
                self.pitch_rate_rad_s,
                self.heading_rad,
            ))
        }
    }
}

/// The lift-off program flown.
#[derive(Clone, Debug)]
enum Start {
    Seed(SeedGravityTurn),
    Ramped(RampedLiftoff),
}

impl Start {
    fn law(&self) -> &dyn Guidance {
        match self {
            Start::Seed(l) => l,
            Start::Ramped(l) => l,
        }
    }

    fn law_mut(&mut self) -> &mut dyn Guidance {
        match self {
            Start::Seed(l) => l,
            Start::Ramped(l) => l,
        }
    }

    fn phase(&self) -> Phase {
        self.law().phase()
    }

    fn start(&mut self, t: f64, state: &State, ctx: &FlightContext) -> Transition {
        self.law_mut().start(t, state, ctx)
    }

    fn steer(&self, t: f64, state: &State, ctx: &FlightContext) -> Steering {
        self.law().steer(t, state, ctx)
    }

    fn events(&self) -> Vec<Direction> {
        self.law().events()
    }

    fn event_value(&self, i: usize, t: f64, state: &State, ctx: &FlightContext) -> f64 {
        self.law().event_value(i, t, state, ctx)
    }

    fn on_event(&mut self, i: usize, t: f64, state: &State, ctx: &FlightContext) -> Transition {
        self.law_mut().on_event(i, t, state, ctx)
    }
}

/// The parameters of PEG.
#[derive(Clone, Debug, PartialEq)]
pub struct PegSettings {
    /// Time between two solutions (s).
    pub cycle_s: f64,
    /// Time-to-go below which the steering is frozen (s).
    pub terminal_freeze_s: f64,
    /// How the free insertion point closes the steering.
    pub free_range: FreeRange,
    /// The open-loop start of stage 1; `None`: PEG from ignition.
    pub liftoff: Option<LiftoffProgram>,
    /// The vehicle as guidance believes it to be; `None`: the flown vehicle. A different model
    /// flies PEG with knowledge errors (thrust, Isp) that the closed loop must absorb.
    pub vehicle_model: Option<Vehicle>,
    /// What to do when the target is out of reach: `None` flies on to depletion; an abort to
    /// orbit re-targets to the best lower orbit ([`abort`]).
    pub abort_to_orbit: Option<AbortToOrbit>,
}

/// Unconverged cycles in a row after which the law gives up (at a 1 s cycle, 10 s on held
/// steering: far longer than a converging flight ever needs, short enough that the held
/// steering is still close to the plan it came from).
pub const MAX_UNCONVERGED_CYCLES: usize = 10;

#[derive(Clone, Debug)]
enum Mode {
    /// The open-loop start from the pad.
    Liftoff(Start),
    /// Re-solving every cycle.
    Active,
    /// Steering frozen until cutoff.
    Terminal,
}

/// PEG for one stage; see the module documentation.
#[derive(Clone, Debug)]
pub struct Peg {
    settings: PegSettings,
    mode: Mode,
    /// The steering flown: the last converged solution, or (before any in this flight, with no
    /// lift-off program to fall back on) the latest iterate, flown without a cutoff.
    solution: Option<PegSolution>,
    /// Whether `solution` converged.
    converged: bool,
    /// Mission time of the last cycle (s).
    last_cycle_s: f64,
    /// When the next cycle (or, from the pad, the next engagement attempt) is due (s).
    next_cycle_s: f64,
    /// Mass at which the Δv to go is used up, when the cutoff falls in this stage (kg).
    cutoff_mass_kg: Option<f64>,
    /// Cycles in a row that did not converge.
    unconverged_cycles: usize,
    /// The throttle's acceleration limit, which the plan's burns are flown within (m/s²).
    max_acceleration_m_s2: f64,
    /// How each stage's burn is flown (per-stage throttles); over `max_acceleration_m_s2`.
    stage_throttles: Option<Vec<PlannedThrottle>>,
    /// Thrust Δv flown since the epoch of a solution handed over by the previous stage, for
    /// the first cycle of this one (m/s).
    carried_flown_m_s: Option<f64>,
    /// Whether the log has been told that the target is out of reach.
    said_out_of_reach: bool,
    /// The lower orbit an abort to orbit re-targeted to (in this stage or an earlier one).
    retarget: Option<TargetOrbit>,
    /// Whether an abort to orbit found no safe orbit within reach (and so searches no more).
    said_no_abort_orbit: bool,
    /// The path the flown solution predicts, while the flight is on it ([`path`]).
    path: Option<Path>,
    /// Cycles that kept their solution and cycles that solved, in this stage.
    kept_cycles: usize,
    solved_cycles: usize,
    /// Predictions the solving cycles of this stage flew (each solve's `predictions`).
    predictions: usize,
    notes: Vec<String>,
}

/// The insertion conditions PEG aims for: the target orbit at its periapsis (anywhere on a
/// circular one), horizontal, in the target's plane at `cutoff_time_s` or, without one, in the
/// launch plane ([`abort::insertion_target`]).
pub fn insertion_target(ctx: &FlightContext, cutoff_time_s: f64) -> CutoffTarget {
    abort::insertion_target(ctx.body, ctx.target, ctx.launch, cutoff_time_s)
}

impl Peg {
    pub fn new(settings: PegSettings) -> Peg {
        let (mode, engage) = match &settings.liftoff {
            Some(l) => (Mode::Liftoff(l.build()), l.engage_time_s),
            None => (Mode::Active, f64::NEG_INFINITY),
        };
        Peg {
            settings,
            mode,
            solution: None,
            converged: false,
            last_cycle_s: f64::NEG_INFINITY,
            next_cycle_s: engage,
            cutoff_mass_kg: None,
            unconverged_cycles: 0,
            max_acceleration_m_s2: f64::INFINITY,
            stage_throttles: None,
            carried_flown_m_s: None,
            said_out_of_reach: false,
            retarget: None,
            said_no_abort_orbit: false,
            path: None,
            kept_cycles: 0,
            solved_cycles: 0,
            predictions: 0,
            notes: Vec::new(),
        }
    }

    /// Cycles of this stage that kept the last solution (the flight on its path) and cycles
    /// that solved.
    pub fn cycle_counts(&self) -> (usize, usize) {
        (self.kept_cycles, self.solved_cycles)
    }

    /// Predictions (integrations of the remaining flight under a trial steering) the solving
    /// cycles of this stage flew, abort-to-orbit searches not counted.
    pub fn predictions(&self) -> usize {
        self.predictions
    }

    /// The rated thrust and exhaust velocity of the burning stage in the vehicle guidance
    /// plans with.
    fn rated(&self, ctx: &FlightContext) -> (f64, f64) {
        let vehicle = self.settings.vehicle_model.as_ref().unwrap_or(ctx.vehicle);
        let stage = &vehicle.stages[ctx.stage_index];
        (stage.thrust_n(), stage.exhaust_velocity_m_s())
    }

    /// Whether the cycle at `t` keeps the flown solution: PEG active on a converged, feasible
    /// solution of an unchanged stage, the flight on the solution's path ([`path`]), and no
    /// refresh due. A refresh is due once the time to go has halved since the solve (the
    /// predictor's discretisation error shrinks with the time to go, so the solution flown is
    /// re-solved as finely as the cycles would) and in the last cycles before the terminal
    /// freeze, so that the freeze starts on the same cycle's fresh solution as it would.
    fn keeps_solution(&mut self, t: f64, state: &State, ctx: &FlightContext) -> bool {
        // UPFG's free-range rule, λ̇ ⊥ λ, holds of the steering as expressed about the cycle's
        // own J/L, not of the path: re-expressed at a later cycle the kept steering breaks it,
        // and the re-solve is a different steering (13.5 m/s of Δv on `seed-peg`). Only the
        // transversality condition, a condition at the cutoff, is the path's.
        if self.settings.free_range != FreeRange::Transversality
            || !matches!(self.mode, Mode::Active)
            || !self.converged
            || self.unconverged_cycles > 0
            || self.carried_flown_m_s.is_some()
        {
            return false;
        }
        let rated = self.rated(ctx);
        let (Some(path), Some(solution)) = (&mut self.path, &self.solution) else {
            return false;
        };
        let time_to_go_s = solution.time_to_go_s - (t - solution.epoch_s);
        if time_to_go_s <= 0.5 * path.solved_time_to_go_s()
            || time_to_go_s < self.settings.terminal_freeze_s + self.settings.cycle_s
            || !path.same_stage(rated)
        {
            return false;
        }
        path.check(ctx.body, solution, t, state, time_to_go_s)
    }

    /// The steering flown, if PEG has engaged: the last converged solution (see
    /// [`Peg::converged`]).
    pub fn solution(&self) -> Option<&PegSolution> {
        self.solution.as_ref()
    }

    /// Whether the steering flown is a converged solution.
    pub fn converged(&self) -> bool {
        self.converged
    }

    /// The orbit aimed for: the mission's target, or the one an abort to orbit lowered it to.
    pub fn target<'a>(&'a self, ctx: &'a FlightContext) -> &'a TargetOrbit {
        self.retarget.as_ref().unwrap_or(ctx.target)
    }

    /// The plan of the remaining burns as guidance sees them, at this state.
    fn plan(&self, state: &State, ctx: &FlightContext) -> BurnPlan {
        let vehicle = self.settings.vehicle_model.as_ref().unwrap_or(ctx.vehicle);
        match &self.stage_throttles {
            Some(stages) => BurnPlan::throttled(vehicle, ctx.stage_index, state.m, |k| {
                stages.get(k).copied().unwrap_or(PlannedThrottle {
                    nominal: 1.0,
                    max_acceleration_m_s2: self.max_acceleration_m_s2,
                })
            }),
            None => BurnPlan::within(
                vehicle,
                ctx.stage_index,
                state.m,
                self.max_acceleration_m_s2,
            ),
        }
    }

    /// One guidance cycle at this state.
    fn cycle(&mut self, t: f64, state: &State, ctx: &FlightContext) -> Transition {
        if self.keeps_solution(t, state, ctx) {
            self.kept_cycles += 1;
            self.last_cycle_s = t;
            self.next_cycle_s = t + self.settings.cycle_s;
            if self.cutoff_mass_kg.is_some_and(|m| state.m <= m) {
                return Transition::Cutoff;
            }
            return Transition::Continue;
        }
        self.path = None;
        self.solved_cycles += 1;
        let plan = self.plan(state, ctx);
        // The cutoff time as the last solution predicted it (now, before any).
        let cutoff_time_s = self
            .solution
            .as_ref()
            .map_or(t, |p| (p.epoch_s + p.time_to_go_s).max(t));
        let target = abort::insertion_target(ctx.body, self.target(ctx), ctx.launch, cutoff_time_s);
        if let (Some(flown), Some(p)) = (self.carried_flown_m_s.take(), &self.solution) {
            self.solution = Some(p.rebased(flown, state.m));
        }
        let mut previous = self.solution.clone();
        // The corrections of the last cycles go on only from a solve on the cycle before (not
        // across a kept or an unconverged cycle).
        if let Some(p) = &mut previous
            && p.epoch_s != self.last_cycle_s
        {
            p.forget_corrections();
        }
        let mut solution = solver::solve(
            ctx.body,
            &target,
            &plan,
            self.settings.free_range,
            t,
            state,
            previous.as_ref(),
        );
        self.predictions += solution.predictions;
        self.last_cycle_s = t;
        self.next_cycle_s = t + self.settings.cycle_s;
        let active = !matches!(self.mode, Mode::Liftoff(_));
        let capacity = plan.delta_v_m_s();
        if !solution.converged {
            return self.hold(t, state, solution, active, capacity);
        }
        if self.unconverged_cycles > 0 {
            self.notes.push(format!(
                "PEG converged again at t = {t:.3} s ({} predictions), after {} unconverged \
                 cycles",
                solution.predictions, self.unconverged_cycles
            ));
            self.unconverged_cycles = 0;
        }
        let mut retargeted = false;
        if !solution.feasible
            && !self.said_no_abort_orbit
            && let Some(abort) = self.settings.abort_to_orbit
        {
            solution = self.abort_to_orbit(&abort, &plan, t, state, ctx, solution);
            // Its correction is from a solution to another orbit, not the flight's.
            solution.forget_corrections();
            retargeted = true;
        }
        if !solution.feasible && !self.said_out_of_reach {
            self.said_out_of_reach = true;
            self.notes.push(format!(
                "the target is out of reach: PEG's converged steering needs {:.1} m/s of \
                 thrust Δv, the remaining stages hold {capacity:.1} m/s ({:.1} m/s short); \
                 flying it to depletion",
                solution.delta_v_to_go_m_s,
                solution.delta_v_to_go_m_s - capacity
            ));
        }
        let current = &plan.burns[0];
        let in_this_stage = solution.feasible
            && solution.delta_v_to_go_m_s <= current.delta_v_m_s(current.burn_time_s);
        self.cutoff_mass_kg = in_this_stage
            .then(|| state.m * (-solution.delta_v_to_go_m_s / current.exhaust_velocity_m_s).exp());
        if active && solution.time_to_go_s < self.settings.terminal_freeze_s {
            self.mode = Mode::Terminal;
        }
        // A path to keep the solution along, if the next cycle would pose the same problem:
        // not after a re-targeting (the next cycle solves for the lower orbit afresh).
        if solution.feasible && !retargeted {
            let cutoff_s = (solution.epoch_s + solution.time_to_go_s).max(t);
            let next = abort::insertion_target(ctx.body, self.target(ctx), ctx.launch, cutoff_s);
            self.path = Some(Path::new(
                &solution,
                t,
                state,
                plan.burns[0],
                self.rated(ctx),
                &target,
                &next,
            ));
        }
        self.solution = Some(solution);
        self.converged = true;
        if self.cutoff_mass_kg.is_some_and(|m| state.m <= m) {
            return Transition::Cutoff;
        }
        Transition::Continue
    }

    /// Re-targets a converged `solution` that is out of reach to the best orbit of `abort`'s
    /// family still in reach, and returns the steering to it; if there is none, says so once
    /// and returns `solution`.
    fn abort_to_orbit(
        &mut self,
        abort: &AbortToOrbit,
        plan: &BurnPlan,
        t: f64,
        state: &State,
        ctx: &FlightContext,
        solution: PegSolution,
    ) -> PegSolution {
        let inputs = CycleInputs {
            body: ctx.body,
            launch: ctx.launch,
            plan,
            free_range: self.settings.free_range,
            t,
            state,
            cutoff_time_s: (solution.epoch_s + solution.time_to_go_s).max(t),
        };
        let flown_to = self.target(ctx).clone();
        match abort.retarget(&inputs, ctx.target, &flown_to, &solution) {
            Some(found) => {
                let orbit = &found.target;
                let apoapsis_m = orbit.apoapsis_altitude_m.unwrap_or(orbit.altitude_m);
                self.notes.push(format!(
                    "abort to orbit at t = {t:.3} s: the target is out of reach by {:.1} m/s; \
                     re-targeted to {:.3} x {:.3} km ({} predictions)",
                    solution.delta_v_to_go_m_s - plan.delta_v_m_s(),
                    orbit.altitude_m / 1e3,
                    apoapsis_m / 1e3,
                    found.solution.predictions
                ));
                self.retarget = Some(found.target);
                found.solution
            }
            None => {
                // The Δv held only falls: what is out of reach now stays so.
                self.said_no_abort_orbit = true;
                self.notes.push(format!(
                    "abort to orbit at t = {t:.3} s: no orbit of periapsis {:.3} km (the safe \
                     altitude) or higher is within reach",
                    abort.safe_altitude_m / 1e3
                ));
                solution
            }
        }
    }

    /// A cycle that did not converge: keep the last converged steering (freezing on it, if its
    /// own time-to-go has run under the freeze), or fail after too many such cycles.
    fn hold(
        &mut self,
        t: f64,
        state: &State,
        iterate: PegSolution,
        active: bool,
        capacity_m_s: f64,
    ) -> Transition {
        self.unconverged_cycles += 1;
        if self.unconverged_cycles == 1 {
            let held = match (&self.solution, self.converged, active) {
                (_, _, false) => "the lift-off program".to_string(),
                (Some(s), true, _) => format!("the converged steering of t = {:.3} s", s.epoch_s),
                _ => "its unconverged iterate, without a cutoff".to_string(),
            };
            self.notes.push(format!(
                "PEG did not converge at t = {t:.3} s ({} predictions, miss {:.3e} m/s): \
                 holding {held}",
                iterate.predictions, iterate.miss_m_s
            ));
        }
        if self.unconverged_cycles > MAX_UNCONVERGED_CYCLES {
            self.notes.push(format!(
                "PEG found no converged steering in {MAX_UNCONVERGED_CYCLES} cycles up to \
                 t = {t:.3} s (last miss {:.3e} m/s; {:.1} m/s to go, the remaining stages \
                 hold {capacity_m_s:.1} m/s)",
                iterate.miss_m_s, iterate.delta_v_to_go_m_s
            ));
            return Transition::Fail;
        }
        if !self.converged {
            // Nothing converged to hold: fly the iterate, never cutting off on it.
            self.solution = Some(iterate);
            self.cutoff_mass_kg = None;
            return Transition::Continue;
        }
        if let Some(held) = &self.solution
            && active
            && held.time_to_go_s - (t - held.epoch_s) < self.settings.terminal_freeze_s
        {
            self.mode = Mode::Terminal;
        }
        if self.cutoff_mass_kg.is_some_and(|m| state.m <= m) {
            return Transition::Cutoff;
        }
        Transition::Continue
    }

    fn cutoff_event(&self, state: &State) -> f64 {
        state.m - self.cutoff_mass_kg.unwrap_or(f64::NEG_INFINITY)
    }
}

impl Guidance for Peg {
    fn phase(&self) -> Phase {
        match &self.mode {
            Mode::Liftoff(start) => start.phase(),
            Mode::Active => Phase::ExplicitGuidance,
            Mode::Terminal => Phase::TerminalGuidance,
        }
    }

    fn start(&mut self, t: f64, state: &State, ctx: &FlightContext) -> Transition {
        if let Mode::Liftoff(start) = &mut self.mode {
            start.start(t, state, ctx);
            if start.phase() != Phase::GravityTurn || t < self.next_cycle_s {
                return Transition::Continue;
            }
            // Engage, if this cycle converges; else the lift-off program flies on and the
            // next attempt is a cycle later.
            let transition = self.cycle(t, state, ctx);
            if self.converged {
                self.mode = Mode::Active;
                if let Some(s) = &self.solution
                    && s.time_to_go_s < self.settings.terminal_freeze_s
                {
                    self.mode = Mode::Terminal;
                }
            } else {
                self.solution = None;
            }
            return transition;
        }
        match self.mode {
            Mode::Active if self.last_cycle_s != t => self.cycle(t, state, ctx),
            _ => Transition::Continue,
        }
    }

    fn steer(&self, t: f64, state: &State, ctx: &FlightContext) -> Steering {
        match (&self.mode, &self.solution) {
            (Mode::Liftoff(start), _) => start.steer(t, state, ctx),
            (_, Some(solution)) => Steering::full_thrust(solution.direction(t)),
            // Before the first solution (never flown: `start` solves at once), straight up.
            (_, None) => Steering::full_thrust(state.r.normalize()),
        }
    }

    fn events(&self) -> Vec<Direction> {
        let cutoff = self.cutoff_mass_kg.map(|_| Direction::Falling);
        match &self.mode {
            // The start's own events, then the engagement (attempt) time.
            Mode::Liftoff(start) => {
                let mut events = start.events();
                events.push(Direction::Rising);
                events
            }
            // 0: next cycle; 1: cutoff, when it falls in this stage.
            Mode::Active => std::iter::once(Direction::Rising).chain(cutoff).collect(),
            Mode::Terminal => cutoff.into_iter().collect(),
        }
    }

    fn event_value(&self, i: usize, t: f64, state: &State, ctx: &FlightContext) -> f64 {
        match &self.mode {
            Mode::Liftoff(start) => {
                if i < start.events().len() {
                    start.event_value(i, t, state, ctx)
                } else {
                    t - self.next_cycle_s
                }
            }
            Mode::Active if i == 0 => t - self.next_cycle_s,
            _ => self.cutoff_event(state),
        }
    }

    fn on_event(&mut self, i: usize, t: f64, state: &State, ctx: &FlightContext) -> Transition {
        match &mut self.mode {
            Mode::Liftoff(start) => {
                if i < start.events().len() {
                    start.on_event(i, t, state, ctx);
                }
                // Engagement, if due, happens in `start`, which the flight calls next.
                Transition::Continue
            }
            Mode::Active if i == 0 => self.cycle(t, state, ctx),
            _ => Transition::Cutoff,
        }
    }

    fn take_notes(&mut self) -> Vec<String> {
        std::mem::take(&mut self.notes)
    }

    fn handover(&self, state: &State, ctx: &FlightContext) -> Option<Handover> {
        let solution = self.solution.as_ref().filter(|_| self.converged)?;
        let vehicle = self.settings.vehicle_model.as_ref().unwrap_or(ctx.vehicle);
        let ve = vehicle.stages[ctx.stage_index].exhaust_velocity_m_s();
        Some(Handover {
            solution: solution.clone(),
            flown_since_m_s: ve * (solution.epoch_mass_kg / state.m).ln(),
            target: self.retarget.clone(),
        })
    }

    fn take_over(&mut self, handover: Handover) {
        if matches!(self.mode, Mode::Liftoff(_)) {
            return;
        }
        self.solution = Some(handover.solution);
        self.path = None;
        self.retarget = handover.target;
        self.converged = true;
        self.carried_flown_m_s = Some(handover.flown_since_m_s);
    }

    fn plan_within_acceleration(&mut self, max_m_s2: f64) {
        self.max_acceleration_m_s2 = max_m_s2;
    }

    fn plan_throttles(&mut self, stages: &[PlannedThrottle]) {
        self.stage_throttles = Some(stages.to_vec());
    }

    fn next_clock_event_s(&self) -> Option<f64> {
        // The cycle (or, from the pad, the engagement attempt): event t − next_cycle_s.
        match self.mode {
            Mode::Liftoff(_) | Mode::Active => Some(self.next_cycle_s),
            Mode::Terminal => None,
        }
    }
}
