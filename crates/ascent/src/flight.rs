//! The result of a flight: outcome, timeline, samples, and the figures taken from them.

use crate::guidance::{Phase, ThrottleMode};
use crate::orbit::Orbit;
use crate::trajectory::Sample;

/// How the flight ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Guidance cut off with the periapsis above the surface.
    Orbit,
    /// The last stage burnt out before guidance cut off.
    PropellantExhausted,
    /// The vehicle hit the surface, or cut off on a trajectory that does.
    Impact,
    /// The run reached one of its end conditions (a time or an altitude) first; an unpowered
    /// vehicle that has not hit the ground ends so.
    EndCondition,
    /// The guidance law could not steer on (PEG found no converged solution, or a law has no
    /// steering to the target from where the vehicle is); the message says why.
    GuidanceFailed,
    /// The first stage's thrust on the pad does not exceed the vehicle's weight: the flight
    /// ends at t = 0 on the ground.
    NoLiftoff,
    /// A rigid-body vehicle's attitude control could not hold it: its body axis turned further
    /// from the commanded thrust direction than the controller's limit.
    AttitudeLost,
}

impl Outcome {
    pub fn name(self) -> &'static str {
        match self {
            Outcome::Orbit => "orbit",
            Outcome::PropellantExhausted => "propellant_exhausted",
            Outcome::Impact => "impact",
            Outcome::EndCondition => "end_condition",
            Outcome::GuidanceFailed => "guidance_failed",
            Outcome::NoLiftoff => "no_liftoff",
            Outcome::AttitudeLost => "attitude_lost",
        }
    }
}

/// What happened at an event of the flight.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EventKind {
    Liftoff,
    /// The guidance law entered this phase.
    PhaseStart(Phase),
    /// A throttle limit became active or inactive: this now sets the throttle.
    Throttle(ThrottleMode),
    /// Maximum dynamic pressure of the flight.
    MaxDynamicPressure,
    /// The burning stage ran out of propellant.
    Burnout,
    /// Guidance shut the engines down.
    Cutoff,
    /// The burnt-out stage was dropped.
    Separation,
    /// The next stage lit.
    Ignition,
    /// One engine of the burning stage shut down (a failure case).
    EngineOut,
    /// A booster group of the burning stage separated (its dry mass and unburnt propellant
    /// dropped) while the stage burns on.
    BoosterSeparation,
    /// Inert mass (fairing, interstage, escape tower) was dropped.
    Jettison,
    /// The attitude error reached the controller's limit (a rigid-body flight).
    AttitudeLost,
    /// A note of the guidance law: it did not converge and holds its last steering, it
    /// converged again, the target is out of reach, it failed.
    Guidance,
    Impact,
    /// End of the run.
    End,
}

impl EventKind {
    pub fn name(self) -> &'static str {
        match self {
            EventKind::Liftoff => "liftoff",
            EventKind::PhaseStart(p) => p.name(),
            EventKind::Throttle(m) => m.name(),
            EventKind::MaxDynamicPressure => "max_q",
            EventKind::Burnout => "burnout",
            EventKind::Cutoff => "cutoff",
            EventKind::Separation => "separation",
            EventKind::Ignition => "ignition",
            EventKind::EngineOut => "engine_out",
            EventKind::BoosterSeparation => "booster_separation",
            EventKind::Jettison => "jettison",
            EventKind::Guidance => "guidance",
            EventKind::Impact => "impact",
            EventKind::End => "end",
            EventKind::AttitudeLost => "attitude_lost",
        }
    }
}

/// One entry of the flight's timeline.
#[derive(Clone, Debug, PartialEq)]
pub struct FlightEvent {
    pub kind: EventKind,
    /// Human label, e.g. "MECO (stage 1 burnout)".
    pub label: String,
    pub sample: Sample,
}

/// A flown mission.
#[derive(Clone, Debug, PartialEq)]
pub struct Flight {
    pub outcome: Outcome,
    /// Why the flight ended, in words.
    pub message: String,
    /// The timeline, in time order.
    pub events: Vec<FlightEvent>,
    /// Recorded samples in time order (at the output step, plus both sides of every event).
    pub samples: Vec<Sample>,
    /// The state at the end of stage 1's burn (burnout or cutoff).
    pub meco: Option<Sample>,
    /// The state at the end of powered flight (`None` after an impact under power, when an end
    /// condition stopped it, or for an unpowered vehicle).
    pub seco: Option<Sample>,
    /// The osculating orbit at the end of powered flight (for an unpowered vehicle: at the
    /// start; when an end condition stops powered flight: there).
    pub orbit: Orbit,
    /// Where the Δv went, from lift-off to the end of powered flight.
    pub budget: DeltaVBudget,
    /// Largest g-load of the powered ascent and its time (s); (0, 0) for a vehicle without
    /// stages.
    pub max_g: (f64, f64),
    /// The state at the located maximum of dynamic pressure of the powered ascent (lift-off to
    /// the last cutoff or burnout, coasts between stages included), if there was any air.
    pub max_q: Option<Sample>,
    /// The state at the located maximum of dynamic pressure after the powered ascent (the coast
    /// after cutoff, the fall after a failed ascent) or, for a vehicle without stages, of the
    /// whole flight; `None` where it stayed zero.
    pub unpowered_max_q: Option<Sample>,
    /// Located maxima of drag, Mach number and drag-to-thrust ratio of the powered ascent;
    /// `None` without drag.
    pub aero: Option<AeroPeaks>,
    pub stats: ode::Stats,
}

