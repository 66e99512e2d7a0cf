//! The `[dispersions]` table: what a Monte Carlo campaign varies, validated against the
//! nominal mission into [`Dispersions`].
//!
//! ```toml
//! [[dispersions.stage]]                    # stage 1, in the order of [[stage]]
//! dry_mass_kg = { sigma = 25.0 }
//! engine_out = { probability = 0.01, window_s = [0.0, 332.7] }
//! [dispersions.stage.engine]
//! thrust_n = { sigma = 1101.0 }            # normal about the nominal, σ in N
//! [dispersions.stage.guidance]
//! pitch_deg = { uniform = [-0.05, 0.05] }  # uniform offset from the nominal, degrees
//! [dispersions.atmosphere]
//! density_scale = { offset = 0.1 }         # every run 10 % denser than the model
//! ```
//!
//! Each dispersion is an offset from the nominal value in the unit of the key it disperses.

use serde::{Deserialize, Serialize};

use super::Scenario;
use super::check::{ScenarioError, check, invalid, number_text};
use crate::mission::Mission;
use crate::montecarlo::{DispersedInput, Dispersion, Dispersions, StageQuantity};

/// What varies from run to run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DispersionsSpec {
    /// Per stage, in firing order (`[[dispersions.stage]]`); stages beyond the list are nominal.
    #[serde(default, rename = "stage", skip_serializing_if = "Vec::is_empty")]
    pub stages: Vec<StageDispersionsSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub atmosphere: Option<AtmosphereDispersionsSpec>,
}

/// How one input varies, as an offset from its nominal value in the key's unit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum DispersionSpec {
    /// Normal about the nominal with this standard deviation.
    Sigma(f64),
    /// Uniform over [low, high] added to the nominal.
    Uniform([f64; 2]),
    /// The same offset in every run (0 flies the nominal).
    Offset(f64),
}

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StageDispersionsSpec {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dry_mass_kg: Option<DispersionSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub propellant_mass_kg: Option<DispersionSpec>,
    /// One engine of the stage fails in some runs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engine_out: Option<EngineOutSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engine: Option<EngineDispersionsSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub guidance: Option<GuidanceDispersionsSpec>,
}

/// The stage's engines (all engines of the stage alike).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineDispersionsSpec {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub thrust_n: Option<DispersionSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub isp_s: Option<DispersionSpec>,
}

/// The parameters of the stage's guidance law (only those its law has).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GuidanceDispersionsSpec {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pitch_deg: Option<DispersionSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vertical_rise_m: Option<DispersionSpec>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub terminal_freeze_s: Option<DispersionSpec>,
}

/// One engine of the stage fails with `probability` in a run, at a time uniform in
/// `window_s` (s after the stage's ignition).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineOutSpec {
    pub probability: f64,
    pub window_s: [f64; 2],
}

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AtmosphereDispersionsSpec {
    /// Factor on the model's density (nominal 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub density_scale: Option<DispersionSpec>,
}

impl DispersionSpec {
    fn to_dispersion(self, key: &str) -> Result<Dispersion, ScenarioError> {
        Ok(match self {
            DispersionSpec::Sigma(sigma) => Dispersion::Normal {
                sigma: check(&format!("{key}.sigma"), sigma, |v| v >= 0.0, ">= 0")?,
            },
            DispersionSpec::Uniform([low, high]) => {
                let key = format!("{key}.uniform");
                let low = check(&key, low, |_| true, "")?;
                let high = check(&key, high, |v| v >= low, "[low, high] with low <= high")?;
                Dispersion::Uniform { low, high }
            }
            DispersionSpec::Offset(d) => {
                Dispersion::Offset(check(&format!("{key}.offset"), d, |_| true, "")?)
            }
        })
    }
}

