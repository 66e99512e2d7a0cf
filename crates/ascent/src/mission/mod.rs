//! The mission and its flight: phases, staging and events, from lift-off to the end of the run.
//!
//! A flight is a sequence of segments. Each segment integrates smooth dynamics (one stage, one
//! guidance mode, or a coast) until the first of its terminal events: stage burnout, impact, or
//! an event of the guidance law (mode switch, cutoff). Every phase boundary is therefore a
//! located event and no integration step straddles a discontinuity. Reported figures come from
//! the state at the event that defines them.
//!
//! - `watch`: what a segment watches (`Watch` tags every event with its meaning) and
//!   the atmosphere's layers;
//! - `flyer`: the flight in progress, one segment's integration, coasts and staging;
//! - `powered`: a stage's powered flight (engine-failure schedule, phase and throttle log);
//! - `termination`: how the flight ended, as data, and its outcome and message in words.

mod flyer;
mod powered;
mod termination;
mod validate;
mod watch;

pub use crate::flight::MissionError;

use crate::aerodynamics::Drag;
use crate::atmosphere::{Atmosphere, AtmosphereModel, DensityScaled};
use crate::attitude::Attitude;
use crate::body::Body;
use crate::dynamics::{EquationsOfMotion, PoweredFlight};
use crate::flight::{DeltaVBudget, EventKind, Flight, FlightError};
use crate::guidance::{
    AbortOrbit, Guidance, GuidanceLaw, LimiterEnvironment, Phase, PlannedThrottle, StageThrottle,
    ThrottleLimited, ThrottleLimits,
};
use crate::launch::{InitialCondition, LaunchAzimuth, LaunchFrame, LaunchSite};
use crate::orbit::{Orbit, TargetOrbit};
use crate::orientation::DatedFrame;
use crate::recorder::FlightLog;
use crate::state::{self, RIGID_BODY_DIM, STATE_DIM, State};
use crate::target_vehicle::TargetVehicle;
use crate::trajectory::{Observables, Sample};
use crate::vehicle::{Stage, Vehicle};
use flyer::{Flyer, SegmentEnd};
use termination::{EndReason, Termination};
use watch::AtmosphereLayers;

/// One engine of a stage shuts down `after_ignition_s` after the stage's ignition and the
/// others burn on: the stage's thrust and mass flow drop by one engine's. At least one engine
/// of the stage must remain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EngineFailure {
    /// The stage (0-based).
    pub stage: usize,
    pub after_ignition_s: f64,
}

/// A validated mission: everything a flight needs, in SI units, grouped as the scenario file
/// groups it: where it flies (`environment`), what flies (`vehicle`), how it is steered and
/// to what orbit (`guidance`), and how the run is computed and ended (`run`).
#[derive(Clone, Debug, PartialEq)]
pub struct Mission {
    pub name: String,
    pub environment: Environment,
    pub vehicle: Vehicle,
    pub guidance: MissionGuidance,
    pub run: RunSettings,
}

/// Where the vehicle flies: the planet, its air, the launch site and the state at t = 0.
#[derive(Clone, Debug, PartialEq)]
pub struct Environment {
    pub body: Body,
    pub atmosphere: AtmosphereModel,
    /// Factor on the atmosphere model's density and pressure (1: the model), for a denser or
    /// thinner day than the model's, as a Monte Carlo campaign disperses it. It acts wherever
    /// the flight uses the air: drag, ambient pressure and dynamic pressure. Guidance that
    /// models the air itself (the q limiter) keeps the model's: it is what the vehicle knows,
    /// not the day's air.
    pub density_scale: f64,
    pub launch: LaunchSite,
    /// Whether the launch azimuth was given or solved for the target inclination.
    pub launch_azimuth: LaunchAzimuth,
    /// Lift-off from the pad, or a given state.
    pub initial: InitialCondition,
    /// The lift-off epoch and the body's orientation at it (`[launch] epoch`); `None` for an
    /// undated flight. The body's `prime_meridian_at_t0_rad` is W(t₀) of this frame.
    pub dated: Option<DatedFrame>,
}

