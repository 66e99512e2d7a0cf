//! Adaptive explicit Runge–Kutta integration with dense output and event location.
//!
//! Two embedded pairs of Dormand and Prince, as in Hairer, Nørsett & Wanner, *Solving Ordinary
//! Differential Equations I* (2nd ed., 1993), codes `DOPRI5` and `DOP853`:
//!
//! - [`Method::Dp5`]: Dormand–Prince 5(4), 7 stages (FSAL), with Shampine's 4th-order
//!   continuous extension.
//! - [`Method::Dop853`]: Dormand–Prince 8(5,3), 12 stages, with the 7th-order continuous
//!   extension (3 extra stages per accepted step).
//! - [`Method::Ros34pw2`]: the linearly implicit Rosenbrock-W method ROS34PW2 of Rang and
//!   Angermann (*BIT Numer. Math.* 45, 2005, pp. 761–787), order 3 with an embedded order 2, 4
//!   stages, L-stable and stiffly accurate, for systems with a few stiff components: it solves
//!   with the matrix I − hγ J, J the rows of ∂f/∂y the system gives for its stiff components
//!   ([`System::stiff_rows`], the others 0; a W-method keeps its order for any such
//!   approximation of the Jacobian), and its dense output is the cubic Hermite interpolant.
//! - [`Method::Ark436`]: the additive (IMEX) Runge–Kutta pair ARK4(3)6L\[2\]SA of Kennedy and
//!   Carpenter (*Appl. Numer. Math.* 44, 2003, pp. 139–181), order 4 with an embedded order 3,
//!   6 stages: explicit in the system's non-stiff part and an L-stable, stiffly accurate ESDIRK
//!   (γ = 1/4) in its stiff part `f_I`, whose stage equations `Y = z + hγ f_I(t, Y)` the
//!   system solves itself ([`System::imex_stage`]); without a stiff part it is the explicit
//!   4(3) pair. Cubic Hermite dense output.
//!
//! Events are located on the dense output with a bracketing root finder, so an event time does
//! not depend on where the steps fell. A terminal event ends the integration with the state
//! computed by a fresh Runge–Kutta step from the start of the step that contains the event to the
//! event time, so that no step straddles the discontinuity the caller puts there.
//!
//! A system may also give quadrature integrands `q(t, y)` from each evaluation
//! ([`System::rhs_quadrature`]); every step carries their integral by its own weights
//! ([`DenseStep::quadrature`]), outside the state and the error control. A step's interpolant is
//! built on first use, so that DOP853's three dense-output evaluations are spent only on steps
//! whose interior is read.
//!
//! This crate knows nothing about rockets: it integrates `dy/dt = f(t, y)` for `y ∈ ℝᴺ`.
//!
//! ```
//! use ode::{integrate, Direction, Event, Options, Stop};
//!
//! // x'' = −x from x(0) = 1: stop where x falls through 0.5, at t = π/3.
//! let oscillator = |_t: f64, y: &[f64; 2], dy: &mut [f64; 2]| {
//!     dy[0] = y[1];
//!     dy[1] = -y[0];
//! };
//! let half = |_t: f64, y: &[f64; 2]| y[0] - 0.5;
//! let events = [Event { function: &half, direction: Direction::Falling, terminal: true }];
//! let sol = integrate(&oscillator, 0.0, [1.0, 0.0], 10.0, &events, &Options::default(), &mut |_| {})
//!     .unwrap();
//! assert_eq!(sol.stop, Stop::Event(0));
//! assert!((sol.t - std::f64::consts::FRAC_PI_3).abs() < 1e-9);
//! ```
//!
//! Why our own integrator: the crates measured for this project either have no event location
//! (`ode_solvers`, `russell_ode`), no Dormand–Prince pair (`diffsol`), or locate events early and
//! carry a wrong DOP853 dense output (`differential-equations` 0.7).

mod events;
mod rk;
mod tableau;

use rk::{
    QuadratureStages, Span, Stages, all_finite, attempt_evaluations, finish_evaluations,
    fsal_index, interpolant_evaluations,
};

/// The most quadrature integrands a [`System`] may give.
pub const QUADRATURES: usize = 4;

/// Quadrature integrands `q(t, y)`, or their integrals over a step ([`DenseStep::quadrature`]).
pub type Quadrature = [f64; QUADRATURES];

