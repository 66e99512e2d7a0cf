//! The mission and its flight: phases, staging and events, from lift-off to the end of the run.
//!
//! A flight is a sequence of segments. Each segment integrates smooth dynamics (one stage, one
//! guidance mode, or a coast) until the first of its terminal events: stage burnout, impact, or
//! an event of the guidance law (mode switch, cutoff). Every phase boundary is therefore a
//! located event and no integration step straddles a discontinuity. Reported figures come from
//! the state at the event that defines them.

use ode::{Direction, Event, EventFunction, Stop};

use crate::aerodynamics::Drag;
use crate::atmosphere::{Atmosphere, AtmosphereModel, DensityScaled};
use crate::body::Body;
use crate::dynamics::{EquationsOfMotion, PoweredFlight};
use crate::flight::{DeltaVBudget, EventKind, Flight, FlightError, Outcome};
use crate::guidance::{
    FlightContext, Guidance, GuidanceLaw, LimiterEnvironment, Phase, ThrottleLimited,
    ThrottleLimits, ThrottleMode, Transition,
};
use crate::launch::{InitialCondition, LaunchAzimuth, LaunchFrame, LaunchSite};
use crate::orbit::{Orbit, TargetOrbit};
use crate::recorder::{FlightLog, SegmentRecorder};
use crate::state::{self, STATE_DIM, State};
use crate::trajectory::{Observables, Sample};
use crate::vehicle::Vehicle;

/// Powered segments end at burnout long before this (s); it only bounds the integrator call.
const POWERED_TIME_LIMIT_S: f64 = 1e7;

/// One engine of a stage shuts down `after_ignition_s` after the stage's ignition and the
/// others burn on: the stage's thrust and mass flow drop by one engine's. At least one engine
/// of the stage must remain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EngineFailure {
    /// The stage (0-based).
    pub stage: usize,
    pub after_ignition_s: f64,
}

/// A validated mission: everything a flight needs, in SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct Mission {
    pub name: String,
    pub body: Body,
    pub atmosphere: AtmosphereModel,
    /// Factor on the atmosphere model's density and pressure (1: the model), for a denser or
    /// thinner day than the model's, as a Monte Carlo campaign disperses it. It acts wherever
    /// the flight uses the air: drag, ambient pressure and dynamic pressure. Guidance that
    /// models the air itself (the q limiter) keeps the model's: it is what the vehicle knows,
    /// not the day's air.
    pub density_scale: f64,
    /// Failure cases: engines that shut down in flight (none in a nominal mission).
    pub engine_failures: Vec<EngineFailure>,
    pub launch: LaunchSite,
    /// Whether the launch azimuth was given or solved for the target inclination.
    pub launch_azimuth: LaunchAzimuth,
    /// Lift-off from the pad, or a given state.
    pub initial: InitialCondition,
    pub target: TargetOrbit,
    pub vehicle: Vehicle,
    /// One guidance law per stage, in firing order.
    pub guidance: Vec<GuidanceLaw>,
    /// Throttle limits every stage's law flies within.
    pub throttle_limits: ThrottleLimits,
    pub integrator: ode::Options,
    /// Standard gravity for g-loads (m/s²).
    pub standard_gravity_m_s2: f64,
    /// Spacing of recorded samples (s).
    pub output_step_s: f64,
    /// Mission time to which the flight coasts after cutoff (s).
    pub coast_until_s: f64,
    /// Conditions that end the run wherever it is.
    pub end: EndConditions,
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

/// How one segment ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum SegmentEnd {
    /// The stage ran out of propellant.
    Burnout,
    /// Guidance cut the engines off.
    Cutoff,
    Impact,
    /// A coast reached its end time.
    Elapsed,
    /// One of the mission's end conditions was reached.
    Stopped,
}

/// Which watched event (or time) ended an integration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum SegmentStop {
    Burnout,
    Impact,
    /// The end condition's altitude was crossed.
    EndAltitude,
    /// The end condition's time was reached.
    EndTime,
    /// The segment's own end time was reached.
    Elapsed,
    /// Event `i` of the guidance law.
    Guidance(usize),
}

