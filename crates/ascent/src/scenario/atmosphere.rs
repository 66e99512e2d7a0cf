//! The `exponential` and `table` atmospheres of a scenario: `[atmosphere.exponential]` and
//! `[atmosphere.table]`.
//!
//! A table is given inline (four arrays) or as a CSV `file`. The library reads no files: the
//! caller reads the file and hands its text to [`AtmosphereSpec::load_table_csv`], which puts
//! the rows inline, so the scenario as flown is self-contained.

use serde::{Deserialize, Serialize};

use super::AtmosphereSpec;
use super::check::{self, ScenarioError, invalid};
use crate::atmosphere::{
    AtmosphereModel, AtmosphereTable, Exponential, MARS_GAMMA, MARS_GAS_CONSTANT,
};

/// ρ = ρ₀ e^(−h/H) at one temperature.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExponentialSpec {
    pub surface_density_kg_m3: f64,
    pub scale_height_km: f64,
    pub temperature_k: f64,
    /// Specific gas constant for p = ρ R T (default 192.1, Mars).
    #[serde(default = "default_gas_constant")]
    pub gas_constant_j_kg_k: f64,
    /// γ for the speed of sound (default 1.29, CO₂).
    #[serde(default = "default_heat_capacity_ratio")]
    pub heat_capacity_ratio: f64,
}

fn default_gas_constant() -> f64 {
    MARS_GAS_CONSTANT
}

fn default_heat_capacity_ratio() -> f64 {
    MARS_GAMMA
}

/// Rows of altitude, temperature, pressure and density, inline or from a CSV file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AtmosphereTableSpec {
    /// CSV file with the columns `altitude_km`, `temperature_k`, `pressure_pa`,
    /// `density_kg_m3` (others ignored; `#` starts a comment line), relative to the scenario
    /// file. Read by the caller, see [`AtmosphereSpec::load_table_csv`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub file: Option<String>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub altitude_km: Vec<f64>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub temperature_k: Vec<f64>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub pressure_pa: Vec<f64>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub density_kg_m3: Vec<f64>,
    /// γ for the speed of sound √(γ p/ρ) (default 1.29, CO₂).
    #[serde(default = "default_heat_capacity_ratio")]
    pub heat_capacity_ratio: f64,
}

impl Default for AtmosphereTableSpec {
    /// No rows, and the same γ as a table written without `heat_capacity_ratio`.
    fn default() -> Self {
        AtmosphereTableSpec {
            file: None,
            altitude_km: Vec::new(),
            temperature_k: Vec::new(),
            pressure_pa: Vec::new(),
            density_kg_m3: Vec::new(),
            heat_capacity_ratio: default_heat_capacity_ratio(),
        }
    }
}

/// The CSV columns of a table file, in the order of [`AtmosphereTableSpec`]'s arrays.
pub const TABLE_CSV_COLUMNS: [&str; 4] = [
    "altitude_km",
    "temperature_k",
    "pressure_pa",
    "density_kg_m3",
];

impl AtmosphereSpec {
    /// The CSV file an `atmosphere.table` names and the caller has to read, if any.
    pub fn table_file(&self) -> Option<&str> {
        self.table.as_ref()?.file.as_deref()
    }

    /// Puts the rows of a table file (its text, as read by the caller) inline in
    /// `[atmosphere.table]` and drops the `file` key. Errors name the column and the line.
    pub fn load_table_csv(&mut self, csv_text: &str) -> Result<(), ScenarioError> {
        let key = "atmosphere.table.file";
        let mut reader = csv::ReaderBuilder::new()
            .comment(Some(b'#'))
            .trim(csv::Trim::All)
            .from_reader(csv_text.as_bytes());
        let headers = reader
            .headers()
            .map_err(|e| invalid(key, format!("cannot read the header line: {e}")))?
            .clone();
        let index: Vec<usize> = TABLE_CSV_COLUMNS
            .iter()
            .map(|name| {
                headers.iter().position(|h| h == *name).ok_or_else(|| {
                    invalid(
                        key,
                        format!(
                            "no column `{name}` (the file needs {}; it has {})",
                            TABLE_CSV_COLUMNS.join(", "),
                            headers.iter().collect::<Vec<_>>().join(", ")
                        ),
                    )
                })
            })
            .collect::<Result<_, _>>()?;
        let mut columns: [Vec<f64>; 4] = Default::default();
        for record in reader.records() {
            let record = record.map_err(|e| invalid(key, e.to_string()))?;
            let line = record.position().map_or(0, |p| p.line());
            for ((name, &i), column) in TABLE_CSV_COLUMNS.iter().zip(&index).zip(&mut columns) {
                let text = record.get(i).unwrap_or("");
                let value = text.parse::<f64>().map_err(|_| {
                    invalid(
                        key,
                        format!("line {line}, column `{name}`: `{text}` is not a number"),
                    )
                })?;
                column.push(value);
            }
        }
        let table = self.table.get_or_insert_with(AtmosphereTableSpec::default);
        let [altitude_km, temperature_k, pressure_pa, density_kg_m3] = columns;
        table.file = None;
        table.altitude_km = altitude_km;
        table.temperature_k = temperature_k;
        table.pressure_pa = pressure_pa;
        table.density_kg_m3 = density_kg_m3;
        Ok(())
    }