/// How the vehicle is steered, and to what: the laws, the limits they fly within, the target
/// orbit they aim for.
#[derive(Clone, Debug, PartialEq)]
pub struct MissionGuidance {
    /// One guidance law per stage, in firing order.
    pub laws: Vec<GuidanceLaw>,
    /// Throttle limits every stage's law flies within.
    pub throttle_limits: ThrottleLimits,
    /// Each stage's own throttle (`[stage.throttle]`: nominal setting, limits over the
    /// mission's), indexed as the stages; empty: every stage at its rated thrust within
    /// `throttle_limits`.
    pub stage_throttle: Vec<StageThrottle>,
    pub target: TargetOrbit,
    /// The vehicle waiting in orbit (`[target_vehicle]`), if any.
    pub target_vehicle: Option<TargetVehicle>,
    /// What counts as a safe orbit, and how PEG aborts to one.
    pub abort: AbortRules,
}

/// The mission's abort rules (the scenario's `[abort]` table): the lowest safe orbit, and
/// whether PEG re-targets to the best orbit still in reach when the target is not (the
/// scenario sets every PEG stage's [`crate::guidance::AbortToOrbit`] from these).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AbortRules {
    /// The abort-to-orbit family PEG re-targets along; `None`: no re-targeting.
    pub to_orbit: Option<AbortOrbit>,
    /// Lowest periapsis altitude of a safe orbit (m above the equatorial radius).
    pub safe_altitude_m: f64,
}

impl Default for AbortRules {
    /// No re-targeting; safe above 100 km.
    fn default() -> AbortRules {
        AbortRules {
            to_orbit: None,
            safe_altitude_m: 100e3,
        }
    }
}

/// How the run is computed and when it ends: the integrator, constants of the reports, the
/// output grid, the coast after cutoff, the end conditions, and the failure cases injected.
#[derive(Clone, Debug, PartialEq)]
pub struct RunSettings {
    pub integrator: ode::Options,
    /// Standard gravity for g-loads (m/s²).
    pub standard_gravity_m_s2: f64,
    /// Spacing of recorded samples (s).
    pub output_step_s: f64,
    /// Mission time to which the flight coasts after cutoff (s).
    pub coast_until_s: f64,
    /// Conditions that end the run wherever it is.
    pub end: EndConditions,
    /// Failure cases: engines that shut down in flight (none in a nominal mission).
    pub engine_failures: Vec<EngineFailure>,
}

/// Conditions that end a run before its own events do: powered or not, the flight stops at the
/// first of them (each a located event).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EndConditions {
    /// Mission time at which the run ends (s).
    pub time_s: Option<f64>,
    /// Altitude whose crossing, either way, ends the run (m).
    pub altitude_m: Option<f64>,
}

/// What to compute besides the summary.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FlyOptions {
    /// Record samples at this spacing (plus every event); `None` records events only.
    pub record_step_s: Option<f64>,
    /// Coast after cutoff until this mission time; `None` stops at cutoff.
    pub coast_until_s: Option<f64>,
}

impl FlyOptions {
    /// Summary and events only, ending at cutoff: the fastest flight.
    pub const SUMMARY_ONLY: FlyOptions = FlyOptions {
        record_step_s: None,
        coast_until_s: None,
    };
}

