//! The point-mass equations of motion in the planet-centred inertial frame.
//!
//! ```text
//! dr/dt = v
//! dv/dt = g(r) + (F / m) t̂ − (½ ρ |v_rel| S C_D / m) v_rel
//! dm/dt = −ṁ
//! ```
//!
//! with g the body's gravity, F the thrust along the guidance's unit vector t̂ (less the
//! ambient-pressure loss of engines with a nozzle exit area), ṁ the propellant flow (the seed's
//! section III; plus, beside the stage's own engines, the booster groups still attached, each on
//! its thrust curve: `vehicle::BoosterGroup`), and, when the vehicle has aerodynamics, drag against the velocity relative to
//! the co-rotating atmosphere v_rel = v − ω × r, with C_D a function of the Mach number
//! |v_rel| / a(h).
//!
//! In a rigid-body flight (the vehicle has a [`RigidBody`]) the integrated vector also carries
//! the attitude quaternion and the body rates ([`crate::state`]'s rigid-body layout), driven by
//! the quaternion kinematics and Euler's equations of [`crate::attitude`]:
//!
//! ```text
//! dq/dt = ½ q ⊗ (0, ω)
//! dω/dt = I⁻¹ (M − ω × I ω)
//! ```
//!
//! with M the body-axis moment about the centre of mass: the gimballed thrust's, the
//! reaction-control roll torque, the aerodynamic normal force's and rate damping
//! ([`crate::control`]). The thrust then points along the gimballed engines, not along the
//! guidance's direction (which the attitude controller tracks), and the aerodynamic normal
//! force joins the drag. With the inertia interpolated in the propellant mass, Euler's equations
//! carry the tensor's rate: I dω/dt = M − ω × I ω − (dI/dt) ω (the variable-mass term kept;
//! the jet damping of the exhaust, −ṁ l² ω across the axis, is left out: it is small against
//! the controller's rate damping 2 ζ ω_n I, `docs/attitude.md`). A body without engines or air falls as
//! the point mass does, term for term.
//!
//! Every evaluation also gives the integrands of the Δv budget ([`crate::flight::DeltaVBudget`])
//! as `ode` quadrature components ([`budget`]), from the thrust, gravity and drag it computes
//! anyway, so that the integrator integrates them with each step's own weights.

use nalgebra::{Matrix3, Vector3};

use crate::aerodynamics::{AirLoad, Drag};
use crate::atmosphere::Atmosphere;
use crate::attitude::quaternion_rate;
use crate::body::Body;
use crate::control::{
    AirData, AttitudeControl, attitude_error_rad as attitude_error_rad_of, thrust_direction_body,
};
use crate::guidance::{FlightContext, Guidance, Steering};
use crate::rigid_body::{MassProperties, RigidBody};
use crate::state::{self, STATE_DIM, State, derivative_vector};

/// Where the Δv budget's integrands sit among the quadrature components of
/// [`EquationsOfMotion`] (`ode::System::rhs_quadrature`), with v̂ = v/|v| (0 where |v| = 0):
/// the budget's integrals over a step are [`ode::DenseStep::quadrature`]'s entries at these
/// indices, and the thrust acceleration at the step's end (the g-load) is
/// [`ode::DenseStep::quadrature_end`]'s.
pub mod budget {
    /// |F|/m, the thrust acceleration (m/s²; 0 unpowered): the ideal Δv's integrand.
    pub const THRUST_ACCELERATION: usize = 0;
    /// g·v̂ (m/s²): minus the gravity loss's integrand.
    pub const GRAVITY_ALONG_VELOCITY: usize = 1;
    /// (|F| − F·v̂)/m (m/s²): the steering loss's integrand.
    pub const STEERING: usize = 2;
    /// D·v̂/m (m/s², D the aerodynamic force): minus the drag loss's integrand.
    pub const DRAG_ALONG_VELOCITY: usize = 3;
}

