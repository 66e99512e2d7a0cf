//! What the flight records while it integrates: samples on the output grid, the Δv budget (the
//! integrals each step carries: [`crate::dynamics::budget`]), the g-load maximum, and the
//! located maxima of dynamic pressure and, when drag is on, of drag, Mach number and
//! drag-to-thrust ratio.
//!
//! The maxima are of the powered ascent: from lift-off to the last cutoff or burnout, coasts
//! between stages included, which are the segments that count in the Δv budget
//! (`in_budget`). What happens after it (the coast after cutoff, the fall after a failed
//! ascent, the whole flight of a vehicle without stages) has its own maximum of dynamic
//! pressure, [`FlightLog::unpowered_max_q`], and no other peak.

use nalgebra::Vector3;

use crate::dynamics::{EquationsOfMotion, budget};
use crate::flight::{AeroPeaks, DeltaVBudget, EventKind, FlightEvent};
use crate::guidance::{Phase, Steering};
use crate::numeric::golden_section_max;
use crate::state::{self, State};
use crate::trajectory::{Observables, Sample};

/// Resolution of the located maximum of dynamic pressure (s).
const PEAK_TIME_TOLERANCE_S: f64 = 1e-7;

/// The running maximum of a quantity over a recorder's span; the steps around it, to place
/// the peak on the dense output, are the integrator call's ([`PeakSteps`]): a step's interpolant
/// is built on demand from the equations that flew it, which live for one call, and a peak is
/// located at the end of the call that took its steps ([`SegmentRecorder::settle`]).
struct PeakTracker {
    best_value: f64,
    best_time: f64,
    awaiting_right: bool,
    /// A step around the best was taken since the peak was last located: it has to be located
    /// again, under the law that flew it.
    fresh: bool,
}

/// The steps around one peak, taken in the current integrator call.
pub(crate) struct PeakSteps<'s, const N: usize> {
    left: Option<ode::DenseStep<'s, N>>,
    right: Option<ode::DenseStep<'s, N>>,
}

impl<const N: usize> Default for PeakSteps<'_, N> {
    fn default() -> Self {
        PeakSteps {
            left: None,
            right: None,
        }
    }
}

/// The steps around the dynamic-pressure peak and the three air-load peaks, of one call.
#[derive(Default)]
pub(crate) struct CallSteps<'s, const N: usize> {
    q: PeakSteps<'s, N>,
    air: [PeakSteps<'s, N>; 3],
}

impl PeakTracker {
    fn new(t: f64, value: f64) -> PeakTracker {
        PeakTracker {
            best_value: value,
            best_time: t,
            awaiting_right: true,
            fresh: false,
        }
    }

    fn observe<'s, const N: usize>(
        &mut self,
        steps: &mut PeakSteps<'s, N>,
        step: &ode::DenseStep<'s, N>,
        value_at_end: f64,
    ) {
        if value_at_end > self.best_value {
            self.best_value = value_at_end;
            self.best_time = step.t_end();
            steps.left = Some(step.clone());
            steps.right = None;
            self.awaiting_right = true;
            self.fresh = true;
        } else if self.awaiting_right {
            steps.right = Some(step.clone());
            self.awaiting_right = false;
            self.fresh = true;
        }
    }

    /// The located maximum (time, state) on the steps around the best step end; `None` when
    /// the segment took no step.
    fn locate<const N: usize>(
        &self,
        around: &PeakSteps<N>,
        value: impl Fn(f64, &State) -> f64,
    ) -> Option<(f64, [f64; N])> {
        let steps: Vec<&ode::DenseStep<N>> =
            around.left.iter().chain(around.right.iter()).collect();
        let (first, last) = (steps.first()?, steps.last()?);
        let eval = |t: f64| {
            let step = steps.iter().find(|s| t <= s.t_end()).unwrap_or(last);
            step.eval(t)
        };
        let f = |t: f64| value(t, &State::from_vector(&eval(t)));
        // Still rising at the end of the last step (a span's call ending on a guidance cycle
        // while the quantity climbs): on a step the quantity is unimodal, so the golden section
        // below would end beside that end, lower, and keep it: no search.
        let end = self.best_time;
        let before_end = (end - PEAK_TIME_TOLERANCE_S).max(first.t_start());
        if around.right.is_none() && f(before_end) < f(end) {
            return Some((end, eval(end)));
        }
        let (t, v) = golden_section_max(f, first.t_start(), last.t_end(), PEAK_TIME_TOLERANCE_S);
        // The golden section never evaluates the ends: keep the sampled maximum if it is higher.
        let best = if f(self.best_time) > v {
            self.best_time
        } else {
            t
        };
        Some((best, eval(best)))
    }
}

