//! The minimum-propellant ascent of a mission's vehicle to its target orbit.
//!
//! The steering angle above the local horizon (in the launch plane) is a free function of time
//! in every stage; staging is as in the scenario (every stage but the last burns to depletion
//! at full thrust, the last is cut off when the orbit is reached); optionally the coast between
//! the last two stages has a free length, and the flight may be held vertical for a given time
//! after lift-off. The dynamics are the mission's own (gravity, thrust, drag when the scenario
//! has it).
//!
//! **Transcription: condensed multiple shooting** (the private `transcription` module).
//! Shooting reuses the project's integrator and equations of motion unchanged, so the optimum
//! is a trajectory of the very simulator that then flies it; collocation would bring its own
//! discretisation of the dynamics, with defects to reconcile with the forward propagation. The
//! ascent is cut into shooting segments, each differenced on its own (short arcs, well
//! conditioned sensitivities), and condensed: the segments' start states are eliminated by
//! chaining their transition matrices, so the solver sees only the controls, the last burn
//! time and the coast, and every iterate is a continuous trajectory.
//!
//! **Solver: SLSQP** (the pure-Rust `slsqp` crate, a translation of Kraft's code as in NLopt).
//! The condensed problem is small — 43 unknowns and 3 equalities (6 inequalities) on the seed
//! with the default grid, 44 with a free coast — so a dense SQP with a BFGS Hessian costs little
//! per iteration next to the integrations (the finite-difference Jacobian is about 13
//! trajectories' worth, 6 M instructions, the least-squares subproblem 2 M), and its bounds and
//! inequality constraints are all the problem needs (each equality is written as two
//! inequalities a hair apart, since the crate takes no equalities). Uncondensed, with the 42
//! start-state unknowns and 42 continuity equalities, the subproblem took 45 M
//! instructions an iteration and 88 % of the solve. Successive convexification with a conic
//! solver would need the dynamics linearised by hand on the same grid and a trust region;
//! SLSQP takes the finite-difference Jacobian as it is.
//!
//! The result is verified, not assumed: the optimal steering becomes `pitch_table` laws (and the
//! coast the last stage's `ignition_delay_s`), and the ordinary simulator flies that mission with
//! its adaptive integrator, events and cutoff at the target energy. The reported orbit, Δv and
//! loss budget are those of that flight.

mod transcription;

use std::sync::Arc;

use crate::flight::{Flight, FlightError};
use crate::guidance::{GuidanceLaw, SteeringTable};
use crate::mission::{FlyOptions, Mission};
use crate::state::State;
use transcription::Transcription;

/// The discretisation of the steering and the shooting.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// Control intervals per stage: the steering angle is linear on each.
    pub control_intervals: usize,
    /// Shooting segments per stage; must divide `control_intervals`.
    pub segments_per_stage: usize,
    /// Fixed DOP853 steps per control interval.
    pub steps_per_interval: usize,
}

impl Grid {
    /// 20 intervals in 4 segments per stage, 2 steps each (about 8 s steps on the seed).
    pub const DEFAULT: Grid = Grid {
        control_intervals: 20,
        segments_per_stage: 4,
        steps_per_interval: 2,
    };

    /// The default grid, with 8 steps per interval when the vehicle flies with drag: the
    /// atmosphere model's density has kinks (its layers, the vacuum above its top) that cost a
    /// fixed-step integrator its order, and with 2 steps the optimiser's predicted final mass
    /// is 2.6 kg off the simulator's on the seed with drag (0.06 kg with 8).
    pub fn for_mission(mission: &Mission) -> Grid {
        Grid {
            steps_per_interval: if mission.vehicle.aerodynamics.is_some() {
                8
            } else {
                Grid::DEFAULT.steps_per_interval
            },
            ..Grid::DEFAULT
        }
    }
}

/// What the optimal ascent may do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AscentOptions {
    /// A coast of free length between the last two stages (between MECO and stage-2 ignition on
    /// a two-stage vehicle); otherwise the scenario's `ignition_delay_s` is kept.
    pub allow_coast: bool,
    /// Fly straight up (steering 90° above the horizon) for this long after lift-off (s).
    pub vertical_rise_s: Option<f64>,
    pub grid: Grid,
}