    /// Each model's sub-table only with that model.
    pub(super) fn check_model_tables(&self) -> Result<(), ScenarioError> {
        let model = self.model.as_str();
        if self.exponential.is_some() && model != "exponential" {
            return Err(invalid(
                "atmosphere.exponential",
                "only applies to model = \"exponential\"",
            ));
        }
        if self.table.is_some() && model != "table" {
            return Err(invalid(
                "atmosphere.table",
                "only applies to model = \"table\"",
            ));
        }
        if self.vacuum_above_km.is_some() && matches!(model, "exponential" | "table") {
            return Err(invalid(
                "atmosphere.vacuum_above_km",
                "only applies to model = \"mars_glenn\" (a table is vacuum above its last row)",
            ));
        }
        Ok(())
    }

    pub(super) fn exponential_model(&self) -> Result<AtmosphereModel, ScenarioError> {
        let Some(e) = &self.exponential else {
            return Err(invalid(
                "atmosphere.exponential",
                "model = \"exponential\" needs an [atmosphere.exponential] table with \
                 surface_density_kg_m3, scale_height_km and temperature_k",
            ));
        };
        let key = |k: &str| format!("atmosphere.exponential.{k}");
        Ok(AtmosphereModel::Exponential(Exponential {
            surface_density_kg_m3: check::SURFACE_DENSITY
                .check(&key("surface_density_kg_m3"), e.surface_density_kg_m3)?,
            scale_height_m: check::SCALE_HEIGHT.to_si(
                &key("scale_height_km"),
                e.scale_height_km,
                1e3,
            )?,
            temperature_k: check::TEMPERATURE.check(&key("temperature_k"), e.temperature_k)?,
            gas_constant_j_kg_k: check::GAS_CONSTANT
                .check(&key("gas_constant_j_kg_k"), e.gas_constant_j_kg_k)?,
            heat_capacity_ratio: check::HEAT_CAPACITY_RATIO
                .check(&key("heat_capacity_ratio"), e.heat_capacity_ratio)?,
        }))
    }

    pub(super) fn table_model(&self) -> Result<AtmosphereModel, ScenarioError> {
        let Some(t) = &self.table else {
            return Err(invalid(
                "atmosphere.table",
                "model = \"table\" needs an [atmosphere.table] with a `file` or the arrays \
                 altitude_km, temperature_k, pressure_pa and density_kg_m3",
            ));
        };
        if let Some(file) = &t.file {
            if !t.altitude_km.is_empty() {
                return Err(invalid(
                    "atmosphere.table.file",
                    "give either `file` or the inline arrays, not both",
                ));
            }
            return Err(invalid(
                "atmosphere.table.file",
                format!(
                    "`{file}` has not been read: the caller reads table files \
                     (AtmosphereSpec::load_table_csv)"
                ),
            ));
        }
        let gamma = check::HEAT_CAPACITY_RATIO.check(
            "atmosphere.table.heat_capacity_ratio",
            t.heat_capacity_ratio,
        )?;
        let table = AtmosphereTable::new(
            t.altitude_km.iter().map(|h| h * 1e3).collect(),
            t.temperature_k.clone(),
            t.pressure_pa.clone(),
            t.density_kg_m3.clone(),
            gamma,
        )
        .map_err(|e| {
            let column = match e.column {
                "altitude" => "altitude_km",
                "temperature" => "temperature_k",
                "pressure" => "pressure_pa",
                "density" => "density_kg_m3",
                other => other,
            };
            invalid(format!("atmosphere.table.{column}"), e.reason)
        })?;
        Ok(AtmosphereModel::Table(table))
    }
}

