//! The `gangway` command line (docs/model.md's contract):
//!
//! ```text
//! gangway params [--params FILE]
//! gangway solve [--params FILE] [--load full|equivalent-cog|static] [--platform hold] --states IN.csv --out OUT.csv
//! gangway run SCENARIO.toml --out DIR [--summary-only]
//! gangway duty SERIES.csv --column FORCE[:SPEED] … [--settings DUTY.toml] --out DIR
//! gangway operability STUDY.toml --out DIR [--method time-domain|spectral] [--threads N] [--resume]
//! gangway vessel show VESSEL.toml
//! gangway vessel import-wamit FILE.4 --ulen L --name NAME [--port-starboard-symmetric] --out VESSEL.toml
//! ```

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use gangway::duty::{self, ActuatorSeries, DutySettings};
use gangway::io::{solve_file_with, PlatformSource, Staging};
use gangway::scenario::{run_scenario_with, RunOptions, Scenario};
use gangway::{LoadModel, Machine, Parameters};

#[derive(Parser)]
#[command(name = "gangway", version, about = "Actuator forces of a motion-compensated offshore gangway")]
struct Command {
    #[command(subcommand)]
    action: Action,
}

#[derive(Subcommand)]
enum Action {
    /// Print the resolved parameter set as JSON.
    Params {
        /// TOML file of parameters overriding the defaults.
        #[arg(long, value_name = "FILE")]
        params: Option<PathBuf>,
    },
    /// Run a scenario file: time series, summary and compensation of every scheme.
    Run {
        /// The scenario (TOML).
        scenario: PathBuf,
        /// Output directory: timeseries.csv and summary.json (one subfolder per value of a sweep).
        ///
        /// DIR is replaced whole: the run is written into a hidden directory beside it, which
        /// takes DIR's name by rename only when everything succeeded; the earlier DIR, with
        /// everything in it, is moved aside just before and removed just after, so no file of it
        /// survives and DIR never mixes two runs (it is absent only between the two renames).
        /// DIR must be new, empty, or hold an earlier run (a summary.json at its top or in a
        /// sweep case's folder); anything else (a file, a link, another directory) is refused
        /// before the run starts. Of two runs into one DIR at once, the last to finish is left.
        /// Interrupted (SIGINT, SIGTERM), the run removes what it wrote and exits with 130 or 143.
        #[arg(long, value_name = "DIR", verbatim_doc_comment)]
        out: PathBuf,
        /// Write only DIR/summary.json, of the scenario's own scheme alone: no time series, no
        /// comparison schemes (so no compensation ratios), no plots. For long sea states.
        #[arg(long)]
        summary_only: bool,
    },
    /// Actuator duty of series from elsewhere: rainflow cycles, damage-equivalent loads, power.
    ///
    /// Writes DIR/duty.json and one range histogram DIR/duty_<column>.svg per column, only when
    /// everything succeeds; DIR is replaced whole, as by `run`.
    Duty {
        /// The series (CSV with a header and a time column `t` in s, strictly increasing).
        series: PathBuf,
        /// A force column (N, or N·m for a torque `T…`), or FORCE:SPEED with its actuator's speed
        /// column (m/s or rad/s) for power and flow; repeat for more actuators.
        #[arg(long, value_name = "FORCE[:SPEED]", required = true)]
        column: Vec<String>,
        /// Duty settings (TOML): Wöhler slopes, reference cycles, bins, S–N curves, hydraulics.
        #[arg(long, value_name = "DUTY.toml")]
        settings: Option<PathBuf>,
        /// Output directory.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
    },
    /// An operability study: every cell of a scatter table at every heading simulated, into
    /// workability, what binds, heat maps.
    ///
    /// Writes DIR/operability.csv, DIR/summary.json, DIR/operability_<heading>.svg and
    /// DIR/workability.svg, only when every cell is done; DIR is replaced whole, as by `run`.
    Operability {
        /// The study (TOML).
        study: PathBuf,
        /// Output directory.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Threads to simulate cells on (all cores when absent); the results are the same for
        /// any number.
        #[arg(long, value_name = "N")]
        threads: Option<usize>,
        /// Keep each finished cell in DIR.cells beside DIR, and take from it the cells an earlier
        /// run finished with the same inputs (the results are the same to the bit; the time
        /// domain's cells only).
        #[arg(long)]
        resume: bool,
        /// How to evaluate the cells, overriding the study's `method`: `time-domain` simulates
        /// each cell's realisations; `spectral` screens every cell in seconds from the machine
        /// linearised about calm water, the RAOs and the spectrum (most probable maxima over the
        /// same durations; no actuator duty).
        #[arg(long, value_name = "METHOD")]
        method: Option<String>,
    },
    /// Vessel files: show one (its table's ranges and long-wave limits) or import one.
    Vessel {
        #[command(subcommand)]
        action: VesselAction,
    },
    /// Solve one state per CSV row into one row of forces.
    Solve {
        /// TOML file of parameters overriding the defaults.
        #[arg(long, value_name = "FILE")]
        params: Option<PathBuf>,
        /// Load model of the gangway on the top platform.
        #[arg(long, default_value = "full", value_parser = ["full", "equivalent-cog", "static"])]
        load: String,
        /// `hold`: the hexapod (platform_kind = "6ups") holds its top platform still in the world
        /// at (0, 0, h0) with the world's axes; no platform column (h a b tx ty c, with _d _dd)
        /// may then be given. Without it the platform columns command the platform, or it levels.
        #[arg(long, value_name = "MODE", value_parser = ["hold"])]
        platform: Option<String>,
        /// Input states (CSV with a header).
        #[arg(long, value_name = "IN.csv")]
        states: PathBuf,
        /// Output forces (CSV), or `-` for standard output.
        ///
        /// Written to a hidden file beside OUT.csv that takes its name only when every row is
        /// solved; an existing OUT.csv keeps its permissions. Refused: the input itself (by any
        /// path or link), a symbolic link, a directory, a FIFO or a device. Interrupted (SIGINT,
        /// SIGTERM), solve removes what it wrote and exits with 130 or 143.
        #[arg(long, value_name = "OUT.csv", verbatim_doc_comment)]
        out: PathBuf,
    },
}

