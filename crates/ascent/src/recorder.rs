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

use crate::dynamics::{EquationsOfMotion, budget};
use crate::flight::{AeroPeaks, DeltaVBudget, EventKind, FlightEvent};
use crate::guidance::Phase;
use crate::numeric::golden_section_max;
use crate::state::{self, State};
use crate::trajectory::{Observables, Sample};

/// Resolution of the located maximum of dynamic pressure (s).
const PEAK_TIME_TOLERANCE_S: f64 = 1e-7;

/// The running maximum of dynamic pressure over one segment, with the steps around it so that
/// the peak can be placed on the dense output.
struct PeakTracker<'a, const N: usize> {
    best_value: f64,
    best_time: f64,
    left: Option<ode::DenseStep<'a, N>>,
    right: Option<ode::DenseStep<'a, N>>,
    awaiting_right: bool,
}

impl<'a, const N: usize> PeakTracker<'a, N> {
    fn new(t: f64, value: f64) -> PeakTracker<'a, N> {
        PeakTracker {
            best_value: value,
            best_time: t,
            left: None,
            right: None,
            awaiting_right: true,
        }
    }

    fn observe(&mut self, step: &ode::DenseStep<'a, N>, value_at_end: f64) {
        if value_at_end > self.best_value {
            self.best_value = value_at_end;
            self.best_time = step.t_end();
            self.left = Some(step.clone());
            self.right = None;
            self.awaiting_right = true;
        } else if self.awaiting_right {
            self.right = Some(step.clone());
            self.awaiting_right = false;
        }
    }

    /// The located maximum (time, state) on the steps around the best step end; `None` when
    /// the segment took no step.
    fn locate(&self, value: impl Fn(f64, &State) -> f64) -> Option<(f64, [f64; N])> {
        let steps: Vec<&ode::DenseStep<N>> = self.left.iter().chain(self.right.iter()).collect();
        let (first, last) = (steps.first()?, steps.last()?);
        let eval = |t: f64| {
            let step = steps.iter().find(|s| t <= s.t_end()).unwrap_or(last);
            step.eval(t)
        };
        let f = |t: f64| value(t, &State::from_vector(&eval(t)));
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

/// Accumulates what one segment contributes: samples, Δv, the g and Q maxima.
pub(crate) struct SegmentRecorder<'a, const N: usize> {
    obs: &'a Observables<'a>,
    eom: &'a EquationsOfMotion<'a>,
    stage: usize,
    phase: Phase,
    record_step_s: Option<f64>,
    segment_start_s: f64,
    samples: Vec<Sample>,
    /// Whether this segment counts in the Δv budget (everything before cutoff).
    in_budget: bool,
    budget: DeltaVBudget,
    max_g: (f64, f64),
    peak: PeakTracker<'a, N>,
    /// Drag, Mach and drag-to-thrust maxima, when drag is on.
    air_peaks: Option<[PeakTracker<'a, N>; 3]>,
}

/// The quantities whose maxima `air_peaks` locates, in its order.
const AIR_PEAKS: [AirPeak; 3] = [AirPeak::Drag, AirPeak::Mach, AirPeak::DragToThrust];

#[derive(Clone, Copy)]
enum AirPeak {
    Drag,
    Mach,
    DragToThrust,
}

/// The sample at a state flown under `eom` by stage `stage` (1-based) in `phase`: its thrust
/// and steering, and the attitude with the gimbal and the attitude error of a rigid body.
pub(crate) fn sample_at<const N: usize>(
    obs: &Observables,
    eom: &EquationsOfMotion,
    (stage, phase): (usize, Phase),
    t: f64,
    y: &[f64; N],
) -> Sample {
    let state = State::from_vector(y);
    let thrust = eom.thrust_at(t, y).map(|(f, _, s)| (f, s));
    let mut sample = obs.sample(t, stage, phase, &state, thrust);
    sample.attitude = state::attitude(y).map(|a| {
        let mut recorded = obs.attitude(&state, &a);
        if eom.rigid_body.is_some_and(|b| b.control.is_some()) {
            recorded.gimbal_rad = state::gimbal_rad(y);
            recorded.gimbal_rate_rad_s = eom.gimbal_rates_at(t, y);
        }
        recorded.attitude_error_rad = eom.attitude_error_at(t, y);
        recorded
    });
    sample
}

impl<'a, const N: usize> SegmentRecorder<'a, N> {
    /// A recorder for a segment starting at `(t0, y0)` of stage `stage` (1-based).
    pub(crate) fn new(
        obs: &'a Observables<'a>,
        eom: &'a EquationsOfMotion<'a>,
        (stage, phase): (usize, Phase),
        (record_step_s, in_budget): (Option<f64>, bool),
        t0: f64,
        y0: &[f64; N],
    ) -> SegmentRecorder<'a, N> {
        let mut rec = SegmentRecorder {
            obs,
            eom,
            stage,
            phase,
            record_step_s,
            segment_start_s: t0,
            samples: Vec::new(),
            in_budget,
            budget: DeltaVBudget::default(),
            max_g: (f64::NEG_INFINITY, t0),
            peak: PeakTracker::new(t0, obs.dynamic_pressure_pa(&State::from_vector(y0))),
            air_peaks: None,
        };
        if eom.drag.is_some() {
            let state = State::from_vector(y0);
            rec.air_peaks =
                Some(AIR_PEAKS.map(|k| PeakTracker::new(t0, rec.air_peak(k, t0, &state))));
        }
        if let Some((force, _, _)) = eom.thrust_at(t0, y0) {
            rec.track_g(t0, force.norm() / state::mass_kg(y0));
        }
        rec
    }

    /// The value of an air-load quantity at a state.
    fn air_peak(&self, kind: AirPeak, t: f64, state: &State) -> f64 {
        let load = self.obs.air_load(state);
        match kind {
            AirPeak::Drag => load.drag.norm(),
            AirPeak::Mach => load.mach.unwrap_or(0.0),
            AirPeak::DragToThrust => match self.eom.thrust(t, state) {
                Some((force, _, _)) if force.norm() > 0.0 => load.drag.norm() / force.norm(),
                _ => 0.0,
            },
        }
    }

    /// The sample at a state of this segment.
    pub(crate) fn sample(&self, t: f64, y: &[f64; N]) -> Sample {
        sample_at(self.obs, self.eom, (self.stage, self.phase), t, y)
    }

    /// Records a sample off the output grid (at an atmosphere boundary), when recording.
    pub(crate) fn push_sample(&mut self, t: f64, y: &[f64; N]) {
        if self.record_step_s.is_some() {
            let s = self.sample(t, y);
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

    /// Takes one accepted step of the segment.
    pub(crate) fn on_step(&mut self, step: &ode::DenseStep<'a, N>) {
        let (t0, t1) = (step.t_start(), step.t_end());
        if let Some(dt) = self.record_step_s {
            let mut k = (t0 / dt).ceil();
            while k * dt < t1 {
                let t = k * dt;
                if t > self.segment_start_s {
                    let s = self.sample(t, &step.eval(t));
                    self.samples.push(s);
                }
                k += 1.0;
            }
        }
        if self.in_budget {
            self.add_budget(step.quadrature());
        }
        // The g-load at the step's end from the integrator's evaluation there.
        if self.eom.powered.is_some() {
            self.track_g(t1, step.quadrature_end()[budget::THRUST_ACCELERATION]);
        }
        let y1 = step.y_end();
        let end = State::from_vector(&y1);
        let q = self.obs.dynamic_pressure_pa(&end);
        self.peak.observe(step, q);
        if self.air_peaks.is_some() {
            let values = AIR_PEAKS.map(|k| self.air_peak(k, t1, &end));
            if let Some(peaks) = &mut self.air_peaks {
                for (peak, value) in peaks.iter_mut().zip(values) {
                    peak.observe(step, value);
                }
            }
        }
    }

    /// The located maximum of dynamic pressure of this segment, as a sample.
    fn max_q_sample(&self) -> Option<Sample> {
        if self.peak.best_value <= 0.0 {
            return None;
        }
        let (t, y) = self.peak.locate(|_, s| self.obs.dynamic_pressure_pa(s))?;
        Some(self.sample(t, &y))
    }

    /// The located maxima of drag, Mach number and drag-to-thrust ratio of this segment, as
    /// samples (each `None` where the quantity stayed zero).
    fn air_peak_samples(&self) -> Option<[Option<Sample>; 3]> {
        let peaks = self.air_peaks.as_ref()?;
        let mut out: [Option<Sample>; 3] = Default::default();
        for ((slot, peak), kind) in out.iter_mut().zip(peaks).zip(AIR_PEAKS) {
            if peak.best_value > 0.0 {
                *slot = peak
                    .locate(|t, s| self.air_peak(kind, t, s))
                    .map(|(t, y)| self.sample(t, &y));
            }
        }
        Some(out)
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

    /// Adds a finished segment's record: its peaks count for the ascent when the segment is
    /// part of it (`in_budget`), else only its dynamic pressure, as the unpowered maximum.
    pub(crate) fn absorb<const N: usize>(&mut self, rec: SegmentRecorder<N>) {
        let ascent = rec.in_budget;
        let q_peak = if ascent {
            &mut self.max_q
        } else {
            &mut self.unpowered_max_q
        };
        keep_larger(q_peak, rec.max_q_sample(), |s| s.dynamic_pressure_pa);
        if let Some([drag, mach, ratio]) = rec.air_peak_samples() {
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
        let (b, r) = (&mut self.budget, &rec.budget);
        b.ideal_m_s += r.ideal_m_s;
        b.gravity_loss_m_s += r.gravity_loss_m_s;
        b.steering_loss_m_s += r.steering_loss_m_s;
        b.drag_loss_m_s += r.drag_loss_m_s;
        if ascent && rec.max_g.0.is_finite() && self.max_g.is_none_or(|(g, _)| rec.max_g.0 > g) {
            self.max_g = Some(rec.max_g);
        }
        self.samples.extend(rec.samples);
    }
}