/// The located maxima of the air loads over a flight with drag, each `None` when the quantity
/// stayed zero (no air along the path).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AeroPeaks {
    /// Largest drag force (`Sample::drag_n`).
    pub max_drag: Option<Sample>,
    /// Largest Mach number against the air (`Sample::mach`).
    pub max_mach: Option<Sample>,
    /// Largest drag-to-thrust ratio in powered flight: the figure that checks the seed's claim
    /// that drag is two orders of magnitude below thrust.
    pub max_drag_to_thrust: Option<Sample>,
}

impl AeroPeaks {
    /// Drag over thrust at a sample (0 when coasting).
    pub fn drag_to_thrust(sample: &Sample) -> f64 {
        if sample.thrust_n > 0.0 {
            sample.drag_n / sample.thrust_n
        } else {
            0.0
        }
    }
}

/// The Δv budget of the ascent, from lift-off to the end of powered flight.
///
/// Along any trajectory d|v|/dt = v̂·a = (F/m) cos α + g·v̂ + D·v̂/m, with α the angle between
/// thrust and velocity. Integrated from lift-off to cutoff this is the identity
///
/// ```text
/// ∫F/m dt = (|v_cutoff| − |v_pad|) + gravity loss + steering loss + drag loss
/// gravity loss  = −∫ g·v̂ dt        (= ∫ g sin γ dt in a central field)
/// steering loss =  ∫ (F/m)(1 − cos α) dt
/// drag loss     = −∫ D·v̂ / m dt
/// ```
///
/// where |v_pad| = ωR cos(latitude) is the rotation gain (for a flight from a given state: its
/// initial inertial speed). Each integral is taken by the integrator with every step's own
/// weights, as a quadrature component of the equations of motion (`dynamics::budget`), coasts
/// between stages included.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DeltaVBudget {
    /// ∫ F/m dt, the ideal Δv the engines delivered (m/s).
    pub ideal_m_s: f64,
    pub gravity_loss_m_s: f64,
    pub steering_loss_m_s: f64,
    pub drag_loss_m_s: f64,
    /// Inertial speed on the pad, the planet's rotation gain (m/s).
    pub rotation_gain_m_s: f64,
    /// Inertial speed at the end of powered flight (m/s).
    pub final_speed_m_s: f64,
}

impl DeltaVBudget {
    /// Left minus right side of the identity; zero up to quadrature error.
    pub fn residual_m_s(&self) -> f64 {
        self.ideal_m_s
            - (self.final_speed_m_s - self.rotation_gain_m_s)
            - self.gravity_loss_m_s
            - self.steering_loss_m_s
            - self.drag_loss_m_s
    }
}

/// A row of the trajectory table: a sample, and the event it marks if any.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrajectoryRow<'a> {
    pub sample: &'a Sample,
    pub event: Option<&'a FlightEvent>,
}

impl Flight {
    /// The first event of a kind.
    pub fn event(&self, kind: EventKind) -> Option<&FlightEvent> {
        self.events.iter().find(|e| e.kind == kind)
    }

    /// The recorded samples merged with the event points, in time order. An event labels the
    /// first unlabelled sample at its time, stage, phase and state (searching on from the
    /// previous event's row, so that events at one instant keep their order); an event with no
    /// such sample (max Q) gets a row of its own, after the rows of its time.
    pub fn trajectory_rows(&self) -> Vec<TrajectoryRow<'_>> {
        let mut rows: Vec<TrajectoryRow> = self
            .samples
            .iter()
            .map(|sample| TrajectoryRow {
                sample,
                event: None,
            })
            .collect();
        let mut from = 0;
        for event in &self.events {
            let e = &event.sample;
            let same = |r: &TrajectoryRow| {
                r.event.is_none()
                    && r.sample.time_s == e.time_s
                    && r.sample.stage == e.stage
                    && r.sample.phase == e.phase
                    && r.sample.state == e.state
            };
            let at = match rows[from..].iter().position(same) {
                Some(i) => from + i,
                None => {
                    let i = rows.partition_point(|r| r.sample.time_s <= e.time_s);
                    rows.insert(
                        i,
                        TrajectoryRow {
                            sample: e,
                            event: None,
                        },
                    );
                    i
                }
            };
            rows[at].event = Some(event);
            from = at;
        }
        rows
    }
}

/// Why a mission cannot fly: the field and the reason.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("invalid mission: `{field}` {reason}")]
pub struct MissionError {
    /// The mission's field, as a path (`vehicle.stages[1].dry_mass_kg`).
    pub field: String,
    pub reason: String,
}

/// A flight that could not be computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum FlightError {
    /// The mission cannot fly as built (see [`crate::mission::Mission::validate`]).
    #[error(transparent)]
    InvalidMission(#[from] MissionError),
    #[error("integration failed in stage {stage} ({phase}): {source}")]
    Integration {
        stage: usize,
        phase: &'static str,
        source: ode::Error,
    },
    #[error(
        "stage {stage} flies `linear_tangent` without coefficients: solve them first \
         (targeting::solve_linear_tangent)"
    )]
    UnsolvedGuidance { stage: usize },
    #[error("stage {stage} ({phase}) reached t = {time_s} s without burnout or cutoff")]
    NoEnd {
        stage: usize,
        phase: &'static str,
        time_s: f64,
    },
}