/// The unit vector along a velocity, zero for a vehicle at rest (where the budget's projections
/// vanish). One division: the budget's integrands only feed the budget's sums (outside the
/// state and the error control), where the rounding of v · (1/|v|) against v / |v| is far
/// below the quadrature's own error.
#[inline(always)]
fn unit_velocity(v: &Vector3<f64>) -> Vector3<f64> {
    let speed = v.norm();
    if speed == 0.0 {
        Vector3::zeros()
    } else {
        v * (1.0 / speed)
    }
}

/// Writes the budget's thrust integrands ([`budget`]) of a thrust `force` (N, PCI) of
/// magnitude `magnitude` (N) into `q`: |F|/m and (|F| − F·v̂)/m, with `per_kg` = 1/m.
#[inline(always)]
fn thrust_integrands(
    q: &mut ode::Quadrature,
    magnitude: f64,
    force: &Vector3<f64>,
    per_kg: f64,
    v_hat: &Vector3<f64>,
) {
    q[budget::THRUST_ACCELERATION] = magnitude * per_kg;
    q[budget::STEERING] = (magnitude - force.dot(v_hat)) * per_kg;
}

/// The engines of the burning stage under a guidance law.
pub struct PoweredFlight<'a> {
    pub guidance: &'a dyn Guidance,
    pub ctx: FlightContext<'a>,
    /// The air whose pressure reduces the thrust of engines with a nozzle exit area.
    pub ambient: &'a dyn Atmosphere,
}

impl PoweredFlight<'_> {
    /// Thrust force (N, PCI), mass flow (kg/s) and the commanded steering at a state. The
    /// throttle is held within the engine's [minimum, maximum] (the maximum 1 unless the
    /// engine is rated above its 100 % thrust).
    #[inline(always)]
    pub fn thrust(&self, t: f64, state: &State) -> (Vector3<f64>, f64, Steering) {
        let (thrust, flow, steering) = self.thrust_magnitude(t, state);
        (thrust * steering.direction, flow, steering)
    }

    /// [`PoweredFlight::thrust`] with the force as its magnitude (N): the force is that times
    /// the steering's direction.
    #[inline(always)]
    fn thrust_magnitude(&self, t: f64, state: &State) -> (f64, f64, Steering) {
        let mut steering = self.guidance.steer(t, state, &self.ctx);
        let stage = self.ctx.stage();
        steering.throttle = steering
            .throttle
            .clamp(stage.engine.min_throttle, stage.engine.max_throttle);
        let feels_pressure = stage.feels_ambient_pressure();
        let pressure = if feels_pressure {
            self.ambient
                .air(self.ctx.body.altitude_m(&state.r))
                .pressure_pa
        } else {
            0.0
        };
        if stage.boosters.is_empty() {
            let thrust = stage.thrust_at_n(pressure, steering.throttle);
            return (thrust, steering.throttle * stage.mass_flow_kg_s(), steering);
        }
        let (thrust, flow) = self.boosters(t, pressure);
        let thrust = stage.thrust_at_n(pressure, steering.throttle) + thrust;
        let flow = steering.throttle * stage.mass_flow_kg_s() + flow;
        (thrust, flow, steering)
    }

    /// Thrust (N) and mass flow (kg/s) of the stage's attached booster groups at mission time
    /// `t` and ambient pressure `pressure_pa`: each on its curve, unthrottled.
    #[inline]
    pub fn boosters(&self, t: f64, pressure_pa: f64) -> (f64, f64) {
        let tau = t - self.ctx.ignition_time_s;
        self.ctx
            .stage()
            .boosters
            .iter()
            .fold((0.0, 0.0), |(f, m), b| {
                (
                    f + b.thrust_at_n(pressure_pa, tau),
                    m + b.mass_flow_kg_s(tau),
                )
            })
    }
}

