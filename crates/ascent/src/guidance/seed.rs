//! The seed's two guidance laws, exactly as its appendix code computes them, generalised to
//! the launch plane of any site and azimuth.

use nalgebra::Vector3;
use ode::Direction;

use super::{FlightContext, Guidance, Phase, Steering, Transition};
use crate::state::State;

/// Ground speeds below this are "at rest on the pad": the flight-path angle is taken as 0, as
/// the seed's code points the vehicle straight up when it has no ground-relative velocity.
const AT_REST_M_S: f64 = 1e-6;

/// The seed's ground velocity v_gr = v − ω × r_g (m/s): against the ground point r_g below the
/// vehicle, the surface point below ([`crate::body::Body::surface_velocity_below`], the seed's
/// definition) raised along the vertical by the pad's height, so that on a pad at any height
/// the vehicle is at rest (for a pad on the reference surface it is the seed's surface point,
/// to the bit). Only the seed's stage-1 law (and PEG's lift-off program, which is that law)
/// uses it; air quantities use [`crate::body::Body::air_relative_velocity`].
pub fn ground_velocity(state: &State, ctx: &FlightContext) -> Vector3<f64> {
    let body = ctx.body;
    let pad_height_m = ctx.launch.site_height_m;
    if pad_height_m == 0.0 {
        return state.v - body.surface_velocity_below(&state.r);
    }
    let ground = body.surface_point_below(&state.r) + pad_height_m * body.geodetic_up(&state.r);
    state.v - body.angular_velocity().cross(&ground)
}

/// Angle between the local vertical and the ground-relative velocity (rad), the seed's γ of
/// stage 1: acos(r̂ · v̂_gr), with v_gr the seed's [`ground_velocity`].
/// Computed as atan2(|r̂ × v_gr|, r̂ · v_gr), which is exact near 0 and defined at rest.
pub fn ground_angle_from_vertical(state: &State, ctx: &FlightContext) -> f64 {
    let v_gr = ground_velocity(state, ctx);
    if v_gr.norm() < AT_REST_M_S {
        return 0.0;
    }
    let r_hat = state.r.normalize();
    r_hat.cross(&v_gr).norm().atan2(r_hat.dot(&v_gr))
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Stage1Mode {
    Vertical,
    PitchOver,
    GravityTurn,
}

/// The seed's stage-1 law (its `stage1` function):
///
/// - thrust along the launch vertical until `vertical_rise_m` above the pad;
/// - then along the fixed inertial direction sin(pitch)·downrange + cos(pitch)·up of the launch
///   frame (the seed's `[sin(pitch) cos(pitch) 0]`);
/// - from the moment the ground-relative velocity is `pitch` or more from the local vertical,
///   along the ground-relative velocity (gravity turn) until burnout.
///
/// The seed tests these conditions afresh at every evaluation; here each is latched at its
/// event, which is the same flight because altitude and the angle only grow in this phase.
#[derive(Clone, Debug)]
pub struct SeedGravityTurn {
    pitch_rad: f64,
    vertical_rise_m: f64,
    mode: Stage1Mode,
}

impl SeedGravityTurn {
    pub fn new(pitch_rad: f64, vertical_rise_m: f64) -> SeedGravityTurn {
        SeedGravityTurn {
            pitch_rad,
            vertical_rise_m,
            mode: Stage1Mode::Vertical,
        }
    }

    fn pitch_event(&self, state: &State, ctx: &FlightContext) -> f64 {
        ground_angle_from_vertical(state, ctx) - self.pitch_rad
    }

    /// Height above the pad less the vertical rise (the seed's "altitude below 100 m" with the
    /// altitude measured from the pad).
    fn rise_event(&self, state: &State, ctx: &FlightContext) -> f64 {
        ctx.body.altitude_m(&state.r) - ctx.launch.site_height_m - self.vertical_rise_m
    }
}

impl Guidance for SeedGravityTurn {
    fn phase(&self) -> Phase {
        match self.mode {
            Stage1Mode::Vertical => Phase::VerticalRise,
            Stage1Mode::PitchOver => Phase::PitchOver,
            Stage1Mode::GravityTurn => Phase::GravityTurn,
        }
    }

    fn start(&mut self, _t: f64, state: &State, ctx: &FlightContext) -> Transition {
        // The seed's precedence: gravity turn first, then "altitude below 100 m".
        if self.mode != Stage1Mode::GravityTurn && self.pitch_event(state, ctx) >= 0.0 {
            self.mode = Stage1Mode::GravityTurn;
        } else if self.mode == Stage1Mode::Vertical && self.rise_event(state, ctx) >= 0.0 {
            self.mode = Stage1Mode::PitchOver;
        }
        Transition::Continue
    }

    fn steer(&self, _t: f64, state: &State, ctx: &FlightContext) -> Steering {
        let launch = ctx.launch;
        let direction = match self.mode {
            Stage1Mode::Vertical => launch.up,
            Stage1Mode::PitchOver => {
                let (s, c) = self.pitch_rad.sin_cos();
                s * launch.downrange + c * launch.up
            }
            Stage1Mode::GravityTurn => ground_velocity(state, ctx).normalize(),
        };
        Steering::full_thrust(direction)
    }

    fn events(&self) -> Vec<Direction> {
        match self.mode {
            Stage1Mode::Vertical => vec![Direction::Rising, Direction::Rising],
            Stage1Mode::PitchOver => vec![Direction::Rising],
            Stage1Mode::GravityTurn => Vec::new(),
        }
    }

    fn event_value(&self, i: usize, _t: f64, state: &State, ctx: &FlightContext) -> f64 {
        match (self.mode, i) {
            (Stage1Mode::Vertical, 1) => self.rise_event(state, ctx),
            _ => self.pitch_event(state, ctx),
        }
    }

    fn on_event(&mut self, i: usize, _t: f64, _state: &State, _ctx: &FlightContext) -> Transition {
        self.mode = match (self.mode, i) {
            (Stage1Mode::Vertical, 1) => Stage1Mode::PitchOver,
            _ => Stage1Mode::GravityTurn,
        };
        Transition::Continue
    }
}

/// The quantities of the seed's stage-2 law at one state (its `stage2` function).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExplicitTerms {
    /// Time-to-go to injection Dt = p (τ − t) (s).
    pub time_to_go_s: f64,
    /// Horizontal and vertical components p1, p2 of the commanded thrust (m/s).
    pub p1: f64,
    pub p2: f64,
}