/// The right-hand side `f(t, y)` of `dy/dt = f(t, y)`, and optionally quadrature integrands.
///
/// A quadrature integrand `q(t, y)` is integrated along the solution as the extra components
/// `dQ/dt = q(t, y)` would be, with the step's own Runge–Kutta weights, `Q = h Σ b_j q(stage j)`
/// (the order of the method), but outside the state: it is neither fed back nor part of the
/// error control, so the steps and the state are those of the system without it, bit for bit.
/// A system gives integrands of values its right-hand side computes anyway (for a rocket, its
/// Δv budget's F/m and g·v̂), so that they cost no extra evaluation.
pub trait System<const N: usize> {
    /// Writes `f(t, y)` into `dydt`.
    fn rhs(&self, t: f64, y: &[f64; N], dydt: &mut [f64; N]);

    /// Whether the system gives quadrature integrands ([`System::rhs_quadrature`]); when it
    /// does, [`integrate`] evaluates every stage with them. The default is `false`.
    #[inline]
    fn has_quadrature(&self) -> bool {
        false
    }

    /// Writes `f(t, y)` into `dydt` (the same numbers as [`System::rhs`]) and the quadrature
    /// integrands at `(t, y)` into `q` (unused entries left as they are). The default computes
    /// `rhs` alone.
    #[inline]
    fn rhs_quadrature(&self, t: f64, y: &[f64; N], dydt: &mut [f64; N], _q: &mut Quadrature) {
        self.rhs(t, y, dydt);
    }

    /// Writes rows of an approximation of the Jacobian ∂f/∂y at `(t, y)` (where `f = f(t, y)`
    /// is given) into `rows`: those of the components the system knows to be stiff, every other
    /// row taken as 0. Only [`Method::Ros34pw2`] reads them; the default (no row) makes that
    /// method an explicit one.
    #[inline]
    fn stiff_rows(&self, _t: f64, _y: &[f64; N], _f: &[f64; N], rows: &mut StiffRows<N>) {
        rows.count = 0;
    }

    /// One stage of the additive method [`Method::Ark436`], for a system split as
    /// `f = f_E + f_I` with `f_I` its stiff part: solves the stage equation
    /// `Y = z + hγ f_I(t, Y)` for `Y` (given `z` and `hγ`; `hγ = 0` gives `Y = z`), and writes
    /// `Y` into `y`, `f(t, Y)` (the whole right-hand side, as [`System::rhs`]) into `f`,
    /// `f_I(t, Y)` into `f_implicit` and, when `q` is given, the quadrature integrands at
    /// `(t, Y)` into it. The method treats `f − f_I` explicitly.
    ///
    /// The default has no stiff part (`Y = z`, `f_I = 0`): the method is then its explicit
    /// tableau. A system whose stiff rows depend on the others only through values it computes
    /// anyway solves them here at the cost of one evaluation.
    #[inline]
    #[allow(clippy::too_many_arguments)]
    fn imex_stage(
        &self,
        t: f64,
        z: &[f64; N],
        _hg: f64,
        y: &mut [f64; N],
        f: &mut [f64; N],
        f_implicit: &mut [f64; N],
        q: Option<&mut Quadrature>,
    ) {
        *y = *z;
        match q {
            Some(q) => self.rhs_quadrature(t, z, f, q),
            None => self.rhs(t, z, f),
        }
        *f_implicit = [0.0; N];
    }
}

/// Up to [`StiffRows::MAX`] rows of a Jacobian: row `r < count` is `∂f_i/∂y` with
/// `i = index[r]`; the rows of the other components are 0 (the approximation a Rosenbrock-W
/// method solves with).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StiffRows<const N: usize> {
    pub count: usize,
    pub index: [usize; 4],
    pub row: [[f64; N]; 4],
}

impl<const N: usize> StiffRows<N> {
    /// The most rows a system may give.
    pub const MAX: usize = 4;

    /// No row.
    pub const fn none() -> Self {
        StiffRows {
            count: 0,
            index: [0; 4],
            row: [[0.0; N]; 4],
        }
    }
}

impl<const N: usize, F> System<N> for F
where
    F: Fn(f64, &[f64; N], &mut [f64; N]) + ?Sized,
{
    #[inline]
    fn rhs(&self, t: f64, y: &[f64; N], dydt: &mut [f64; N]) {
        self(t, y, dydt)
    }
}

/// The Runge–Kutta pair.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Dormand–Prince 5(4) with 4th-order dense output.
    Dp5,
    /// Dormand–Prince 8(5,3) with 7th-order dense output.
    Dop853,
    /// Rosenbrock-W ROS34PW2, order 3(2), linearly implicit in the system's stiff rows,
    /// with the cubic Hermite dense output.
    Ros34pw2,
    /// Kennedy–Carpenter ARK4(3)6L\[2\]SA, order 4(3): explicit in the non-stiff part, ESDIRK in
    /// the stiff part the system solves ([`System::imex_stage`]); cubic Hermite dense output.
    Ark436,
}

