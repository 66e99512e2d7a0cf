//! `ascent size`: the seed's section II sizing as a command, the Δv split that minimises the
//! lift-off mass, a ready scenario for the sized vehicle, and its flight with the pitch-over
//! angle targeted.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::{Context, anyhow};
use ascent::atmosphere::{Atmosphere, MarsGlenn};
use ascent::body::Body;
use ascent::propulsion::{ENGINE_PRESETS, EnginePreset};
use ascent::scenario::{Limit, SizedScenario, check, number_text};
use ascent::sizing::{
    EngineCount, SizedVehicle, SizingConditions, StageDesign, StructureModel, optimal_split, size,
    structural_ratio_from_payload_fraction,
};
use ascent::targeting::{TargetingError, best_pitch};
use ascent::{Scenario, Summary};
use clap::Args;
use serde::Serialize;

use crate::Failure;
use crate::output::Staged;

/// Per-stage lists take one value per stage, stage 1 first, comma-separated; a single value
/// applies to every stage. Defaults are the seed's section II.
#[derive(Debug, Args, Clone)]
pub struct SizeArgs {
    /// Payload above the last stage (kg).
    #[arg(
        long,
        value_name = "KG",
        default_value_t = 24_500.0,
        allow_negative_numbers = true
    )]
    pub payload_kg: f64,
    /// Ideal Δv of each stage (m/s); as many values as stages.
    #[arg(
        long,
        value_name = "M_S,..",
        value_delimiter = ',',
        default_value = "3000,2000",
        allow_hyphen_values = true
    )]
    pub delta_v_m_s: Vec<f64>,
    /// Keep the total Δv and split it between the stages to minimise the lift-off mass.
    #[arg(long)]
    pub optimal_split: bool,
    /// Carried mass over initial mass of each stage (default 0.43,0.57 for two stages).
    #[arg(
        long,
        value_name = "L,..",
        value_delimiter = ',',
        conflicts_with = "structural_ratio",
        allow_hyphen_values = true
    )]
    pub payload_fraction: Vec<f64>,
    /// Structure over structure plus propellant of each stage.
    #[arg(
        long,
        value_name = "E,..",
        value_delimiter = ',',
        allow_hyphen_values = true
    )]
    pub structural_ratio: Vec<f64>,
    /// Engine preset of each stage (rl10b2, methalox_25klbf, mav_hybrid).
    #[arg(
        long,
        value_name = "PRESET,..",
        value_delimiter = ',',
        default_value = "rl10b2"
    )]
    pub engine: Vec<String>,
    /// Override the presets' vacuum thrust per engine (N).
    #[arg(
        long,
        value_name = "N,..",
        value_delimiter = ',',
        allow_hyphen_values = true
    )]
    pub thrust_n: Vec<f64>,
    /// Override the presets' vacuum Isp (s).
    #[arg(
        long,
        value_name = "S,..",
        value_delimiter = ',',
        allow_hyphen_values = true
    )]
    pub isp_s: Vec<f64>,
    /// Engines per stage (default 6,2 for two stages).
    #[arg(
        long,
        value_name = "N,..",
        value_delimiter = ',',
        conflicts_with = "thrust_to_weight"
    )]
    pub engines: Vec<u32>,
    /// Fewest engines giving this thrust-to-weight at each stage's ignition (surface gravity;
    /// stage 1 at the surface pressure).
    #[arg(
        long,
        value_name = "TW,..",
        value_delimiter = ',',
        allow_hyphen_values = true
    )]
    pub thrust_to_weight: Vec<f64>,
    /// Standard gravity of the Isp definition (m/s²; the seed's 9.806).
    #[arg(
        long,
        value_name = "M_S2",
        default_value_t = 9.806,
        allow_negative_numbers = true
    )]
    pub standard_gravity_m_s2: f64,
    /// Target circular orbit of the written scenario and of `--fly` (km).
    #[arg(
        long,
        value_name = "KM",
        default_value_t = 200.0,
        allow_negative_numbers = true
    )]
    pub target_altitude_km: f64,
    /// Stage-1 pitch-over angle of the written scenario without `--fly` (deg from vertical).
    #[arg(
        long,
        value_name = "DEG",
        default_value_t = 4.35,
        allow_negative_numbers = true
    )]
    pub pitch_deg: f64,
    /// Name of the written scenario.
    #[arg(long, default_value = "sized")]
    pub name: String,
    /// Write a ready scenario for the sized vehicle (with the targeted pitch after `--fly`).
    #[arg(long, value_name = "FILE")]
    pub write_scenario: Option<PathBuf>,
    /// Fly the sized vehicle to the target with the pitch-over angle that leaves the most
    /// propellant, and report the orbit.
    #[arg(long)]
    pub fly: bool,
    /// Bracket of the pitch-over search (deg from vertical).
    #[arg(
        long,
        value_name = "LOW,HIGH",
        value_delimiter = ',',
        default_value = "2,8",
        allow_hyphen_values = true
    )]
    pub pitch_bracket_deg: Vec<f64>,
    /// Print the result as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// `--json`: the sized stages, and the flight when `--fly`.
