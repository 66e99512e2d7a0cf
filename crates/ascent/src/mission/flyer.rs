//! One flight in progress: the state, what it has recorded, and the integration of one segment
//! with the events it watches.

use ode::{Direction, Event, EventFunction, Stop};

use super::watch::{
    AtmosphereLayers, ClockEvent, Own, SegmentStop, StateEvent, VectorEvent, Watch, terminal,
};
use super::{EndReason, Mission};
use crate::aerodynamics::Aerodynamics;
use crate::dynamics::{EquationsOfMotion, PoweredFlight};
use crate::flight::{EventKind, FlightError};
use crate::guidance::{Handover, Phase};
use crate::launch::LaunchFrame;
use crate::recorder::{CallSteps, FlightLog, Flown, SegmentRecorder};
use crate::state::{self, State};
use crate::trajectory::{Observables, Sample};

/// How a phase of the flight (a powered stage, a coast) ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum SegmentEnd {
    /// The first stage's full thrust on the pad does not exceed the vehicle's weight there
    /// (N): the vehicle never leaves the ground.
    NoLiftoff {
        thrust_n: f64,
        weight_n: f64,
    },
    /// The stage ran out of propellant.
    Burnout,
    /// Guidance cut the engines off.
    Cutoff,
    Impact,
    /// A coast reached its end time.
    Elapsed,
    /// One of the mission's end conditions was reached.
    Stopped,
    /// The guidance law could not steer on (its last note says why).
    GuidanceFailed,
    /// The attitude error reached the controller's limit (rad).
    AttitudeLost {
        error_rad: f64,
    },
}

impl SegmentEnd {
    /// The flight is over: the vehicle hit the surface or an end condition stopped the run.
    pub(super) fn ends_flight(self) -> bool {
        matches!(
            self,
            SegmentEnd::Impact
                | SegmentEnd::Stopped
                | SegmentEnd::NoLiftoff { .. }
                | SegmentEnd::GuidanceFailed
                | SegmentEnd::AttitudeLost { .. }
        )
    }
}

/// One flight in progress: where it is and what it has recorded.
pub(super) struct Flyer<'a, const N: usize> {
    pub(super) mission: &'a Mission,
    pub(super) frame: &'a LaunchFrame,
    pub(super) obs: Observables<'a>,
    pub(super) record_step_s: Option<f64>,
    pub(super) integrator: ode::Options,
    pub(super) log: FlightLog,
    /// Where the vehicle is among the atmosphere's discontinuities.
    pub(super) layers: AtmosphereLayers,
    /// The meanings of one integrator call's events, in order (scratch, reused by every call).
    pub(super) tags: Vec<Watch>,
    pub(super) t: f64,
    pub(super) y: [f64; N],
    /// Which end condition stopped the run, once one has.
    pub(super) stopped: Option<EndReason>,
    /// What the last stage's law handed over at its burnout, for the next stage's.
    pub(super) handover: Option<Handover>,
    /// The aerodynamics of the current configuration (stage, booster groups attached).
    pub(super) aero: Option<&'a Aerodynamics>,
}

impl<'a, const N: usize> Flyer<'a, N> {
    pub(super) fn state(&self) -> State {
        State::from_vector(&self.y)
    }

    /// Flies on with the aerodynamics of a new configuration (when the vehicle has drag).
    pub(super) fn set_aero(&mut self, aero: Option<&'a Aerodynamics>) {
        if self.mission.vehicle.aerodynamics.is_some() {
            self.aero = aero;
            self.obs.aerodynamics = aero;
        }
    }

    /// The sample of the current state, labelled with a stage and phase (no steering).
    pub(super) fn sample_now(&self, stage: usize, phase: Phase) -> Sample {
        let state = self.state();
        let mut sample = self.obs.sample(self.t, stage, phase, &state, None);
        sample.attitude = state::attitude(&self.y).map(|a| self.obs.attitude(&state, &a));
        sample
    }