#[derive(Subcommand)]
enum VesselAction {
    /// Print a vessel file's description, its RAO table's frequencies and headings, and how its
    /// RAOs at the lowest frequency compare with the long-wave limits.
    Show {
        /// The vessel file (TOML, its RAO table beside it).
        vessel: PathBuf,
    },
    /// Convert a WAMIT motion RAO file (`.4`) into a vessel file (VESSEL.toml and VESSEL.csv).
    ImportWamit {
        /// WAMIT's `.4` file.
        file: PathBuf,
        /// WAMIT's length scale ULEN (m) of the run: its rotations are divided by it.
        #[arg(long, value_name = "METRES")]
        ulen: f64,
        /// The vessel's name in errors and summaries.
        #[arg(long)]
        name: String,
        /// The hull is symmetric about its centre plane (the file may then give 0° to 180° only).
        #[arg(long)]
        port_starboard_symmetric: bool,
        /// Water depth (m) of the WAMIT run; deep water when absent.
        #[arg(long, value_name = "METRES")]
        water_depth: Option<f64>,
        /// Where the RAO reference point is in the hull's coordinates, `x,y,z` (m).
        #[arg(long, value_name = "X,Y,Z", default_value = "0,0,0")]
        reference_point: String,
        /// The vessel file to write (its RAO table goes beside it, with `.csv`).
        #[arg(long, value_name = "VESSEL.toml")]
        out: PathBuf,
    },
}

/// Every error reaches the user as its message, prefixed `error: `.
type Failure = Box<dyn std::error::Error>;

fn parameters(file: &Option<PathBuf>) -> Result<Parameters, Failure> {
    match file {
        Some(path) => Ok(Parameters::load(path)?),
        None => Ok(Parameters::default()),
    }
}

