//! How a scenario is run: integrator, output, end conditions and constants.

use serde::{Deserialize, Serialize};

use super::check::{self, ScenarioError, invalid};
use crate::mission::EndConditions;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IntegratorSpec {
    /// `dop853` (default) or `dp5`.
    #[serde(default = "default_method")]
    pub method: String,
    #[serde(default = "default_tolerance")]
    pub rtol: f64,
    #[serde(default = "default_tolerance")]
    pub atol: f64,
    #[serde(default = "default_max_steps")]
    pub max_steps: usize,
}

fn default_method() -> String {
    "dop853".to_string()
}

fn default_tolerance() -> f64 {
    1e-10
}

fn default_max_steps() -> usize {
    100_000
}

impl Default for IntegratorSpec {
    fn default() -> Self {
        IntegratorSpec {
            method: default_method(),
            rtol: default_tolerance(),
            atol: default_tolerance(),
            max_steps: default_max_steps(),
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// Spacing of trajectory samples (s).
    #[serde(default = "default_output_step_s")]
    pub step_s: f64,
    /// Mission time to coast to after cutoff (s; the seed's figure 2 shows 6500 s).
    #[serde(default = "default_coast_until_s")]
    pub coast_until_s: f64,
}

fn default_output_step_s() -> f64 {
    1.0
}

fn default_coast_until_s() -> f64 {
    6500.0
}

impl Default for OutputSpec {
    fn default() -> Self {
        OutputSpec {
            step_s: default_output_step_s(),
            coast_until_s: default_coast_until_s(),
        }
    }
}

/// Conditions that end the run wherever the flight is (`[end]`): the first reached wins, and
/// impact always ends it.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EndSpec {
    /// Mission time at which the run ends (s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_s: Option<f64>,
    /// Altitude whose crossing, up or down, ends the run (km).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub altitude_km: Option<f64>,
}

impl EndSpec {
    pub fn is_empty(&self) -> bool {
        *self == EndSpec::default()
    }

    pub(super) fn to_conditions(&self) -> Result<EndConditions, ScenarioError> {
        Ok(EndConditions {
            time_s: match self.time_s {
                Some(t) => Some(check::END_TIME.check("end.time_s", t)?),
                None => None,
            },
            altitude_m: match self.altitude_km {
                Some(h) => Some(check::END_ALTITUDE.to_si("end.altitude_km", h, 1e3)?),
                None => None,
            },
        })
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstantsSpec {
    /// g₀ of the Isp definition and of g-loads (m/s²; default 9.80665, the seed uses 9.806).
    #[serde(default = "default_standard_gravity")]
    pub standard_gravity_m_s2: f64,
}

fn default_standard_gravity() -> f64 {
    9.80665
}

impl Default for ConstantsSpec {
    fn default() -> Self {
        ConstantsSpec {
            standard_gravity_m_s2: default_standard_gravity(),
        }
    }
}

impl IntegratorSpec {
    pub(super) fn to_options(&self) -> Result<ode::Options, ScenarioError> {
        let method = match self.method.as_str() {
            "dop853" => ode::Method::Dop853,
            "dp5" => ode::Method::Dp5,
            "ros34pw2" => ode::Method::Ros34pw2,
            "ark436" => ode::Method::Ark436,
            other => {
                return Err(invalid(
                    "integrator.method",
                    format!("unknown method `{other}` (known: ark436, dop853, dp5, ros34pw2)"),
                ));
            }
        };
        // As a float, so that the range check sees the whole number (a usize above 2⁵³ rounds,
        // but stays far outside the range).
        check::MAX_STEPS.check("integrator.max_steps", self.max_steps as f64)?;
        Ok(ode::Options {
            method,
            rtol: check::RTOL.check("integrator.rtol", self.rtol)?,
            atol: check::ATOL.check("integrator.atol", self.atol)?,
            max_steps: self.max_steps,
            ..ode::Options::default()
        })
    }
}

/// One `[[engine_failure]]` table: an engine of `stage` (counted from 1) shuts down
/// `after_ignition_s` after the stage's ignition. Two tables on the same stage and time are two
/// engines out at once.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineFailureSpec {
    pub stage: usize,
    pub after_ignition_s: f64,
}

/// The mission's engine failures, checked against the vehicle: a stage it has, a time within
/// the stage's longest possible burn (at its lowest throttle, with its failed engines out), and
/// at least one engine left on every stage.
pub(super) fn engine_failures(
    specs: &[EngineFailureSpec],
    vehicle: &crate::vehicle::Vehicle,
) -> Result<Vec<crate::mission::EngineFailure>, ScenarioError> {
    let mut failures = Vec::with_capacity(specs.len());
    for (i, spec) in specs.iter().enumerate() {
        let key = |name: &str| format!("engine_failure[{}].{name}", i + 1);
        check::FAILED_STAGE.check(&key("stage"), spec.stage as f64)?;
        let Some(stage) = vehicle.stages.get(spec.stage - 1) else {
            return Err(invalid(
                key("stage"),
                format!(
                    "is {} but the vehicle has {} stage(s)",
                    spec.stage,
                    vehicle.stages.len()
                ),
            ));
        };
        let lost = specs.iter().filter(|s| s.stage == spec.stage).count();
        let engines = stage.engine_count as usize;
        if lost >= engines {
            return Err(invalid(
                key("stage"),
                format!(
                    "{lost} engine(s) out on stage {} of {engines}: at least one must remain",
                    spec.stage
                ),
            ));
        }
        let t = check::FAILURE_TIME.check(&key("after_ignition_s"), spec.after_ignition_s)?;
        let longest_s = stage.burn_time_s() / stage.engine.min_throttle * engines as f64
            / (engines - lost) as f64;
        if t >= longest_s {
            return Err(invalid(
                key("after_ignition_s"),
                format!(
                    "is {} s, outside the flight: stage {} burns for {} s at most",
                    check::number_text(t),
                    spec.stage,
                    check::number_text(longest_s)
                ),
            ));
        }
        failures.push(crate::mission::EngineFailure {
            stage: spec.stage - 1,
            after_ignition_s: t,
        });
    }
    Ok(failures)
}