impl Method {
    /// Order of the propagated solution (5, 8, 3 or 4).
    pub const fn order(self) -> u32 {
        match self {
            Method::Dp5 => 5,
            Method::Dop853 => 8,
            Method::Ros34pw2 => 3,
            Method::Ark436 => 4,
        }
    }
}

/// Integration options. Error control per component `i` uses the scale
/// `atol + rtol · max(|y_i|, |y_new_i|)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    pub method: Method,
    /// Relative tolerance, in (0, 1).
    pub rtol: f64,
    /// Absolute tolerance, > 0 (same for every component).
    pub atol: f64,
    /// First trial step; `None` picks one as Hairer's `hinit` does.
    /// A magnitude (> 0): its sign follows the direction of integration.
    pub initial_step: Option<f64>,
    /// Largest step magnitude allowed (default: unbounded).
    pub max_step: f64,
    /// Largest number of accepted + rejected steps in one [`integrate`] call.
    pub max_steps: usize,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            method: Method::Dop853,
            rtol: 1e-10,
            atol: 1e-10,
            initial_step: None,
            max_step: f64::INFINITY,
            max_steps: 100_000,
        }
    }
}

fn invalid(name: &'static str, reason: String) -> Error {
    Error::InvalidOption { name, reason }
}

impl Options {
    /// Checks that tolerances and step limits are usable.
    ///
    /// `rtol` must lie in (0, 1) and `atol` be finite and > 0; `max_step` > 0 (may be +∞);
    /// `initial_step`, if given, finite and > 0; `max_steps` ≥ 1. The error names the option.
    pub fn validate(&self) -> Result<(), Error> {
        if !(self.rtol > 0.0 && self.rtol < 1.0) {
            return Err(invalid(
                "rtol",
                format!("must be in (0, 1), got {}", self.rtol),
            ));
        }
        if !(self.atol > 0.0 && self.atol.is_finite()) {
            return Err(invalid(
                "atol",
                format!("must be finite and > 0, got {}", self.atol),
            ));
        }
        if self.max_step.is_nan() || self.max_step <= 0.0 {
            return Err(invalid(
                "max_step",
                format!("must be > 0 (may be infinite), got {}", self.max_step),
            ));
        }
        if let Some(h) = self.initial_step
            && !(h > 0.0 && h.is_finite())
        {
            return Err(invalid(
                "initial_step",
                format!("must be finite and > 0 (a magnitude), got {h}"),
            ));
        }
        if self.max_steps == 0 {
            return Err(invalid("max_steps", "must be at least 1".to_string()));
        }
        Ok(())
    }
}

/// Work counters.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Right-hand-side evaluations [`integrate`] made (including event location's dense-output
    /// stages and event snapping).
    ///
    /// For a run without events and with finite derivatives throughout: DOPRI5 makes
    /// `6·(accepted + rejected) + 1` evaluations, DOP853 `11·(accepted + rejected) +
    /// accepted + 1` and ARK4(3)6L `5·(accepted + rejected) + accepted + 1` (each of its stage
    /// evaluations [`System::imex_stage`] counts as one), plus 1 when the initial step is chosen by `hinit`. A DOP853 step in which an
    /// event is located adds its interpolant's 3 dense-output stages; a terminal event adds 6
    /// (DOPRI5) or 12 (DOP853) for the snapping step, unless the event falls exactly on the end of
    /// the step (which needs neither). The dense-output stages of a step whose interior only the
    /// observer reads ([`DenseStep::eval`]) are evaluated then, and not counted here.
    pub evaluations: u64,
    pub accepted_steps: u64,
    pub rejected_steps: u64,
}

impl std::ops::AddAssign for Stats {
    fn add_assign(&mut self, other: Stats) {
        self.evaluations += other.evaluations;
        self.accepted_steps += other.accepted_steps;
        self.rejected_steps += other.rejected_steps;
    }
}