/// Equations of motion of one flight segment: gravity, thrust when powered, drag when the
/// vehicle has aerodynamics.
pub struct EquationsOfMotion<'a> {
    pub body: &'a Body,
    pub powered: Option<PoweredFlight<'a>>,
    pub drag: Option<Drag<'a>>,
    /// The vehicle as a rigid body: its attitude is integrated too (in the rigid-body layout).
    pub rigid_body: Option<&'a RigidBody>,
}

impl EquationsOfMotion<'_> {
    /// Thrust force, mass flow and steering when powered.
    #[inline]
    pub fn thrust(&self, t: f64, state: &State) -> Option<(Vector3<f64>, f64, Steering)> {
        self.powered.as_ref().map(|p| p.thrust(t, state))
    }

    /// The time derivative of the state.
    #[inline]
    pub fn derivative(&self, t: f64, state: &State) -> [f64; STATE_DIM] {
        self.derivative_and_budget(t, state, None)
    }

    /// The time derivative of the state, and the Δv budget's integrands ([`budget`]) into
    /// `quadrature` when given (the same derivative either way).
    #[inline(always)]
    fn derivative_and_budget(
        &self,
        t: f64,
        state: &State,
        mut quadrature: Option<&mut ode::Quadrature>,
    ) -> [f64; STATE_DIM] {
        let gravity = self.body.gravity(&state.r);
        let mut a = gravity;
        // The budget's v̂ and 1/m from one division, 1/(|v| m) (its integrands feed only the
        // budget's sums, outside the state and the error control).
        let projections = quadrature.as_deref_mut().map(|q| {
            let speed = state.v.norm();
            let (v_hat, per_kg) = if speed == 0.0 {
                (Vector3::zeros(), 1.0 / state.m)
            } else {
                let k = 1.0 / (speed * state.m);
                (state.v * (state.m * k), speed * k)
            };
            *q = [0.0; ode::QUADRATURES];
            q[budget::GRAVITY_ALONG_VELOCITY] = gravity.dot(&v_hat);
            (v_hat, per_kg)
        });
        let mut mdot = 0.0;
        if let Some((thrust, flow, steering)) =
            self.powered.as_ref().map(|p| p.thrust_magnitude(t, state))
        {
            let force = thrust * steering.direction;
            a += force / state.m;
            mdot = flow;
            if let (Some(q), Some((v_hat, per_kg))) = (quadrature.as_deref_mut(), &projections) {
                // |F| the engines' thrust.
                thrust_integrands(q, thrust, &force, *per_kg, v_hat);
            }
        }
        if let Some(drag) = &self.drag {
            let force = drag.force(self.body, state);
            a += force / state.m;
            if let (Some(q), Some((v_hat, per_kg))) = (quadrature, &projections) {
                q[budget::DRAG_ALONG_VELOCITY] = force.dot(v_hat) * per_kg;
            }
        }
        derivative_vector(&state.v, &a, -mdot)
    }
}

/// A rigid body's reading of an integrated vector: the point-mass state, the attitude as a
/// rotation matrix (body → PCI, from the normalised quaternion), the body rates and the gimbal
/// angles, each computed once per evaluation.
struct RigidView {
    state: State,
    /// Body → PCI (its transpose turns PCI vectors into body axes).
    body_to_pci: Matrix3<f64>,
    omega: Vector3<f64>,
    gimbal: [f64; 2],
}

impl RigidView {
    /// `None` in the point-mass layout.
    #[inline]
    fn of<const N: usize>(y: &[f64; N]) -> Option<RigidView> {
        let (attitude, gimbal) = (state::attitude(y)?, state::gimbal_rad(y)?);
        let state = State::from_vector(y);
        Some(RigidView {
            state,
            body_to_pci: attitude.body_to_inertial.to_rotation_matrix().into_inner(),
            omega: attitude.body_rates_rad_s,
            gimbal,
        })
    }

    /// A PCI vector in body axes.
    #[inline]
    fn to_body(&self, x: &Vector3<f64>) -> Vector3<f64> {
        self.body_to_pci.tr_mul(x)
    }
}