#[derive(Serialize)]
struct SizeReport<'a> {
    #[serde(flatten)]
    vehicle: &'a SizedVehicle,
    surface_gravity_m_s2: f64,
    /// The targeted flight's summary (`--fly`); `null` when not flown or no pitch reaches orbit.
    flight: Option<Summary>,
    /// Why `flight` is null after `--fly`.
    flight_message: Option<String>,
    targeting_flights: Option<usize>,
    scenario_file: Option<String>,
}

fn input(e: impl std::fmt::Display) -> Failure {
    Failure::Input(anyhow!("{e}"))
}

/// One value per stage from a list of one or `n` values.
fn per_stage<T: Clone>(flag: &str, values: &[T], n: usize) -> Result<Vec<T>, Failure> {
    match values.len() {
        1 => Ok(vec![values[0].clone(); n]),
        len if len == n => Ok(values.to_vec()),
        len => Err(input(format!(
            "--{flag}: give 1 value or one per stage ({n}, as --delta-v-m-s), got {len}"
        ))),
    }
}

fn check(flag: &str, values: &[f64], ok: impl Fn(f64) -> bool, what: &str) -> Result<(), Failure> {
    match values.iter().find(|v| !(v.is_finite() && ok(**v))) {
        Some(v) => Err(input(format!(
            "--{flag}: every value must be {what}, got {}",
            number_text(*v)
        ))),
        None => Ok(()),
    }
}

/// Every value in the range the written scenario's key has (`limit`).
fn check_limit(flag: &str, values: &[f64], limit: &Limit) -> Result<(), Failure> {
    for &v in values {
        limit
            .check(&format!("--{flag}"), v)
            .map_err(|e| input(format!("{e} (as `{}`)", limit.key)))?;
    }
    Ok(())
}

/// The sized masses, burn times and ratios: finite and within the scenario's ranges, so that
/// nothing infinite is printed or written and the written scenario loads.
fn check_sized(sized: &SizedVehicle) -> Result<(), Failure> {
    let out_of_range = |what: String, v: f64| {
        input(format!(
            "the sized vehicle is out of range: {what} = {} (a flag's value is too large or too \
             small to size a vehicle; see the ranges in docs/validation.md)",
            number_text(v)
        ))
    };
    let liftoff = sized.liftoff_mass_kg;
    if !check::INITIAL_MASS.range.contains(liftoff) {
        return Err(out_of_range("lift-off mass (kg)".to_string(), liftoff));
    }
    for (k, st) in sized.stages.iter().enumerate() {
        let stage = k + 1;
        let values = [
            (
                "initial mass (kg)",
                st.initial_mass_kg,
                &check::INITIAL_MASS,
            ),
            (
                "propellant mass (kg)",
                st.propellant_mass_kg,
                &check::PROPELLANT_MASS,
            ),
            ("dry mass (kg)", st.dry_mass_kg, &check::STAGE_DRY_MASS),
            ("burn time (s)", st.burn_time_s, &check::BURN_TIME),
            ("engines", f64::from(st.engines), &check::ENGINE_COUNT),
        ];
        for (what, v, limit) in values {
            if !limit.range.contains(v) {
                return Err(out_of_range(format!("stage {stage} {what}"), v));
            }
        }
        if !(st.thrust_to_weight.is_finite() && st.mass_flow_kg_s.is_finite()) {
            return Err(out_of_range(
                format!("stage {stage} thrust-to-weight"),
                st.thrust_to_weight,
            ));
        }
    }
    Ok(())
}