/// One accepted step and its continuous extension over `[t_start, t_end]`
/// (`t_end < t_start` when integrating backwards).
///
/// The interpolant is DOPRI5's `contd5` (order 4) or DOP853's `contd8` (order 7) of Hairer's
/// codes (ROS34PW2 and ARK4(3)6L: the cubic Hermite interpolant of the ends), in the nested form `y₀ + θ(Δ + (1−θ)(F₁ + θ(F₂ + …)))` with `θ = (t − t_start)/h`.
///
/// When the system gives quadrature integrands ([`System::has_quadrature`]) the step also
/// carries their integrals over it and their values at its end (zero otherwise).
///
/// The interpolant is built on the first [`DenseStep::eval`] inside the step, from the step's
/// stages and, for DOP853, its three extra stages, evaluated then with the step's system
/// (which is why the step borrows it): a step whose interior nobody reads costs no
/// dense-output evaluation. The numbers are those of building it at once, bit for bit. (The step
/// was accepted on its own stages: should a dense-output stage not be finite, the interpolated
/// states are not either.)
#[derive(Clone)]
pub struct DenseStep<'s, const N: usize> {
    system: &'s dyn System<N>,
    method: Method,
    t_start: f64,
    t_end: f64,
    /// Step length used by the Runge–Kutta stages (`≈ t_end − t_start`).
    h: f64,
    y_start: [f64; N],
    y_end: [f64; N],
    /// The stages `k_0..k_12` the interpolant is built from (DOPRI5: `k_0..k_6`; ROS34PW2:
    /// `f(t_start, y_start)` and `f(t_end, y_end)` in `k_0` and `k_5`; ARK4(3)6L: in `k_0` and
    /// `k_12`), on the heap and shared by
    /// the step's clones, so that a step moves and clones at the size of its interpolant.
    stages: std::rc::Rc<[[f64; N]; 13]>,
    /// `F₁..F₆` (DOPRI5 uses `F₁..F₃`; `F₀ = y_end − y_start`), once built.
    coefficients: std::cell::OnceCell<[[f64; N]; 6]>,
    /// `∫ q dt` over the step, `h Σ b_j q_j` with the step's weights.
    quadrature: Quadrature,
    /// `q(t_end, y_end)`.
    quadrature_end: Quadrature,
}

impl<const N: usize> std::fmt::Debug for DenseStep<'_, N> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DenseStep")
            .field("method", &self.method)
            .field("t_start", &self.t_start)
            .field("t_end", &self.t_end)
            .field("y_start", &self.y_start)
            .field("y_end", &self.y_end)
            .field("interpolated", &self.is_interpolated())
            .finish_non_exhaustive()
    }
}

impl<const N: usize> DenseStep<'_, N> {
    /// Whether the interpolant has been built (by an [`DenseStep::eval`] inside the step).
    #[inline]
    pub fn is_interpolated(&self) -> bool {
        self.coefficients.get().is_some()
    }
    /// The interpolant's coefficients, built on first use (DOP853: 3 evaluations).
    #[inline]
    fn coefficients(&self) -> &[[f64; N]; 6] {
        self.coefficients.get_or_init(|| {
            let span = rk::Span {
                t: self.t_start,
                y: &self.y_start,
                h: self.h,
                t_new: self.t_end,
            };
            rk::interpolant(self.method, self.system, span, &self.y_end, &self.stages)
        })
    }
    #[inline]
    pub fn t_start(&self) -> f64 {
        self.t_start
    }
    #[inline]
    pub fn t_end(&self) -> f64 {
        self.t_end
    }
    /// Signed step length `t_end − t_start` as used by the Runge–Kutta stages.
    #[inline]
    pub fn h(&self) -> f64 {
        self.h
    }
    /// The method that produced the step.
    #[inline]
    pub fn method(&self) -> Method {
        self.method
    }
    /// The interpolated state at `t` (meant for `t` within the step; exact at both ends, which
    /// need no interpolant).
    #[inline]
    pub fn eval(&self, t: f64) -> [f64; N] {
        if t == self.t_start {
            return self.y_start;
        }
        if t == self.t_end {
            return self.y_end;
        }
        let x = (t - self.t_start) / self.h;
        rk::eval_dense(
            self.method,
            x,
            &self.y_start,
            &self.y_end,
            self.coefficients(),
        )
    }
    #[inline]
    pub fn y_start(&self) -> [f64; N] {
        self.y_start
    }
    #[inline]
    pub fn y_end(&self) -> [f64; N] {
        self.y_end
    }
    /// The integrals `∫ q dt` of the system's quadrature integrands over the step (signed like
    /// `h`), by the step's own weights: DOP853's 8th-order `b`, DOPRI5's 5th-order, ROS34PW2's
    /// 3rd-order, ARK4(3)6L's 4th-order. Zero when the system gives none.
    #[inline]
    pub fn quadrature(&self) -> &Quadrature {
        &self.quadrature
    }
    /// The quadrature integrands at the end of the step, `q(t_end, y_end)`, from the
    /// evaluation there that the method makes anyway. Zero when the system gives none.
    #[inline]
    pub fn quadrature_end(&self) -> &Quadrature {
        &self.quadrature_end
    }
}

