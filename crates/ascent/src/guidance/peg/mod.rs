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
//! - **Terminal freeze**: once the time-to-go is below `terminal_freeze_s`, the steering of the
//!   last cycle is held (re-solving on a vanishing time-to-go is ill-conditioned).
//! - **Cutoff** on its own velocity-to-go: when the thrust Δv flown since the last solution,
//!   v_e ln(m_then / m), reaches the Δv to go it predicted. This is a smooth function of the
//!   mass and is located exactly; it holds under throttling too, since ∫F/m dt = v_e ln(m₀/m)
//!   whatever the thrust.
//!
//! PEG flies in the plane of the target (for now the launch plane, the seed's equatorial case):
//! the plane normal is one input of [`solver::CutoffTarget`], ready for an inclined target.

pub mod plan;
pub mod solver;

use ode::Direction;

use super::seed::SeedGravityTurn;
use super::{FlightContext, Guidance, Phase, Steering, Transition};
use crate::state::State;
use crate::vehicle::Vehicle;
use plan::BurnPlan;
pub use solver::{CutoffTarget, FreeRange, PegSolution};

/// How stage 1 leaves the pad before PEG engages: the seed's vertical rise, pitch-over and
/// gravity turn.
#[derive(Clone, Debug, PartialEq)]
pub struct LiftoffProgram {
    /// Pitch-over angle from the launch vertical (rad).
    pub pitch_rad: f64,
    /// Height at which the pitch-over starts (m).
    pub vertical_rise_m: f64,
    /// Mission time at which PEG takes over (s); at the end of the pitch-over if that is later.
    pub engage_time_s: f64,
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
}

#[derive(Clone, Debug)]
enum Mode {
    /// The open-loop start from the pad.
    Liftoff(SeedGravityTurn),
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
    solution: Option<PegSolution>,
    next_cycle_s: f64,
    /// Mass at which the Δv to go is used up, when the cutoff falls in this stage (kg).
    cutoff_mass_kg: Option<f64>,
}

/// The insertion conditions PEG aims for: the target orbit at its periapsis (anywhere on a
/// circular one), horizontal, in the launch plane.
pub fn insertion_target(ctx: &FlightContext) -> CutoffTarget {
    CutoffTarget::Insertion {
        radius_m: ctx.target.radius_m(ctx.body),
        speed_m_s: ctx.target.insertion_speed_m_s(ctx.body),
        flight_path_angle_rad: 0.0,
        plane_normal: ctx.launch.plane_normal(),
    }
}

impl Peg {
    pub fn new(settings: PegSettings) -> Peg {
        let mode = match &settings.liftoff {
            Some(l) => Mode::Liftoff(SeedGravityTurn::new(l.pitch_rad, l.vertical_rise_m)),
            None => Mode::Active,
        };
        Peg {
            settings,
            mode,
            solution: None,
            next_cycle_s: f64::INFINITY,
            cutoff_mass_kg: None,
        }
    }

    /// The latest solution, if PEG has engaged.
    pub fn solution(&self) -> Option<&PegSolution> {
        self.solution.as_ref()
    }

    fn engage_time_s(&self) -> f64 {
        self.settings
            .liftoff
            .as_ref()
            .map_or(f64::NEG_INFINITY, |l| l.engage_time_s)
    }

    /// One guidance cycle at this state.
    fn cycle(&mut self, t: f64, state: &State, ctx: &FlightContext) -> Transition {
        let vehicle = self.settings.vehicle_model.as_ref().unwrap_or(ctx.vehicle);
        let plan = BurnPlan::from_vehicle(vehicle, ctx.stage_index, state.m);
        let target = insertion_target(ctx);
        let solution = solver::solve(
            ctx.body,
            &target,
            &plan,
            self.settings.free_range,
            t,
            state,
            self.solution.as_ref(),
        );
        let current = &plan.burns[0];
        let in_this_stage = solution.feasible
            && solution.delta_v_to_go_m_s <= current.delta_v_m_s(current.burn_time_s);
        self.cutoff_mass_kg = in_this_stage
            .then(|| state.m * (-solution.delta_v_to_go_m_s / current.exhaust_velocity_m_s).exp());
        self.next_cycle_s = t + self.settings.cycle_s;
        if solution.time_to_go_s < self.settings.terminal_freeze_s {
            self.mode = Mode::Terminal;
        }
        self.solution = Some(solution);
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
        let engage_at = self.engage_time_s();
        if let Mode::Liftoff(start) = &mut self.mode {
            start.start(t, state, ctx);
            if start.phase() != Phase::GravityTurn || t < engage_at {
                return Transition::Continue;
            }
            self.mode = Mode::Active;
        }
        match self.mode {
            Mode::Active if self.solution.as_ref().is_none_or(|s| s.epoch_s != t) => {
                self.cycle(t, state, ctx)
            }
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
            // The start's own events, then the engagement time.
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
                    t - self.engage_time_s()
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
}