fn run(command: Command) -> Result<(), Failure> {
    match command.action {
        Action::Params { params } => {
            let p = parameters(&params)?;
            let json = serde_json::to_string_pretty(&p)?;
            // A closed pipe (`gangway params | head`) is not an error of ours.
            match writeln!(std::io::stdout(), "{json}") {
                Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e.into()),
                _ => Ok(()),
            }
        }
        Action::Run { scenario, out, summary_only } => {
            gangway::io::check_output_directory(&out)?;
            let scenario = Scenario::load(&scenario)?;
            Ok(run_scenario_with(&scenario, &out, RunOptions { summary_only })?)
        }
        Action::Vessel { action } => vessel_command(action),
        Action::Operability { study, out, threads, resume, method } => {
            gangway::io::check_output_directory(&out)?;
            if threads == Some(0) {
                return Err("--threads 0: give at least one thread".into());
            }
            let method: Option<gangway::operability::Method> = method.map(|m| m.parse().map_err(|e: String| format!("--method: {e}"))).transpose()?;
            let mut loaded = gangway::operability::Study::load(&study)?;
            if let Some(method) = method {
                loaded.method = method;
            }
            let run = gangway::operability::run_operability(&loaded, &study, &out, threads, resume)?;
            if resume {
                let cells: usize = run.machines.iter().map(|(_, r)| r.cells.len()).sum();
                eprintln!("{} of {cells} cells taken from {}", run.reused, gangway::operability::cache_directory(&out).display());
            }
            for (machine, result) in &run.machines {
                let prefix = machine.as_ref().map_or(String::new(), |name| format!("{name}: "));
                for heading in &loaded.headings_deg {
                    eprintln!("{prefix}heading {heading}°: workability {:.1} %", 100.0 * result.workability(*heading));
                }
            }
            Ok(())
        }
        Action::Duty { series, column, settings, out } => Ok(duty_of_series(&series, &column, settings.as_deref(), &out)?),
        Action::Solve { params, load, platform, states, out } => {
            let machine = Machine::new(parameters(&params)?);
            let load: LoadModel = load.parse()?;
            let platform = if platform.is_some() { PlatformSource::Hold } else { PlatformSource::Columns };
            solve_file_with(&machine, load, platform, &states, &out)?;
            Ok(())
        }
    }
}

/// `gangway duty`: the series' columns read and checked, their duty written into `out` whole.
fn duty_of_series(series: &Path, columns: &[String], settings: Option<&Path>, out: &Path) -> Result<(), Failure> {
    gangway::io::check_output_directory(out)?;
    let pairs = columns.iter().map(|c| duty::column_argument(c)).collect::<Result<Vec<_>, _>>()?;
    let forces: Vec<&str> = pairs.iter().map(|(force, _)| force.as_str()).collect();
    let mut stems = std::collections::BTreeSet::new();
    if let Some(twice) = forces.iter().find(|f| !stems.insert(duty::file_stem(f))) {
        return Err(duty::DutyError::DuplicateColumn((*twice).to_owned()).into());
    }
    let settings = match settings {
        Some(path) => duty::load_settings(path, &forces)?,
        None => DutySettings::default(),
    };
    if let Some(without) = settings.hydraulics.keys().find(|name| pairs.iter().any(|(f, speed)| f == *name && speed.is_none())) {
        return Err(duty::DutyError::NoSpeed(without.clone()).into());
    }
    let mut wanted: Vec<String> = Vec::new();
    for (force, speed) in &pairs {
        for name in std::iter::once(force).chain(speed) {
            if !wanted.contains(name) {
                wanted.push(name.clone());
            }
        }
    }
    let table = duty::read_series(series, &wanted)?;
    let actuators: Vec<ActuatorSeries> = pairs
        .iter()
        .map(|(force, speed)| ActuatorSeries {
            name: force,
            unit: duty::force_unit(force),
            force: table.column(force),
            speed: speed.as_deref().map(|s| (s, table.column(s))),
        })
        .collect();
    let result = duty::duty(&table.time, &actuators, &settings)?;
    if let Some(quantity) = result.first_non_finite() {
        return Err(duty::DutyError::NonFinite(quantity).into());
    }
    let staging = Staging::create(out)?;
    if let Err(e) = duty::write_duty(staging.path(), &result) {
        staging.discard();
        return Err(e.into());
    }
    Ok(staging.move_into(out)?)
}