/// Which sign changes of an event function count.
///
/// Signs are compared in the order the integration visits the times: from the start of a step to
/// its end. When integrating backwards (`t_end < t0`), [`Direction::Rising`] therefore fires
/// where `g` *decreases* as a function of `t` (it grows as the integration proceeds).
///
/// A value that is exactly zero at the start of a step never fires in that step: a crossing needs
/// a strictly negative (rising) or strictly positive (falling) start value. A zero at the end of a
/// step fires (and then does not fire again in the next step).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// From negative to zero or positive (in the direction of integration).
    Rising,
    /// From positive to zero or negative.
    Falling,
    /// Either.
    Either,
}

/// A scalar function of the state whose zeros are events.
pub trait EventFunction<const N: usize> {
    fn value(&self, t: f64, y: &[f64; N]) -> f64;
}

impl<const N: usize, F> EventFunction<N> for F
where
    F: Fn(f64, &[f64; N]) -> f64 + ?Sized,
{
    #[inline]
    fn value(&self, t: f64, y: &[f64; N]) -> f64 {
        self(t, y)
    }
}

/// An event to watch for during [`integrate`].
pub struct Event<'a, const N: usize> {
    pub function: &'a dyn EventFunction<N>,
    pub direction: Direction,
    /// A terminal event stops the integration at its time.
    pub terminal: bool,
}

/// A located event.
///
/// `t` is the end of the root finder's final bracket (width ≈ machine precision in `t`) that lies
/// on the far side of the crossing, so `g` has already changed sign (or is zero) there, as seen
/// on the dense output.
#[derive(Clone, Debug, PartialEq)]
pub struct EventHit<const N: usize> {
    /// Index of the event in the slice given to [`integrate`].
    pub index: usize,
    pub t: f64,
    pub y: [f64; N],
    /// `true` if the function went from negative to zero or positive (in the direction of
    /// integration), `false` if from positive to zero or negative.
    pub rising: bool,
}

/// Why [`integrate`] stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// `t_end` was reached.
    EndTime,
    /// The terminal event with this index fired.
    Event(usize),
}

/// Result of one [`integrate`] call.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution<const N: usize> {
    /// Final time and state (at `t_end`, or at the terminal event).
    pub t: f64,
    pub y: [f64; N],
    pub stop: Stop,
    /// Every located event in time order; a terminal event, if any, is last.
    pub hits: Vec<EventHit<N>>,
    pub stats: Stats,
    /// Step size the controller proposed last, a good first step for a following call.
    ///
    /// A magnitude (> 0), usable as [`Options::initial_step`]. When the last step was shortened
    /// to land on `t_end`, it is not smaller than the step the controller had proposed before the
    /// shortening (a short final step says nothing about the step the solution allows). It is
    /// `initial_step` (or 0 if none) when `t_end == t0` and no step was taken.
    pub next_step: f64,
}

/// Integration failures; each carries the time at which it happened.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Error {
    #[error("invalid integrator option `{name}`: {reason}")]
    InvalidOption { name: &'static str, reason: String },
    #[error("step size became too small at t = {t} s")]
    StepSizeTooSmall { t: f64 },
    #[error("more than {max_steps} steps before t = {t} s")]
    TooManySteps { t: f64, max_steps: usize },
    #[error("non-finite state or derivative at t = {t} s")]
    NonFinite { t: f64 },
}

/// Step-size controller constants of Hairer's codes.
struct Controller {
    /// Exponent of the error in the step factor.
    expo1: f64,
    /// Exponent of the error in the shrink factor after a rejection (ARK4(3)6L: the estimate
    /// behaves as h² in a stiff transient, its stage order, not as h⁴; the others: `expo1`).
    expo_reject: f64,
    /// Lund stabilisation exponent (PI controller).
    beta: f64,
    safe: f64,
    /// `1/facmin`: largest shrink divisor.
    facc1: f64,
    /// `1/facmax`: smallest divisor (largest growth).
    facc2: f64,
}

