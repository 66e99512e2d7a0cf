//! Powered flight of one stage under its guidance law: the engine-failure schedule, the
//! phase and throttle-mode log, and the loop over the law's segments until burnout, cutoff or
//! the end of the flight.

use ode::Direction;

use super::flyer::{Flyer, SegmentEnd};
use super::termination;
use super::watch::{LawEvent, Own, SegmentStop, Watch};
use super::{EngineFailure, Mission};
use crate::atmosphere::{Atmosphere, DensityScaled};
use crate::dynamics::PoweredFlight;
use crate::flight::{EventKind, FlightError};
use crate::guidance::{FlightContext, Guidance, Phase, ThrottleMode, Transition};
use crate::launch::InitialCondition;
use crate::recorder::{FlightLog, Flown, SegmentRecorder, sample_at};
use crate::state;
use crate::trajectory::Sample;
use crate::vehicle::Vehicle;

/// The law events held without an allocation (more are allocated).
const INLINE_LAW_EVENTS: usize = 8;

/// Powered segments end at burnout long before this (s); it only bounds the integrator call.
const POWERED_TIME_LIMIT_S: f64 = 1e7;

/// The engine failures of one stage: the mission times at which its engines go out, in order.
/// From the n-th failure on, the flight context (and so the dynamics and the guidance) sees
/// the stage with n engines fewer.
struct FailureSchedule {
    times_s: Vec<f64>,
}

impl FailureSchedule {
    /// The schedule of stage `k` (0-based) lit at `ignition_s`.
    fn new(mission: &Mission, k: usize, ignition_s: f64) -> FailureSchedule {
        let mut times_s: Vec<f64> = mission
            .run
            .engine_failures
            .iter()
            .filter(|f: &&EngineFailure| f.stage == k)
            .map(|f| ignition_s + f.after_ignition_s)
            .collect();
        times_s.sort_by(f64::total_cmp);
        FailureSchedule { times_s }
    }

    /// The time of the next failure once `lost` engines are out.
    fn next_s(&self, lost: usize) -> Option<f64> {
        self.times_s.get(lost).copied()
    }
}

/// What a stage drops during its burn, besides its propellant.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Drop {
    /// Booster group `i` of the stage separates.
    Booster(usize),
    /// Jettison `i` of the stage.
    Jettison(usize),
}

/// The drops of one stage (booster separations and jettisons) at their mission times, in
/// order, and the corners of its boosters' thrust (times where a curve bends or jumps). Both
/// are time events: a drop changes the mass exactly there, a corner only ends the step there.
struct DropSchedule {
    drops: Vec<(f64, Drop)>,
    corners_s: Vec<f64>,
}

impl DropSchedule {
    /// The schedule of stage `k` (0-based) lit at `ignition_s`.
    fn new(mission: &Mission, k: usize, ignition_s: f64) -> DropSchedule {
        let stage = &mission.vehicle.stages[k];
        let mut drops: Vec<(f64, Drop)> = stage
            .boosters
            .iter()
            .enumerate()
            .map(|(i, b)| {
                (
                    ignition_s + b.separation_after_ignition_s(),
                    Drop::Booster(i),
                )
            })
            .chain(
                stage
                    .jettisons
                    .iter()
                    .enumerate()
                    .map(|(i, j)| (ignition_s + j.after_ignition_s, Drop::Jettison(i))),
            )
            .collect();
        drops.sort_by(|a, b| a.0.total_cmp(&b.0));
        // A corner after the group's separation is no corner of the flight.
        let mut corners_s: Vec<f64> = stage
            .boosters
            .iter()
            .flat_map(|b| {
                let separation = b.separation_after_ignition_s();
                b.corners_s().into_iter().filter(move |&c| c < separation)
            })
            .map(|c| ignition_s + c)
            .collect();
        corners_s.sort_by(f64::total_cmp);
        corners_s.dedup();
        DropSchedule { drops, corners_s }
    }

