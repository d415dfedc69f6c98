//! The `gangway` command line (MODEL.md's contract):
//!
//! ```text
//! gangway params [--params FILE]
//! gangway solve [--params FILE] [--load full|equivalent-cog|static] --states IN.csv --out OUT.csv
//! ```

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use gangway::io::solve_file;
use gangway::scenario::{run_scenario, Scenario};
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
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
    },
    /// Solve one state per CSV row into one row of forces.
    Solve {
        /// TOML file of parameters overriding the defaults.
        #[arg(long, value_name = "FILE")]
        params: Option<PathBuf>,
        /// Load model of the gangway on the top platform.
        #[arg(long, default_value = "full", value_parser = ["full", "equivalent-cog", "static"])]
        load: String,
        /// Input states (CSV with a header).
        #[arg(long, value_name = "IN.csv")]
        states: PathBuf,
        /// Output forces (CSV); written only when every row is solved.
        #[arg(long, value_name = "OUT.csv")]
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
        Action::Run { scenario, out } => {
            let scenario = Scenario::load(&scenario)?;
            Ok(run_scenario(&scenario, &out)?)
        }
        Action::Solve { params, load, states, out } => {
            let machine = Machine::new(parameters(&params)?);
            let load: LoadModel = load.parse()?;
            solve_file(&machine, load, &states, &out)?;
            Ok(())
        }
    }
}

fn main() -> ExitCode {
    match run(Command::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}