impl Controller {
    const fn of(method: Method) -> Controller {
        match method {
            // DOPRI5: beta = 0.04, expo1 = 0.2 − 0.75·beta, facmin 0.2, facmax 10.
            Method::Dp5 => Controller {
                expo1: 0.2 - 0.75 * 0.04,
                expo_reject: 0.2 - 0.75 * 0.04,
                beta: 0.04,
                safe: 0.9,
                facc1: 1.0 / 0.2,
                facc2: 1.0 / 10.0,
            },
            // DOP853: beta = 0, expo1 = 1/8, facmin 0.333, facmax 6.
            Method::Dop853 => Controller {
                expo1: 1.0 / 8.0,
                expo_reject: 1.0 / 8.0,
                beta: 0.0,
                safe: 0.9,
                facc1: 1.0 / 0.333,
                facc2: 1.0 / 6.0,
            },
            // ROS34PW2: the error of the embedded order-2 solution is O(h³); facmin 0.2,
            // facmax 6 (as Hairer's RODAS).
            Method::Ros34pw2 => Controller {
                expo1: 1.0 / 3.0,
                expo_reject: 1.0 / 3.0,
                beta: 0.0,
                safe: 0.9,
                facc1: 1.0 / 0.2,
                facc2: 1.0 / 6.0,
            },
            // ARK4(3)6L[2]SA: the embedded order-3 solution's error is O(h⁴); facmin 0.2,
            // facmax 6.
            Method::Ark436 => Controller {
                expo1: 1.0 / 4.0,
                expo_reject: 1.0 / 2.0,
                beta: 0.0,
                safe: 0.9,
                facc1: 1.0 / 0.2,
                facc2: 1.0 / 6.0,
            },
        }
    }
}

/// Hairer's `hinit`: a first step such that `h^order · max(‖f₀‖, ‖f′‖) ≈ 0.01` (one evaluation).
#[allow(clippy::too_many_arguments)]
fn hinit<const N: usize, S: System<N> + ?Sized>(
    system: &S,
    t: f64,
    y: &[f64; N],
    f0: &[f64; N],
    dir: f64,
    hmax: f64,
    order: u32,
    rtol: f64,
    atol: f64,
) -> f64 {
    let (mut dnf, mut dny) = (0.0, 0.0);
    for i in 0..N {
        let sk = atol + rtol * y[i].abs();
        dnf += (f0[i] / sk).powi(2);
        dny += (y[i] / sk).powi(2);
    }
    let h = if dnf <= 1e-10 || dny <= 1e-10 {
        1e-6
    } else {
        (dny / dnf).sqrt() * 0.01
    };
    let h = dir * h.min(hmax);
    // Explicit Euler step, then estimate the second derivative.
    let mut y1 = *y;
    for (y1i, f0i) in y1.iter_mut().zip(f0) {
        *y1i += h * f0i;
    }
    let mut f1 = [0.0; N];
    system.rhs(t + h, &y1, &mut f1);
    let mut der2 = 0.0;
    for i in 0..N {
        let sk = atol + rtol * y[i].abs();
        der2 += ((f1[i] - f0[i]) / sk).powi(2);
    }
    let der2 = der2.sqrt() / h.abs();
    // f64::max ignores a NaN from a non-finite f1; the first step then fails and shrinks.
    let der12 = der2.max(dnf.sqrt());
    let h1 = if der12 <= 1e-15 {
        (h.abs() * 1e-3).max(1e-6)
    } else {
        (0.01 / der12).powf(1.0 / f64::from(order))
    };
    dir * (100.0 * h.abs()).min(h1).min(hmax)
}

/// An event found inside the current step.
#[derive(Clone, Copy)]
struct Found {
    t: f64,
    index: usize,
    rising: bool,
}