impl Scenario {
    /// The scenario's dispersions, validated against its nominal `mission`: every key belongs
    /// to a stage and a law that has it, every σ is ≥ 0, and a bounded dispersion (uniform,
    /// offset) keeps the value in its range in every run. No table: no dispersions.
    pub fn to_dispersions(&self, mission: &Mission) -> Result<Dispersions, ScenarioError> {
        let Some(spec) = &self.dispersions else {
            return Ok(Dispersions::default());
        };
        let n_stages = mission.vehicle.stages.len();
        if spec.stages.len() > n_stages {
            return Err(invalid(
                "dispersions.stage",
                format!(
                    "{} tables for a vehicle of {n_stages} stage(s)",
                    spec.stages.len()
                ),
            ));
        }
        let mut inputs = Vec::new();
        for (k, stage) in spec.stages.iter().enumerate() {
            let engine = stage.engine.clone().unwrap_or_default();
            let guidance = stage.guidance.clone().unwrap_or_default();
            let quantities = [
                (StageQuantity::Thrust, engine.thrust_n),
                (StageQuantity::Isp, engine.isp_s),
                (StageQuantity::DryMass, stage.dry_mass_kg),
                (StageQuantity::PropellantMass, stage.propellant_mass_kg),
                (StageQuantity::PitchOver, guidance.pitch_deg),
                (StageQuantity::VerticalRise, guidance.vertical_rise_m),
                (StageQuantity::TerminalFreeze, guidance.terminal_freeze_s),
            ];
            for (quantity, d) in quantities {
                let Some(d) = d else { continue };
                let key = format!("dispersions.stage[{}].{}", k + 1, quantity.key());
                if DispersedInput::nominal(mission, k, quantity).is_none() {
                    return Err(invalid(
                        key,
                        format!(
                            "stage {}'s guidance law `{}` has no such parameter",
                            k + 1,
                            mission.guidance.laws[k].name()
                        ),
                    ));
                }
                let input = DispersedInput::Stage {
                    stage: k,
                    quantity,
                    dispersion: d.to_dispersion(&key)?,
                };
                check_bounds(&key, &input, mission)?;
                inputs.push(input);
            }
            if let Some(out) = &stage.engine_out {
                let key = format!("dispersions.stage[{}].engine_out", k + 1);
                let probability = check(
                    &format!("{key}.probability"),
                    out.probability,
                    |v| (0.0..=1.0).contains(&v),
                    "in [0, 1]",
                )?;
                let window = format!("{key}.window_s");
                let [earliest, latest] = out.window_s;
                let earliest = check(
                    &window,
                    earliest,
                    |v| v >= 0.0,
                    "[earliest, latest] with earliest >= 0 s",
                )?;
                let latest = check(
                    &window,
                    latest,
                    |v| v >= earliest,
                    "[earliest, latest] with earliest <= latest",
                )?;
                let engines = mission.vehicle.stages[k].engine_count;
                if engines < 2 && probability > 0.0 {
                    return Err(invalid(
                        key,
                        format!(
                            "stage {} has {engines} engine: an engine-out needs two or more",
                            k + 1
                        ),
                    ));
                }
                inputs.push(DispersedInput::EngineOut {
                    stage: k,
                    probability,
                    window_s: (earliest, latest),
                });
            }
        }
        if let Some(d) = spec.atmosphere.as_ref().and_then(|a| a.density_scale) {
            let key = "dispersions.atmosphere.density_scale";
            let input = DispersedInput::DensityScale(d.to_dispersion(key)?);
            check_bounds(key, &input, mission)?;
            inputs.push(input);
        }
        Ok(Dispersions { inputs })
    }
}