    /// Logs an event between segments and records its sample as a trajectory row, unless the
    /// last row already is that instant (the end of a coast to ignition).
    pub(super) fn mark(&mut self, kind: EventKind, label: String, sample: Sample) {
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
    pub(super) fn equations<'b>(&self, powered: Option<PoweredFlight<'b>>) -> EquationsOfMotion<'b>
    where
        'a: 'b,
    {
        let mut eom = self.mission.equations_of_motion(powered);
        if let Some(drag) = &mut eom.drag {
            drag.atmosphere = self.obs.atmosphere;
            if let Some(aero) = self.aero {
                drag.aerodynamics = aero;
            }
        }
        eom
    }

    /// Integrates one segment from the current state until `t_end` or the first of the
    /// terminal events: burnout, impact and the end conditions, always watched, and the
    /// segment's `own` (a guidance law's, an engine failure). The atmosphere's layer
    /// boundaries are watched too and crossed without ending the segment. Returns what stopped
    /// it and the sample at the segment's end. Segments before cutoff count in the Δv budget.
    pub(super) fn segment(
        &mut self,
        eom: &EquationsOfMotion,
        labels: (usize, Phase),
        t_end: f64,
        in_budget: bool,
        own: &Own,
    ) -> Result<(SegmentStop, Sample), FlightError> {
        let mut rec = match self.open(eom, labels, in_budget) {
            Ok(rec) => rec,
            Err(end) => return Ok((SegmentStop::Watched(Watch::Impact), *end)),
        };
        let watch = self.integrate(&mut rec, eom, t_end, own)?;
        let end = self.close(rec, &Flown::at(eom, self.t, &self.y));
        Ok((self.stop(watch, t_end), end))
    }