/// Integrates from `(t0, y0)` to `t_end` (either direction), watching `events`.
///
/// `observer` receives every accepted step in order; the last one ends exactly at the returned
/// time. When a terminal event fires inside a step, the state at the event is recomputed by a
/// Runge–Kutta step of the truncated length, and that truncated step is what the observer gets.
///
/// After each accepted step every event function is evaluated at the step end; a sign change
/// allowed by its [`Direction`] is located on the dense output by Brent's method to about
/// machine precision in `t`. Events in one step are handled in time order (at equal times,
/// non-terminal ones first): non-terminal ones are recorded in [`Solution::hits`] with the
/// interpolated state, and the first terminal one ends the call.
///
/// A trial step whose stages or result are not finite is rejected and retried with a step
/// shrunk by the controller's largest factor; [`Error::NonFinite`] is returned only when that
/// drives the step below the smallest allowed step (`1e-14 · max(|t|, min(1, |t_end − t0|))`),
/// which otherwise gives [`Error::StepSizeTooSmall`].
pub fn integrate<'s, const N: usize, S: System<N>>(
    system: &'s S,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    events: &[Event<'_, N>],
    options: &Options,
    observer: &mut dyn FnMut(&DenseStep<'s, N>),
) -> Result<Solution<N>, Error> {
    options.validate()?;
    if !t0.is_finite() {
        return Err(invalid("t0", format!("must be finite, got {t0}")));
    }
    if !t_end.is_finite() {
        return Err(invalid("t_end", format!("must be finite, got {t_end}")));
    }
    if !all_finite(&y0) {
        return Err(invalid("y0", "must be finite".to_string()));
    }
    let method = options.method;
    let mut stats = Stats::default();
    let mut hits = Vec::new();
    if t_end == t0 {
        return Ok(Solution {
            t: t0,
            y: y0,
            stop: Stop::EndTime,
            hits,
            stats,
            next_step: options.initial_step.unwrap_or(0.0),
        });
    }

    let dir = if t_end > t0 { 1.0 } else { -1.0 };
    let ctl = Controller::of(method);
    let (rtol, atol, hmax) = (options.rtol, options.atol, options.max_step);

    let mut k: Stages<N> = [[0.0; N]; 16];
    // The quadrature integrands at each stage, when the system gives them.
    let mut quadrature_stages: QuadratureStages = [[0.0; QUADRATURES]; 16];
    let mut qk = system.has_quadrature().then_some(&mut quadrature_stages);
    rk::first(method, system, t0, &y0, (&mut k, qk.as_deref_mut()));
    stats.evaluations += 1;
    if !all_finite(&k[0]) {
        return Err(Error::NonFinite { t: t0 });
    }
    let mut h = match options.initial_step {
        Some(h0) => dir * h0.min(hmax),
        None => {
            stats.evaluations += 1;
            hinit(
                system,
                t0,
                &y0,
                &k[0],
                dir,
                hmax,
                method.order(),
                rtol,
                atol,
            )
        }
    };

    // Event values at the start of the current step; allocated once per call.
    let mut g_prev: Vec<f64> = events.iter().map(|e| e.function.value(t0, &y0)).collect();
    let mut g_new = vec![0.0; events.len()];
    let mut found: Vec<Found> = Vec::with_capacity(events.len());

    let h_floor_scale = (t_end - t0).abs().min(1.0);
    let mut t = t0;
    let mut y = y0;
    let mut y_new = [0.0; N];
    let mut facold: f64 = 1e-4;
    let mut spare: Option<std::rc::Rc<[[f64; N]; 13]>> = None;
    let mut reject = false;
    let mut nonfinite = false;
    let mut attempts = 0usize;

    loop {
        if attempts >= options.max_steps {
            return Err(Error::TooManySteps {
                t,
                max_steps: options.max_steps,
            });
        }
        if h.abs() < 1e-14 * t.abs().max(h_floor_scale) {
            return Err(if nonfinite {
                Error::NonFinite { t }
            } else {
                Error::StepSizeTooSmall { t }
            });
        }
        // Land exactly on t_end; stretch the step by up to 1% (within max_step) rather than
        // leave a sliver, as Hairer's codes do.
        let h_proposed = h;
        let remaining = t_end - t;
        let last = remaining.abs() <= (1.01 * h.abs()).min(hmax);
        if last {
            h = remaining;
        }
        let t_new = if last { t_end } else { t + h };

        attempts += 1;
        stats.evaluations += attempt_evaluations(method);
        let span = Span { t, y: &y, h, t_new };
        let mut err = rk::attempt(
            method,
            system,
            span,
            (&mut k, qk.as_deref_mut()),
            &mut y_new,
            (rtol, atol),
        );
        if err <= 1.0 {
            stats.evaluations += finish_evaluations(method);
            if !rk::finish(method, system, span, (&mut k, qk.as_deref_mut()), &y_new) {
                err = f64::INFINITY;
            }
        }
        nonfinite = !err.is_finite();
        let fac11 = err.powf(ctl.expo1);

        if err > 1.0 {
            // Rejected: shrink (by at most 1/facmin; by exactly that for a non-finite trial).
            stats.rejected_steps += 1;
            h /= (err.powf(ctl.expo_reject) / ctl.safe).min(ctl.facc1);
            reject = true;
            continue;
        }

        // Accepted: PI controller proposal for the next step.
        stats.accepted_steps += 1;
        // x^0 = 1 for every x: DOP853's and ROS34PW2's controller (β = 0) skips the power.
        let stabilisation = if ctl.beta == 0.0 {
            1.0
        } else {
            facold.powf(ctl.beta)
        };
        let fac = (fac11 / stabilisation / ctl.safe).clamp(ctl.facc2, ctl.facc1);
        facold = err.max(1e-4);
        let mut h_next = h / fac;
        if h_next.abs() > hmax {
            h_next = dir * hmax;
        }
        if reject {
            h_next = dir * h_next.abs().min(h.abs());
        }
        reject = false;
        let next_step = if last {
            h_next.abs().max(h_proposed.abs().min(hmax))
        } else {
            h_next.abs()
        };

        let step = rk::dense(
            system,
            method,
            span,
            &y_new,
            &k,
            qk.as_deref(),
            spare.take(),
        );

        // Events: sign changes over the step, located on the dense output.
        found.clear();
        for (i, ev) in events.iter().enumerate() {
            let g0 = g_prev[i];
            let g1 = ev.function.value(t_new, &y_new);
            g_new[i] = g1;
            let rising = g0 < 0.0 && g1 >= 0.0;
            let falling = g0 > 0.0 && g1 <= 0.0;
            let fires = match ev.direction {
                Direction::Rising => rising,
                Direction::Falling => falling,
                Direction::Either => rising || falling,
            };
            if fires {
                if g1 != 0.0 && !step.is_interpolated() {
                    stats.evaluations += interpolant_evaluations(method);
                }
                let te = if g1 == 0.0 {
                    t_new
                } else {
                    let g = |tt: f64| ev.function.value(tt, &step.eval(tt));
                    events::brent(g, t, t_new, g0, g1, 2.0 * f64::EPSILON * h.abs())
                };
                found.push(Found {
                    t: te,
                    index: i,
                    rising,
                });
            }
        }
        if !found.is_empty() {
            found.sort_unstable_by(|a, b| {
                (dir * a.t)
                    .total_cmp(&(dir * b.t))
                    .then(events[a.index].terminal.cmp(&events[b.index].terminal))
                    .then(a.index.cmp(&b.index))
            });
            let mut terminal = None;
            for f in &found {
                if events[f.index].terminal {
                    terminal = Some(*f);
                    break;
                }
                hits.push(EventHit {
                    index: f.index,
                    t: f.t,
                    y: step.eval(f.t),
                    rising: f.rising,
                });
            }
            if let Some(f) = terminal {
                // Snap: a fresh step from the start of this step to the event time.
                let (y_event, snapped) = if f.t == t_new {
                    (y_new, step)
                } else {
                    let hs = f.t - t;
                    let mut ys = [0.0; N];
                    stats.evaluations += attempt_evaluations(method) + finish_evaluations(method);
                    let snap = Span {
                        t,
                        y: &y,
                        h: hs,
                        t_new: f.t,
                    };
                    let e = rk::attempt(
                        method,
                        system,
                        snap,
                        (&mut k, qk.as_deref_mut()),
                        &mut ys,
                        (rtol, atol),
                    );
                    if !(e.is_finite()
                        && rk::finish(method, system, snap, (&mut k, qk.as_deref_mut()), &ys))
                    {
                        return Err(Error::NonFinite { t: f.t });
                    }
                    (
                        ys,
                        rk::dense(system, method, snap, &ys, &k, qk.as_deref(), None),
                    )
                };
                observer(&snapped);
                hits.push(EventHit {
                    index: f.index,
                    t: f.t,
                    y: y_event,
                    rising: f.rising,
                });
                return Ok(Solution {
                    t: f.t,
                    y: y_event,
                    stop: Stop::Event(f.index),
                    hits,
                    stats,
                    next_step,
                });
            }
        }

        observer(&step);
        // The step's stage block, for the next step to reuse unless the observer kept a clone.
        spare = Some(step.stages);
        t = t_new;
        y = y_new;
        rk::carry(method, (&mut k, qk.as_deref_mut()));
        std::mem::swap(&mut g_prev, &mut g_new);
        if last {
            return Ok(Solution {
                t,
                y,
                stop: Stop::EndTime,
                hits,
                stats,
                next_step,
            });
        }
        h = h_next;
    }
}

/// Integrates with `steps` equal steps and no error control (for convergence-order checks).
///
/// Returns `y0` unchanged when `steps == 0` or `t_end == t0`.
pub fn integrate_fixed<const N: usize, S: System<N> + ?Sized>(
    system: &S,
    method: Method,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    steps: usize,
) -> [f64; N] {
    if steps == 0 || t_end == t0 {
        return y0;
    }
    let h = (t_end - t0) / steps as f64;
    let mut k: Stages<N> = [[0.0; N]; 16];
    let mut y = y0;
    let mut y_new = [0.0; N];
    for i in 0..steps {
        let t = t0 + i as f64 * h;
        let t_new = if i + 1 == steps {
            t_end
        } else {
            t0 + (i + 1) as f64 * h
        };
        if i == 0 || method != Method::Dp5 {
            rk::first(method, system, t, &y, (&mut k, None));
        } else {
            k[0] = k[fsal_index(method)];
        }
        let span = Span { t, y: &y, h, t_new };
        rk::step(method, system, span, (&mut k, None), &mut y_new);
        y = y_new;
    }
    y
}