impl Default for AscentOptions {
    fn default() -> Self {
        AscentOptions {
            allow_coast: false,
            vertical_rise_s: None,
            grid: Grid::DEFAULT,
        }
    }
}

/// Why no optimal ascent was found.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum OptimizeError {
    /// An option of [`AscentOptions`] (named by its field) is out of range.
    #[error("`{option}`: {reason}")]
    Option {
        option: &'static str,
        reason: String,
    },
    /// The vehicle has no stages: an unpowered flight has no steering to optimise.
    #[error("nothing to optimise: the vehicle has no stages (an unpowered flight has no steering)")]
    Unpowered,
    #[error("the optimiser stopped without a solution: {0}")]
    Solver(String),
    #[error(
        "the optimiser stopped {violation:.3e} (scaled) away from meeting its constraints ({status})"
    )]
    NotConverged { violation: f64, status: String },
    /// The closest ascent the optimiser found burns the last stage to depletion and still
    /// misses the orbit: the target is beyond the vehicle's reach (with this staging and, if
    /// any, the coast allowed).
    #[error(
        "the target is out of reach: the closest ascent the optimiser found burns every stage \
         to depletion and still misses the orbit by {violation:.3e} (scaled; {status})"
    )]
    OutOfReach { violation: f64, status: String },
    #[error("the optimal steering could not be flown: {0}")]
    Flight(#[from] FlightError),
}

/// How the solver went.
#[derive(Clone, Debug, PartialEq)]
pub struct SolverReport {
    /// SLSQP's termination status.
    pub status: String,
    /// Evaluations of the constraints alone, at line-search points (each integrates the whole
    /// trajectory once).
    pub evaluations: usize,
    /// Evaluations with the finite-difference Jacobian, one per SQP iterate.
    pub iterations: usize,
    /// Largest constraint violation at the solution (scaled: R for positions, √(μ/R) for
    /// velocities).
    pub max_violation: f64,
    pub unknowns: usize,
    pub constraints: usize,
}

/// The minimum-propellant ascent and its forward propagation.
#[derive(Clone, Debug)]
pub struct OptimalAscent {
    /// The steering of every stage, times from the stage's ignition.
    pub steering: Vec<Arc<SteeringTable>>,
    /// The coast between the last two stages (s).
    pub coast_s: f64,
    /// The last stage's burn time in the optimum (s).
    pub last_burn_s: f64,
    /// The final mass the optimiser predicts (kg).
    pub predicted_final_mass_kg: f64,
    /// The optimiser's own trajectory, (mission time s, state) at the start of every shooting
    /// segment and at cutoff: what the flown `flight` is checked against.
    pub shooting_nodes: Vec<(f64, State)>,
    /// The mission flying the optimal steering as `pitch_table` laws.
    pub mission: Mission,
    /// That mission flown by the ordinary simulator (the scenario's full run).
    pub flight: Flight,
    pub solver: SolverReport,
}

/// Equalities are met within this (scaled): each equality c = 0 is the pair of inequalities
/// c ≤ ε and −c ≤ ε.
const EQUALITY_SLACK: f64 = 1e-10;

/// A solution further than this (scaled) from meeting its constraints is not reported:
/// 3.4 m in position, 3.6 mm/s in velocity on the seed's Mars.
const CONVERGED_VIOLATION: f64 = 1e-6;

/// The objective counts as steady when it changes by less than this (relative) per iteration…
const STALL_CHANGE: f64 = 1e-11;

/// …for this many iterations in a row.
const STALL_ITERATIONS: usize = 5;

/// Most evaluations SLSQP may make.
const MAX_EVALUATIONS: usize = 3000;

/// A last burn within this fraction of the stage's burn time burns it to depletion.
const DEPLETED: f64 = 1e-6;

/// The first guess of a free coast (s).
const COAST_GUESS_S: f64 = 100.0;

/// Most control intervals per stage: the finite-difference Jacobian flies every segment once
/// per control node in it and the dense subproblem grows with the square of the unknowns, so
/// the cost grows faster than the intervals (on the seed, in 4 segments: 20 intervals solve in
/// 0.26 G instructions, about 0.04 s, 40 in 0.83 G, 100 in 6.0 G).
pub const MAX_CONTROL_INTERVALS: usize = 100;