    /// The stack once `lost` engines of stage `k` are out and the first `done` drops made: the
    /// vehicle the flight context holds.
    fn vehicle(&self, mission: &Mission, k: usize, lost: usize, done: usize) -> Vehicle {
        let mut vehicle = if lost == 0 {
            mission.vehicle.clone()
        } else {
            mission.vehicle.with_engines_lost(k, lost)
        };
        if done == 0 {
            return vehicle;
        }
        let stage = &mut vehicle.stages[k];
        let gone = &self.drops[..done];
        let boosters = std::mem::take(&mut stage.boosters);
        stage.boosters = boosters
            .into_iter()
            .enumerate()
            .filter(|(i, _)| !gone.iter().any(|d| d.1 == Drop::Booster(*i)))
            .map(|(_, b)| b)
            .collect();
        let jettisons = std::mem::take(&mut stage.jettisons);
        stage.jettisons = jettisons
            .into_iter()
            .enumerate()
            .filter(|(i, _)| !gone.iter().any(|d| d.1 == Drop::Jettison(*i)))
            .map(|(_, j)| j)
            .collect();
        vehicle
    }

    /// Which of the stage's booster groups are still attached after `done` drops.
    fn attached(&self, mission: &Mission, k: usize, done: usize) -> Vec<bool> {
        let gone = &self.drops[..done];
        (0..mission.vehicle.stages[k].boosters.len())
            .map(|i| !gone.iter().any(|d| d.1 == Drop::Booster(i)))
            .collect()
    }
}

/// Every stack a stage's flight may hold: one per (engines lost, drops made), built at
/// ignition so the flight context can borrow them; the mission's own vehicle for none.
struct Configurations<'a> {
    base: &'a Vehicle,
    /// `vehicles[lost][done]`, `None` at (0, 0): the mission's vehicle.
    vehicles: Vec<Vec<Option<Vehicle>>>,
}

impl<'a> Configurations<'a> {
    fn new(
        mission: &'a Mission,
        k: usize,
        failures: &FailureSchedule,
        drops: &DropSchedule,
    ) -> Configurations<'a> {
        let vehicles = (0..=failures.times_s.len())
            .map(|lost| {
                (0..=drops.drops.len())
                    .map(|done| (lost + done > 0).then(|| drops.vehicle(mission, k, lost, done)))
                    .collect()
            })
            .collect();
        Configurations {
            base: &mission.vehicle,
            vehicles,
        }
    }

    fn at(&self, lost: usize, done: usize) -> &Vehicle {
        self.vehicles[lost][done].as_ref().unwrap_or(self.base)
    }
}

/// The law's phase and throttle mode as the timeline last showed them: only changes are
/// logged (a law within throttle limits starts at its own demand).
/// How one integrator call of a stage's powered flight ended.
enum CallEnd {
    /// The span ended: what stopped it and the row at its end.
    Closed(SegmentStop, Box<Sample>),
    /// The law's clock event (a guidance cycle) with nothing else due: the span stays open if
    /// the cycle turns out quiet. `before` is what the law flew there, `law_events` its events.
    Cycle {
        event: usize,
        before: Flown,
        law_events: Vec<Direction>,
    },
}

struct ModeLog {
    phase: Option<Phase>,
    throttle: Option<ThrottleMode>,
}

impl ModeLog {
    fn new(law: &dyn Guidance) -> ModeLog {
        ModeLog {
            phase: None,
            throttle: law.throttle_mode().map(|_| ThrottleMode::Demand),
        }
    }

    /// Whether the law's phase or throttle mode differs from the one logged.
    fn changed(&self, phase: Phase, throttle: Option<ThrottleMode>) -> bool {
        self.phase != Some(phase) || self.throttle != throttle
    }

