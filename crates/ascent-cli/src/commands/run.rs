//! `ascent run`: fly a scenario, print the summary, write the run directory.

use std::path::PathBuf;

use anyhow::Context;
use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressFinish, ProgressStyle};

use ascent::targeting::solve_linear_tangent;

use crate::args::ScenarioArgs;
use crate::{Failure, output, text};

#[derive(Debug, Args, Clone, Default)]
pub struct RunArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Print the summary as one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    /// Write the run directory: summary.json, events.csv, trajectory.csv, scenario.toml,
    /// the figures (SVG and PNG) and report.html.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// No progress bar while the run directory is written (it shows only on a terminal).
    #[arg(long, short)]
    pub quiet: bool,
}

/// Runs the command.
pub fn run(args: &RunArgs) -> Result<(), Failure> {
    if let Some(dir) = &args.out {
        crate::inputs::check_out_dir("--out", dir)?;
    }
    let (mut scenario, mut mission) = args.scenario.mission()?;
    // Tangent laws without coefficients get them by targeting on the simulation first.
    let mut solved = None;
    if mission.needs_targeting() {
        let solution = solve_linear_tangent(&mission)
            .context("targeting the linear tangent coefficients failed")?;
        for stage in &mut scenario.stages {
            stage
                .guidance
                .fill_tangent_coefficients(solution.coefficients);
        }
        solved = Some((solution.coefficients, solution.flights));
        mission = solution.mission;
    }
    let flight = mission
        .fly(&mission.full_run())
        .context("the flight could not be computed")?;
    let summary = flight.summary(&mission);
    if let Some(dir) = &args.out {
        let progress = output_progress(args.quiet);
        output::write_run(dir, &scenario, &mission, &flight, &summary, &progress)?;
    }
    if args.json {
        println!("{}", serde_json::to_string_pretty(&summary)?);
    } else {
        if let Some((c, flights)) = solved {
            println!(
                "linear tangent solved by targeting: a = {:.9}, b = {:.9e} 1/s ({flights} flights)",
                c.a, c.b_per_s
            );
        }
        print!("{}", text::summary(&mission, &flight, &summary));
        println!(
            "Body {}, atmosphere {}{}",
            mission.environment.body.name,
            mission.environment.atmosphere.name(),
            if scenario.atmosphere.is_none() {
                " (the body's own)"
            } else {
                ""
            }
        );
        if let Some(dir) = &args.out {
            println!("Wrote {}", dir.display());
        }
    }
    Ok(())
}

/// A bar on stderr counting the files of the run directory; indicatif draws it only when
/// stderr is a terminal, and `--quiet` hides it.
fn output_progress(quiet: bool) -> ProgressBar {
    let target = if quiet {
        ProgressDrawTarget::hidden()
    } else {
        ProgressDrawTarget::stderr()
    };
    // Cleared also when an error ends the writing early, before its message is printed.
    let bar = ProgressBar::with_draw_target(None, target).with_finish(ProgressFinish::AndClear);
    if let Ok(style) = ProgressStyle::with_template("writing {bar:30} {pos}/{len} {msg}") {
        bar.set_style(style);
    }
    bar
}