/// An event closure over a state vector.
struct StateEvent<F: Fn(f64, &State) -> f64>(F);

impl<F: Fn(f64, &State) -> f64> EventFunction<STATE_DIM> for StateEvent<F> {
    fn value(&self, t: f64, y: &[f64; STATE_DIM]) -> f64 {
        (self.0)(t, &State::from_vector(y))
    }
}

/// One flight in progress: where it is and what it has recorded.
struct Flyer<'a> {
    mission: &'a Mission,
    frame: &'a LaunchFrame,
    obs: Observables<'a>,
    record_step_s: Option<f64>,
    integrator: ode::Options,
    log: FlightLog,
    /// Where the vehicle is among the atmosphere's discontinuities.
    layers: AtmosphereLayers,
    t: f64,
    y: [f64; STATE_DIM],
    /// Why an end condition stopped the run, once one has.
    stopped: Option<String>,
}

/// The discontinuity altitudes of the atmosphere, when the air is in the equations of motion,
/// and the layer between them the vehicle is in. Each segment watches the two boundaries of
/// its layer (rising through the upper, falling through the lower) and continues in the next
/// layer when one is crossed, so no step straddles a jump of density or pressure. The layer
/// is tracked by crossings, not recomputed from the altitude, so a state located a rounding
/// error on the near side of a boundary does not fire it again.
struct AtmosphereLayers {
    boundaries_m: Vec<f64>,
    /// Number of boundaries below the vehicle.
    layer: usize,
}

impl AtmosphereLayers {
    fn new(boundaries_m: Vec<f64>, altitude_m: f64) -> AtmosphereLayers {
        let layer = boundaries_m.partition_point(|&b| b <= altitude_m);
        AtmosphereLayers {
            boundaries_m,
            layer,
        }
    }

    /// The boundary below (crossed falling) and above (crossed rising) the current layer.
    fn bounds(&self) -> (Option<f64>, Option<f64>) {
        let below = self.layer.checked_sub(1).map(|i| self.boundaries_m[i]);
        (below, self.boundaries_m.get(self.layer).copied())
    }
}

impl<'a> Flyer<'a> {
    fn state(&self) -> State {
        State::from_vector(&self.y)
    }

    /// Logs an event between segments and records its sample as a trajectory row, unless the
    /// last row already is that instant (the end of a coast to ignition).
    fn mark(&mut self, kind: EventKind, label: String, sample: Sample) {
        let recorded = self.log.samples.last().is_some_and(|s| {
            s.time_s == sample.time_s
                && s.stage == sample.stage
                && s.phase == sample.phase
                && s.state == sample.state
        });
        if !recorded {
            self.log.samples.push(sample.clone());
        }
        self.log.event(kind, label, sample);
    }