    /// Logs the phase start and the throttle mode of stage `k` (0-based) that changed, at
    /// `start`.
    fn log(
        &mut self,
        log: &mut FlightLog,
        k: usize,
        (phase, throttle): (Phase, Option<ThrottleMode>),
        start: Sample,
    ) {
        if self.phase != Some(phase) {
            log.event(
                EventKind::PhaseStart(phase),
                format!("stage {}: {}", k + 1, phase.name().replace('_', " ")),
                start.clone(),
            );
            self.phase = Some(phase);
        }
        if let Some(mode) = throttle.filter(|_| self.throttle != throttle) {
            log.event(
                EventKind::Throttle(mode),
                format!("stage {}: {}", k + 1, mode.label()),
                start,
            );
            self.throttle = throttle;
        }
    }
}

impl Mission {
    /// Stage 1's full thrust at the pad's ambient pressure with `vehicle`'s engines (this
    /// mission's vehicle, or it with engines lost) and the stack's weight on the rotating pad
    /// (N): m |g − ω × (ω × r)|, gravity less the centripetal acceleration the ground already
    /// gives it. The vehicle lifts off when the thrust exceeds the weight.
    pub fn pad_thrust_and_weight_n(&self, vehicle: &Vehicle) -> (f64, f64) {
        let stage = &vehicle.stages[0];
        let s = self.initial_state(&self.launch_frame());
        let body = &self.environment.body;
        let feels_pressure = stage.feels_ambient_pressure();
        let pressure = if feels_pressure {
            let air = DensityScaled {
                model: &self.environment.atmosphere,
                scale: self.environment.density_scale,
            };
            air.air(body.altitude_m(&s.r)).pressure_pa
        } else {
            0.0
        };
        let omega = body.angular_velocity();
        let apparent = body.gravity(&s.r) - omega.cross(&omega.cross(&s.r));
        let boosters: f64 = stage
            .boosters
            .iter()
            .map(|b| b.thrust_at_n(pressure, 0.0))
            .sum();
        (
            stage.thrust_at_n(pressure, 1.0) + boosters,
            s.m * apparent.norm(),
        )
    }
}

impl<'a, const N: usize> Flyer<'a, N> {
    /// Makes drop `i` of stage `k`'s schedule (lit at `ignition_s`) now: the mass falls by
    /// what it drops (a booster group's dry mass and unburnt propellant, from its analytic
    /// burn at the located time; a jettison's mass), and the timeline logs it with the state
    /// before the drop.
    fn drop(&mut self, k: usize, drops: &DropSchedule, i: usize, ignition_s: f64, phase: Phase) {
        let stage = &self.mission.vehicle.stages[k];
        let (kind, mass, label) = match drops.drops[i].1 {
            Drop::Booster(g) => {
                let b = &stage.boosters[g];
                let mass = b.dropped_mass_kg(self.t - ignition_s);
                let label = format!(
                    "stage {}: {} separation ({} dropped, {:.1} kg)",
                    k + 1,
                    b.name,
                    b.count,
                    mass
                );
                (EventKind::BoosterSeparation, mass, label)
            }
            Drop::Jettison(j) => {
                let jet = &stage.jettisons[j];
                let label = format!(
                    "stage {}: {} jettison ({:.1} kg)",
                    k + 1,
                    jet.name,
                    jet.mass_kg
                );
                (EventKind::Jettison, jet.mass_kg, label)
            }
        };
        let before = self.sample_now(k + 1, phase);
        self.mark(kind, label, before);
        let m = state::mass_kg(&self.y) - mass;
        state::set_mass_kg(&mut self.y, m);
    }