/// The stage designs the flags describe, and each stage's preset.
fn designs(args: &SizeArgs) -> Result<(Vec<StageDesign>, Vec<&'static EnginePreset>), Failure> {
    let n = args.delta_v_m_s.len();
    check(
        "delta-v-m-s",
        &args.delta_v_m_s,
        |v| v > 0.0 && v <= 1e5,
        "in (0, 1e5] m/s",
    )?;
    check_limit(
        "standard-gravity-m-s2",
        &[args.standard_gravity_m_s2],
        &check::STANDARD_GRAVITY,
    )?;
    // The seed's values, which are the defaults only for two stages.
    fn seed_two<T: Clone>(flag: &str, seed: [T; 2], n: usize) -> Result<Vec<T>, Failure> {
        if n == 2 {
            Ok(seed.to_vec())
        } else {
            Err(input(format!(
                "--{flag}: required for {n} stages (the default is the seed's two)"
            )))
        }
    }
    let structure: Vec<StructureModel> = if !args.structural_ratio.is_empty() {
        check(
            "structural-ratio",
            &args.structural_ratio,
            |v| v > 0.0 && v < 1.0,
            "in (0, 1)",
        )?;
        per_stage("structural-ratio", &args.structural_ratio, n)?
            .into_iter()
            .map(StructureModel::StructuralRatio)
            .collect()
    } else {
        let given = if args.payload_fraction.is_empty() {
            seed_two("payload-fraction", [0.43, 0.57], n)?
        } else {
            args.payload_fraction.clone()
        };
        check(
            "payload-fraction",
            &given,
            |v| v > 0.0 && v < 1.0,
            "in (0, 1)",
        )?;
        per_stage("payload-fraction", &given, n)?
            .into_iter()
            .map(StructureModel::PayloadFraction)
            .collect()
    };
    let presets: Vec<&'static EnginePreset> = per_stage("engine", &args.engine, n)?
        .iter()
        .map(|key| {
            EnginePreset::find(key).ok_or_else(|| {
                let known: Vec<&str> = ENGINE_PRESETS.iter().map(|p| p.key).collect();
                input(format!(
                    "--engine: unknown preset `{key}` (known: {})",
                    known.join(", ")
                ))
            })
        })
        .collect::<Result<_, _>>()?;
    let mut engines: Vec<_> = presets
        .iter()
        .map(|p| p.engine(args.standard_gravity_m_s2))
        .collect();
    if !args.thrust_n.is_empty() {
        check_limit("thrust-n", &args.thrust_n, &check::THRUST)?;
        for (e, f) in engines
            .iter_mut()
            .zip(per_stage("thrust-n", &args.thrust_n, n)?)
        {
            e.thrust_n = f;
        }
    }
    if !args.isp_s.is_empty() {
        check_limit("isp-s", &args.isp_s, &check::ISP)?;
        for (e, isp) in engines.iter_mut().zip(per_stage("isp-s", &args.isp_s, n)?) {
            e.isp_s = isp;
        }
    }
    let counts: Vec<EngineCount> = if !args.thrust_to_weight.is_empty() {
        check(
            "thrust-to-weight",
            &args.thrust_to_weight,
            |v| v > 0.0 && v <= 1e3,
            "in (0, 1000]",
        )?;
        per_stage("thrust-to-weight", &args.thrust_to_weight, n)?
            .into_iter()
            .map(EngineCount::ThrustToWeight)
            .collect()
    } else {
        let given: Vec<u32> = if args.engines.is_empty() {
            seed_two("engines", [6, 2], n)?
        } else {
            args.engines.clone()
        };
        let counts: Vec<f64> = given.iter().map(|&c| f64::from(c)).collect();
        check_limit("engines", &counts, &check::ENGINE_COUNT)?;
        per_stage("engines", &given, n)?
            .into_iter()
            .map(EngineCount::Fixed)
            .collect()
    };
    let designs = args
        .delta_v_m_s
        .iter()
        .zip(structure)
        .zip(engines)
        .zip(counts)
        .map(
            |(((&delta_v_m_s, structure), engine), engines)| StageDesign {
                delta_v_m_s,
                structure,
                engine,
                engines,
            },
        )
        .collect();
    Ok((designs, presets))
}