/// A bounded dispersion must keep its value flyable at both ends of its range.
fn check_bounds(key: &str, input: &DispersedInput, mission: &Mission) -> Result<(), ScenarioError> {
    let dispersion = match input {
        DispersedInput::Stage { dispersion, .. } | DispersedInput::DensityScale(dispersion) => {
            dispersion
        }
        DispersedInput::EngineOut { .. } => return Ok(()),
    };
    let Some((low, high)) = dispersion.bounds() else {
        return Ok(());
    };
    for offset in [low, high] {
        if let Err(e) = input.apply(&mut mission.clone(), Some(offset)) {
            return Err(invalid(
                key,
                format!(
                    "the offset {} takes the value to {} {}, which {}",
                    number_text(offset),
                    number_text(e.value),
                    e.unit,
                    e.reason
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::montecarlo::SEED_DISPERSED_SCENARIO_TOML;
    use crate::scenario::SEED_SCENARIO_TOML;

    /// The error of the seed scenario with `dispersions` appended, from parsing or validation.
    fn error(dispersions: &str) -> String {
        let text = format!("{SEED_SCENARIO_TOML}\n{dispersions}");
        match Scenario::from_toml(&text) {
            Err(e) => e.to_string(),
            Ok(s) => s.to_mission().unwrap_err().to_string(),
        }
    }

    #[test]
    fn the_example_campaign_validates_and_round_trips() {
        let s = Scenario::from_toml(SEED_DISPERSED_SCENARIO_TOML).unwrap();
        let m = s.to_mission().unwrap();
        assert_eq!(s.to_dispersions(&m).unwrap().inputs.len(), 13);
        assert_eq!(Scenario::from_toml(&s.to_toml()).unwrap(), s);
        // The nominal is the seed's.
        let mut seed_mission = Scenario::seed().to_mission().unwrap();
        seed_mission.name = m.name.clone();
        assert_eq!(m, seed_mission);
    }

    #[test]
    fn bad_dispersions_are_rejected_naming_the_key() {
        let stage1 = "[[dispersions.stage]]\n";
        let cases = [
            (
                format!("{stage1}[dispersions.stage.engine]\nthrust_n = {{ sigma = -1.0 }}"),
                "`dispersions.stage[1].engine.thrust_n.sigma`: must be >= 0, got -1",
            ),
            (
                format!("{stage1}dry_mass_kg = {{ uniform = [5.0, -5.0] }}"),
                "`dispersions.stage[1].dry_mass_kg.uniform`: must be [low, high] with low <= high",
            ),
            (
                format!(
                    "{stage1}[dispersions.stage.engine]\nthrust_n = {{ uniform = [-200000.0, 0.0] }}"
                ),
                "`dispersions.stage[1].engine.thrust_n`: the offset -200000 takes the value to -89900 N, which must be > 0",
            ),
            (
                format!("{stage1}[dispersions.stage.guidance]\npitch_deg = {{ offset = 90.0 }}"),
                "which must be in (0, 90) degrees",
            ),
            (
                format!(
                    "{stage1}{stage1}[dispersions.stage.guidance]\npitch_deg = {{ sigma = 0.1 }}"
                ),
                "`dispersions.stage[2].guidance.pitch_deg`: stage 2's guidance law `seed_explicit` has no such parameter",
            ),
            (
                format!("{stage1}engine_out = {{ probability = 1.5, window_s = [0.0, 10.0] }}"),
                "`dispersions.stage[1].engine_out.probability`: must be in [0, 1], got 1.5",
            ),
            (
                format!("{stage1}engine_out = {{ probability = 0.1, window_s = [20.0, 10.0] }}"),
                "`dispersions.stage[1].engine_out.window_s`: must be [earliest, latest] with earliest <= latest",
            ),
            (
                format!("{stage1}{stage1}{stage1}"),
                "`dispersions.stage`: 3 tables for a vehicle of 2 stage(s)",
            ),
            (
                format!("{stage1}[dispersions.stage.engine]\nthrust_n = {{ sigma = nan }}"),
                "`dispersions.stage[1].engine.thrust_n.sigma`: must be a finite number, got NaN",
            ),
        ];
        for (toml, expected) in cases {
            let e = error(&toml);
            assert!(
                e.contains(expected),
                "{toml}\n  got: {e}\n  want: {expected}"
            );
        }
    }

    #[test]
    fn unknown_keys_and_distributions_are_rejected() {
        let e =
            error("[[dispersions.stage]]\n[dispersions.stage.engine]\nthrust = { sigma = 1.0 }");
        assert!(e.contains("unknown field `thrust`"), "{e}");
        let e =
            error("[[dispersions.stage]]\n[dispersions.stage.engine]\nthrust_n = { normal = 1.0 }");
        assert!(
            e.contains("unknown variant `normal`") && e.contains("sigma"),
            "{e}"
        );
        let e = error("[dispersions]\nwind = 3");
        assert!(e.contains("unknown field `wind`"), "{e}");
    }

    #[test]
    fn an_engine_out_needs_two_engines() {
        let text = SEED_SCENARIO_TOML.replace("engine_count = 2", "engine_count = 1");
        let text = format!(
            "{text}\n[[dispersions.stage]]\n[[dispersions.stage]]\nengine_out = {{ probability = 0.1, window_s = [0.0, 10.0] }}"
        );
        let e = Scenario::from_toml(&text)
            .unwrap()
            .to_mission()
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("`dispersions.stage[2].engine_out`: stage 2 has 1 engine"),
            "{e}"
        );
    }
}