    /// The equations of one segment, in the flight's air (the model at the mission's density
    /// scale). `powered` may borrow a context shorter-lived than the flight (a stage after an
    /// engine-out).
    fn equations<'b>(&self, powered: Option<PoweredFlight<'b>>) -> EquationsOfMotion<'b>
    where
        'a: 'b,
    {
        let mut eom = self.mission.equations_of_motion(powered);
        if let Some(drag) = &mut eom.drag {
            drag.atmosphere = self.obs.atmosphere;
        }
        eom
    }

    /// Integrates one segment from the current state until `t_end` or the first of the
    /// terminal `events` (burnout, impact and the end conditions are always watched). Returns
    /// what stopped it and the sample at the segment's end. Segments before cutoff count in the
    /// Δv budget.
    fn segment(
        &mut self,
        eom: &EquationsOfMotion,
        labels: (usize, Phase),
        t_end: f64,
        in_budget: bool,
        guidance_events: &[Event<'_, STATE_DIM>],
    ) -> Result<(SegmentStop, Sample), FlightError> {
        let (stage, phase) = labels;
        let vehicle = &self.mission.vehicle;
        // A vehicle without stages (stage 0) never burns out.
        let burnout_mass = match stage.checked_sub(1) {
            Some(k) if k < vehicle.stages.len() => vehicle.burnout_mass_kg(k),
            _ => 0.0,
        };
        let body = &self.mission.body;
        let conditions = self.mission.end;
        let burnout = StateEvent(|_, s: &State| s.m - burnout_mass);
        let impact = StateEvent(|_, s: &State| body.altitude_m(&s.r));
        let end_altitude = conditions
            .altitude_m
            .map(|h| StateEvent(move |_, s: &State| body.altitude_m(&s.r) - h));
        let t_stop = conditions.time_s.map_or(t_end, |t| t.min(t_end));
        let mut base_events = vec![
            Event {
                function: &burnout,
                direction: Direction::Falling,
                terminal: true,
            },
            Event {
                function: &impact,
                direction: Direction::Falling,
                terminal: true,
            },
        ];
        if let Some(f) = &end_altitude {
            base_events.push(Event {
                function: f,
                direction: Direction::Either,
                terminal: true,
            });
        }
        let first_guidance = base_events.len();
        base_events.extend(guidance_events.iter().map(|e| Event {
            function: e.function,
            direction: e.direction,
            terminal: e.terminal,
        }));
        let first_layer_event = base_events.len();
        let mut rec = SegmentRecorder::new(
            &self.obs,
            eom,
            labels,
            (self.record_step_s, in_budget),
            self.t,
            &self.y,
        );
        let start = rec.sample(self.t, &self.y);
        // A segment that continues the previous one (same phase, same state) adds no row.
        let continues = self.log.samples.last().is_some_and(|s| {
            s.time_s == start.time_s && s.phase == start.phase && s.state == start.state
        });
        if !continues {
            self.log.samples.push(start);
        }
        let solution = loop {
            let (below, above) = self.layers.bounds();
            let lower =
                StateEvent(move |_, s: &State| body.altitude_m(&s.r) - below.unwrap_or(0.0));
            let upper =
                StateEvent(move |_, s: &State| body.altitude_m(&s.r) - above.unwrap_or(0.0));
            let mut events: Vec<Event<STATE_DIM>> = base_events
                .iter()
                .map(|e| Event {
                    function: e.function,
                    direction: e.direction,
                    terminal: e.terminal,
                })
                .collect();
            let watched: [(Option<f64>, &dyn EventFunction<STATE_DIM>, Direction); 2] = [
                (below, &lower, Direction::Falling),
                (above, &upper, Direction::Rising),
            ];
            for (bound, function, direction) in watched {
                if bound.is_some() {
                    events.push(Event {
                        function,
                        direction,
                        terminal: true,
                    });
                }
            }
            let solution = ode::integrate(
                eom,
                self.t,
                self.y,
                t_stop,
                &events,
                &self.integrator,
                &mut |step| rec.on_step(step),
            )
            .map_err(|source| FlightError::Integration {
                stage,
                phase: phase.name(),
                source,
            })?;
            self.integrator.initial_step = Some(solution.next_step);
            self.t = solution.t;
            self.y = solution.y;
            match solution.stop {
                // A layer boundary: carry on in the next layer, same segment.
                Stop::Event(i) if i >= first_layer_event => {
                    let fell = i == first_layer_event && below.is_some();
                    if fell {
                        self.layers.layer -= 1;
                    } else {
                        self.layers.layer += 1;
                    }
                    self.log.stats += solution.stats;
                    // A row at the crossing, where drag and pressure jump.
                    rec.push_sample(self.t, &self.y);
                }
                _ => break solution,
            }
        };
        self.log.stats += solution.stats;
        let end = rec.sample(self.t, &self.y);
        self.log.absorb(rec);
        self.log.samples.push(end.clone());
        let stop = match solution.stop {
            Stop::Event(0) => SegmentStop::Burnout,
            Stop::Event(1) => SegmentStop::Impact,
            Stop::Event(i) if i >= first_guidance => SegmentStop::Guidance(i - first_guidance),
            Stop::Event(_) => {
                let h = conditions.altitude_m.unwrap_or_default();
                self.stopped = Some(format!("altitude {:.3} km reached", h / 1e3));
                SegmentStop::EndAltitude
            }
            Stop::EndTime if t_stop < t_end || conditions.time_s == Some(t_end) => {
                self.stopped = Some("end time reached".to_string());
                SegmentStop::EndTime
            }
            Stop::EndTime => SegmentStop::Elapsed,
        };
        Ok((stop, end))
    }

    /// Unpowered flight of stage `stage` (1-based) until `t_end` or impact; `in_budget` for a
    /// coast before cutoff.
    fn coast(
        &mut self,
        stage: usize,
        t_end: f64,
        in_budget: bool,
    ) -> Result<SegmentEnd, FlightError> {
        let eom = self.equations(None);
        let (stop, end) = self.segment(&eom, (stage, Phase::Coast), t_end, in_budget, &[])?;
        Ok(match stop {
            SegmentStop::Impact => {
                self.log.event(EventKind::Impact, "impact", end);
                SegmentEnd::Impact
            }
            SegmentStop::EndAltitude | SegmentStop::EndTime => SegmentEnd::Stopped,
            _ => SegmentEnd::Elapsed,
        })
    }

    /// Powered flight of stage `k` (0-based) under its guidance law until burnout, cutoff or
    /// impact. Logs the phase changes, an engine-out and the end.
    fn powered_stage(&mut self, k: usize) -> Result<SegmentEnd, FlightError> {
        let m = self.mission;
        // Each engine failure of the stage is a time event of its own: from the n-th on, the
        // context (and so the dynamics and the guidance) sees the stage with n engines fewer.
        let mut failures_at: Vec<f64> = m
            .engine_failures
            .iter()
            .filter(|f| f.stage == k)
            .map(|f| self.t + f.after_ignition_s)
            .collect();
        failures_at.sort_by(f64::total_cmp);
        let degraded: Vec<Vehicle> = (1..=failures_at.len())
            .map(|lost| m.vehicle.with_engines_lost(k, lost))
            .collect();
        let mut lost = 0;
        let mut ctx = FlightContext {
            body: &m.body,
            launch: self.frame,
            target: &m.target,
            vehicle: &m.vehicle,
            stage_index: k,
            ignition_time_s: self.t,
        };
        let mut law = m.stage_guidance(k);
        let engine_out_label = |ctx: &FlightContext| {
            let all = m.vehicle.stages[k].engine_count;
            let left = ctx.stage().engine_count;
            format!("stage {}: engine out ({left} of {all} burning)", k + 1)
        };
        // Failures at ignition: the stage lights without those engines.
        while failures_at.get(lost).is_some_and(|&t| t <= self.t) {
            ctx.vehicle = &degraded[lost];
            lost += 1;
            let at = self
                .obs
                .sample(self.t, k + 1, law.phase(), &self.state(), None);
            self.log
                .event(EventKind::EngineOut, engine_out_label(&ctx), at);
        }
        let mut transition = law.start(self.t, &self.state(), &ctx);
        let mut logged: Option<Phase> = None;
        // A law within throttle limits starts at its own demand; only changes are logged.
        let mut logged_throttle = law.throttle_mode().map(|_| ThrottleMode::Demand);
        loop {
            let phase = law.phase();
            if transition == Transition::Cutoff {
                return Ok(SegmentEnd::Cutoff);
            }
            let (stop, end, engine_out_event) = {
                let law_ref: &dyn Guidance = law.as_ref();
                let eom = self.equations(Some(PoweredFlight {
                    guidance: law_ref,
                    ctx,
                    ambient: self.obs.atmosphere,
                }));
                let throttle = law_ref.throttle_mode();
                if logged != Some(phase) || logged_throttle != throttle {
                    let start = SegmentRecorder::new(
                        &self.obs,
                        &eom,
                        (k + 1, phase),
                        (None, false),
                        self.t,
                        &self.y,
                    )
                    .sample(self.t, &self.y);
                    if logged != Some(phase) {
                        self.log.event(
                            EventKind::PhaseStart(phase),
                            format!("stage {}: {}", k + 1, phase.name().replace('_', " ")),
                            start.clone(),
                        );
                        logged = Some(phase);
                    }
                    if let Some(mode) = throttle.filter(|_| logged_throttle != throttle) {
                        self.log.event(
                            EventKind::Throttle(mode),
                            format!("stage {}: {}", k + 1, mode.label()),
                            start,
                        );
                        logged_throttle = throttle;
                    }
                }
                let functions: Vec<_> = (0..law_ref.events().len())
                    .map(|i| StateEvent(move |t, s: &State| law_ref.event_value(i, t, s, &ctx)))
                    .collect();
                let mut events: Vec<Event<STATE_DIM>> = functions
                    .iter()
                    .zip(law_ref.events())
                    .map(|(f, direction)| Event {
                        function: f,
                        direction,
                        terminal: true,
                    })
                    .collect();
                let engine_out = failures_at
                    .get(lost)
                    .map(|&t_out| StateEvent(move |t, _: &State| t - t_out));
                // Its index among the segment's own events, after the law's.
                let engine_out_event = engine_out.as_ref().map(|function| {
                    events.push(Event {
                        function,
                        direction: Direction::Rising,
                        terminal: true,
                    });
                    events.len() - 1
                });
                let t_end = self.t + POWERED_TIME_LIMIT_S;
                let (stop, end) = self.segment(&eom, (k + 1, phase), t_end, true, &events)?;
                (stop, end, engine_out_event)
            };
            // A guidance event that lands on burnout (a steering table's last time equal to
            // the burn time) leaves a state at burnout mass, from which the burnout event could
            // not fire again: it is the burnout.
            let burnt_out = state::mass_kg(&self.y) <= m.vehicle.burnout_mass_kg(k);
            let stop = match stop {
                SegmentStop::Guidance(_) if burnt_out => SegmentStop::Burnout,
                other => other,
            };
            match stop {
                SegmentStop::Burnout => {
                    let label = if k + 1 == m.vehicle.stages.len() {
                        format!("stage {} propellant exhausted", k + 1)
                    } else if k == 0 {
                        "MECO (stage 1 burnout)".to_string()
                    } else {
                        format!("stage {} burnout", k + 1)
                    };
                    self.log.event(EventKind::Burnout, label, end);
                    return Ok(SegmentEnd::Burnout);
                }
                SegmentStop::Impact => {
                    self.log.event(EventKind::Impact, "impact", end);
                    return Ok(SegmentEnd::Impact);
                }
                SegmentStop::EndAltitude | SegmentStop::EndTime => return Ok(SegmentEnd::Stopped),
                SegmentStop::Guidance(i) if Some(i) == engine_out_event => {
                    ctx.vehicle = &degraded[lost];
                    lost += 1;
                    self.log
                        .event(EventKind::EngineOut, engine_out_label(&ctx), end);
                }
                SegmentStop::Guidance(i) => {
                    let state = self.state();
                    transition = law.on_event(i, self.t, &state, &ctx);
                    if transition == Transition::Continue {
                        transition = law.start(self.t, &state, &ctx);
                    }
                }
                SegmentStop::Elapsed => {
                    return Err(FlightError::NoEnd {
                        stage: k + 1,
                        phase: phase.name(),
                        time_s: self.t,
                    });
                }
            }
        }
    }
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
            body: &self.body,
            powered,
            drag: self.vehicle.aerodynamics.as_ref().map(|aerodynamics| Drag {
                atmosphere: &self.atmosphere,
                aerodynamics,
            }),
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
                .any(|s| s.engine.feels_ambient_pressure())
    }

    /// The atmosphere's discontinuity altitudes that the flight must not straddle (m): all of
    /// them when the air is in the dynamics, none otherwise.
    pub fn air_boundaries_m(&self) -> Vec<f64> {
        if self.air_in_dynamics() {
            self.atmosphere.discontinuities_m()
        } else {
            Vec::new()
        }
    }

    /// A fresh law for stage `k` (0-based): the scenario's, within the throttle limits.
    pub fn stage_guidance(&self, k: usize) -> Box<dyn Guidance> {
        let law = self.guidance[k].build();
        if self.throttle_limits.is_empty() {
            return law;
        }
        Box::new(ThrottleLimited::new(
            law,
            self.throttle_limits,
            LimiterEnvironment {
                standard_gravity_m_s2: self.standard_gravity_m_s2,
                atmosphere: self.atmosphere.clone(),
                aerodynamics: self.vehicle.aerodynamics.clone(),
            },
        ))
    }

    /// The launch-aligned inertial frame of this mission.
    pub fn launch_frame(&self) -> LaunchFrame {
        LaunchFrame::new(&self.body, &self.launch)
    }

    /// Options that record the whole run as the scenario asks.
    pub fn full_run(&self) -> FlyOptions {
        FlyOptions {
            record_step_s: Some(self.output_step_s),
            coast_until_s: Some(self.coast_until_s),
        }
    }

    /// The state at t = 0: on the pad at rest on the rotating surface, or the given one.
    pub fn initial_state(&self, frame: &LaunchFrame) -> State {
        let (r, v) = match self.initial {
            InitialCondition::Pad => {
                let r = frame.site_position;
                (r, self.body.angular_velocity().cross(&r))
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

    /// Flies the mission.
    pub fn fly(&self, options: &FlyOptions) -> Result<Flight, FlightError> {
        if let Some(k) = self.guidance.iter().position(GuidanceLaw::needs_targeting) {
            return Err(FlightError::UnsolvedGuidance { stage: k + 1 });
        }
        let frame = self.launch_frame();
        let atmosphere = DensityScaled {
            model: &self.atmosphere,
            scale: self.density_scale,
        };
        let mut flyer = Flyer {
            mission: self,
            frame: &frame,
            obs: Observables {
                body: &self.body,
                atmosphere: &atmosphere,
                launch: &frame,
                standard_gravity_m_s2: self.standard_gravity_m_s2,
                aerodynamics: self.vehicle.aerodynamics.as_ref(),
            },
            layers: AtmosphereLayers::new(
                self.air_boundaries_m(),
                self.body.altitude_m(&frame.site_position),
            ),
            record_step_s: options.record_step_s,
            integrator: self.integrator.clone(),
            log: FlightLog::default(),
            t: 0.0,
            y: self.initial_state(&frame).to_vector(),
            stopped: None,
        };
        let n_stages = self.vehicle.stages.len();
        let (first_stage, first_phase) = match self.guidance.first() {
            Some(law) => (1, law.build().phase()),
            None => (0, Phase::Coast),
        };
        let start = flyer
            .obs
            .sample(0.0, first_stage, first_phase, &flyer.state(), None);
        let label = match self.initial {
            InitialCondition::Pad => "lift-off",
            InitialCondition::State { .. } => "start (given state)",
        };
        flyer.log.event(EventKind::Liftoff, label, start);

        let mut end = SegmentEnd::Burnout;
        let mut last_stage = first_stage;
        let mut meco: Option<Sample> = None;
        if n_stages == 0 {
            // An unpowered vehicle: one coast to the end of the run.
            let t_end = self.end.time_s.unwrap_or(self.coast_until_s);
            end = flyer.coast(0, t_end, false)?;
        }
        for k in 0..n_stages {
            if k > 0 {
                // Drop the burnt-out stage; coast to ignition if the stage asks for it.
                let dropped = flyer
                    .obs
                    .sample(flyer.t, k, Phase::Coast, &flyer.state(), None);
                flyer.mark(
                    EventKind::Separation,
                    format!("stage {k} separation"),
                    dropped,
                );
                state::set_mass_kg(&mut flyer.y, self.vehicle.ignition_mass_kg(k));
                let delay = self.vehicle.stages[k].ignition_delay_s;
                if delay > 0.0 {
                    let coast = flyer.coast(k + 1, flyer.t + delay, true)?;
                    if matches!(coast, SegmentEnd::Impact | SegmentEnd::Stopped) {
                        end = coast;
                        break;
                    }
                }
                let lit = flyer
                    .obs
                    .sample(flyer.t, k + 1, Phase::Coast, &flyer.state(), None);
                flyer.mark(
                    EventKind::Ignition,
                    format!("stage {} ignition", k + 1),
                    lit,
                );
            }
            last_stage = k + 1;
            end = flyer.powered_stage(k)?;
            if k == 0 && !matches!(end, SegmentEnd::Impact | SegmentEnd::Stopped) {
                meco = flyer.log.samples.last().cloned();
            }
            if end != SegmentEnd::Burnout {
                break;
            }
        }

        // End of powered flight.
        let cutoff_state = flyer.state();
        let orbit = Orbit::from_state(self.body.gm_m3_s2, &cutoff_state.r, &cutoff_state.v);
        let periapsis_altitude_m = orbit.periapsis_radius_m - self.body.equatorial_radius_m;
        let t = flyer.t;
        let powered = n_stages > 0 && !matches!(end, SegmentEnd::Impact | SegmentEnd::Stopped);
        let seco = powered.then(|| {
            flyer
                .obs
                .sample(t, last_stage, Phase::Coast, &cutoff_state, None)
        });
        let (outcome, message) = match end {
            SegmentEnd::Cutoff => {
                let label = if n_stages > 1 {
                    "SECO (guidance cutoff)"
                } else {
                    "cutoff"
                };
                let sample = seco.clone().expect("cutoff has a state");
                flyer.log.event(EventKind::Cutoff, label, sample);
                if periapsis_altitude_m > 0.0 {
                    let apo = (orbit.apoapsis_radius_m - self.body.equatorial_radius_m) / 1e3;
                    (
                        Outcome::Orbit,
                        format!(
                            "orbit reached: cutoff at t = {t:.3} s, {:.3} × {apo:.3} km",
                            periapsis_altitude_m / 1e3
                        ),
                    )
                } else {
                    (
                        Outcome::Impact,
                        format!(
                            "cutoff at t = {t:.3} s on a suborbital trajectory \
                             (periapsis {:.3} km): the vehicle falls back",
                            periapsis_altitude_m / 1e3
                        ),
                    )
                }
            }
            SegmentEnd::Burnout => (
                Outcome::PropellantExhausted,
                format!(
                    "stage {last_stage} propellant exhausted at t = {t:.3} s before the target \
                     energy; periapsis {:.3} km",
                    periapsis_altitude_m / 1e3
                ),
            ),
            SegmentEnd::Stopped | SegmentEnd::Elapsed => {
                let sample = flyer.log.samples.last().expect("a segment records its end");
                let during = if n_stages == 0 {
                    "unpowered".to_string()
                } else {
                    format!(
                        "stage {last_stage} ({})",
                        sample.phase.name().replace('_', " ")
                    )
                };
                (
                    Outcome::EndCondition,
                    format!(
                        "{} at t = {t:.3} s ({during}): altitude {:.3} km, {:.3} m/s relative to \
                         the planet",
                        flyer.stopped.as_deref().unwrap_or("end of run"),
                        sample.altitude_m / 1e3,
                        sample.velocity_ned_m_s.norm()
                    ),
                )
            }
            SegmentEnd::Impact => {
                let phase = flyer
                    .log
                    .samples
                    .last()
                    .map_or("flight", |s| s.phase.name());
                (
                    Outcome::Impact,
                    format!(
                        "impact at t = {t:.3} s during stage {last_stage} ({})",
                        phase.replace('_', " ")
                    ),
                )
            }
        };

        if let Some(t_end) = options.coast_until_s
            && matches!(end, SegmentEnd::Cutoff | SegmentEnd::Burnout)
            && t_end > flyer.t
        {
            flyer.coast(last_stage, t_end, false)?;
        }
        let end_label = match &flyer.stopped {
            Some(why) => format!("end of run: {why}"),
            None => "end of run".to_string(),
        };
        let mut log = flyer.log;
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
                rotation_gain_m_s: self.initial_state(&frame).v.norm(),
                final_speed_m_s: cutoff_state.v.norm(),
                ..log.budget
            },
            max_g: log.max_g.unwrap_or((0.0, 0.0)),
            max_q: log.max_q,
            aero: log.aero,
            stats: log.stats,
        })
    }
}