impl ExplicitTerms {
    /// Commanded pitch above the local horizon χ = atan2(p2, p1) (rad).
    pub fn chi_rad(&self) -> f64 {
        self.p2.atan2(self.p1)
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Stage2Mode {
    Explicit,
    Terminal,
}

/// The seed's stage-2 explicit law, adapted from Ariane 4's (flat planet, circular target):
///
/// ```text
/// u = v sin γ, w = v cos γ           (horizontal and vertical inertial speed)
/// Du = v_des − u, Dw = −w, Dr = h_des − h
/// τ = v_e / (F / M₀),  q = Du / v_e,  p = 1 − e^(−q),  Dt = p (τ − t)
/// C = (q − p) / (q − p − q p / 2)    if Dt ≥ freeze, else 0
/// p1 = v_e Dt / (τ − t),  p2 = Dw − g Dt + C (Dr / Dt − w / 2),  g = −μ/R²
/// χ = atan2(p2, p1),  thrust = cos χ · (downrange horizontal) + sin χ · r̂
/// ```
///
/// with t the stage time. Here τ − t is computed as v_e m / F, which is the same number for a
/// full-thrust burn from M₀. Cutoff when the semi-major axis reaches the target radius, located
/// as the specific energy reaching −μ / (2 r_des) (monotone, unlike a). The freeze at
/// Dt = `terminal_freeze_s` is an event and is latched. In the terminal phase the time-to-go
/// reaching zero before the energy (the horizontal speed has reached v_des below the target
/// altitude, which the seed's equatorial ascent never does but an inclined or oblate one can)
/// also cuts off: past it the law would command thrust against the velocity.
#[derive(Clone, Debug)]
pub struct SeedExplicit {
    terminal_freeze_s: f64,
    mode: Stage2Mode,
    /// The figures fixed for the stage, latched by `start` (see [`StageFigures`]).
    fixed: Option<StageFigures>,
    notes: Vec<String>,
}

/// What the law needs of the body, the target and the engines, the same at every evaluation
/// of a stage: the target speed v_des = √(μ / r_des), the surface gravity μ / R², 1 / v_e and
/// v_e / F for the thrust F it was computed at. `start` latches them (a square root and four
/// divisions fewer per evaluation, one of them on the chain each evaluation waits on:
/// q = Du / v_e is Du · (1 / v_e)). An engine-out changes only the engine count, so only the
/// thrust: every evaluation reads the thrust from the stage and uses the latched v_e / F only
/// at that same thrust, so nothing latched goes stale.
#[derive(Clone, Copy, Debug, PartialEq)]
struct StageFigures {
    speed_m_s: f64,
    surface_gravity_m_s2: f64,
    per_exhaust_velocity_s_m: f64,
    thrust_n: f64,
    exhaust_velocity_per_thrust_s_kg: f64,
}

impl StageFigures {
    fn of(ctx: &FlightContext) -> StageFigures {
        let stage = ctx.stage();
        let ve = stage.exhaust_velocity_m_s();
        StageFigures {
            speed_m_s: ctx.target.speed_m_s(ctx.body),
            surface_gravity_m_s2: ctx.body.surface_gravity_m_s2(),
            per_exhaust_velocity_s_m: 1.0 / ve,
            thrust_n: stage.thrust_n(),
            exhaust_velocity_per_thrust_s_kg: ve / stage.thrust_n(),
        }
    }
}

/// The burn's part of the law at one state: v_e, q = Du / v_e, p = 1 − e^(−q) and the
/// time-to-go Dt = p (τ − t), all that the time-to-go event needs.
struct Burn {
    ve: f64,
    q: f64,
    p: f64,
    dt: f64,
}

impl SeedExplicit {
    pub fn new(terminal_freeze_s: f64) -> SeedExplicit {
        SeedExplicit {
            terminal_freeze_s,
            mode: Stage2Mode::Explicit,
            fixed: None,
            notes: Vec::new(),
        }
    }

    /// Evaluates the law at a state.
    pub fn terms(&self, state: &State, ctx: &FlightContext) -> ExplicitTerms {
        self.terms_at(&Vertical::of(state), state, ctx)
    }

    /// The stage's fixed figures: latched by `start`, else (a law evaluated before it)
    /// computed.
    #[inline(always)]
    fn fixed(&self, ctx: &FlightContext) -> StageFigures {
        self.fixed.unwrap_or_else(|| StageFigures::of(ctx))
    }

    /// The burn's terms at a state whose vertical is computed.
    #[inline(always)]
    fn burn(&self, vertical: &Vertical, state: &State, ctx: &FlightContext) -> Burn {
        let stage = ctx.stage();
        let ve = stage.exhaust_velocity_m_s();
        let fixed = self.fixed(ctx);
        // τ − t = v_e m / F, with v_e / F latched unless the thrust has changed since.
        let thrust = stage.thrust_n();
        let ve_per_thrust = if thrust == fixed.thrust_n {
            fixed.exhaust_velocity_per_thrust_s_kg
        } else {
            ve / thrust
        };
        let tau_minus_t = state.m * ve_per_thrust;
        let du = fixed.speed_m_s - vertical.u;
        let q = du * fixed.per_exhaust_velocity_s_m;
        let p = one_minus_exp_neg(q);
        Burn {
            ve,
            q,
            p,
            dt: p * tau_minus_t,
        }
    }

    /// The time-to-go Dt at a state (the law's event functions), without the steering.
    fn time_to_go_s(&self, state: &State, ctx: &FlightContext) -> f64 {
        self.burn(&Vertical::of(state), state, ctx).dt
    }

    /// The law's terms with the state's vertical already computed (the steering reuses it).
    #[inline(always)]
    fn terms_at(&self, vertical: &Vertical, state: &State, ctx: &FlightContext) -> ExplicitTerms {
        let Burn { ve, q, p, dt } = self.burn(vertical, state, ctx);
        let w = vertical.w;
        // Altitude as the target measures it, above the equatorial radius (on the seed's
        // sphere the height above the surface); the geodetic height would aim an inclined
        // ascent on an oblate body below the target radius.
        let alt = vertical.r_m - ctx.body.equatorial_radius_m;
        let dw = -w;
        let dr = ctx.target.altitude_m - alt;
        // Within a mode the law stays smooth: the switch to C = 0 happens at the freeze event,
        // not inside a step.
        let gain = match self.mode {
            // C (Dr/Dt − w/2) with C = (q − p) / (q − p − q p / 2), as one division:
            // (q − p)(Dr − w Dt / 2) / ((q − p − q p / 2) Dt).
            Stage2Mode::Explicit => {
                let k = q - p;
                k * (dr - 0.5 * w * dt) / ((k - 0.5 * q * p) * dt)
            }
            // C = 0: the Dr/Dt term is absent, so a vanishing Dt never divides here.
            Stage2Mode::Terminal => 0.0,
        };
        // p1 = v_e Dt / (τ − t) = v_e p.
        let p1 = ve * p;
        let g = -self.fixed(ctx).surface_gravity_m_s2;
        let p2 = dw - g * dt + gain;
        ExplicitTerms {
            time_to_go_s: dt,
            p1,
            p2,
        }
    }
}

/// The Taylor coefficients of (1 − e^(−q)) / q = Σₙ (−q)ⁿ / (n + 1)!, n = 0..17: each the
/// correctly rounded 1/(n + 1)! (the factorials up to 18! are exact in f64).
const ONE_MINUS_EXP_NEG: [f64; 18] = {
    let mut c = [0.0; 18];
    let mut factorial = 1.0;
    let mut n = 0;
    while n < 18 {
        factorial *= (n + 1) as f64;
        let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
        c[n] = sign / factorial;
        n += 1;
    }
    c
};

/// p = 1 − e^(−q), the burn's fraction of the time to τ. For |q| ≤ 1 (where the seed's
/// law runs) its Taylor series to q¹⁸, q Σₙ (−q)ⁿ/(n + 1)! (truncation below 1/19! ≈ 8·10⁻¹⁸
/// relative), by Estrin's scheme: inline products on q, q², q⁴, q⁸ and q¹⁶ instead of a call
/// to `exp` on the chain of square roots and divisions each evaluation waits on. Within a few
/// ulp of the exact value (1 − exp(−q) loses accuracy as q → 0); beyond |q| ≤ 1, 1 − exp(−q).
#[inline(always)]
fn one_minus_exp_neg(q: f64) -> f64 {
    if q.abs() > 1.0 {
        return 1.0 - (-q).exp();
    }
    let c = &ONE_MINUS_EXP_NEG;
    let q2 = q * q;
    let q4 = q2 * q2;
    let q8 = q4 * q4;
    let q16 = q8 * q8;
    let a: [f64; 9] = core::array::from_fn(|k| c[2 * k] + c[2 * k + 1] * q);
    let b0 = a[0] + a[1] * q2;
    let b1 = a[2] + a[3] * q2;
    let b2 = a[4] + a[5] * q2;
    let b3 = a[6] + a[7] * q2;
    let d0 = b0 + b1 * q4;
    let d1 = b2 + b3 * q4;
    q * ((d0 + d1 * q8) + a[8] * q16)
}

/// The local vertical of a state, computed once per evaluation: |r|, r̂, the vertical speed
/// w = v · r̂ and the horizontal speed u = |v − w r̂| = √(|v|² − (v · r)² / |r|²). The speeds
/// come from v · r and |r|² directly, not through r̂, which keeps the chain of dependent
/// square roots and divisions that each evaluation waits on short.
struct Vertical {
    r_m: f64,
    r_hat: Vector3<f64>,
    w: f64,
    u: f64,
}

impl Vertical {
    #[inline]
    fn of(state: &State) -> Vertical {
        let r2 = state.r.norm_squared();
        let r_m = r2.sqrt();
        let per_r = 1.0 / r_m;
        let vr = state.v.dot(&state.r);
        let u2 = state.v.norm_squared() - vr * vr / r2;
        Vertical {
            r_m,
            r_hat: state.r * per_r,
            w: vr * per_r,
            u: u2.max(0.0).sqrt(),
        }
    }
}

/// Unit vector of the horizontal in the launch plane at `r`, pointing downrange.
pub fn downrange_horizontal(r: &Vector3<f64>, ctx: &FlightContext) -> Vector3<f64> {
    ctx.launch.plane_normal().cross(&r.normalize()).normalize()
}

impl Guidance for SeedExplicit {
    fn phase(&self) -> Phase {
        match self.mode {
            Stage2Mode::Explicit => Phase::ExplicitGuidance,
            Stage2Mode::Terminal => Phase::TerminalGuidance,
        }
    }

    fn start(&mut self, t: f64, state: &State, ctx: &FlightContext) -> Transition {
        self.fixed = Some(StageFigures::of(ctx));
        if ctx.energy_past_target_j_kg(state) >= 0.0 {
            return Transition::Cutoff;
        }
        let time_to_go = self.time_to_go_s(state, ctx);
        if t == ctx.ignition_time_s && time_to_go < 0.0 {
            // Dt = p (τ − t) with p = 1 − e^(−Du/v_e) is negative when the horizontal
            // speed is already past the target's: the law would thrust backwards, and cutting
            // off at once would burn nothing. It has no steering to this target from here.
            let r_hat = state.r.normalize();
            let u = (state.v - state.v.dot(&r_hat) * r_hat).norm();
            self.notes.push(format!(
                "seed_explicit has no steering to the target from here: the horizontal speed \
                 at ignition, {u:.1} m/s, is already above the target's {:.1} m/s (time-to-go \
                 {time_to_go:.1} s)",
                ctx.target.speed_m_s(ctx.body)
            ));
            return Transition::Fail;
        }
        if self.mode == Stage2Mode::Explicit && time_to_go < self.terminal_freeze_s {
            self.mode = Stage2Mode::Terminal;
        }
        if self.mode == Stage2Mode::Terminal && time_to_go <= 0.0 {
            return Transition::Cutoff;
        }
        Transition::Continue
    }

    fn steer(&self, _t: f64, state: &State, ctx: &FlightContext) -> Steering {
        // cos χ · horizontal + sin χ · vertical with χ = atan2(p2, p1), written without the
        // trigonometry: (p1 · horizontal + p2 · vertical) / |(p1, p2)|.
        // The horizontal ĥ = n × r̂ / |n × r̂| (n the launch plane's normal) depends on the
        // position alone, so it is ready before the law's terms are (off the chain of square
        // roots, divisions and the exponential that each evaluation waits on); after p2 the
        // chain is one square root, one division and a scaling.
        let vertical = Vertical::of(state);
        let across = ctx.launch.plane_normal().cross(&vertical.r_hat);
        let horizontal = across * (1.0 / across.norm());
        let terms = self.terms_at(&vertical, state, ctx);
        let norm = (terms.p1 * terms.p1 + terms.p2 * terms.p2).sqrt();
        let direction = if norm > 0.0 {
            (terms.p1 * horizontal + terms.p2 * vertical.r_hat) * (1.0 / norm)
        } else {
            horizontal // atan2(0, 0) = 0: along the horizontal
        };
        Steering::full_thrust(direction)
    }

    fn events(&self) -> Vec<Direction> {
        match self.mode {
            // 0: cutoff (energy reaches the target's); 1: terminal freeze, or in the terminal
            // phase the time-to-go running out.
            Stage2Mode::Explicit | Stage2Mode::Terminal => {
                vec![Direction::Rising, Direction::Falling]
            }
        }
    }

    fn event_value(&self, i: usize, _t: f64, state: &State, ctx: &FlightContext) -> f64 {
        match (self.mode, i) {
            (_, 0) => ctx.energy_past_target_j_kg(state),
            (Stage2Mode::Explicit, _) => self.time_to_go_s(state, ctx) - self.terminal_freeze_s,
            (Stage2Mode::Terminal, _) => self.time_to_go_s(state, ctx),
        }
    }

    fn on_event(&mut self, i: usize, _t: f64, _state: &State, _ctx: &FlightContext) -> Transition {
        match (self.mode, i) {
            (Stage2Mode::Explicit, 1) => {
                self.mode = Stage2Mode::Terminal;
                Transition::Continue
            }
            _ => Transition::Cutoff,
        }
    }

    fn take_notes(&mut self) -> Vec<String> {
        std::mem::take(&mut self.notes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scenario;
    use crate::mission::Mission;

    fn seed_mission() -> Mission {
        Scenario::seed().to_mission().unwrap()
    }

    fn context<'a>(
        m: &'a Mission,
        frame: &'a crate::launch::LaunchFrame,
        stage_index: usize,
    ) -> FlightContext<'a> {
        FlightContext {
            body: &m.environment.body,
            launch: frame,
            target: &m.guidance.target,
            vehicle: &m.vehicle,
            stage_index,
            ignition_time_s: 0.0,
        }
    }

    /// A state `height_m` above the pad with a ground-relative speed of 100 m/s at `angle_rad`
    /// from the vertical, towards downrange.
    fn stage1_state(ctx: &FlightContext, height_m: f64, angle_rad: f64) -> State {
        let launch = ctx.launch;
        let r = launch.site_position + height_m * launch.up;
        let (s, c) = angle_rad.sin_cos();
        let v =
            ctx.body.surface_velocity_below(&r) + 100.0 * (s * launch.downrange + c * launch.up);
        State { r, v, m: 90e3 }
    }

    #[test]
    fn one_minus_exp_neg_is_expm1_within_a_few_ulp() {
        // Reference: −expm1(−q), libm's accurate e^x − 1 (an independent evaluation).
        for i in -2000..=2000 {
            let q = f64::from(i) * 1e-3;
            for q in [q, q * 1e-6, q + 0.5e-3] {
                let got = one_minus_exp_neg(q);
                let exact = -(-q).exp_m1();
                let ulp = f64::EPSILON * exact.abs();
                assert!(
                    (got - exact).abs() <= 4.0 * ulp,
                    "q = {q}: {got} vs {exact} ({} ulp)",
                    (got - exact).abs() / ulp.max(f64::MIN_POSITIVE)
                );
            }
        }
        assert_eq!(one_minus_exp_neg(0.0), 0.0);
        // Beyond |q| = 1 it is 1 − exp(−q) itself.
        for q in [1.5_f64, -3.0, 20.0] {
            assert_eq!(one_minus_exp_neg(q), 1.0 - (-q).exp());
        }
    }

    #[test]
    fn ground_angle_is_measured_from_the_vertical() {
        let m = seed_mission();
        let frame = m.launch_frame();
        let ctx = context(&m, &frame, 0);
        for angle in [0.01_f64, 0.3, 1.2] {
            let got = ground_angle_from_vertical(&stage1_state(&ctx, 1000.0, angle), &ctx);
            // At 1 km the vertical through the vehicle is the pad's to 1e-15: the angle is the one
            // built in.
            assert!((got - angle).abs() < 1e-12, "{got} vs {angle}");
        }
        // At rest with the surface (the pad): straight up, angle 0.
        let pad = stage1_state(&ctx, 0.0, 0.0);
        let at_rest = State {
            v: ctx.body.surface_velocity_below(&pad.r),
            ..pad
        };
        assert_eq!(ground_angle_from_vertical(&at_rest, &ctx), 0.0);
    }

    #[test]
    fn stage_start_past_the_pitch_angle_goes_straight_to_the_gravity_turn() {
        // The seed's precedence: a state already `pitch` or more from the vertical turns at
        // once, even above the vertical-rise height (which alone would mean the pitch-over).
        let m = seed_mission();
        let frame = m.launch_frame();
        let ctx = context(&m, &frame, 0);
        let pitch = 0.1;
        let cases = [
            // (height above the pad, angle from the vertical, phase after start)
            (1000.0, 0.3, Phase::GravityTurn),
            (50.0, 0.3, Phase::GravityTurn),
            (1000.0, 0.05, Phase::PitchOver),
            (50.0, 0.05, Phase::VerticalRise),
        ];
        for (height, angle, phase) in cases {
            let state = stage1_state(&ctx, height, angle);
            let mut law = SeedGravityTurn::new(pitch, 100.0);
            assert_eq!(law.start(0.0, &state, &ctx), Transition::Continue);
            assert_eq!(law.phase(), phase, "height {height}, angle {angle}");
            let dir = law.steer(0.0, &state, &ctx).direction;
            let expected = match phase {
                Phase::GravityTurn => {
                    (state.v - ctx.body.surface_velocity_below(&state.r)).normalize()
                }
                Phase::PitchOver => pitch.sin() * frame.downrange + pitch.cos() * frame.up,
                _ => frame.up,
            };
            assert!((dir - expected).norm() < 1e-15, "{phase:?}");
            // The latched mode has only the events that can still end it.
            let n = match phase {
                Phase::VerticalRise => 2,
                Phase::PitchOver => 1,
                _ => 0,
            };
            assert_eq!(law.events().len(), n);
        }
        // In the gravity turn a start (after another transition) keeps it, whatever the state.
        let mut law = SeedGravityTurn::new(pitch, 100.0);
        law.start(0.0, &stage1_state(&ctx, 1000.0, 0.3), &ctx);
        law.start(0.0, &stage1_state(&ctx, 50.0, 0.0), &ctx);
        assert_eq!(law.phase(), Phase::GravityTurn);
    }

    #[test]
    fn stage_start_exactly_at_the_thresholds_latches_them() {
        // "angle ≥ pitch" and "altitude ≥ rise": equality counts, as in the seed's conditions.
        let m = seed_mission();
        let frame = m.launch_frame();
        let ctx = context(&m, &frame, 0);
        let state = stage1_state(&ctx, 1000.0, 0.3);
        let mut law = SeedGravityTurn::new(ground_angle_from_vertical(&state, &ctx), 5000.0);
        law.start(0.0, &state, &ctx);
        assert_eq!(law.phase(), Phase::GravityTurn);
        let state = stage1_state(&ctx, 1000.0, 0.01);
        let mut law = SeedGravityTurn::new(0.1, m.environment.body.altitude_m(&state.r));
        law.start(0.0, &state, &ctx);
        assert_eq!(law.phase(), Phase::PitchOver);
    }

    #[test]
    fn stage1_events_switch_modes() {
        let m = seed_mission();
        let frame = m.launch_frame();
        let ctx = context(&m, &frame, 0);
        let pitch = 0.1;
        let mut law = SeedGravityTurn::new(pitch, 100.0);
        let state = stage1_state(&ctx, 150.0, 0.05);
        // Event 0: the angle from the vertical less the pitch; event 1: altitude less the rise.
        let angle = ground_angle_from_vertical(&state, &ctx);
        assert!((law.event_value(0, 0.0, &state, &ctx) - (angle - pitch)).abs() < 1e-15);
        let h = m.environment.body.altitude_m(&state.r);
        assert!((law.event_value(1, 0.0, &state, &ctx) - (h - 100.0)).abs() < 1e-9);
        law.on_event(1, 0.0, &state, &ctx);
        assert_eq!(law.phase(), Phase::PitchOver);
        assert!((law.event_value(0, 0.0, &state, &ctx) - (angle - pitch)).abs() < 1e-15);
        law.on_event(0, 0.0, &state, &ctx);
        assert_eq!(law.phase(), Phase::GravityTurn);
        // From the vertical rise, event 0 goes straight to the gravity turn.
        let mut law = SeedGravityTurn::new(pitch, 100.0);
        law.on_event(0, 0.0, &state, &ctx);
        assert_eq!(law.phase(), Phase::GravityTurn);
    }

    #[test]
    fn chi_is_the_angle_of_p2_over_p1() {
        // (p1, p2) = (1, √3): χ = 60°; (−1, 0): 180°; (0, −2): −90°; (3, 4): atan(4/3) = 53.13°.
        let terms = |p1: f64, p2: f64| ExplicitTerms {
            time_to_go_s: 1.0,
            p1,
            p2,
        };
        let deg = |x: f64| x.to_degrees();
        assert!((deg(terms(1.0, 3f64.sqrt()).chi_rad()) - 60.0).abs() < 1e-12);
        assert!((deg(terms(-1.0, 0.0).chi_rad()) - 180.0).abs() < 1e-12);
        assert!((deg(terms(0.0, -2.0).chi_rad()) + 90.0).abs() < 1e-12);
        assert!((deg(terms(3.0, 4.0).chi_rad()) - 53.130_102_354_155_98).abs() < 1e-12);
    }

    /// A stage-2 state at `altitude_m` above the equatorial radius, horizontal, downrange, at
    /// `speed` inertial, with the seed's stage-2 ignition mass.
    fn stage2_state(ctx: &FlightContext, altitude_m: f64, speed: f64) -> State {
        let r = (ctx.body.equatorial_radius_m + altitude_m) * ctx.launch.up;
        let v = speed * downrange_horizontal(&r, ctx);
        State {
            r,
            v,
            m: ctx.vehicle.ignition_mass_kg(1),
        }
    }

    #[test]
    fn explicit_terms_at_a_hand_worked_state() {
        // At 100 km, horizontal, 500 m/s below the 200 km circular speed:
        // q = 500 / v_e, p = 1 − e^(−q), Dt = p v_e m / F, p1 = v_e p, p2 = −g Dt + C (Dr / Dt)
        // (w = 0, Dw = 0), C = (q − p) / (q − p − q p / 2).
        let m = seed_mission();
        let frame = m.launch_frame();
        let ctx = context(&m, &frame, 1);
        let v_des = (4.28283e13_f64 / (3396.19e3 + 200e3)).sqrt();
        let state = stage2_state(&ctx, 100e3, v_des - 500.0);
        let ve = 465.5_f64 * 9.806; // the seed's g0
        let (mass, thrust) = (state.m, 2.0 * 110_100.0); // two RL-10B-2
        let q = 500.0 / ve;
        let p = 1.0 - (-q).exp();
        let dt = p * ve * mass / thrust;
        let c = (q - p) / (q - p - q * p / 2.0);
        let g0 = 4.28283e13 / (3396.19e3_f64 * 3396.19e3);
        let p2 = g0 * dt + c * (100e3 / dt);
        let law = SeedExplicit::new(30.0);
        let t = law.terms(&state, &ctx);
        assert!(
            (t.time_to_go_s - dt).abs() < 1e-6 * dt,
            "{} vs {dt}",
            t.time_to_go_s
        );
        assert!((t.p1 - ve * p).abs() < 1e-6 * ve * p);
        assert!((t.p2 - p2).abs() < 1e-6 * p2, "{} vs {p2}", t.p2);
        assert!((t.chi_rad() - p2.atan2(ve * p)).abs() < 1e-6);
        // The steering is cos χ horizontal + sin χ up.
        let dir = law.steer(0.0, &state, &ctx).direction;
        let chi = p2.atan2(ve * p);
        let expected = chi.cos() * downrange_horizontal(&state.r, &ctx) + chi.sin() * frame.up;
        assert!((dir - expected).norm() < 1e-6);
    }

    #[test]
    fn an_engine_out_after_start_is_felt_by_the_latched_law() {
        // `start` latches figures at two RL-10B-2; an engine-out then flies the same law on one
        // (it does not call `start` again): the time-to-go is p v_e m / F with the thrust of the
        // one engine left, twice the two engines' at the same state, as a law that never
        // latched computes it.
        let m = seed_mission();
        let frame = m.launch_frame();
        let ctx = context(&m, &frame, 1);
        let state = stage2_state(&ctx, 100e3, 3000.0);
        let mut law = SeedExplicit::new(30.0);
        assert_eq!(law.start(0.0, &state, &ctx), Transition::Continue);
        let both = law.terms(&state, &ctx).time_to_go_s;
        let one_out = m.vehicle.with_engines_lost(1, 1);
        let after = FlightContext {
            vehicle: &one_out,
            ..ctx
        };
        let ve = 465.5_f64 * 9.806;
        let v_des = (4.28283e13_f64 / (3396.19e3 + 200e3)).sqrt();
        let p = 1.0 - (-(v_des - 3000.0) / ve).exp();
        let dt = p * ve * state.m / 110_100.0;
        let latched = law.terms(&state, &after);
        assert!(
            (latched.time_to_go_s - dt).abs() < 1e-9 * dt,
            "{latched:?} vs {dt}"
        );
        assert!((latched.time_to_go_s - 2.0 * both).abs() < 1e-9 * dt);
        let fresh = SeedExplicit::new(30.0).terms(&state, &after);
        assert!((latched.time_to_go_s - fresh.time_to_go_s).abs() < 1e-12 * dt);
        assert!((latched.p2 - fresh.p2).abs() < 1e-12 * fresh.p2.abs());
        assert!((law.event_value(1, 0.0, &state, &after) - (dt - 30.0)).abs() < 1e-9 * dt);
    }

    #[test]
    fn stage2_starting_under_the_freeze_or_at_zero_time_to_go() {
        // Time-to-go Dt ≈ (v_des − u) m / F for a small speed deficit: a deficit of F/m · 5 s
        // starts 5 s from cutoff, under the 30 s freeze: terminal phase at once, no altitude
        // gain. A deficit of zero is Dt = 0: cutoff at ignition; a surplus (Dt < 0) too.
        let m = seed_mission();
        let frame = m.launch_frame();
        let ctx = context(&m, &frame, 1);
        let v_des = m.guidance.target.speed_m_s(&m.environment.body);
        let accel = 2.0 * 110_100.0 / 42_982.0; // two RL-10B-2 on 42,982 kg
        let freeze = 30.0;

        let mut law = SeedExplicit::new(freeze);
        let state = stage2_state(&ctx, 100e3, v_des - 5.0 * accel);
        let dt = law.terms(&state, &ctx).time_to_go_s;
        assert!((dt - 5.0).abs() < 0.05, "{dt}");
        assert_eq!(law.start(0.0, &state, &ctx), Transition::Continue);
        assert_eq!(law.phase(), Phase::TerminalGuidance);
        // Terminal: C = 0, so p2 = Dw − g Dt = g0 Dt (horizontal flight).
        let g0 = m.environment.body.surface_gravity_m_s2();
        let p2 = law.terms(&state, &ctx).p2;
        assert!((p2 - g0 * dt).abs() < 1e-9 * p2, "{p2} vs {}", g0 * dt);
        // Its events: the energy reaching the target's, and Dt reaching zero.
        assert!((law.event_value(1, 0.0, &state, &ctx) - dt).abs() < 1e-12);
        assert_eq!(
            law.event_value(0, 0.0, &state, &ctx),
            ctx.energy_past_target_j_kg(&state)
        );
        assert_eq!(law.on_event(1, 0.0, &state, &ctx), Transition::Cutoff);

        // Just above the freeze: the explicit phase, with the altitude gain.
        let mut law = SeedExplicit::new(freeze);
        let state = stage2_state(&ctx, 100e3, v_des - 31.0 * accel);
        assert_eq!(law.start(0.0, &state, &ctx), Transition::Continue);
        assert_eq!(law.phase(), Phase::ExplicitGuidance);
        let dt = law.terms(&state, &ctx).time_to_go_s;
        assert!(dt > freeze && dt < 32.0, "{dt}");
        assert!((law.event_value(1, 0.0, &state, &ctx) - (dt - freeze)).abs() < 1e-12);
        assert_eq!(law.on_event(1, 0.0, &state, &ctx), Transition::Continue);
        assert_eq!(law.phase(), Phase::TerminalGuidance);
        // The explicit phase's cutoff event cuts off.
        let mut law = SeedExplicit::new(freeze);
        assert_eq!(law.on_event(0, 0.0, &state, &ctx), Transition::Cutoff);

        // Zero time-to-go below the target energy, under the freeze: cutoff at ignition.
        let state = stage2_state(&ctx, 100e3, v_des);
        assert!(ctx.energy_past_target_j_kg(&state) < 0.0);
        let mut law = SeedExplicit::new(freeze);
        assert!(law.terms(&state, &ctx).time_to_go_s.abs() < 1e-9);
        assert_eq!(law.start(0.0, &state, &ctx), Transition::Cutoff);
        // Negative time-to-go: the law has no steering to the target (it would thrust
        // backwards), so it fails at ignition and says why.
        let state = stage2_state(&ctx, 100e3, v_des + 10.0);
        assert!(ctx.energy_past_target_j_kg(&state) < 0.0);
        let mut law = SeedExplicit::new(freeze);
        assert!(law.terms(&state, &ctx).time_to_go_s < 0.0);
        assert_eq!(law.start(0.0, &state, &ctx), Transition::Fail);
        let notes = law.take_notes();
        assert!(notes[0].contains("no steering to the target"), "{notes:?}");
        // Zero freeze: Dt = 0 is not under it; explicit, and no cutoff yet.
        let state = stage2_state(&ctx, 100e3, v_des);
        let mut law = SeedExplicit::new(0.0);
        assert_eq!(law.start(0.0, &state, &ctx), Transition::Continue);
        assert_eq!(law.phase(), Phase::ExplicitGuidance);
        // Past the target energy: cutoff at ignition, even far from Dt = 0.
        let state = stage2_state(&ctx, 1000e3, v_des - 500.0);
        assert!(ctx.energy_past_target_j_kg(&state) > 0.0);
        assert!(SeedExplicit::new(freeze).terms(&state, &ctx).time_to_go_s > 60.0);
        assert_eq!(
            SeedExplicit::new(freeze).start(0.0, &state, &ctx),
            Transition::Cutoff
        );
    }

    #[test]
    fn a_raised_pad_is_at_rest_and_the_rise_counts_from_it() {
        // A pad 131 m above the ellipsoid co-rotates with the planet: at rest on it the ground
        // velocity is zero (the surface point below moves ω × 131 m ≈ 9 mm/s slower), and the
        // vertical rise is measured from the pad's height.
        let mut m = seed_mission();
        m.environment.launch.altitude_m = 131.0;
        let frame = m.launch_frame();
        let ctx = context(&m, &frame, 0);
        let body = &m.environment.body;
        let r = frame.site_position;
        let on_pad = State {
            r,
            v: body.angular_velocity().cross(&r),
            m: 90e3,
        };
        let v_gr = ground_velocity(&on_pad, &ctx);
        assert!(v_gr.norm() < 1e-9, "{v_gr:?}");
        assert_eq!(ground_angle_from_vertical(&on_pad, &ctx), 0.0);
        // 150 m above the pad along its vertical, moving 100 m/s at 0.3 rad from it relative
        // to the pad (the ground point below, at the pad's height): 50 m past a 100 m rise,
        // 0.2 rad past a 0.1 rad pitch.
        let r = frame.site_position + 150.0 * frame.up;
        let v = body.angular_velocity().cross(&frame.site_position)
            + 100.0 * (0.3_f64.sin() * frame.downrange + 0.3_f64.cos() * frame.up);
        let climbing = State { r, v, m: 90e3 };
        let law = SeedGravityTurn::new(0.1, 100.0);
        let rise = law.event_value(1, 0.0, &climbing, &ctx);
        assert!((rise - 50.0).abs() < 1e-6, "{rise}");
        let past = law.event_value(0, 0.0, &climbing, &ctx);
        assert!((past - 0.2).abs() < 1e-9, "{past}");
    }

    #[test]
    fn ground_speeds_under_a_micrometre_per_second_are_rest() {
        // On a planet that does not rotate the ground velocity is the velocity itself: a
        // horizontal 0.5 µm/s is "at rest" (angle 0, straight up), exactly 1 µm/s is not (π/2).
        let mut m = seed_mission();
        m.environment.body.rotation_rate_rad_s = 0.0;
        let frame = m.launch_frame();
        let ctx = context(&m, &frame, 0);
        for (speed, angle) in [(0.5e-6, 0.0), (1e-6, std::f64::consts::FRAC_PI_2)] {
            let state = State {
                r: frame.site_position,
                v: speed * frame.downrange,
                m: 90e3,
            };
            let got = ground_angle_from_vertical(&state, &ctx);
            assert!((got - angle).abs() < 1e-12, "{speed}: {got}");
        }
    }

    #[test]
    fn explicit_terms_of_a_climbing_state() {
        // At 100 km, climbing at w = 80 m/s with u = v_des − 300 m/s horizontally:
        // q = 300 / v_e, Dt = p v_e m / F, p1 = v_e p, p2 = −w + g0 Dt + C (Dr / Dt − w / 2).
        let m = seed_mission();
        let frame = m.launch_frame();
        let ctx = context(&m, &frame, 1);
        let v_des = (4.28283e13_f64 / (3396.19e3 + 200e3)).sqrt();
        let (u, w) = (v_des - 300.0, 80.0);
        let r = (3396.19e3 + 100e3) * frame.up;
        let state = State {
            r,
            v: u * downrange_horizontal(&r, &ctx) + w * frame.up,
            m: ctx.vehicle.ignition_mass_kg(1),
        };
        let ve = 465.5_f64 * 9.806;
        let q = 300.0 / ve;
        let p = 1.0 - (-q).exp();
        let dt = p * ve * state.m / (2.0 * 110_100.0);
        let c = (q - p) / (q - p - q * p / 2.0);
        let g0 = 4.28283e13 / (3396.19e3_f64 * 3396.19e3);
        let p2 = -w + g0 * dt + c * (100e3 / dt - w / 2.0);
        let t = SeedExplicit::new(30.0).terms(&state, &ctx);
        assert!(
            (t.time_to_go_s - dt).abs() < 1e-9 * dt,
            "{}",
            t.time_to_go_s
        );
        assert!((t.p1 - ve * p).abs() < 1e-9 * ve * p);
        assert!((t.p2 - p2).abs() < 1e-9 * p2.abs(), "{} vs {p2}", t.p2);
    }

    #[test]
    fn steering_without_trigonometry_is_the_atan2_form_off_the_launch_plane() {
        // A state 300 km out of the launch plane (so |n × r̂| < 1), climbing and off-plane in
        // velocity too: the steering equals cos χ · ĥ + sin χ · r̂ with χ = atan2(p2, p1) and
        // the vector forms of the law (u = |v − (v · r̂) r̂|, p1 = v_e Dt / (τ − t)), to rounding.
        let m = seed_mission();
        let frame = m.launch_frame();
        let ctx = context(&m, &frame, 1);
        let r = (3396.19e3 + 120e3) * frame.up + 300e3 * frame.plane_normal();
        let v = 3000.0 * downrange_horizontal(&r, &ctx) + 150.0 * r.normalize()
            - 40.0 * frame.plane_normal();
        let state = State {
            r,
            v,
            m: ctx.vehicle.ignition_mass_kg(1) - 5000.0,
        };
        for law in [SeedExplicit::new(30.0), {
            let mut terminal = SeedExplicit::new(30.0);
            terminal.mode = Stage2Mode::Terminal;
            terminal
        }] {
            let t = law.terms(&state, &ctx);
            let r_hat = r.normalize();
            let u = (v - v.dot(&r_hat) * r_hat).norm();
            let stage = ctx.stage();
            let ve = stage.exhaust_velocity_m_s();
            let tau = ve * state.m / stage.thrust_n();
            let q = (ctx.target.speed_m_s(ctx.body) - u) / ve;
            let dt = (1.0 - (-q).exp()) * tau;
            assert!((t.time_to_go_s - dt).abs() < 1e-12 * dt, "{t:?} vs {dt}");
            assert!((t.p1 - ve * dt / tau).abs() < 1e-12 * t.p1, "{t:?}");
            let chi = t.chi_rad();
            let expected = chi.cos() * downrange_horizontal(&r, &ctx) + chi.sin() * r_hat;
            let dir = law.steer(0.0, &state, &ctx).direction;
            assert!((dir - expected).norm() < 1e-15, "{dir:?} vs {expected:?}");
        }
    }

    #[test]
    fn terminal_law_at_zero_time_to_go_points_along_the_horizontal() {
        // At the target speed, horizontal: Dt = 0 and (terminal) C = 0, so p1 = p2 = 0 and
        // χ = atan2(0, 0) = 0: the thrust lies along the downrange horizontal.
        let m = seed_mission();
        let frame = m.launch_frame();
        let ctx = context(&m, &frame, 1);
        let v_des = m.guidance.target.speed_m_s(&m.environment.body);
        let state = stage2_state(&ctx, 100e3, v_des);
        let mut law = SeedExplicit::new(30.0);
        assert_eq!(law.start(0.0, &state, &ctx), Transition::Cutoff);
        assert_eq!(law.phase(), Phase::TerminalGuidance);
        let t = law.terms(&state, &ctx);
        assert!(t.p1.abs() < 1e-9 && t.p2.abs() < 1e-9, "{t:?}");
        let dir = law.steer(0.0, &state, &ctx).direction;
        let horizontal = downrange_horizontal(&state.r, &ctx);
        assert!((dir - horizontal).norm() < 1e-12, "{dir:?}");
        // Both modes watch the energy rising to the target's and Dt falling (to the freeze,
        // then to zero).
        let both = vec![Direction::Rising, Direction::Falling];
        assert_eq!(law.events(), both);
        assert_eq!(SeedExplicit::new(30.0).events(), both);
    }

    #[test]
    fn the_failure_note_gives_the_horizontal_speed() {
        // Horizontal 10 m/s above the target's, climbing at 50 m/s: the note names the
        // horizontal component, not the speed.
        let m = seed_mission();
        let frame = m.launch_frame();
        let ctx = context(&m, &frame, 1);
        let v_des = m.guidance.target.speed_m_s(&m.environment.body);
        let r = (3396.19e3 + 100e3) * frame.up;
        let state = State {
            r,
            v: (v_des + 10.0) * downrange_horizontal(&r, &ctx) + 50.0 * frame.up,
            m: ctx.vehicle.ignition_mass_kg(1),
        };
        let mut law = SeedExplicit::new(30.0);
        assert_eq!(law.start(0.0, &state, &ctx), Transition::Fail);
        let notes = law.take_notes();
        let expected = format!("{:.1} m/s, is already above", v_des + 10.0);
        assert!(notes[0].contains(&expected), "{notes:?} lacks {expected}");
    }
}