impl Mission {
    /// The equations of motion of this mission's vehicle: gravity, the given thrust, and drag
    /// when the vehicle has aerodynamics, in the atmosphere model's air (a flight flies in it
    /// at the mission's `density_scale`).
    pub fn equations_of_motion<'a>(
        &'a self,
        powered: Option<PoweredFlight<'a>>,
    ) -> EquationsOfMotion<'a> {
        EquationsOfMotion {
            body: &self.environment.body,
            powered,
            drag: self.vehicle.aerodynamics.as_ref().map(|aerodynamics| Drag {
                atmosphere: &self.environment.atmosphere,
                aerodynamics,
            }),
            rigid_body: self.vehicle.rigid_body.as_deref(),
        }
    }

    /// Whether the air enters the equations of motion: drag is on, or an engine's thrust
    /// depends on ambient pressure.
    pub fn air_in_dynamics(&self) -> bool {
        self.vehicle.aerodynamics.is_some()
            || self
                .vehicle
                .stages
                .iter()
                .any(Stage::feels_ambient_pressure)
    }

    /// The atmosphere's discontinuity altitudes that the flight must not straddle (m): all of
    /// them when the air is in the dynamics, none otherwise.
    pub fn air_boundaries_m(&self) -> Vec<f64> {
        if self.air_in_dynamics() {
            self.environment.atmosphere.discontinuities_m()
        } else {
            Vec::new()
        }
    }

    /// A fresh law for stage `k` (0-based): the scenario's, within the throttle limits.
    pub fn stage_guidance(&self, k: usize) -> Box<dyn Guidance> {
        let law = self.guidance.laws[k].build();
        if !self.guidance.stage_throttle.is_empty() {
            return self.stage_guidance_throttled(k, law);
        }
        if self.guidance.throttle_limits.is_empty() {
            return law;
        }
        Box::new(ThrottleLimited::new(
            law,
            self.guidance.throttle_limits,
            LimiterEnvironment {
                standard_gravity_m_s2: self.run.standard_gravity_m_s2,
                atmosphere: self.environment.atmosphere.clone(),
                aerodynamics: self.vehicle.aerodynamics.clone(),
            },
        ))
    }

    /// Stage `k`'s law at its own throttle: its nominal setting, its limits over the
    /// mission's; the law plans every stage's burn so ([`Guidance::plan_throttles`]).
    fn stage_guidance_throttled(&self, k: usize, mut law: Box<dyn Guidance>) -> Box<dyn Guidance> {
        let g0 = self.run.standard_gravity_m_s2;
        let stage_throttle = |i: usize| {
            let s = self
                .guidance
                .stage_throttle
                .get(i)
                .copied()
                .unwrap_or_default();
            (s.nominal, s.limits.over(&self.guidance.throttle_limits))
        };
        let planned: Vec<PlannedThrottle> = (0..self.vehicle.stages.len())
            .map(|i| {
                let (nominal, limits) = stage_throttle(i);
                PlannedThrottle {
                    nominal,
                    max_acceleration_m_s2: limits.max_g_load.map_or(f64::INFINITY, |n| n * g0),
                }
            })
            .collect();
        law.plan_throttles(&planned);
        let (nominal, limits) = stage_throttle(k);
        if limits.is_empty() && nominal == 1.0 {
            return law;
        }
        Box::new(ThrottleLimited::with_nominal(
            law,
            limits,
            nominal,
            LimiterEnvironment {
                standard_gravity_m_s2: g0,
                atmosphere: self.environment.atmosphere.clone(),
                aerodynamics: self.vehicle.aerodynamics.clone(),
            },
        ))
    }

    /// The launch-aligned inertial frame of this mission.
    pub fn launch_frame(&self) -> LaunchFrame {
        LaunchFrame::new(&self.environment.body, &self.environment.launch)
    }

    /// Options that record the whole run as the scenario asks.
    pub fn full_run(&self) -> FlyOptions {
        FlyOptions {
            record_step_s: Some(self.run.output_step_s),
            coast_until_s: Some(self.run.coast_until_s),
        }
    }

    /// The state at t = 0: on the pad at rest on the rotating surface, or the given one.
    pub fn initial_state(&self, frame: &LaunchFrame) -> State {
        let (r, v) = match self.environment.initial {
            InitialCondition::Pad => {
                let r = frame.site_position;
                (r, self.environment.body.angular_velocity().cross(&r))
            }
            InitialCondition::State {
                position_m,
                velocity_m_s,
            } => (position_m, velocity_m_s),
        };
        State {
            r,
            v,
            m: self.vehicle.ignition_mass_kg(0),
        }
    }

    /// Flies the mission: lift-off, then each stage's powered flight in firing order with
    /// staging (and any coast to ignition) between them, until guidance cuts off, the last
    /// stage burns out or the flight ends; then the coast the options ask for.
    pub fn fly(&self, options: &FlyOptions) -> Result<Flight, FlightError> {
        if self.vehicle.rigid_body.is_some() {
            self.fly_in_layout::<RIGID_BODY_DIM>(options)
        } else {
            self.fly_in_layout::<STATE_DIM>(options)
        }
    }

    /// The attitude at t = 0 of a rigid-body flight: the given Euler angles relative to the
    /// NED axes at the start (by default, on the pad, nose up with body z along the launch
    /// azimuth), and the given body rates.
    pub fn initial_attitude(&self, frame: &LaunchFrame) -> Option<Attitude> {
        let body = self.vehicle.rigid_body.as_ref()?;
        let r = self.initial_state(frame).r;
        let euler = body
            .initial_euler_321_ned_rad
            .unwrap_or(match self.environment.initial {
                InitialCondition::Pad => [
                    self.environment.launch.azimuth_rad,
                    std::f64::consts::FRAC_PI_2,
                    0.0,
                ],
                InitialCondition::State { .. } => [0.0; 3],
            });
        Some(Attitude::from_euler_321_ned(
            &self.environment.body.ned_rotation(&r),
            euler,
            body.initial_body_rates_rad_s,
        ))
    }

    /// [`Mission::fly`] with the integrated vector of `N` entries ([`crate::state`]'s layouts).
    fn fly_in_layout<const N: usize>(&self, options: &FlyOptions) -> Result<Flight, FlightError> {
        self.validate()?;
        if let Some(k) = self
            .guidance
            .laws
            .iter()
            .position(GuidanceLaw::needs_targeting)
        {
            return Err(FlightError::UnsolvedGuidance { stage: k + 1 });
        }
        let frame = self.launch_frame();
        let atmosphere = DensityScaled {
            model: &self.environment.atmosphere,
            scale: self.environment.density_scale,
        };
        let mut flyer = Flyer::<N> {
            mission: self,
            frame: &frame,
            obs: Observables {
                body: &self.environment.body,
                atmosphere: &atmosphere,
                launch: &frame,
                standard_gravity_m_s2: self.run.standard_gravity_m_s2,
                aerodynamics: self.vehicle.aerodynamics.as_ref(),
            },
            layers: AtmosphereLayers::new(
                self.air_boundaries_m(),
                self.environment.body.altitude_m(&frame.site_position),
            ),
            tags: Vec::new(),
            record_step_s: options.record_step_s,
            integrator: self.run.integrator.clone(),
            log: FlightLog::default(),
            t: 0.0,
            y: state::flight_vector(
                &self.initial_state(&frame),
                self.initial_attitude(&frame).as_ref(),
            ),
            stopped: None,
            handover: None,
            aero: self.vehicle.aerodynamics.as_ref(),
        };
        let first_stage = flyer.lift_off();
        let n_stages = self.vehicle.stages.len();
        let mut end = SegmentEnd::Burnout;
        let mut last_stage = first_stage;
        let mut meco: Option<Sample> = None;
        if n_stages == 0 {
            // An unpowered vehicle: one coast to the end of the run.
            let t_end = self.run.end.time_s.unwrap_or(self.run.coast_until_s);
            end = flyer.coast(0, t_end, false)?;
        }
        for k in 0..n_stages {
            if k > 0
                && let Some(coast) = flyer.stage(k)?
            {
                end = coast;
                break;
            }
            last_stage = k + 1;
            end = flyer.powered_stage(k)?;
            if k == 0 && !end.ends_flight() {
                meco = flyer.log.samples.last().cloned();
            }
            if end != SegmentEnd::Burnout {
                break;
            }
        }
        flyer.finish(end, last_stage, meco, options)
    }
}