    /// Opens a span of the recorder at the current state, its first row unless it continues
    /// the last (same phase, same state). The surface is a located event in every phase. A
    /// falling crossing fires only from a positive altitude, so a span that starts on (or a
    /// rounding error below) the surface going down has already impacted: it ends where it
    /// starts, `Err` with the sample there.
    pub(super) fn open(
        &mut self,
        eom: &EquationsOfMotion,
        labels: (usize, Phase),
        in_budget: bool,
    ) -> Result<SegmentRecorder<'a, N>, Box<Sample>> {
        let mut rec = SegmentRecorder::new(
            self.obs,
            eom,
            labels,
            (self.record_step_s, in_budget),
            self.t,
            &self.y,
        );
        let start = rec.sample(eom, self.t, &self.y);
        let continues = self.log.samples.last().is_some_and(|s| {
            s.time_s == start.time_s && s.phase == start.phase && s.state == start.state
        });
        if !continues {
            self.log.samples.push(start.clone());
        }
        if self.descending_on_surface() {
            rec.settle(eom, &CallSteps::default());
            self.log.absorb(rec);
            return Err(Box::new(self.log.samples.last().cloned().unwrap_or(start)));
        }
        Ok(rec)
    }

    /// Integrates from the current state under `eom`, recording into `rec`, until `t_end` or
    /// the first of the terminal events: burnout, impact and the end conditions, always
    /// watched, and `own` (a guidance law's, an engine failure). The atmosphere's layer
    /// boundaries are watched too and crossed without stopping. Returns the event that
    /// stopped it, `None` at the end time; the peaks found are settled under `eom`.
    pub(super) fn integrate(
        &mut self,
        rec: &mut SegmentRecorder<'a, N>,
        eom: &EquationsOfMotion,
        t_end: f64,
        own: &Own,
    ) -> Result<Option<Watch>, FlightError> {
        let (stage, phase) = rec.labels();
        let vehicle = &self.mission.vehicle;
        // A vehicle without stages (stage 0) never burns out.
        let burnout_mass = match stage.checked_sub(1) {
            Some(k) if k < vehicle.stages.len() => vehicle.burnout_mass_kg(k),
            _ => 0.0,
        };
        let body = &self.mission.environment.body;
        let conditions = self.mission.run.end;
        let burnout = StateEvent(|_, s: &State| s.m - burnout_mass);
        let impact = StateEvent(|_, s: &State| body.altitude_m(&s.r));
        let end_altitude = conditions
            .altitude_m
            .map(|h| StateEvent(move |_, s: &State| body.altitude_m(&s.r) - h));
        let clocks = own
            .clocks
            .map(|c| c.map(|(watch, t_c)| (watch, ClockEvent(t_c))));
        let attitude_lost = own.attitude_limit_rad.map(|limit| {
            VectorEvent(move |t, y: &[f64; N]| eom.attitude_error_at(t, y).unwrap_or(0.0) - limit)
        });
        let t_stop = conditions.time_s.map_or(t_end, |t| t.min(t_end));
        // The events' meanings, in the table's order (kept from call to call: no allocation).
        let mut tags = std::mem::take(&mut self.tags);
        // The steps around the peaks, which live as long as the equations that flew them.
        let mut steps = CallSteps::default();
        let watch = loop {
            let layers = self.layers.watches();
            let boundary = |w: Option<Watch>| match w {
                Some(Watch::AirLayer { boundary_m, .. }) => boundary_m,
                _ => 0.0,
            };
            let (below, above) = (boundary(layers[0]), boundary(layers[1]));
            let lower = StateEvent(move |_, s: &State| body.altitude_m(&s.r) - below);
            let upper = StateEvent(move |_, s: &State| body.altitude_m(&s.r) - above);
            let layer_functions: [&dyn EventFunction<N>; 2] = [&lower, &upper];
            // The events and, in `tags`, what each means.
            tags.clear();
            let mut events: Vec<Event<N>> = Vec::with_capacity(9 + own.law.len());
            macro_rules! watch_for {
                ($watch:expr, $event:expr) => {{
                    tags.push($watch);
                    events.push($event);
                }};
            }
            watch_for!(Watch::Burnout, terminal(&burnout, Direction::Falling));
            watch_for!(Watch::Impact, terminal(&impact, Direction::Falling));
            if let Some(f) = &end_altitude {
                watch_for!(Watch::EndAltitude, terminal(f, Direction::Either));
            }
            for (i, (function, &direction)) in own.law.iter().zip(own.directions).enumerate() {
                watch_for!(Watch::Guidance(i), terminal(function, direction));
            }
            for (watch, function) in clocks.iter().flatten() {
                watch_for!(*watch, terminal(function, Direction::Rising));
            }
            if let Some(function) = &attitude_lost {
                watch_for!(Watch::AttitudeLost, terminal(function, Direction::Rising));
            }
            for (watch, function) in layers.into_iter().zip(layer_functions) {
                if let Some(watch @ Watch::AirLayer { direction, .. }) = watch {
                    watch_for!(watch, terminal(function, direction));
                }
            }
            let solution = ode::integrate(
                eom,
                self.t,
                self.y,
                t_stop,
                &events,
                &self.integrator,
                &mut |step| rec.on_step(eom, step, &mut steps),
            )
            .map_err(|source| FlightError::Integration {
                stage,
                phase: phase.name(),
                source,
            })?;
            self.integrator.initial_step = Some(solution.next_step);
            self.t = solution.t;
            self.y = solution.y;
            self.log.stats += solution.stats;
            match solution.stop {
                Stop::Event(i) => match tags[i] {
                    // A layer boundary: carry on in the next layer, same segment.
                    Watch::AirLayer { direction, .. } => {
                        self.layers.cross(direction);
                        // A row at the crossing, where drag and pressure jump.
                        rec.push_sample(eom, self.t, &self.y);
                    }
                    watch => break Some(watch),
                },
                Stop::EndTime => break None,
            }
        };
        self.tags = tags;
        rec.settle(eom, &steps);
        Ok(watch)
    }

    /// Closes a span at the current state: its record absorbed, and the row at its end, as
    /// `flown` (what the span's law flew there).
    pub(super) fn close(&mut self, rec: SegmentRecorder<'a, N>, flown: &Flown) -> Sample {
        let end = flown.sample(&self.obs, rec.labels(), self.t, &self.y);
        self.log.absorb(rec);
        self.log.samples.push(end.clone());
        end
    }

    /// What stopped an integration that ended on `watch` (`None`: at its end time, `t_end`
    /// or the end condition's time); an end condition is remembered as the run's end.
    pub(super) fn stop(&mut self, watch: Option<Watch>, t_end: f64) -> SegmentStop {
        let conditions = self.mission.run.end;
        let t_stop = conditions.time_s.map_or(t_end, |t| t.min(t_end));
        match watch {
            Some(Watch::EndAltitude) => {
                self.stopped = Some(EndReason::Altitude {
                    altitude_m: conditions.altitude_m.unwrap_or_default(),
                });
                SegmentStop::Watched(Watch::EndAltitude)
            }
            Some(watch) => SegmentStop::Watched(watch),
            None if t_stop < t_end || conditions.time_s == Some(t_end) => {
                self.stopped = Some(EndReason::Time);
                SegmentStop::Watched(Watch::EndTime)
            }
            None => SegmentStop::Elapsed,
        }
    }

    /// Whether the vehicle is on or below the surface (altitude ≤ 0) with its altitude
    /// decreasing. The altitude is a function of the inertial position alone (the reference
    /// ellipsoid is symmetric about the spin axis), so its rate is ∇h · v; it is read as the
    /// change of h over a millisecond of straight-line motion, which is zero to rounding for a
    /// vehicle at rest on the rotating pad.
    fn descending_on_surface(&self) -> bool {
        let body = &self.mission.environment.body;
        let s = self.state();
        let h = body.altitude_m(&s.r);
        const DT_S: f64 = 1e-3;
        h <= 0.0 && body.altitude_m(&(s.r + s.v * DT_S)) < h
    }

    /// Unpowered flight of stage `stage` (1-based) until `t_end` or impact; `in_budget` for a
    /// coast before cutoff.
    pub(super) fn coast(
        &mut self,
        stage: usize,
        t_end: f64,
        in_budget: bool,
    ) -> Result<SegmentEnd, FlightError> {
        let eom = self.equations(None);
        let (stop, end) = self.segment(
            &eom,
            (stage, Phase::Coast),
            t_end,
            in_budget,
            &Own::default(),
        )?;
        Ok(match stop {
            SegmentStop::Watched(Watch::Impact) => {
                self.log.event(EventKind::Impact, "impact", end);
                SegmentEnd::Impact
            }
            SegmentStop::Watched(Watch::EndAltitude | Watch::EndTime) => SegmentEnd::Stopped,
            _ => SegmentEnd::Elapsed,
        })
    }

    /// Staging before stage `k` (0-based, k ≥ 1): drops the burnt-out stage, coasts to
    /// ignition if the stage asks for it and lights it. Returns how the coast ended when the
    /// flight ended during it.
    pub(super) fn stage(&mut self, k: usize) -> Result<Option<SegmentEnd>, FlightError> {
        let vehicle = &self.mission.vehicle;
        let dropped = self.sample_now(k, Phase::Coast);
        self.mark(
            EventKind::Separation,
            format!("stage {k} separation"),
            dropped,
        );
        state::set_mass_kg(&mut self.y, vehicle.ignition_mass_kg(k));
        let attached = vec![true; vehicle.stages[k].boosters.len()];
        self.set_aero(self.mission.vehicle.aerodynamics_in(k, &attached));
        let delay = vehicle.stages[k].ignition_delay_s;
        if delay > 0.0 {
            let coast = self.coast(k + 1, self.t + delay, true)?;
            if coast.ends_flight() {
                return Ok(Some(coast));
            }
        }
        let lit = self.sample_now(k + 1, Phase::Coast);
        self.mark(
            EventKind::Ignition,
            format!("stage {} ignition", k + 1),
            lit,
        );
        Ok(None)
    }
}