#[cfg(test)]
mod tests {
    use crate::atmosphere::Atmosphere;
    use crate::scenario::{SEED_SCENARIO_TOML, Scenario};

    fn with_atmosphere(block: &str) -> String {
        let start = SEED_SCENARIO_TOML.find("[atmosphere]").unwrap();
        let end = SEED_SCENARIO_TOML.find("[launch]").unwrap();
        format!(
            "{}{block}\n{}",
            &SEED_SCENARIO_TOML[..start],
            &SEED_SCENARIO_TOML[end..]
        )
    }

    #[test]
    fn an_exponential_atmosphere_from_the_scenario() {
        let text = with_atmosphere(
            "[atmosphere]\nmodel = \"exponential\"\n[atmosphere.exponential]\n\
             surface_density_kg_m3 = 0.020\nscale_height_km = 11.1\ntemperature_k = 210.0\n",
        );
        let m = Scenario::from_toml(&text).unwrap().to_mission().unwrap();
        let rho = m.environment.atmosphere.density_kg_m3(22.2e3);
        assert!((rho - 0.020 * (-2.0f64).exp()).abs() < 1e-15);
    }

    #[test]
    fn a_table_from_csv_text_goes_inline() {
        let text = with_atmosphere(
            "[atmosphere]\nmodel = \"table\"\n[atmosphere.table]\nfile = \"p.csv\"\n",
        );
        let mut s = Scenario::from_toml(&text).unwrap();
        assert_eq!(s.atmosphere.as_ref().unwrap().table_file(), Some("p.csv"));
        let err = s.to_mission().unwrap_err().to_string();
        assert!(
            err.contains("atmosphere.table.file") && err.contains("not been read"),
            "{err}"
        );
        let csv = "# a profile\naltitude_km, temperature_k, pressure_pa, density_kg_m3, note\n\
                   0, 214, 610, 0.0150, a\n10, 200, 250, 0.0065, b\n";
        s.atmosphere.as_mut().unwrap().load_table_csv(csv).unwrap();
        assert_eq!(s.atmosphere.as_ref().unwrap().table_file(), None);
        let m = s.to_mission().unwrap();
        // Halfway up: √(0.0150 · 0.0065) by log-linear interpolation.
        let rho = m.environment.atmosphere.density_kg_m3(5e3);
        assert!((rho - (0.0150f64 * 0.0065).sqrt()).abs() < 1e-15);
        assert_eq!(m.environment.atmosphere.density_kg_m3(10.001e3), 0.0);
        // The inline scenario parses back to the same mission.
        let again = Scenario::from_toml(&s.to_toml())
            .unwrap()
            .to_mission()
            .unwrap();
        assert_eq!(again, m);
    }

    #[test]
    fn bad_tables_name_the_key() {
        let mut s = Scenario::seed();
        s.atmosphere.as_mut().unwrap().model = "table".into();
        s.atmosphere.as_mut().unwrap().vacuum_above_km = None;
        let bad =
            "altitude_km,temperature_k,pressure_pa,density_kg_m3\n0,214,610,0.015\n5,200,x,0.01\n";
        let err = s
            .atmosphere
            .as_mut()
            .unwrap()
            .load_table_csv(bad)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("line 3") && err.contains("pressure_pa"),
            "{err}"
        );
        let err = s
            .atmosphere
            .as_mut()
            .unwrap()
            .load_table_csv("altitude_km,temperature_k\n0,1\n")
            .unwrap_err();
        assert!(err.to_string().contains("no column `pressure_pa`"), "{err}");
        let descending = "altitude_km,temperature_k,pressure_pa,density_kg_m3\n5,214,610,0.015\n0,200,500,0.01\n";
        s.atmosphere
            .as_mut()
            .unwrap()
            .load_table_csv(descending)
            .unwrap();
        let err = s.to_mission().unwrap_err().to_string();
        assert!(
            err.contains("atmosphere.table.altitude_km") && err.contains("increase"),
            "{err}"
        );
        let text = with_atmosphere(
            "[atmosphere]\nmodel = \"mars_glenn\"\n[atmosphere.table]\naltitude_km = [0.0]\n",
        );
        let err = Scenario::from_toml(&text)
            .unwrap()
            .to_mission()
            .unwrap_err()
            .to_string();
        assert!(err.contains("only applies"), "{err}");
    }
}