/// Accumulates what one span of the flight contributes: samples, Δv, the g and Q maxima. A
/// span is one segment, or several integrator calls of one powered phase joined across quiet
/// guidance cycles; the recorder does not hold the equations of motion (whose law a cycle
/// changes), each call is given the ones it flies.
pub(crate) struct SegmentRecorder<'a, const N: usize> {
    obs: Observables<'a>,
    stage: usize,
    phase: Phase,
    record_step_s: Option<f64>,
    /// The time of the span's last row: its start, or a quiet cycle on the output grid.
    last_row_s: f64,
    samples: Vec<Sample>,
    /// Whether this segment counts in the Δv budget (everything before cutoff).
    in_budget: bool,
    budget: DeltaVBudget,
    max_g: (f64, f64),
    peak: PeakTracker,
    /// Drag, Mach and drag-to-thrust maxima, when drag is on.
    air_peaks: Option<[PeakTracker; 3]>,
    /// The located maxima of dynamic pressure and of the air loads so far, each under the law
    /// that flew it ([`SegmentRecorder::settle`]).
    max_q: Option<LocatedQ<N>>,
    air_maxima: [Option<Sample>; 3],
}

/// A located maximum of dynamic pressure, whose sample is made only if it stays the largest
/// (many are superseded while the pressure climbs through the cycles before max Q).
struct LocatedQ<const N: usize> {
    pressure_pa: f64,
    t: f64,
    y: [f64; N],
    flown: Flown,
}

/// The quantities whose maxima `air_peaks` locates, in its order.
const AIR_PEAKS: [AirPeak; 3] = [AirPeak::Drag, AirPeak::Mach, AirPeak::DragToThrust];

#[derive(Clone, Copy)]
enum AirPeak {
    Drag,
    Mach,
    DragToThrust,
}

/// What a sample takes from the equations of motion (so from the guidance law at that
/// instant): the thrust and steering, and a rigid body's gimbal rates and attitude error. Kept
/// so that the sample at a guidance cycle can be made with the law before the cycle after the
/// law has moved on.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Flown {
    thrust: Option<(Vector3<f64>, Steering)>,
    /// A controlled rigid body: its gimbal rates.
    gimbal_rate_rad_s: Option<Option<[f64; 2]>>,
    attitude_error_rad: Option<f64>,
}

impl Flown {
    /// What `eom` flies at `(t, y)`.
    pub(crate) fn at<const N: usize>(eom: &EquationsOfMotion, t: f64, y: &[f64; N]) -> Flown {
        let attitude = state::attitude(y).is_some();
        Flown {
            thrust: eom.thrust_at(t, y).map(|(f, _, s)| (f, s)),
            gimbal_rate_rad_s: (attitude && eom.rigid_body.is_some_and(|b| b.control.is_some()))
                .then(|| eom.gimbal_rates_at(t, y)),
            attitude_error_rad: if attitude {
                eom.attitude_error_at(t, y)
            } else {
                None
            },
        }
    }

    /// The sample at `(t, y)` of stage `stage` (1-based) in `phase`, as flown so.
    pub(crate) fn sample<const N: usize>(
        &self,
        obs: &Observables,
        (stage, phase): (usize, Phase),
        t: f64,
        y: &[f64; N],
    ) -> Sample {
        let state = State::from_vector(y);
        let mut sample = obs.sample(t, stage, phase, &state, self.thrust);
        sample.attitude = state::attitude(y).map(|a| {
            let mut recorded = obs.attitude(&state, &a);
            if let Some(rate) = self.gimbal_rate_rad_s {
                recorded.gimbal_rad = state::gimbal_rad(y);
                recorded.gimbal_rate_rad_s = rate;
            }
            recorded.attitude_error_rad = self.attitude_error_rad;
            recorded
        });
        sample
    }
}