/// The engines' part of a powered rigid body's loads with attitude control: the thrust along
/// the gimballed engines and its moment, and the controller's outputs.
struct GimballedThrust {
    /// Thrust (N, body axes).
    thrust_body: Vector3<f64>,
    /// Moment of the thrust and the roll torque (N m, body axes).
    moment: Vector3<f64>,
    /// The gimbal command (pitch, yaw) (rad).
    command: [f64; 2],
}

impl EquationsOfMotion<'_> {
    /// The gimballed thrust of a controlled rigid body with mass properties `props` whose
    /// engines give `force` (along the guidance's `direction`, PCI): its magnitude along the
    /// gimbal angles, its moment about the centre of mass, and the controller's command and roll
    /// torque (module documentation of [`crate::control`]).
    #[inline]
    fn gimballed(
        control: &AttitudeControl,
        view: &RigidView,
        props: &MassProperties,
        force: &Vector3<f64>,
        direction: &Vector3<f64>,
    ) -> GimballedThrust {
        let magnitude = force.norm();
        let (command, roll) = Self::gimbal_command(control, view, props, magnitude, direction);
        Self::gimballed_at(&view.gimbal, props, magnitude, command, roll)
    }

    /// The controller's gimbal command (pitch, yaw) (rad) and roll torque (N m) for a
    /// controlled rigid body whose engines give a thrust of `magnitude` (N) along the
    /// guidance's `direction`: they depend on the attitude, the rates and the mass, not on the
    /// gimbal angles.
    #[inline]
    fn gimbal_command(
        control: &AttitudeControl,
        view: &RigidView,
        props: &MassProperties,
        magnitude: f64,
        direction: &Vector3<f64>,
    ) -> ([f64; 2], f64) {
        let t = &props.tensor;
        let inertia = Vector3::new(t.m11, t.m22, t.m33);
        control.command(
            &view.to_body(direction),
            &view.omega,
            &inertia,
            magnitude,
            props.gimbal_arm_m,
        )
    }

    /// The thrust of `magnitude` (N) along the engines at `gimbal` and its moment, with the
    /// controller's `command` and `roll` torque.
    #[inline]
    fn gimballed_at(
        gimbal: &[f64; 2],
        props: &MassProperties,
        magnitude: f64,
        command: [f64; 2],
        roll: f64,
    ) -> GimballedThrust {
        let arm = props.gimbal_arm_m;
        let thrust_body = magnitude * thrust_direction_body(gimbal);
        // (−l, 0, 0) × T t_b, and the reaction-control roll torque.
        let moment = Vector3::new(roll, arm * thrust_body.z, -arm * thrust_body.y);
        GimballedThrust {
            thrust_body,
            moment,
            command,
        }
    }

    /// The aerodynamic force (N, PCI: drag and the normal force) and moment (N m, body axes) on
    /// a rigid body: one air state and one air-relative velocity for both.
    #[inline]
    fn rigid_aero(&self, body: &RigidBody, view: &RigidView) -> (Vector3<f64>, Vector3<f64>) {
        let Some(drag) = &self.drag else {
            return (Vector3::zeros(), Vector3::zeros());
        };
        let state = &view.state;
        let air = drag.atmosphere.air(self.body.altitude_m(&state.r));
        if air.density_kg_m3 == 0.0 {
            return (Vector3::zeros(), Vector3::zeros());
        }
        let v_air = self.body.air_relative_velocity(&state.r, &state.v);
        let load = AirLoad::of_air_velocity(&air, &v_air, Some(drag.aerodynamics));
        let Some(aero) = &body.aero else {
            return (load.drag, Vector3::zeros());
        };
        let data = AirData {
            velocity_body_m_s: view.to_body(&v_air),
            dynamic_pressure_pa: 0.5 * air.density_kg_m3 * v_air.norm_squared(),
            mach: load.mach.unwrap_or(0.0),
            reference_area_m2: drag.aerodynamics.reference_area_m2,
        };
        let (normal, moment) = aero.force_and_moment(&data, &view.omega);
        (load.drag + view.body_to_pci * normal, moment)
    }

    /// The thrust of a rigid body (force PCI, mass flow, steering): along the gimballed engines
    /// under attitude control, else along the guidance's direction.
    #[inline]
    fn rigid_thrust(
        &self,
        body: &RigidBody,
        view: &RigidView,
        t: f64,
    ) -> Option<(Vector3<f64>, f64, Steering)> {
        let (force, flow, steering) = self.thrust(t, &view.state)?;
        if body.control.is_none() {
            return Some((force, flow, steering));
        }
        let thrust_body = force.norm() * thrust_direction_body(&view.gimbal);
        Some((view.body_to_pci * thrust_body, flow, steering))
    }

    /// The thrust (force, mass flow, steering) at an integrated vector: in the rigid-body layout
    /// along the gimballed engines, else along the guidance's direction.
    #[inline]
    pub fn thrust_at<const N: usize>(
        &self,
        t: f64,
        y: &[f64; N],
    ) -> Option<(Vector3<f64>, f64, Steering)> {
        match self.rigid_body.zip(RigidView::of(y)) {
            Some((body, view)) => self.rigid_thrust(body, &view, t),
            None => self.thrust(t, &State::from_vector(y)),
        }
    }

    /// The gimbal angles' rates (rad/s) at an integrated vector of a rigid body with attitude
    /// control; `None` otherwise.
    pub fn gimbal_rates_at<const N: usize>(&self, t: f64, y: &[f64; N]) -> Option<[f64; 2]> {
        let body = self.rigid_body?;
        let control = body.control.as_ref()?;
        let view = RigidView::of(y)?;
        let command = match self.thrust(t, &view.state) {
            Some((force, _, steering)) => {
                let props = body.mass_properties(view.state.m);
                Self::gimballed(control, &view, &props, &force, &steering.direction).command
            }
            None => [0.0, 0.0],
        };
        Some(control.gimbal_rates(&command, &view.gimbal))
    }

    /// The attitude error (rad) at an integrated vector of a powered rigid body with attitude
    /// control: the angle between its body x axis and the guidance's direction; `None`
    /// otherwise.
    pub fn attitude_error_at<const N: usize>(&self, t: f64, y: &[f64; N]) -> Option<f64> {
        let body = self.rigid_body?;
        body.control.as_ref()?;
        let attitude = state::attitude(y)?;
        let (_, _, steering) = self.thrust(t, &State::from_vector(y))?;
        Some(attitude_error_rad_of(
            &attitude.to_body(&steering.direction),
        ))
    }
}