impl<const N: usize> Flyer<'_, N> {
    /// Logs the start of the flight; returns the first stage (1-based; 0 without stages).
    fn lift_off(&mut self) -> usize {
        let (first_stage, first_phase) = match self.mission.guidance.laws.first() {
            Some(law) => (1, law.build().phase()),
            None => (0, Phase::Coast),
        };
        let start = self.sample_now(first_stage, first_phase);
        let label = match self.mission.environment.initial {
            InitialCondition::Pad => "lift-off",
            InitialCondition::State { .. } => "start (given state)",
        };
        self.log.event(EventKind::Liftoff, label, start);
        first_stage
    }

    /// The end of powered flight: the orbit at cutoff, the outcome, the coast after cutoff the
    /// options ask for, and the flight's record.
    fn finish(
        mut self,
        end: SegmentEnd,
        last_stage: usize,
        meco: Option<Sample>,
        options: &FlyOptions,
    ) -> Result<Flight, FlightError> {
        let m = self.mission;
        let n_stages = m.vehicle.stages.len();
        let cutoff_state = self.state();
        let orbit = Orbit::from_state(
            m.environment.body.gm_m3_s2,
            &cutoff_state.r,
            &cutoff_state.v,
        );
        let t_s = self.t;
        let powered = n_stages > 0 && !end.ends_flight();
        let seco = powered.then(|| self.sample_now(last_stage, Phase::Coast));
        let last = self.log.samples.last().cloned();
        let termination = match (end, &seco, &last) {
            (SegmentEnd::NoLiftoff { thrust_n, weight_n }, _, _) => {
                // The engines lit, the vehicle stayed: the timeline's first event says so.
                if let Some(first) = self.log.events.first_mut() {
                    first.label = "ignition on the pad (no lift-off)".to_string();
                }
                Termination::NoLiftoff { thrust_n, weight_n }
            }
            (SegmentEnd::Cutoff, Some(sample), _) => {
                let label = termination::cutoff_label(n_stages);
                self.log.event(EventKind::Cutoff, label, sample.clone());
                Termination::Cutoff {
                    t_s,
                    orbit: &orbit,
                    equatorial_radius_m: m.environment.body.equatorial_radius_m,
                }
            }
            (SegmentEnd::Burnout, _, _) => Termination::PropellantExhausted {
                t_s,
                stage: last_stage,
                periapsis_altitude_m: orbit.periapsis_radius_m
                    - m.environment.body.equatorial_radius_m,
            },
            (SegmentEnd::AttitudeLost { error_rad }, _, _) => Termination::AttitudeLost {
                t_s,
                stage: last_stage,
                error_rad,
            },
            (SegmentEnd::GuidanceFailed, _, _) => Termination::GuidanceFailed {
                t_s,
                // The law's last note says why.
                why: self
                    .log
                    .events
                    .iter()
                    .rev()
                    .find(|e| e.kind == EventKind::Guidance)
                    .map_or("no steering".to_string(), |e| e.label.clone()),
            },
            (SegmentEnd::Stopped | SegmentEnd::Elapsed, _, Some(last)) => {
                Termination::EndCondition {
                    t_s,
                    reason: self.stopped,
                    stage: if n_stages == 0 { 0 } else { last_stage },
                    last,
                }
            }
            _ => Termination::Impact {
                t_s,
                stage: last_stage,
                last: last.as_ref(),
            },
        };
        let (outcome, message) = termination.outcome();
        if let Some(t_end) = options.coast_until_s
            && matches!(end, SegmentEnd::Cutoff | SegmentEnd::Burnout)
            && t_end > self.t
        {
            self.coast(last_stage, t_end, false)?;
        }
        let end_label = termination::end_label(self.stopped);
        let mut log = self.log;
        if let Some(last) = log.samples.last().cloned()
            && log.events.last().map(|e| e.kind) != Some(EventKind::Impact)
        {
            log.event(EventKind::End, end_label, last);
        }
        if let Some(q) = log.max_q.clone() {
            log.event(EventKind::MaxDynamicPressure, "max Q", q);
        }
        log.events
            .sort_by(|a, b| a.sample.time_s.total_cmp(&b.sample.time_s));
        Ok(Flight {
            outcome,
            message,
            events: log.events,
            samples: log.samples,
            meco,
            seco,
            orbit,
            budget: DeltaVBudget {
                rotation_gain_m_s: m.initial_state(self.frame).v.norm(),
                final_speed_m_s: cutoff_state.v.norm(),
                ..log.budget
            },
            max_g: log.max_g.unwrap_or((0.0, 0.0)),
            max_q: log.max_q,
            unpowered_max_q: log.unpowered_max_q,
            aero: log.aero,
            stats: log.stats,
        })
    }
}