/// The sample at a state flown under `eom` by stage `stage` (1-based) in `phase`: its thrust
/// and steering, and the attitude with the gimbal and the attitude error of a rigid body.
pub(crate) fn sample_at<const N: usize>(
    obs: &Observables,
    eom: &EquationsOfMotion,
    labels: (usize, Phase),
    t: f64,
    y: &[f64; N],
) -> Sample {
    Flown::at(eom, t, y).sample(obs, labels, t, y)
}

impl<'a, const N: usize> SegmentRecorder<'a, N> {
    /// A recorder for a segment starting at `(t0, y0)` of stage `stage` (1-based).
    pub(crate) fn new(
        obs: Observables<'a>,
        eom: &EquationsOfMotion,
        (stage, phase): (usize, Phase),
        (record_step_s, in_budget): (Option<f64>, bool),
        t0: f64,
        y0: &[f64; N],
    ) -> SegmentRecorder<'a, N> {
        let mut rec = SegmentRecorder {
            obs,
            stage,
            phase,
            record_step_s,
            last_row_s: t0,
            samples: Vec::new(),
            in_budget,
            budget: DeltaVBudget::default(),
            max_g: (f64::NEG_INFINITY, t0),
            peak: PeakTracker::new(t0, obs.dynamic_pressure_pa(&State::from_vector(y0))),
            air_peaks: None,
            max_q: None,
            air_maxima: Default::default(),
        };
        if eom.drag.is_some() {
            let state = State::from_vector(y0);
            rec.air_peaks =
                Some(AIR_PEAKS.map(|k| PeakTracker::new(t0, rec.air_peak(eom, k, t0, &state))));
        }
        if let Some((force, _, _)) = eom.thrust_at(t0, y0) {
            rec.track_g(t0, force.norm() / state::mass_kg(y0));
        }
        rec
    }

    /// The stage and phase this span records.
    pub(crate) fn labels(&self) -> (usize, Phase) {
        (self.stage, self.phase)
    }

    /// The value of an air-load quantity at a state.
    fn air_peak(&self, eom: &EquationsOfMotion, kind: AirPeak, t: f64, state: &State) -> f64 {
        let load = self.obs.air_load(state);
        match kind {
            AirPeak::Drag => load.drag.norm(),
            AirPeak::Mach => load.mach.unwrap_or(0.0),
            AirPeak::DragToThrust => match eom.thrust(t, state) {
                Some((force, _, _)) if force.norm() > 0.0 => load.drag.norm() / force.norm(),
                _ => 0.0,
            },
        }
    }

    /// The sample at a state of this segment.
    pub(crate) fn sample(&self, eom: &EquationsOfMotion, t: f64, y: &[f64; N]) -> Sample {
        sample_at(&self.obs, eom, (self.stage, self.phase), t, y)
    }

    /// Records a sample off the output grid (at an atmosphere boundary), when recording.
    pub(crate) fn push_sample(&mut self, eom: &EquationsOfMotion, t: f64, y: &[f64; N]) {
        if self.record_step_s.is_some() {
            let s = self.sample(eom, t, y);
            self.samples.push(s);
        }
    }

    /// Keeps the largest g-load of a thrust acceleration `accel_m_s2` at `t`.
    fn track_g(&mut self, t: f64, accel_m_s2: f64) {
        let g = accel_m_s2 / self.obs.standard_gravity_m_s2;
        if g > self.max_g.0 {
            self.max_g = (g, t);
        }
    }

    /// Adds a step's integrals of the budget's integrands ([`budget`], see [`DeltaVBudget`]),
    /// which the integrator took with the step's own weights.
    fn add_budget(&mut self, integrals: &ode::Quadrature) {
        let b = &mut self.budget;
        b.ideal_m_s += integrals[budget::THRUST_ACCELERATION];
        b.gravity_loss_m_s -= integrals[budget::GRAVITY_ALONG_VELOCITY];
        b.steering_loss_m_s += integrals[budget::STEERING];
        b.drag_loss_m_s -= integrals[budget::DRAG_ALONG_VELOCITY];
    }

    /// Takes one accepted step of the segment, flown under `eom`; the steps around each
    /// peak are kept in `steps`, the call's.
    pub(crate) fn on_step<'s>(
        &mut self,
        eom: &EquationsOfMotion,
        step: &ode::DenseStep<'s, N>,
        steps: &mut CallSteps<'s, N>,
    ) {
        let (t0, t1) = (step.t_start(), step.t_end());
        if let Some(dt) = self.record_step_s {
            let mut k = (t0 / dt).ceil();
            while k * dt < t1 {
                let t = k * dt;
                if t > self.last_row_s {
                    let s = self.sample(eom, t, &step.eval(t));
                    self.samples.push(s);
                }
                k += 1.0;
            }
        }
        if self.in_budget {
            self.add_budget(step.quadrature());
        }
        // The g-load at the step's end from the integrator's evaluation there.
        if eom.powered.is_some() {
            self.track_g(t1, step.quadrature_end()[budget::THRUST_ACCELERATION]);
        }
        let y1 = step.y_end();
        let end = State::from_vector(&y1);
        let q = self.obs.dynamic_pressure_pa(&end);
        self.peak.observe(&mut steps.q, step, q);
        if self.air_peaks.is_some() {
            let values = AIR_PEAKS.map(|k| self.air_peak(eom, k, t1, &end));
            if let Some(peaks) = &mut self.air_peaks {
                for ((peak, around), value) in peaks.iter_mut().zip(&mut steps.air).zip(values) {
                    peak.observe(around, step, value);
                }
            }
        }
    }

    /// Locates the maxima whose steps were taken since the last call, under `eom`, the
    /// equations (and so the law) that flew those steps, and keeps each if it is the span's
    /// largest yet. Called at the end of every integrator call of the span, before the law
    /// moves on: a peak is located once, not once per guidance cycle.
    pub(crate) fn settle(&mut self, eom: &EquationsOfMotion, steps: &CallSteps<N>) {
        if std::mem::take(&mut self.peak.fresh)
            && self.peak.best_value > 0.0
            && let Some((t, y)) = self
                .peak
                .locate(&steps.q, |_, s| self.obs.dynamic_pressure_pa(s))
        {
            // The sample's own dynamic pressure, which the flight compares.
            let pressure_pa = self.obs.dynamic_pressure_pa(&State::from_vector(&y));
            if self
                .max_q
                .as_ref()
                .is_none_or(|q| pressure_pa > q.pressure_pa)
            {
                let flown = Flown::at(eom, t, &y);
                self.max_q = Some(LocatedQ {
                    pressure_pa,
                    t,
                    y,
                    flown,
                });
            }
        }
        let Some(peaks) = &self.air_peaks else {
            return;
        };
        let mut located: [Option<Sample>; 3] = Default::default();
        for (((slot, peak), around), kind) in
            located.iter_mut().zip(peaks).zip(&steps.air).zip(AIR_PEAKS)
        {
            if peak.fresh && peak.best_value > 0.0 {
                *slot = peak
                    .locate(around, |t, s| self.air_peak(eom, kind, t, s))
                    .map(|(t, y)| self.sample(eom, t, &y));
            }
        }
        if let Some(peaks) = &mut self.air_peaks {
            for peak in peaks {
                peak.fresh = false;
            }
        }
        let [drag, mach, ratio] = located;
        let [max_drag, max_mach, max_ratio] = &mut self.air_maxima;
        keep_larger(max_drag, drag, |s| s.drag_n);
        keep_larger(max_mach, mach, |s| s.mach.unwrap_or(0.0));
        keep_larger(max_ratio, ratio, AeroPeaks::drag_to_thrust);
    }

    /// Continues the span past a quiet guidance cycle at `(t, y)` (the law changed its
    /// steering, nothing else): the row there when it is on the output grid, as `before` (the
    /// law before the cycle) flew it, as a segment ending there would have recorded it; the
    /// g-load there under `eom`, the new law's; and a peak whose best step ends there starts
    /// afresh from it, as a new segment's would (its region never spans two laws).
    pub(crate) fn resume(&mut self, eom: &EquationsOfMotion, t: f64, y: &[f64; N], before: &Flown) {
        if let Some(dt) = self.record_step_s
            && (t / dt).ceil() * dt == t
            && t > self.last_row_s
        {
            let row = before.sample(&self.obs, (self.stage, self.phase), t, y);
            self.samples.push(row);
            self.last_row_s = t;
        }
        if let Some((force, _, _)) = eom.thrust_at(t, y) {
            self.track_g(t, force.norm() / state::mass_kg(y));
        }
        let state = State::from_vector(y);
        if self.peak.awaiting_right {
            self.peak = PeakTracker::new(t, self.obs.dynamic_pressure_pa(&state));
        }
        if let Some(peaks) = &self.air_peaks {
            let restart = peaks.each_ref().map(|p| p.awaiting_right);
            let values = AIR_PEAKS.map(|k| self.air_peak(eom, k, t, &state));
            if let Some(peaks) = &mut self.air_peaks {
                for ((peak, value), restart) in peaks.iter_mut().zip(values).zip(restart) {
                    if restart {
                        *peak = PeakTracker::new(t, value);
                    }
                }
            }
        }
    }
}