    /// Powered flight of stage `k` (0-based) under its guidance law until burnout, cutoff or
    /// impact. Logs the phase changes, an engine-out and the end.
    pub(super) fn powered_stage(&mut self, k: usize) -> Result<SegmentEnd, FlightError> {
        let m = self.mission;
        let failures = FailureSchedule::new(m, k, self.t);
        let drops = DropSchedule::new(m, k, self.t);
        let configurations = Configurations::new(m, k, &failures, &drops);
        let (mut lost, mut done, mut corner) = (0, 0, 0);
        let mut ctx = FlightContext {
            body: &m.environment.body,
            launch: self.frame,
            target: &m.guidance.target,
            vehicle: &m.vehicle,
            stage_index: k,
            ignition_time_s: self.t,
        };
        self.set_aero(m.vehicle.aerodynamics_in(k, &drops.attached(m, k, 0)));
        // Corners at ignition (a curve's first point) are no event.
        while drops.corners_s.get(corner).is_some_and(|&c| c <= self.t) {
            corner += 1;
        }
        let mut law = m.stage_guidance(k);
        if let Some(handover) = self.handover.take() {
            law.take_over(handover);
        }
        let engine_out_label = |ctx: &FlightContext| {
            let all = m.vehicle.stages[k].engine_count;
            let left = ctx.stage().engine_count;
            format!("stage {}: engine out ({left} of {all} burning)", k + 1)
        };
        // Failures at ignition: the stage lights without those engines.
        while failures.next_s(lost).is_some_and(|t| t <= self.t) {
            lost += 1;
            ctx.vehicle = configurations.at(lost, done);
            let at = self.sample_now(k + 1, law.phase());
            self.log
                .event(EventKind::EngineOut, engine_out_label(&ctx), at);
        }
        // Drops at ignition (a jettison at 0 s): made before the stage lights.
        while drops.drops.get(done).is_some_and(|d| d.0 <= self.t) {
            self.drop(k, &drops, done, ctx.ignition_time_s, law.phase());
            done += 1;
            ctx.vehicle = configurations.at(lost, done);
            self.set_aero(m.vehicle.aerodynamics_in(k, &drops.attached(m, k, done)));
        }
        if k == 0 && self.t == 0.0 && m.environment.initial == InitialCondition::Pad {
            let (thrust_n, weight_n) = m.pad_thrust_and_weight_n(ctx.vehicle);
            if thrust_n <= weight_n {
                // The flight's one row: the vehicle on the pad.
                let pad = self.sample_now(k + 1, law.phase());
                self.log.samples.push(pad);
                return Ok(SegmentEnd::NoLiftoff { thrust_n, weight_n });
            }
        }
        let mut transition = law.start(self.t, &self.state(), &ctx);
        let mut modes = ModeLog::new(law.as_ref());
        // The recorder's span, open across quiet guidance cycles (kept in place: it is large),
        // and, while it is held at a cycle (the current time), what the law flew there before it.
        let mut span: Option<SegmentRecorder<'a, N>> = None;
        let mut held: Option<Flown> = None;
        // The law's notes already taken (by a cycle found not quiet), logged next.
        let mut notes: Option<Vec<String>> = None;
        // The law's event directions already read (by a cycle's quietness check), used next.
        let mut directions: Option<Vec<Direction>> = None;
        loop {
            let phase = law.phase();
            for note in notes.take().unwrap_or_else(|| law.take_notes()) {
                let at = self.sample_now(k + 1, phase);
                let label = format!("stage {}: {note}", k + 1);
                self.log.event(EventKind::Guidance, label, at);
            }
            match transition {
                Transition::Cutoff => return Ok(SegmentEnd::Cutoff),
                Transition::Fail => return Ok(SegmentEnd::GuidanceFailed),
                Transition::Continue => {}
            }
            let throttle = law.throttle_mode();
            let call = {
                let law_ref: &dyn Guidance = law.as_ref();
                let eom = self.equations(Some(PoweredFlight {
                    guidance: law_ref,
                    ctx,
                    ambient: self.obs.atmosphere,
                }));
                if modes.changed(phase, throttle) {
                    let start = sample_at(&self.obs, &eom, (k + 1, phase), self.t, &self.y);
                    modes.log(&mut self.log, k, (phase, throttle), start);
                }
                let law_events = directions.take().unwrap_or_else(|| law_ref.events());
                // The law's event functions, without an allocation for the few a law has.
                let function = |index| LawEvent {
                    law: law_ref,
                    ctx: &ctx,
                    index,
                };
                let inline: [LawEvent; INLINE_LAW_EVENTS] = std::array::from_fn(function);
                let spilled: Vec<LawEvent>;
                let law_functions = if law_events.len() <= INLINE_LAW_EVENTS {
                    &inline[..law_events.len()]
                } else {
                    spilled = (0..law_events.len()).map(function).collect();
                    &spilled[..]
                };
                let attitude_limit_rad = m
                    .vehicle
                    .rigid_body
                    .as_ref()
                    .and_then(|b| b.control.as_ref())
                    .map(|c| c.max_attitude_error_rad);
                // Already beyond the limit (a step of the command at a guidance event): lost
                // where the segment starts.
                if let Some(limit) = attitude_limit_rad
                    && eom.attitude_error_at(self.t, &self.y).unwrap_or(0.0) - limit >= 0.0
                {
                    if let (Some(rec), Some(before)) = (span.take(), held.take()) {
                        self.close(rec, &before);
                    }
                    let at = sample_at(&self.obs, &eom, (k + 1, phase), self.t, &self.y);
                    let error_rad = at
                        .attitude
                        .and_then(|a| a.attitude_error_rad)
                        .unwrap_or_default();
                    self.log.samples.push(at.clone());
                    self.log.event(EventKind::AttitudeLost, "attitude lost", at);
                    return Ok(SegmentEnd::AttitudeLost { error_rad });
                }
                let own = Own {
                    law: law_functions,
                    directions: &law_events,
                    clocks: [
                        failures.next_s(lost).map(|t| (Watch::EngineOut, t)),
                        drops.drops.get(done).map(|&(t, _)| (Watch::Drop, t)),
                        drops.corners_s.get(corner).map(|&t| (Watch::Corner, t)),
                    ],
                    attitude_limit_rad,
                };
                // A clock event of the law ends the integration on a step that lands on it
                // (the event fires at the step's end, no step back); the law's event still
                // says what happened.
                let limit = self.t + POWERED_TIME_LIMIT_S;
                let clock_s = law_ref
                    .next_clock_event_s()
                    .filter(|&t| t > self.t && t < limit);
                let t_end = clock_s.unwrap_or(limit);
                let rec = match &mut span {
                    Some(rec) => {
                        if let Some(before) = held.take() {
                            rec.resume(&eom, self.t, &self.y, &before);
                        }
                        rec
                    }
                    None => match self.open(&eom, (k + 1, phase), true) {
                        Ok(rec) => span.insert(rec),
                        Err(end) => {
                            self.log.event(EventKind::Impact, "impact", *end);
                            return Ok(SegmentEnd::Impact);
                        }
                    },
                };
                let watch = self.integrate(rec, &eom, t_end, &own)?;
                let flown = Flown::at(&eom, self.t, &self.y);
                // A cycle of the law (its clock event, nothing else due now) may leave the
                // span open: decided once the law has taken the cycle, below.
                let due = failures.next_s(lost).is_some_and(|t| t <= self.t)
                    || drops.drops.get(done).is_some_and(|d| d.0 <= self.t)
                    || drops.corners_s.get(corner).is_some_and(|&c| c <= self.t);
                let burnt_out = state::mass_kg(&self.y) <= m.vehicle.burnout_mass_kg(k);
                match watch {
                    Some(Watch::Guidance(i)) if clock_s == Some(self.t) && !due && !burnt_out => {
                        CallEnd::Cycle {
                            event: i,
                            before: flown,
                            law_events,
                        }
                    }
                    _ => {
                        let end = match span.take() {
                            Some(rec) => self.close(rec, &flown),
                            None => flown.sample(&self.obs, (k + 1, phase), self.t, &self.y),
                        };
                        CallEnd::Closed(self.stop(watch, t_end), Box::new(end))
                    }
                }
            };
            let (stop, end) = match call {
                CallEnd::Closed(stop, end) => (stop, *end),
                CallEnd::Cycle {
                    event: i,
                    before,
                    law_events,
                } => {
                    let state = self.state();
                    transition = law.on_event(i, self.t, &state, &ctx);
                    if transition == Transition::Continue {
                        transition = law.start(self.t, &state, &ctx);
                    }
                    let taken = law.take_notes();
                    let now = law.events();
                    // Quiet: the law steers on in the same phase, throttle mode and events,
                    // with nothing to say. The span then goes on, no row and no peak search
                    // here; anything else ends it here as a segment would have.
                    let quiet = transition == Transition::Continue
                        && taken.is_empty()
                        && law.phase() == phase
                        && law.throttle_mode() == throttle
                        && now == law_events;
                    directions = Some(now);
                    if quiet {
                        if let Some(rec) = &mut span {
                            self.log.fold_budget(rec);
                        }
                        held = Some(before);
                    } else {
                        if let Some(rec) = span.take() {
                            self.close(rec, &before);
                        }
                        notes = Some(taken);
                    }
                    continue;
                }
            };
            // A guidance event that lands on burnout (a steering table's last time equal to
            // the burn time) leaves a state at burnout mass, from which the burnout event could
            // not fire again: it is the burnout.
            let burnt_out = state::mass_kg(&self.y) <= m.vehicle.burnout_mass_kg(k);
            let watch = match stop {
                SegmentStop::Watched(Watch::Guidance(_)) if burnt_out => Watch::Burnout,
                SegmentStop::Watched(watch) => watch,
                SegmentStop::Elapsed => {
                    return Err(FlightError::NoEnd {
                        stage: k + 1,
                        phase: phase.name(),
                        time_s: self.t,
                    });
                }
            };
            match watch {
                Watch::Burnout => {
                    let label = termination::burnout_label(k, m.vehicle.stages.len());
                    self.log.event(EventKind::Burnout, label, end);
                    self.handover = law.handover(&self.state(), &ctx);
                    return Ok(SegmentEnd::Burnout);
                }
                Watch::Impact => {
                    self.log.event(EventKind::Impact, "impact", end);
                    return Ok(SegmentEnd::Impact);
                }
                Watch::EndAltitude | Watch::EndTime => return Ok(SegmentEnd::Stopped),
                Watch::AttitudeLost => {
                    let error_rad = end
                        .attitude
                        .and_then(|a| a.attitude_error_rad)
                        .unwrap_or_default();
                    self.log
                        .event(EventKind::AttitudeLost, "attitude lost", end);
                    return Ok(SegmentEnd::AttitudeLost { error_rad });
                }
                _ => {}
            }
            // Failures due by now: the one watched, and any at the time another event stopped
            // the segment (a failure on a guidance cycle's time, a second engine at the same
            // time), whose function then starts the next segment at zero and could not fire.
            if watch == Watch::EngineOut {
                lost += 1;
                ctx.vehicle = configurations.at(lost, done);
                self.log
                    .event(EventKind::EngineOut, engine_out_label(&ctx), end.clone());
            }
            while failures.next_s(lost).is_some_and(|t_out| t_out <= self.t) {
                lost += 1;
                ctx.vehicle = configurations.at(lost, done);
                self.log
                    .event(EventKind::EngineOut, engine_out_label(&ctx), end.clone());
            }
            // Drops due by now, as failures are; a corner passed only ends the step there.
            if watch == Watch::Corner {
                corner += 1;
            }
            while drops.corners_s.get(corner).is_some_and(|&c| c <= self.t) {
                corner += 1;
            }
            let mut dropped = false;
            while watch == Watch::Drop && !dropped
                || drops.drops.get(done).is_some_and(|d| d.0 <= self.t)
            {
                self.drop(k, &drops, done, ctx.ignition_time_s, phase);
                done += 1;
                dropped = true;
                ctx.vehicle = configurations.at(lost, done);
            }
            if dropped {
                self.set_aero(m.vehicle.aerodynamics_in(k, &drops.attached(m, k, done)));
            }
            // A layer crossing never ends a segment (it continues in the next layer), and an
            // engine out is logged above: only the law's events remain.
            if let Watch::Guidance(i) = watch {
                let state = self.state();
                transition = law.on_event(i, self.t, &state, &ctx);
                if transition == Transition::Continue {
                    transition = law.start(self.t, &state, &ctx);
                }
            }
        }
    }
}