impl EquationsOfMotion<'_> {
    /// The rates of either layout into `dydt` (module documentation), and the Δv budget's
    /// integrands ([`budget`]) into `quadrature` when given (the same rates either way).
    #[inline(always)]
    fn rates<const N: usize>(
        &self,
        t: f64,
        y: &[f64; N],
        dydt: &mut [f64; N],
        quadrature: Option<&mut ode::Quadrature>,
    ) {
        let (Some(body), Some(q), Some(view)) =
            (self.rigid_body, state::raw_quaternion(y), RigidView::of(y))
        else {
            let rates = self.derivative_and_budget(t, &State::from_vector(y), quadrature);
            state::set_point_mass_rates(dydt, &rates);
            return;
        };
        self.rigid_rates(body, &q, &view, t, dydt, quadrature, None);
    }

    /// The rigid body's rates (module documentation) into `dydt` and the Δv budget's
    /// integrands into `quadrature` when given. With `stage = Some(hγ)` the gimbal angles are
    /// those of an implicit stage (`ode::System::imex_stage`): `view`'s are the stage's
    /// explicit part z, and the actuator's equation is solved for them with the command
    /// computed once ([`AttitudeControl::implicit_gimbal`]), before the thrust is turned along
    /// them. Returns the gimbal angles the rates are at.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn rigid_rates<const N: usize>(
        &self,
        body: &RigidBody,
        q: &nalgebra::Quaternion<f64>,
        view: &RigidView,
        t: f64,
        dydt: &mut [f64; N],
        mut quadrature: Option<&mut ode::Quadrature>,
        stage: Option<f64>,
    ) -> [f64; 2] {
        let state = &view.state;
        let props = body.mass_properties(state.m);
        let (aero_force, aero_moment) = self.rigid_aero(body, view);
        let gravity = self.body.gravity(&state.r);
        let mut a = gravity + aero_force / state.m;
        let v_hat = quadrature.as_deref_mut().map(|q| {
            let v_hat = unit_velocity(&state.v);
            *q = [0.0; ode::QUADRATURES];
            q[budget::GRAVITY_ALONG_VELOCITY] = gravity.dot(&v_hat);
            q[budget::DRAG_ALONG_VELOCITY] = aero_force.dot(&v_hat) / state.m;
            v_hat
        });
        let mut moment = body.applied_moment_n_m + aero_moment;
        let mut mdot = 0.0;
        // Engines off: the actuator centres the nozzle.
        let mut command = [0.0, 0.0];
        let mut gimbal = view.gimbal;
        let solve = |command: &[f64; 2], gimbal: &mut [f64; 2]| {
            if let (Some(hg), Some(control)) = (stage, &body.control) {
                *gimbal = control.implicit_gimbal(command, &view.gimbal, hg);
            }
        };
        let mut solved = false;
        if let Some((force, flow, steering)) = self.thrust(t, state) {
            let force = match &body.control {
                Some(control) => {
                    // |F| once for the controller's authority and the thrust along the engines.
                    let magnitude = force.norm();
                    let (c, roll) =
                        Self::gimbal_command(control, view, &props, magnitude, &steering.direction);
                    solve(&c, &mut gimbal);
                    solved = true;
                    let g = Self::gimballed_at(&gimbal, &props, magnitude, c, roll);
                    let along_engines = view.body_to_pci * g.thrust_body;
                    a += along_engines / state.m;
                    moment += g.moment;
                    command = g.command;
                    along_engines
                }
                None => {
                    a += force / state.m;
                    force
                }
            };
            mdot = flow;
            if let (Some(q), Some(v_hat)) = (quadrature, &v_hat) {
                thrust_integrands(q, force.norm(), &force, 1.0 / state.m, v_hat);
            }
        }
        if !solved {
            solve(&command, &mut gimbal);
        }
        state::set_point_mass_rates(dydt, &derivative_vector(&state.v, &a, -mdot));
        // Euler's equations with the tensor's rate: I dω/dt = M − ω × I ω − (dI/dt) ω.
        let omega = &view.omega;
        let h_rate = props.tensor_per_kg * (-mdot) * omega;
        let omega_dot = props.inverse * (moment - omega.cross(&(props.tensor * omega)) - h_rate);
        let gimbal_rates = body
            .control
            .as_ref()
            .map_or([0.0, 0.0], |c| c.gimbal_rates(&command, &gimbal));
        state::set_attitude_rates(dydt, &quaternion_rate(q, omega), &omega_dot, &gimbal_rates);
        gimbal
    }
}