/// Everything the flight accumulates across segments.
#[derive(Default)]
pub(crate) struct FlightLog {
    pub events: Vec<FlightEvent>,
    pub samples: Vec<Sample>,
    pub stats: ode::Stats,
    pub budget: DeltaVBudget,
    /// Largest g-load of the powered ascent and its time.
    pub max_g: Option<(f64, f64)>,
    /// Located maximum of dynamic pressure of the powered ascent.
    pub max_q: Option<Sample>,
    /// Located maximum of dynamic pressure of the unpowered flight after the ascent (or of a
    /// vehicle without stages).
    pub unpowered_max_q: Option<Sample>,
    /// Air-load maxima of the powered ascent, when drag is on.
    pub aero: Option<AeroPeaks>,
}

/// Keeps the sample with the larger value.
fn keep_larger(
    slot: &mut Option<Sample>,
    candidate: Option<Sample>,
    value: impl Fn(&Sample) -> f64,
) {
    if let Some(c) = candidate
        && slot.as_ref().is_none_or(|s| value(&c) > value(s))
    {
        *slot = Some(c);
    }
}

impl FlightLog {
    pub(crate) fn event(&mut self, kind: EventKind, label: impl Into<String>, sample: Sample) {
        self.events.push(FlightEvent {
            kind,
            label: label.into(),
            sample,
        });
    }