/// `gangway vessel show` and `gangway vessel import-wamit`.
fn vessel_command(action: VesselAction) -> Result<(), Failure> {
    use gangway::vessel::{import_wamit, long_wave_checks, Vessel, WamitImport, WaterDepth};
    match action {
        VesselAction::Show { vessel } => {
            let vessel = Vessel::load(&vessel)?;
            let mut out = String::new();
            let (low, high) = vessel.table.frequency_range();
            let headings: Vec<String> = vessel.table.headings().iter().map(|h| format!("{}", (h.to_degrees() * 1e6).round() / 1e6)).collect();
            out += &format!("vessel {}: {}\nsource: {}\n", vessel.name, vessel.description, vessel.source);
            out += &format!("reference point (hull coordinates): {:?} m\nwater depth: {:?}\n", vessel.reference_point, vessel.water_depth);
            out += &format!(
                "frequencies: {} from {low} to {high} rad/s (periods {:.3} to {:.3} s)\nheadings ({}): {}°\n",
                vessel.table.frequencies().len(),
                std::f64::consts::TAU / high,
                std::f64::consts::TAU / low,
                if vessel.symmetry == gangway::vessel::HeadingSymmetry::PortStarboard { "port–starboard symmetric, mirrored ones included" } else { "as given" },
                headings.join(", ")
            );
            out += "long-wave limits at the lowest frequency (|H| / limit, phase error):\n";
            for check in long_wave_checks(&vessel) {
                out += &format!(
                    "  {:<6} at {:>5}°: |H| = {:.6} against {:.6} (ratio {:.4}), phase {:+.2}° from the limit's\n",
                    check.dof,
                    check.heading_deg,
                    check.value.norm(),
                    check.limit.norm(),
                    check.amplitude_ratio(),
                    check.phase_error_deg()
                );
            }
            match write!(std::io::stdout(), "{out}") {
                Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e.into()),
                _ => Ok(()),
            }
        }
        VesselAction::ImportWamit { file, ulen, name, port_starboard_symmetric, water_depth, reference_point, out } => {
            let point: Vec<f64> = reference_point
                .split(',')
                .map(|x| x.trim().parse::<f64>().ok().filter(|x| x.is_finite()))
                .collect::<Option<Vec<f64>>>()
                .filter(|p| p.len() == 3)
                .ok_or_else(|| format!("--reference-point `{reference_point}`: give three finite numbers x,y,z (m)"))?;
            let water_depth = match water_depth {
                None => WaterDepth::Infinite,
                Some(d) if d.is_finite() && d > 0.0 => WaterDepth::Finite(d),
                Some(d) => return Err(format!("--water-depth {d}: a depth is positive (m); leave it out for deep water").into()),
            };
            let text = gangway::machine::read_text_file(&file, gangway::vessel::MAX_VESSEL_BYTES)?;
            let settings = WamitImport { name, ulen, port_starboard_symmetric, reference_point: [point[0], point[1], point[2]], water_depth };
            let (vessel, left_out) = import_wamit(&file.display().to_string(), &text, &settings)?;
            vessel.write(&out)?;
            eprintln!(
                "wrote {} ({} frequencies, {} headings; {left_out} lines at zero or infinite frequency left out)",
                out.display(),
                vessel.table.frequencies().len(),
                vessel.table.headings().len()
            );
            Ok(())
        }
    }
}

/// `text` with its control characters escaped (`\u{1b}`), line breaks and tabs kept: a
/// message that quotes a binary input must not drive the terminal.
fn printable(text: &str) -> String {
    text.chars().map(|c| if c.is_control() && c != '\n' && c != '\t' { c.escape_default().to_string() } else { c.to_string() }).collect()
}

fn main() -> ExitCode {
    gangway::io::remove_partials_on_interrupt();
    match run(Command::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {}", printable(&message.to_string()));
            ExitCode::FAILURE
        }
    }
}