/// Re-splits the total Δv for the least lift-off mass. Payload fractions are first turned into
/// the structural ratios they imply at the given split (a fixed λ makes the lift-off mass
/// independent of the split).
fn split_optimally(designs: &mut [StageDesign]) -> Result<(), Failure> {
    let structure: Vec<(f64, f64)> = designs
        .iter()
        .map(|d| {
            let c = d.engine.exhaust_velocity_m_s();
            let epsilon = match d.structure {
                StructureModel::StructuralRatio(e) => e,
                StructureModel::PayloadFraction(l) => {
                    structural_ratio_from_payload_fraction(l, d.delta_v_m_s, c)
                }
            };
            (epsilon, c)
        })
        .collect();
    let total: f64 = designs.iter().map(|d| d.delta_v_m_s).sum();
    let split =
        optimal_split(&structure, total).map_err(|e| input(format!("--optimal-split: {e}")))?;
    for ((d, dv), (epsilon, _)) in designs.iter_mut().zip(split).zip(structure) {
        d.delta_v_m_s = dv;
        d.structure = StructureModel::StructuralRatio(epsilon);
    }
    Ok(())
}

/// Runs the command.
pub fn run(args: &SizeArgs) -> Result<(), Failure> {
    check_limit("payload-kg", &[args.payload_kg], &check::PAYLOAD_MASS)?;
    check("payload-kg", &[args.payload_kg], |v| v > 0.0, "> 0")?;
    check_limit(
        "target-altitude-km",
        &[args.target_altitude_km],
        &check::TARGET_ALTITUDE,
    )?;
    check_limit("pitch-deg", &[args.pitch_deg], &check::PITCH)?;
    check_limit("pitch-bracket-deg", &args.pitch_bracket_deg, &check::PITCH)?;
    if let Some(path) = &args.write_scenario {
        crate::inputs::check_out_file("--write-scenario", path)?;
    }
    let (mut designs, presets) = designs(args)?;
    if args.optimal_split {
        split_optimally(&mut designs)?;
    }
    let body = Body::mars_seed();
    let conditions = SizingConditions {
        surface_gravity_m_s2: body.surface_gravity_m_s2(),
        liftoff_pressure_pa: MarsGlenn::SEED.air(0.0).pressure_pa,
    };
    let sized = size(args.payload_kg, &designs, &conditions).map_err(input)?;
    check_sized(&sized)?;

    let wants_scenario = args.fly || args.write_scenario.is_some();
    if wants_scenario && designs.len() < 2 {
        return Err(input(
            "--fly and --write-scenario need at least two stages (the seed's laws: a gravity \
             turn, then explicit guidance)",
        ));
    }
    let preset_refs: Vec<Option<&'static EnginePreset>> =
        presets.iter().map(|p| Some(*p)).collect();
    let mut spec = SizedScenario {
        name: args.name.clone(),
        description: Some(format!(
            "Sized by `ascent size`: payload {} kg, Δv {} m/s",
            args.payload_kg,
            designs
                .iter()
                .map(|d| format!("{:.1}", d.delta_v_m_s))
                .collect::<Vec<_>>()
                .join(" + ")
        )),
        target_altitude_km: args.target_altitude_km,
        pitch_deg: args.pitch_deg,
        presets: &preset_refs,
        standard_gravity_m_s2: args.standard_gravity_m_s2,
    };
    let mut flight = None;
    let mut flight_message = None;
    let mut targeting_flights = None;
    if args.fly {
        let [lo, hi] = args.pitch_bracket_deg[..] else {
            return Err(input("--pitch-bracket-deg: give LOW,HIGH"));
        };
        let mission = Scenario::from_sizing(&sized, &spec)
            .to_mission()
            .map_err(|e| input(format!("the sized vehicle's scenario: {e}")))?;
        match best_pitch(&mission, (lo.to_radians(), hi.to_radians())) {
            Ok(solution) => {
                spec.pitch_deg = solution.pitch_rad.to_degrees();
                targeting_flights = Some(solution.flights);
                flight = Some(solution.flight.summary(&solution.mission));
            }
            Err(TargetingError::Bracket(reason)) => {
                return Err(input(format!("--pitch-bracket-deg: {reason}")));
            }
            Err(e @ TargetingError::NoOrbit { .. }) => flight_message = Some(e.to_string()),
            Err(e) => return Err(Failure::Runtime(anyhow!(e).context("targeting failed"))),
        }
    }
    if let Some(path) = &args.write_scenario {
        let scenario = Scenario::from_sizing(&sized, &spec);
        let dir = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(std::path::Path::new("."));
        let name = path.file_name().and_then(|n| n.to_str()).ok_or_else(|| {
            input(format!(
                "--write-scenario: `{}` is not a file name",
                path.display()
            ))
        })?;
        let mut staged = Staged::new(dir)?;
        staged.add(name, |w| {
            w.write_all(scenario.to_toml().as_bytes())?;
            Ok(())
        })?;
        staged.commit().context("cannot write the scenario")?;
    }
    let report = SizeReport {
        vehicle: &sized,
        surface_gravity_m_s2: conditions.surface_gravity_m_s2,
        flight,
        flight_message,
        targeting_flights,
        scenario_file: args
            .write_scenario
            .as_ref()
            .map(|p| p.display().to_string()),
    };
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print!("{}", table(&report, args.optimal_split));
    }
    Ok(())
}