/// Most shooting segments per stage.
pub const MAX_SEGMENTS_PER_STAGE: usize = 50;

/// Most fixed integration steps per control interval.
pub const MAX_STEPS_PER_INTERVAL: usize = 100;

/// Checks what the transcription's size depends on before anything is allocated or flown.
fn check_entry(mission: &Mission, grid: &Grid) -> Result<(), OptimizeError> {
    if mission.vehicle.stages.is_empty() {
        return Err(OptimizeError::Unpowered);
    }
    let bounds = [
        (
            "control_intervals",
            grid.control_intervals,
            MAX_CONTROL_INTERVALS,
        ),
        (
            "segments_per_stage",
            grid.segments_per_stage,
            MAX_SEGMENTS_PER_STAGE,
        ),
        (
            "steps_per_interval",
            grid.steps_per_interval,
            MAX_STEPS_PER_INTERVAL,
        ),
    ];
    for (option, value, max) in bounds {
        if !(1..=max).contains(&value) {
            return Err(OptimizeError::Option {
                option,
                reason: format!("must be in [1, {max}], got {value}"),
            });
        }
    }
    Ok(())
}

/// Computes the minimum-propellant ascent of `mission`'s vehicle to its target orbit.
pub fn optimal_ascent(
    mission: &Mission,
    options: &AscentOptions,
) -> Result<OptimalAscent, OptimizeError> {
    check_entry(mission, &options.grid)?;
    let tr = Transcription::new(mission, options)?;
    let guide = mission.fly(&FlyOptions {
        record_step_s: Some(1.0),
        coast_until_s: None,
    })?;
    let x0 = tr.guess(&guide, COAST_GUESS_S);
    let (x, solver) = solve(&tr, x0)?;
    let n = mission.vehicle.stages.len();
    if solver.max_violation > CONVERGED_VIOLATION {
        // Minimum propellant with the constraints unmet and no propellant left to spend: the
        // propellant, not the solver, is what stops it.
        let depleted =
            tr.last_burn_s(&x) >= (1.0 - DEPLETED) * mission.vehicle.stages[n - 1].burn_time_s();
        let (violation, status) = (solver.max_violation, solver.status);
        return Err(if depleted {
            OptimizeError::OutOfReach { violation, status }
        } else {
            OptimizeError::NotConverged { violation, status }
        });
    }
    let steering = (0..n)
        .map(|k| {
            let (t, a) = tr.steering(k, &x);
            SteeringTable::new(t, a)
                .map(Arc::new)
                .map_err(|e| OptimizeError::Solver(format!("stage {} steering: {e}", k + 1)))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let coast_s = tr.coast_s(&x);
    let last_burn_s = tr.last_burn_s(&x);
    let mut optimal = mission.clone();
    for (law, table) in optimal.guidance.laws.iter_mut().zip(&steering) {
        *law = GuidanceLaw::PitchTable(table.clone());
    }
    if n > 1 {
        optimal.vehicle.stages[n - 1].ignition_delay_s = coast_s;
    }
    let flight = optimal.fly(&optimal.full_run())?;
    let last = &mission.vehicle.stages[n - 1];
    Ok(OptimalAscent {
        steering,
        coast_s,
        last_burn_s,
        predicted_final_mass_kg: mission.vehicle.ignition_mass_kg(n - 1)
            - last.mass_flow_kg_s() * last_burn_s,
        shooting_nodes: tr.nodes(&x),
        mission: optimal,
        flight,
        solver,
    })
}

/// Constraint values and Jacobian at the last point asked for.
struct Cache {
    x: Vec<f64>,
    values: Vec<f64>,
    jacobian: Option<Vec<Vec<f64>>>,
}

/// Runs SLSQP on the transcription from `x0`.
fn solve(tr: &Transcription, x0: Vec<f64>) -> Result<(Vec<f64>, SolverReport), OptimizeError> {
    use std::cell::{Cell, RefCell};
    let cache: RefCell<Option<Cache>> = RefCell::new(None);
    let evaluations = Cell::new(0usize);
    let iterations = Cell::new(0usize);
    let objective_var = tr.objective_var();
    // The convergence test. NLopt's SLSQP leaves Kraft's own test off and stops on a change of
    // the objective only between feasible iterates, but an optimum sits on the edge of the
    // band each equality is given, feasible or not by roundoff. So: once the objective has
    // stopped changing for a few iterations with the constraints met, the band is widened
    // a little, the iterate becomes strictly feasible, and SLSQP's own test ends the run.
    let slack = Cell::new(EQUALITY_SLACK);
    let last_objective = Cell::new(f64::NAN);
    let stalled = Cell::new(0usize);
    // The constraint values (and, when asked, the Jacobian) at x, computed once per point.
    let at = |x: &[f64], want_jacobian: bool| {
        let mut cache = cache.borrow_mut();
        let fresh = cache.as_ref().is_none_or(|c| c.x != x);
        if fresh || (want_jacobian && cache.as_ref().is_some_and(|c| c.jacobian.is_none())) {
            let (values, jacobian) = if want_jacobian {
                iterations.set(iterations.get() + 1);
                let (v, j) = tr.jacobian(x);
                let violation = v.iter().fold(0.0f64, |m, c| m.max(c.abs()));
                let f = x[objective_var];
                let steady = (f - last_objective.get()).abs() <= STALL_CHANGE * f.abs();
                let met = violation <= 1.5 * EQUALITY_SLACK;
                stalled.set(if steady && met { stalled.get() + 1 } else { 0 });
                if stalled.get() >= STALL_ITERATIONS {
                    slack.set(2.0 * EQUALITY_SLACK);
                }
                last_objective.set(f);
                (v, Some(j))
            } else {
                evaluations.set(evaluations.get() + 1);
                (tr.values(x), None)
            };
            // A non-finite constraint (a trajectory through the planet) is far from feasible.
            let values = values
                .into_iter()
                .map(|v| if v.is_finite() { v } else { 1e3 })
                .collect();
            *cache = Some(Cache {
                x: x.to_vec(),
                values,
                jacobian,
            });
        }
        std::cell::RefMut::map(cache, |c| c.as_mut().expect("filled above"))
    };
    let objective = |x: &[f64], gradient: Option<&mut [f64]>, _: &mut ()| {
        if let Some(g) = gradient {
            g.fill(0.0);
            g[objective_var] = 1.0;
        }
        x[objective_var]
    };
    // Each equality c = 0 as c − ε ≤ 0 and −c − ε ≤ 0.
    let rows: Vec<(usize, f64)> = (0..tr.constraints())
        .flat_map(|i| [(i, 1.0), (i, -1.0)])
        .collect();
    let closures: Vec<_> = rows
        .iter()
        .map(|&(i, sign)| {
            let (at, slack) = (&at, &slack);
            move |x: &[f64], gradient: Option<&mut [f64]>, _: &mut ()| {
                let c = at(x, gradient.is_some());
                if let Some(g) = gradient {
                    let row = &c.jacobian.as_ref().expect("computed with the gradient")[i];
                    for (g, r) in g.iter_mut().zip(row) {
                        *g = sign * r;
                    }
                }
                sign * c.values[i] - slack.get()
            }
        })
        .collect();
    let constraints: Vec<&dyn slsqp::Func<()>> =
        closures.iter().map(|c| c as &dyn slsqp::Func<()>).collect();
    let stop = slsqp::StopTols {
        ftol_rel: 1e-9,
        xtol_rel: 1e-8,
        ..slsqp::StopTols::default()
    };
    let bounds = tr.bounds();
    let x0: Vec<f64> = x0
        .iter()
        .zip(&bounds)
        .map(|(x, (lo, hi))| x.clamp(*lo, *hi))
        .collect();
    let (status, x) = match slsqp::minimize(
        objective,
        &x0,
        &bounds,
        &constraints,
        (),
        MAX_EVALUATIONS,
        Some(stop),
    ) {
        Ok((status, x, _)) => (format!("{status:?}"), x),
        Err((status, x, _)) => (format!("{status:?}"), x),
    };
    let violation = tr.values(&x).iter().fold(0.0f64, |m, v| {
        if v.is_finite() {
            m.max(v.abs())
        } else {
            f64::INFINITY
        }
    });
    Ok((
        x,
        SolverReport {
            status,
            evaluations: evaluations.get(),
            iterations: iterations.get(),
            max_violation: violation,
            unknowns: tr.unknowns(),
            constraints: tr.constraints(),
        },
    ))
}
