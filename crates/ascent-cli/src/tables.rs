//! Reads the CSV files that `pitch_table` laws name (`file = "…"`) into the scenario's inline
//! arrays before validation: the library does no I/O.
//!
//! The CSV has a header with `time_s` (from the stage's ignition) and `steering_angle_deg`
//! columns, and optionally `stage` (1-based): when present, only that stage's rows are read, so
//! one file (such as `ascent optimize --out`'s `steering.csv`) can serve every stage.

use std::path::Path;

use anyhow::anyhow;
use ascent::Scenario;
use ascent::scenario::GuidanceSpec;

use crate::Failure;

/// Resolves every `file` of a `pitch_table` law, relative to `base` (the scenario's folder).
pub fn resolve_pitch_tables(scenario: &mut Scenario, base: &Path) -> Result<(), Failure> {
    for (k, stage) in scenario.stages.iter_mut().enumerate() {
        if let GuidanceSpec::PitchTable {
            time_s,
            steering_angle_deg,
            file: file @ Some(_),
        } = &mut stage.guidance
        {
            let key = format!("stage[{}].guidance.file", k + 1);
            if !time_s.is_empty() || !steering_angle_deg.is_empty() {
                return Err(Failure::Input(anyhow!(
                    "`{key}`: give either `file` or `time_s` and `steering_angle_deg`, not both"
                )));
            }
            let path = base.join(file.as_deref().unwrap_or_default());
            let (t, a) = read_table(&path, k + 1)
                .map_err(|e| Failure::Input(anyhow!("`{key}` ({}): {e}", path.display())))?;
            *time_s = t;
            *steering_angle_deg = a;
            *file = None;
        }
    }
    Ok(())
}

/// The `time_s` and `steering_angle_deg` columns of a CSV, for one stage.
fn read_table(path: &Path, stage: usize) -> anyhow::Result<(Vec<f64>, Vec<f64>)> {
    let text = crate::inputs::read_text(path)?;
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let header = reader.headers()?.clone();
    let column = |name: &str| {
        header
            .iter()
            .position(|h| h.trim() == name)
            .ok_or_else(|| anyhow!("no `{name}` column"))
    };
    let (ti, ai) = (column("time_s")?, column("steering_angle_deg")?);
    let si = column("stage").ok();
    let (mut times, mut angles) = (Vec::new(), Vec::new());
    for (line, record) in reader.records().enumerate() {
        let record = record?;
        let number = |i: usize| -> anyhow::Result<f64> {
            let cell = record.get(i).unwrap_or("").trim();
            cell.parse()
                .map_err(|_| anyhow!("row {}: `{cell}` is not a number", line + 1))
        };
        if let Some(si) = si
            && number(si)? != stage as f64
        {
            continue;
        }
        times.push(number(ti)?);
        angles.push(number(ai)?);
    }
    if times.is_empty() {
        return Err(anyhow!("no rows for stage {stage}"));
    }
    Ok((times, angles))
}