/// The sizing as the terminal shows it.
fn table(r: &SizeReport, optimal: bool) -> String {
    let v = r.vehicle;
    let mut out = String::new();
    let w = &mut out;
    let split: Vec<String> = v
        .stages
        .iter()
        .map(|s| format!("{:.1}", s.delta_v_m_s))
        .collect();
    let _ = writeln!(
        w,
        "ascent size: {} stages, payload {:.1} kg, Δv {:.1} m/s ({}{})",
        v.stages.len(),
        v.payload_mass_kg,
        v.total_delta_v_m_s,
        split.join(" + "),
        if optimal {
            ", split for the least lift-off mass"
        } else {
            ""
        }
    );
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "stage  engine                   n  Δv (m/s)   M0 (kg)   Mp (kg)  dry (kg)       λ       ε    T/W  ṁ/engine (kg/s)  burn (s)"
    );
    for (k, s) in v.stages.iter().enumerate() {
        let _ = writeln!(
            w,
            "{:>5}  {:<22} {:>3}  {:>8.1}  {:>8.1}  {:>8.1}  {:>8.1}  {:>6.4}  {:>6.4}  {:>5.3}  {:>15.3}  {:>8.2}",
            k + 1,
            s.engine,
            s.engines,
            s.delta_v_m_s,
            s.initial_mass_kg,
            s.propellant_mass_kg,
            s.dry_mass_kg,
            s.payload_fraction,
            s.structural_ratio,
            s.thrust_to_weight,
            s.mass_flow_per_engine_kg_s,
            s.burn_time_s
        );
    }
    let _ = writeln!(w);
    let _ = writeln!(
        w,
        "lift-off mass {:.1} kg; T/W against {:.4} m/s² (stage 1 at the surface pressure)",
        v.liftoff_mass_kg, r.surface_gravity_m_s2
    );
    if let Some(f) = &r.flight {
        let _ = writeln!(
            w,
            "flown to {:.1} km with the pitch-over targeted ({} flights): {}",
            f.target_altitude_km,
            r.targeting_flights.unwrap_or(0),
            f.message
        );
        let _ = writeln!(
            w,
            "  pitch-over {:.4} deg, SECO mass {}, Δv used {:.1} m/s",
            f.pitch_deg.unwrap_or(f64::NAN),
            f.seco_mass_kg
                .map_or("—".to_string(), |m| format!("{m:.1} kg")),
            f.delta_v_m_s
        );
    }
    if let Some(m) = &r.flight_message {
        let _ = writeln!(w, "not flown to orbit: {m}");
    }
    if let Some(p) = &r.scenario_file {
        let _ = writeln!(w, "Wrote {p}");
    }
    out
}