/// Either layout: the point-mass rates, and in the rigid-body layout the rigid body's (the
/// translation under the gimballed thrust and the normal force, the attitude, the gimbal); the
/// Δv budget's integrands as quadrature components ([`budget`]).
impl<const N: usize> ode::System<N> for EquationsOfMotion<'_> {
    #[inline]
    fn rhs(&self, t: f64, y: &[f64; N], dydt: &mut [f64; N]) {
        self.rates(t, y, dydt, None);
    }

    #[inline]
    fn has_quadrature(&self) -> bool {
        true
    }

    #[inline]
    fn rhs_quadrature(&self, t: f64, y: &[f64; N], dydt: &mut [f64; N], q: &mut ode::Quadrature) {
        self.rates(t, y, dydt, Some(q));
    }

    /// The stiff part of a controlled rigid body: the gimbal actuator. Its rate
    /// ρ tanh((δ_c − δ)/(τ ρ)) has ∂/∂δ = −(1/τ) sech² = −(1/τ) (1 − (δ̇/ρ)²) (read off the rate
    /// `f` itself), and through the command δ_c it follows the attitude and the body rates with
    /// gains of order 1/τ too (the controller's ω_n² I/(T l τ) and 2 ζ ω_n I/(T l τ)): those
    /// entries by forward differences of the command (the guidance's direction and the thrust do
    /// not depend on them). The two gimbal rows, every other row 0: with them a linearly
    /// implicit method (`ode::Method::Ros34pw2`) steps over the actuator's 1/τ, which bounds an
    /// explicit method's step.
    fn stiff_rows(&self, t: f64, y: &[f64; N], f: &[f64; N], rows: &mut ode::StiffRows<N>) {
        rows.count = 0;
        let (Some(body), Some(view), Some(rates)) =
            (self.rigid_body, RigidView::of(y), state::gimbal_rad(f))
        else {
            return;
        };
        let Some(control) = &body.control else {
            return;
        };
        let (rho, tau) = (control.gimbal_rate_rad_s, control.actuator_time_constant_s);
        rows.count = 2;
        rows.index[..2].copy_from_slice(&state::GIMBAL_ENTRIES);
        for ((row, rate), entry) in rows.row.iter_mut().zip(rates).zip(state::GIMBAL_ENTRIES) {
            *row = [0.0; N];
            row[entry] = -(1.0 - (rate / rho).powi(2)) / tau;
        }
        let Some((force, _, steering)) = self.thrust(t, &view.state) else {
            return;
        };
        let props = body.mass_properties(view.state.m);
        for j in state::ATTITUDE_ENTRIES {
            let eps = 1e-8 * y[j].abs().max(1.0);
            let mut yj = *y;
            yj[j] += eps;
            let Some(v) = RigidView::of(&yj) else {
                return;
            };
            let g = Self::gimballed(control, &v, &props, &force, &steering.direction);
            let perturbed = control.gimbal_rates(&g.command, &v.gimbal);
            for r in 0..2 {
                rows.row[r][j] = (perturbed[r] - rates[r]) / eps;
            }
        }
    }

    /// The IMEX split of a controlled rigid body for `ode::Method::Ark436`: the stiff part
    /// f_I is the gimbal rows' whole rate ρ tanh((δ_c − δ)/(τ ρ)) (0 elsewhere), the rest is
    /// explicit. The stage's non-stiff rows are z's; the command δ_c depends on them only (the
    /// attitude, the rates, the mass, the time), so the stage equation is two independent
    /// scalar equations in δ ([`AttitudeControl::implicit_gimbal`]), solved with the command
    /// of this one evaluation. Any other vehicle has no stiff part.
    fn imex_stage(
        &self,
        t: f64,
        z: &[f64; N],
        hg: f64,
        y: &mut [f64; N],
        f: &mut [f64; N],
        f_implicit: &mut [f64; N],
        q: Option<&mut ode::Quadrature>,
    ) {
        *y = *z;
        *f_implicit = [0.0; N];
        let controlled = (self.rigid_body)
            .filter(|b| b.control.is_some())
            .zip(state::raw_quaternion(z))
            .zip(RigidView::of(z));
        let Some(((body, quaternion), view)) = controlled else {
            self.rates(t, z, f, q);
            return;
        };
        let gimbal = self.rigid_rates(body, &quaternion, &view, t, f, q, Some(hg));
        for (entry, angle) in state::GIMBAL_ENTRIES.into_iter().zip(gimbal) {
            y[entry] = angle;
            f_implicit[entry] = f[entry];
        }
    }
}