    /// Adds a finished span's record, its peaks settled ([`SegmentRecorder::settle`]): its
    /// peaks count for the ascent when the span is part of it (`in_budget`), else only its
    /// dynamic pressure, as the unpowered maximum.
    pub(crate) fn absorb<const N: usize>(&mut self, mut rec: SegmentRecorder<N>) {
        let ascent = rec.in_budget;
        let q_peak = if ascent {
            &mut self.max_q
        } else {
            &mut self.unpowered_max_q
        };
        let located = rec.max_q.take();
        let max_q = located.map(|q| q.flown.sample(&rec.obs, rec.labels(), q.t, &q.y));
        keep_larger(q_peak, max_q, |s| s.dynamic_pressure_pa);
        if rec.air_peaks.is_some() {
            let [drag, mach, ratio] = std::mem::take(&mut rec.air_maxima);
            let aero = self.aero.get_or_insert_with(AeroPeaks::default);
            let (drag, mach, ratio) = if ascent {
                (drag, mach, ratio)
            } else {
                (None, None, None)
            };
            keep_larger(&mut aero.max_drag, drag, |s| s.drag_n);
            keep_larger(&mut aero.max_mach, mach, |s| s.mach.unwrap_or(0.0));
            keep_larger(
                &mut aero.max_drag_to_thrust,
                ratio,
                AeroPeaks::drag_to_thrust,
            );
        }
        self.fold_budget(&mut rec);
        if ascent && rec.max_g.0.is_finite() && self.max_g.is_none_or(|(g, _)| rec.max_g.0 > g) {
            self.max_g = Some(rec.max_g);
        }
        self.samples.extend(rec.samples);
    }

    /// Adds the Δv a recorder has integrated since it was last folded, and clears it there. A
    /// span folds at each quiet guidance cycle, so the flight's sums are added in the order of
    /// a segment per cycle (the same figures to the bit).
    pub(crate) fn fold_budget<const N: usize>(&mut self, rec: &mut SegmentRecorder<N>) {
        let (b, r) = (&mut self.budget, std::mem::take(&mut rec.budget));
        b.ideal_m_s += r.ideal_m_s;
        b.gravity_loss_m_s += r.gravity_loss_m_s;
        b.steering_loss_m_s += r.steering_loss_m_s;
        b.drag_loss_m_s += r.drag_loss_m_s;
    }
}
