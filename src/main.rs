//! The `gangway` command line (docs/model.md's contract):
//!
//! ```text
//! gangway params [--params FILE]
//! gangway solve [--params FILE] [--load full|equivalent-cog|static] [--platform hold] [--threads N] --states IN.csv --out OUT.csv
//! gangway run SCENARIO.toml --out DIR [--summary-only]
//! gangway duty SERIES.csv --column FORCE[:SPEED] … [--settings DUTY.toml] --out DIR
//! gangway operability STUDY.toml --out DIR [--method time-domain|spectral] [--threads N] [--resume]
//! gangway vessel show VESSEL.toml
//! gangway vessel import-wamit FILE.4 --ulen L --name NAME [--port-starboard-symmetric] --out VESSEL.toml
//! gangway completions bash|zsh|fish|elvish|powershell
//! gangway man [COMMAND…]
//! ```
//!
//! Every command that writes files (`solve`, `run`, `duty`, `operability`, `vessel import-wamit`)
//! ends a success with one line on stderr: what it wrote where, how much, how long it took and
//! the run's main figures; `--quiet` (anywhere on the line) leaves it out. Standard output holds
//! only what a command is asked to print (`params`, `vessel show`, `solve --out -`,
//! `completions`, `man`).
//!
//! The help of `solve` and `run` is built from the constants the parsers and writers use (the
//! column lists of `gangway::io` and `gangway::scenario`), so it names the same columns they do.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::{CommandFactory, Parser, Subcommand, ValueEnum};
use gangway::duty;
use gangway::io::{solve_file_with, PlatformSource};
use gangway::machine::PlatformKind;
use gangway::scenario::{run_scenario_with, RunOptions, Scenario};
use gangway::{LoadModel, Machine, Parameters};

/// `gangway operability --method`: how the cells are evaluated.
#[derive(Clone, Copy, Debug, ValueEnum)]
enum MethodArgument {
    /// Each cell's realisations simulated.
    TimeDomain,
    /// Each cell screened from the linearised machine, the RAOs and the spectrum.
    Spectral,
}

impl From<MethodArgument> for gangway::operability::Method {
    fn from(argument: MethodArgument) -> gangway::operability::Method {
        match argument {
            MethodArgument::TimeDomain => gangway::operability::Method::TimeDomain,
            MethodArgument::Spectral => gangway::operability::Method::Spectral,
        }
    }
}

#[derive(Parser)]
#[command(
    name = "gangway",
    version,
    about = "Actuator forces of a motion-compensated offshore gangway",
    long_about = "Actuator forces of a motion-compensated offshore gangway: a 3UPU/UP (or 6-UPS hexapod) \
stabilising platform on a ship's deck carrying an RRP gangway (slew, luff, telescope) that a person walks across. \
Solve states row by row, simulate scenarios and operability studies, count the actuators' duty, and import vessels' RAOs.",
    after_help = TOP_EXAMPLES,
    after_long_help = top_long_help()
)]
struct Command {
    /// Print nothing on success (no summary line, no workability lines); errors still go to
    /// stderr. Anywhere on the line: `gangway --quiet run …` or `gangway run … --quiet`.
    #[arg(long, short, global = true)]
    quiet: bool,
    #[command(subcommand)]
    action: Action,
}

#[derive(Subcommand)]
enum Action {
    /// Print the resolved parameter set as JSON.
    ///
    /// Every parameter of docs/model.md with its value: the defaults, overridden by FILE's keys
    /// (SI units and radians, keys ending `_deg` in degrees). An unknown key or a value outside
    /// its physical range is refused with the key, its line and the range.
    #[command(after_help = "Examples:\n  gangway params\n  gangway params --params hexapod.toml | grep platform_kind")]
    Params {
        /// TOML file of parameters overriding the defaults.
        #[arg(long, value_name = "FILE")]
        params: Option<PathBuf>,
    },
    /// Run a scenario file: time series, summary and compensation of every scheme.
    ///
    /// Simulates the scenario (the ship's motion or a sea state on a vessel, the landing point,
    /// the person's walk, the compensation scheme, an optional sweep, [duty] and [sensing]) under
    /// its own compensation scheme and, for comparison, under every other scheme on the same
    /// ship motion, and writes the results into DIR, whole or not at all.
    #[command(after_help = short_help(RUN_EXAMPLES, "run", "lists the files written and what happens to a DIR that exists"), after_long_help = run_long_help())]
    Run {
        /// The scenario (TOML).
        scenario: PathBuf,
        /// Output directory: timeseries.csv, summary.json, the SVG plots and replay.html (one
        /// folder per value of a sweep). Replaced whole: `--help` says how, and which DIR is
        /// refused.
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Write only DIR/summary.json, of the scenario's own scheme alone: no time series, no
        /// comparison schemes (so no compensation ratios), no plots, no replay. For long sea
        /// states.
        #[arg(long)]
        summary_only: bool,
    },
    /// Actuator duty of series from elsewhere: rainflow cycles, damage-equivalent loads, power.
    ///
    /// Reads the force columns (and their actuators' speeds) of SERIES.csv and writes
    /// DIR/duty.json and one range histogram DIR/duty_<column>.svg per column, only when
    /// everything succeeds; DIR is replaced whole, as by `run`.
    #[command(after_help = short_help(DUTY_EXAMPLES, "duty", "describes the series, the settings and the output"), after_long_help = duty_long_help())]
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
        /// Output directory (new, empty, or an earlier output of this tool, marked by its
        /// .gangway-output; replaced whole).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
    },
    /// An operability study: every cell of a scatter table at every heading simulated, into
    /// workability, what binds, heat maps.
    ///
    /// Writes DIR/operability.csv, DIR/summary.json, DIR/duty_cells.csv (the time domain's),
    /// DIR/operability_<heading>.svg and DIR/workability.svg, only when every cell is done; DIR
    /// is replaced whole, as by `run`. The study file's format is docs/operability.md's.
    #[command(after_help = short_help(OPERABILITY_EXAMPLES, "operability", "describes the files written"), after_long_help = operability_long_help())]
    Operability {
        /// The study (TOML).
        study: PathBuf,
        /// Output directory (new, empty, or an earlier output of this tool, marked by its
        /// .gangway-output; replaced whole).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Threads to simulate cells on (all cores when absent; 1 to 256); the results are the
        /// same for any number.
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
        method: Option<MethodArgument>,
    },
    /// Vessel files: show one (its table's ranges and long-wave limits) or import one.
    #[command(after_help = VESSEL_EXAMPLES)]
    Vessel {
        #[command(subcommand)]
        action: VesselAction,
    },
    /// Solve one state per CSV row into one row of forces.
    ///
    /// Reads IN.csv (one state of the ship, the platform, the gangway and the person per row)
    /// and writes one row of actuator forces, leg lengths and the gangway's load per row to
    /// OUT.csv, only when every row is solved.
    #[command(after_help = short_help(SOLVE_EXAMPLES, "solve", "lists the input and output columns"), after_long_help = solve_long_help())]
    Solve {
        /// TOML file of parameters overriding the defaults.
        #[arg(long, value_name = "FILE")]
        params: Option<PathBuf>,
        /// Load model of the gangway on the top platform: `full` (its exact wrench, with the
        /// gangway's inertial forces), `equivalent-cog` (its weight along the true gravity in T
        /// at the combined centre of gravity) or `static` (m·(g − a_T) at T's origin, no moment).
        #[arg(long, default_value = "full", value_parser = ["full", "equivalent-cog", "static"])]
        load: String,
        /// `hold`: the hexapod (platform_kind = "6ups") holds its top platform still in the world
        /// at (0, 0, h0) with the world's axes; no platform column (h a b tx ty c, with _d _dd)
        /// may then be given. Without it the platform columns command the platform, or it levels.
        #[arg(long, value_name = "MODE", value_parser = ["hold"])]
        platform: Option<String>,
        /// Input states (CSV with a header; the columns are listed below).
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
        /// Threads to solve the rows on (all cores when absent; 1 to 256), beside one reading
        /// them; the output is the same to the byte for any number.
        #[arg(long, value_name = "N")]
        threads: Option<usize>,
    },
    /// Print a completion script for SHELL on standard output.
    ///
    /// Built from the same definitions as the command line itself, so it completes every
    /// command and option of this version.
    #[command(after_help = COMPLETIONS_EXAMPLES)]
    Completions {
        /// The shell to complete in.
        shell: clap_complete::Shell,
    },
    /// Print the manual page (roff) on standard output: gangway(1), or a command's.
    #[command(after_help = MAN_EXAMPLES)]
    Man {
        /// The command whose page to print (`run`, `vessel import-wamit`, …); gangway's own page
        /// (every command listed) when absent.
        command: Vec<String>,
    },
}

#[derive(Subcommand)]
enum VesselAction {
    /// Print a vessel file's description, its RAO table's frequencies and headings, and how its
    /// RAOs at the lowest frequency compare with the long-wave limits.
    ///
    /// The long-wave limits (heave → 1∠0°, pitch → k∠∓90° in head and following seas, roll →
    /// k∠−90° in beam seas) catch a wrong length scale or sign. The file format is
    /// docs/vessels.md's.
    #[command(after_help = "Example:\n  gangway vessel show models/vessels/barge-60m.toml")]
    Show {
        /// The vessel file (TOML, its RAO table beside it).
        vessel: PathBuf,
    },
    /// Convert a WAMIT motion RAO file (`.4`) into a vessel file (VESSEL.toml and VESSEL.csv).
    ///
    /// Rotations are divided by ULEN; the lines at zero and infinite frequency (periods 0 and
    /// −1) are left out. On success one line on stderr names the two files written, the
    /// frequencies and headings, and the lines left out (`--quiet` leaves it out).
    #[command(after_help = "Example:\n  gangway vessel import-wamit hull.4 --ulen 30 --name hull --port-starboard-symmetric --out hull.toml")]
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

const TOP_EXAMPLES: &str = "\
Examples:
  gangway run models/scenarios/transfer.toml --out run
  gangway solve --states models/states/sea-state.csv --out forces.csv
  gangway help solve                 # its input and output columns
  gangway completions bash > ~/.local/share/bash-completion/completions/gangway
  gangway man | man -l -";

fn top_long_help() -> String {
    format!(
        "{TOP_EXAMPLES}

Every command that writes files ends a success with one line on stderr (what it wrote where, how
much, how long it took, the main figures); --quiet leaves it out. Standard output holds only what
a command prints: params, vessel show, solve --out -, completions and man.

Exit status: 0 on success; 1 on any error, its message on stderr prefixed `error: `, nothing
written; 130 or 143 when interrupted by SIGINT or SIGTERM (what was written is removed); 2 for a
command line clap cannot parse.

`gangway COMMAND --help` describes each command in full; docs/model.md is the model and the
command-line contract."
    )
}

const SOLVE_EXAMPLES: &str = "\
Examples:
  gangway solve --states models/states/sea-state.csv --out forces.csv
  gangway solve --load static --states in.csv --out - | head
  gangway solve --params hexapod.toml --platform hold --states in.csv --out forces.csv";

const RUN_EXAMPLES: &str = "\
Examples:
  gangway run models/scenarios/transfer.toml --out run
  gangway run models/scenarios/sea-state.toml --out sea --summary-only   # three hours: the summary alone
  gangway run models/scenarios/paper-4.3-person-transfer.toml --out sweep  # a sweep: a folder per value";

const DUTY_EXAMPLES: &str = "\
Examples:
  gangway duty run/timeseries.csv --column F4:l4_d --column F1:l1_d --out duty
  gangway duty log.csv --column F_cyl --settings duty.toml --out duty";

const OPERABILITY_EXAMPLES: &str = "\
Examples:
  gangway operability models/studies/north-atlantic.toml --out study
  gangway operability models/studies/north-atlantic.toml --out screen --method spectral
  gangway operability models/studies/north-atlantic.toml --out study --threads 2 --resume";

const VESSEL_EXAMPLES: &str = "\
Examples:
  gangway vessel show models/vessels/barge-60m.toml
  gangway vessel import-wamit hull.4 --ulen 30 --name hull --port-starboard-symmetric --out hull.toml";

const COMPLETIONS_EXAMPLES: &str = "\
Examples:
  gangway completions bash > ~/.local/share/bash-completion/completions/gangway
  gangway completions zsh > ~/.zfunc/_gangway     # with fpath+=(~/.zfunc) before compinit
  gangway completions fish > ~/.config/fish/completions/gangway.fish";

const MAN_EXAMPLES: &str = "\
Examples:
  gangway man | man -l -
  gangway man solve > gangway-solve.1
  gangway man vessel import-wamit | man -l -";

/// What each DIR-writing command does with a DIR that exists: src/io/staging.rs's
/// `check_output_directory` and `Staging::move_into`, in words.
const EXISTING_DIRECTORY: &str = "\
An existing DIR:
  DIR must be new, empty, or an earlier output of this tool: every output directory holds a
  .gangway-output file listing the files and folders its run wrote, and DIR is replaced only
  while it holds that list, those files and nothing else. A directory that holds other files or
  a symbolic link, a directory that holds (or lies above) one of the command's inputs, a file,
  and a symbolic link are refused before the run starts, with the reason, and nothing is
  touched.
  DIR is replaced whole: the run is written into a hidden .DIR.partial-PID beside it, which takes
  DIR's name by rename only when everything succeeded; the earlier DIR, with everything in it, is
  moved aside just before and removed just after, so no file of it survives and DIR never mixes
  two runs (it is absent only between the two renames). Of two runs into one DIR at once, the
  last to finish is left, whole. A run that fails leaves the earlier DIR as it was.
  Interrupted (SIGINT, SIGTERM), the run removes what it wrote and exits with 130 or 143.";

/// The input columns `solve` requires. `gangway::io` keeps its own list private; the test
/// `the_required_columns_in_solves_help_are_the_parsers` checks this one against the parser
/// (each refused when left out, the three alone accepted).
const REQUIRED_COLUMNS: [&str; 3] = ["gamma", "alpha", "l5"];

/// The unit and meaning of an input column without its `_d`/`_dd` suffix; `None` for a column
/// this help does not know (the test `every_column_in_the_help_has_a_unit_and_a_meaning` fails
/// then).
fn input_meaning(base: &str) -> Option<(&'static str, &'static str)> {
    Some(match base {
        "t" => ("s", "time, copied to the output"),
        "m_pp" => ("kg", "the person's mass (0 when absent: no person)"),
        "surge" | "sway" | "heave" => ("m", "the ship: S's origin in W (x to the bow, y to port, z up)"),
        "roll" | "pitch" | "yaw" => ("rad", "the ship: S's attitude, R_S = Rz(yaw)·Ry(pitch)·Rx(roll)"),
        "h" => ("m", "the platform: T's origin above S (h0 when absent)"),
        "a" | "b" => ("rad", "the platform's tilt in S, R_ST = Rx(a)·Ry(b): given, it commands; without a it levels"),
        "gamma" => ("rad", "the gangway's slew about z_T"),
        "alpha" => ("rad", "the gangway's luff, positive raising the tip"),
        "l5" => ("m", "the telescope's length, pitch axis to tip"),
        "l_pp" => ("m", "the person's distance from the pitch axis along the gangway, in [0, l5]"),
        "tx" | "ty" => ("m", "6ups hexapod only, with a: T's origin in S along x_S, y_S"),
        "c" => ("rad", "6ups hexapod only, with a: T's turn, R_ST = Rz(c)·Rx(a)·Ry(b)"),
        _ => return None,
    })
}

/// The unit and meaning of an output column of `solve` (and of a run's time series).
fn output_meaning(name: &str) -> Option<(&'static str, &'static str)> {
    let of = |columns: fn(PlatformKind) -> &'static [&'static str]| [PlatformKind::ThreeUpuUp, PlatformKind::Hexapod].iter().any(|k| columns(*k).contains(&name));
    Some(match name {
        "t" => ("s", "the input's time"),
        "T1" => ("N·m", "slewing torque, about z_T"),
        "T2" => ("N·m", "luffing torque"),
        "F4" => ("N", "luffing cylinder's force, positive pushing"),
        "F5" => ("N", "telescoping force (the person's push F_pp not included)"),
        "F_pp" => ("N", "the person's push along the gangway, towards the tip"),
        "load_fx" | "load_fy" | "load_fz" => ("N", "the --load model's force on T, in T"),
        "load_mx" | "load_my" | "load_mz" => ("N·m", "the --load model's moment on T about its origin, in T"),
        _ if of(PlatformKind::leg_force_columns) => ("N", "leg forces, positive pushing the platforms apart"),
        _ if of(PlatformKind::leg_length_columns) => ("m", "leg lengths, joint to joint"),
        _ => return None,
    })
}

/// The widest a line of help is written (clap's width when the output is not a terminal).
const HELP_WIDTH: usize = 100;

/// Rows `names  unit  [rates]  meaning`, consecutive names of one meaning on one row; names
/// wider than a column get a line of their own, meanings wrap under themselves.
fn column_table(rows: &[(String, &str, bool, String)]) -> String {
    let mut grouped: Vec<(Vec<&str>, &str, bool, &str)> = Vec::new();
    for (name, unit, rates, meaning) in rows {
        match grouped.last_mut() {
            Some((names, u, r, m)) if *u == *unit && *r == *rates && *m == meaning.as_str() => names.push(name),
            _ => grouped.push((vec![name], unit, *rates, meaning)),
        }
    }
    const NAMES: usize = 24;
    let width = grouped.iter().map(|(names, ..)| names.join(" ").chars().count()).filter(|w| *w <= NAMES).max().unwrap_or(0);
    let rates_width = if grouped.iter().any(|(_, _, rates, _)| *rates) { "_d _dd".len() + 2 } else { 0 };
    let indent = 2 + width + 2 + 4 + 2 + rates_width;
    let mut text = String::new();
    for (names, unit, rates, meaning) in grouped {
        let names = names.join(" ");
        if names.chars().count() > width {
            text += &format!("  {names}\n");
            text += &format!("  {:width$}  ", "");
        } else {
            text += &format!("  {names:<width$}  ");
        }
        let rates = if rates { "_d _dd" } else { "" };
        text += &format!("{unit:<4}  {:<rates_width$}", rates);
        text += &wrapped(meaning, indent, HELP_WIDTH);
        text += "\n";
    }
    text
}

/// `text` broken at spaces into lines of at most `width` characters, every line after the
/// first indented by `indent` (the first is taken to start there).
fn wrapped(text: &str, indent: usize, width: usize) -> String {
    let mut out = String::new();
    let mut column = indent;
    for word in text.split(' ') {
        let length = word.chars().count();
        if column > indent && column + 1 + length > width {
            out += &format!("\n{:indent$}", "");
            column = indent;
        } else if column > indent {
            out.push(' ');
            column += 1;
        }
        out += word;
        column += length;
    }
    out
}

/// A command's short help (`-h`): its examples and where the rest is.
fn short_help(examples: &str, command: &str, rest: &str) -> String {
    format!("{examples}\n\n`gangway {command} --help` {rest}.")
}

fn solve_long_help() -> String {
    use gangway::io::{input_columns_of, output_columns};
    let names = input_columns_of(PlatformKind::Hexapod);
    let mut rows = Vec::new();
    for name in &names {
        let is_rate = |suffix: &str| name.strip_suffix(suffix).is_some_and(|base| names.iter().any(|n| n == base));
        if is_rate("_d") || is_rate("_dd") {
            continue;
        }
        let rates = names.contains(&format!("{name}_d")) && names.contains(&format!("{name}_dd"));
        let (unit, meaning) = input_meaning(name).unwrap_or(("?", "(not described)"));
        let meaning = if REQUIRED_COLUMNS.contains(&name.as_str()) { format!("{meaning} (required)") } else { meaning.to_owned() };
        rows.push((name.clone(), unit, rates, meaning));
    }
    let inputs = column_table(&rows);
    let (three, six) = (output_columns(PlatformKind::ThreeUpuUp), output_columns(PlatformKind::Hexapod));
    let mut outputs: Vec<(String, &str, bool, String)> = Vec::new();
    for name in three.iter().chain(six.iter().filter(|n| !three.contains(n))) {
        let (unit, meaning) = output_meaning(name).unwrap_or(("?", "(not described)"));
        outputs.push(((*name).to_owned(), unit, false, meaning.to_owned()));
    }
    let outputs = column_table(&outputs);
    format!(
        "{SOLVE_EXAMPLES}

Input columns (IN.csv): a header line, then one state per row, comma-separated, the columns in
any order; SI units and radians. Required: {required}. A column left out is 0 (h is h0); an
unknown or duplicate column, a malformed or non-finite value or a short row is refused. `_d _dd`:
the column also takes NAME_d (its unit per s) and NAME_dd (per s²); the ship's angle rates are the
angles' time derivatives.

{inputs}
The platform: without `a` it levels (z_T vertical; h may still be given); `a` without `b` means
b = 0; a rate of a or b without a is refused. tx ty c: the 6ups hexapod only, and only with a.
With --platform hold no platform column (h a b tx ty c or their rates) may be given.

Output columns (OUT.csv), in this order, one row per input row:
  3upu-up: {three}
  6ups:    {six}

{outputs}
A row that cannot be solved stops the run with its line, row and reason, and no output file is
left: a leg outside [leg_min, leg_max], l5 outside [l5_min, l5_max], l_pp outside [0, l5], a
negative m_pp, a singular J_q, a deck tilted 90° or more, the luffing cylinder's dead point.

On success one line on stderr: `wrote OUT.csv: N rows solved in T s (R rows/s)`; --quiet leaves
it out, and with --out - standard output holds the CSV alone.",
        required = REQUIRED_COLUMNS.join(" "),
        three = wrapped(&three.join(" "), 11, HELP_WIDTH),
        six = wrapped(&six.join(" "), 11, HELP_WIDTH),
    )
}

fn run_long_help() -> String {
    use gangway::io::{input_columns_of, output_columns};
    use gangway::scenario::{duty_actuators, header_of};
    // The time series' columns beyond solve's inputs and outputs, from the writer's own header.
    let extra = |kind: PlatformKind| {
        let known: Vec<String> = input_columns_of(kind).into_iter().chain(output_columns(kind).iter().map(|s| (*s).to_owned())).collect();
        header_of(kind).into_iter().filter(|c| !known.contains(c)).collect::<Vec<_>>().join(" ")
    };
    format!(
        "{RUN_EXAMPLES}

What DIR holds after a run:
  timeseries.csv       one row per sample of the scenario's own scheme: every input column of
                       `gangway solve`, then its output columns but t, then
                       3upu-up: {extra_three}
                       6ups:    {extra_six}
                       (tip errors in m, actuator speeds in m/s); wave_elevation (m) in a sea state
  summary.json         statistics of every force (min, max, mean, rms, peak and its time); each
                       scheme's tip error and compensation ratio; saturations; the duty (rainflow
                       cycles, damage-equivalent loads, power); the sea state, sensing and
                       parameters used
  leg_forces.svg, gangway_forces.svg, gangway_torques.svg, tip_error.svg
                       the forces, torques and every scheme's tip error against time
  duty_<actuator>.svg  {duties}
  replay.html          a 3D replay of the scenario's own scheme (deck, platform and legs coloured
                       by force, gangway, person, landing point, the sea): one self-contained file
                       to open in a browser from disk; replay.html#t=12.5 opens paused at 12.5 s
A scenario with a [sweep] writes one folder per value, named NAME=VALUE (m_pp=40), holding the
files above, and sweep_<force>.svg overlays at DIR's top. With --summary-only DIR holds
summary.json alone (in each case's folder for a sweep).

{EXISTING_DIRECTORY}

On success one line on stderr: `wrote DIR: …` with the files, the scheme, the samples, the time
taken, the peak leg force and the largest tip error; --quiet leaves it out.",
        extra_three = wrapped(&extra(PlatformKind::ThreeUpuUp), 32, HELP_WIDTH),
        extra_six = wrapped(&extra(PlatformKind::Hexapod), 32, HELP_WIDTH),
        duties = wrapped(
            &format!(
                "one range histogram per actuator: {} (6ups: {})",
                duty_actuators(PlatformKind::ThreeUpuUp).join(" "),
                duty_actuators(PlatformKind::Hexapod).join(" ")
            ),
            23,
            HELP_WIDTH
        ),
    )
}

fn duty_long_help() -> String {
    format!(
        "{DUTY_EXAMPLES}

SERIES.csv: a header and a time column `t` (s, strictly increasing, at least two samples); other
columns are read only when --column names them. A run's own timeseries.csv works: its speeds
are l1_d l2_d l3_d (legs), l4_d (F4), l5_d (F5), gamma_d (T1).

DUTY.toml (the keys of a scenario's [duty] table), for example:
  slopes = [3, 4, 5, 10]                 # Wöhler slopes m (the default)
  reference_cycles = 2e5                 # N_ref (default: one cycle per second of the series)
  sn_curves = {{ F4 = {{ k = 1e20, m = 3 }} }}
  [hydraulics]
  supply_pressure = 2.1e7
  cylinders = {{ F4 = {{ piston_area = 0.0123, rod_side_area = 0.0080 }} }}

DIR/duty.json holds, per column, the rainflow cycles (ASTM E1049-85), the largest range, the range
histogram, the damage-equivalent load per slope, Miner's damage where an S–N curve is given, and
with a speed the power (peak, mean positive and negative, RMS, energy) and hydraulic flow.

{EXISTING_DIRECTORY}

On success one line on stderr: `wrote DIR: …` with the files, the samples, the time taken and the
largest range; --quiet leaves it out."
    )
}

fn operability_long_help() -> String {
    format!(
        "{OPERABILITY_EXAMPLES}

DIR/operability.csv: one row per cell, heading_deg,hs,tp,probability,operable,binding, then
utilisation_<criterion> per criterion. DIR/summary.json: the workability per heading, the best
heading, what binds, the cells simulated, the inputs with their hashes, the method and seeds.
DIR/duty_cells.csv (time domain): each cell's damage-equivalent loads. DIR/operability_<heading>.svg:
a heat map of Hs against period per heading; DIR/workability.svg: workability against heading.

{EXISTING_DIRECTORY}

On success stderr has one line per heading, `heading H°: workability W %`, then one line
`wrote DIR: …` with the files, the cells, the method and the time taken (with --resume first a
line of the cells taken from DIR.cells); --quiet leaves them all out."
    )
}

/// Every error reaches the user as its message, prefixed `error: `.
type Failure = Box<dyn std::error::Error>;

fn parameters(file: &Option<PathBuf>) -> Result<Parameters, Failure> {
    match file {
        Some(path) => Ok(Parameters::load(path)?),
        None => Ok(Parameters::default()),
    }
}

/// Where a command's closing line goes: stderr, unless `--quiet`.
#[derive(Clone, Copy)]
struct Report {
    quiet: bool,
    /// When the command started.
    started: Instant,
}

impl Report {
    /// `line` on stderr, unless quiet.
    fn line(&self, line: &str) {
        if !self.quiet {
            eprintln!("{line}");
        }
    }

    /// The time since the command started, as `1.38 s`.
    fn elapsed(&self) -> String {
        seconds(self.started.elapsed().as_secs_f64())
    }
}

/// A duration (s) to three significant figures, as `0.00412 s` or `12.3 s`.
fn seconds(t: f64) -> String {
    format!("{} s", significant(t, 3))
}

/// `x` to `digits` significant figures, in plain digits where that is short.
fn significant(x: f64, digits: i32) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let magnitude = x.abs().log10().floor() as i32;
    if !(-4..15).contains(&magnitude) {
        return format!("{x:.*e}", (digits - 1).max(0) as usize);
    }
    let decimals = (digits - 1 - magnitude).max(0) as usize;
    let text = format!("{x:.decimals$}");
    // 60.00 reads as 60, 1.50 as 1.5.
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        text
    }
}

fn run(command: Command) -> Result<(), Failure> {
    let report = Report { quiet: command.quiet, started: Instant::now() };
    match command.action {
        Action::Params { params } => {
            let p = parameters(&params)?;
            let json = serde_json::to_string_pretty(&p)?;
            print_on_stdout(&format!("{json}\n"))
        }
        Action::Run { scenario, out, summary_only } => {
            gangway::io::check_output_directory(&out, std::slice::from_ref(&scenario))?;
            let scenario = Scenario::load(&scenario)?;
            // The vessel and its table too, before the run rather than after it.
            gangway::io::check_output_directory(&out, &scenario.inputs)?;
            run_scenario_with(&scenario, &out, RunOptions { summary_only })?;
            let took = report.elapsed();
            report.line(&run_line(&scenario, &out, summary_only, &took));
            Ok(())
        }
        Action::Vessel { action } => vessel_command(action, &report),
        Action::Operability { study, out, threads, resume, method } => {
            let options = gangway::operability::StudyOptions { threads, resume, method: method.map(Into::into) };
            let (loaded, run) = gangway::operability::run_study_file(&study, &out, options)?;
            if resume {
                let cells: usize = run.machines.iter().map(|(_, r)| r.cells.len()).sum();
                report.line(&format!("{} of {cells} cells taken from {}", run.reused, gangway::operability::cache_directory(&out).display()));
                if run.rejected > 0 {
                    report.line(&format!(
                        "{} cached cell{} not taken (not its cell's valid outcome: tampered with, swapped or truncated) and computed again",
                        run.rejected,
                        if run.rejected == 1 { " was" } else { "s were" }
                    ));
                }
            }
            for (machine, result) in &run.machines {
                let prefix = machine.as_ref().map_or(String::new(), |name| format!("{name}: "));
                for heading in &loaded.headings_deg {
                    report.line(&format!("{prefix}heading {heading}°: workability {:.1} %", 100.0 * result.workability(*heading)));
                }
            }
            let cells: usize = run.machines.iter().map(|(_, r)| r.cells.len()).sum();
            let machines = if run.machines.len() > 1 { format!(" for each of {} machines", run.machines.len()) } else { String::new() };
            report.line(&format!(
                "wrote {}: {}; {} cells{machines} at {} heading{} ({}) in {}",
                out.display(),
                files_written(&out),
                cells / run.machines.len().max(1),
                loaded.headings_deg.len(),
                if loaded.headings_deg.len() == 1 { "" } else { "s" },
                loaded.method.name(),
                report.elapsed()
            ));
            Ok(())
        }
        Action::Duty { series, column, settings, out } => duty_of_series(&series, &column, settings.as_deref(), &out, &report),
        Action::Solve { params, load, platform, states, out, threads } => {
            let machine = Machine::new(parameters(&params)?);
            let load: LoadModel = load.parse()?;
            let platform = if platform.is_some() { PlatformSource::Hold } else { PlatformSource::Columns };
            let rows = solve_file_with(&machine, load, platform, threads, &states, &out)?;
            let time = report.started.elapsed().as_secs_f64();
            let rate = if time > 0.0 { format!(" ({} rows/s)", significant(rows as f64 / time, 3)) } else { String::new() };
            let place = if out == Path::new("-") { "standard output".to_owned() } else { out.display().to_string() };
            report.line(&format!("wrote {place}: {rows} row{} solved in {}{rate}", if rows == 1 { "" } else { "s" }, seconds(time)));
            Ok(())
        }
        Action::Completions { shell } => {
            let mut script = Vec::new();
            clap_complete::generate(shell, &mut Command::command(), "gangway", &mut script);
            print_on_stdout(&String::from_utf8_lossy(&script))
        }
        Action::Man { command } => {
            let mut page = Command::command();
            page.build();
            for name in &command {
                let Some(sub) = page.find_subcommand(name).cloned() else {
                    let known: Vec<&str> = page.get_subcommands().map(|c| c.get_name()).collect();
                    return Err(format!("man: no command `{}` (commands: {})", command.join(" "), known.join(", ")).into());
                };
                page = sub;
            }
            let mut roff = Vec::new();
            // A command's page names the program's version as gangway's own does.
            clap_mangen::Man::new(page).source(format!("gangway {}", env!("CARGO_PKG_VERSION"))).render(&mut roff)?;
            print_on_stdout(&String::from_utf8_lossy(&roff))
        }
    }
}

/// `text` on standard output; a closed pipe (`gangway params | head`) is not an error of ours.
fn print_on_stdout(text: &str) -> Result<(), Failure> {
    let mut stdout = std::io::stdout().lock();
    match stdout.write_all(text.as_bytes()).and_then(|()| stdout.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(format!("writing to standard output: {e}").into()),
        _ => Ok(()),
    }
}

/// What a command left in `dir`: its files by name, SVGs counted (`timeseries.csv,
/// summary.json, 10 SVGs`), and the folders with their own files (a sweep's cases) counted.
fn files_written(dir: &Path) -> String {
    let mut names: Vec<String> = Vec::new();
    let (mut svgs, mut folders) = (0, 0);
    let mut entries: Vec<_> = std::fs::read_dir(dir).map(|d| d.flatten().collect()).unwrap_or_default();
    entries.sort_by_key(|e| e.file_name());
    for entry in entries {
        let name = entry.file_name().to_string_lossy().into_owned();
        if name == gangway::io::OUTPUT_MARKER {
            // The marker that makes the directory replaceable is no result.
            continue;
        }
        if entry.path().is_dir() {
            folders += 1;
        } else if name.ends_with(".svg") {
            svgs += 1;
        } else {
            names.push(name);
        }
    }
    // The data files first, in the order a reader looks for them.
    names.sort_by_key(|n| (!n.ends_with(".csv"), n.clone()));
    if folders > 0 {
        names.push(format!("{folders} case folder{}", if folders == 1 { "" } else { "s" }));
    }
    if svgs > 0 {
        names.push(format!("{svgs} SVG{}", if svgs == 1 { "" } else { "s" }));
    }
    match names.len() {
        0 => "nothing".to_owned(),
        1 => names.remove(0),
        n => format!("{} and {}", names[..n - 1].join(", "), names[n - 1]),
    }
}

/// `run`'s closing line, from the summaries it wrote: the files, the scheme, the samples, the
/// time it `took`, the peak leg force and the largest tip error (over the cases of a sweep). A figure the
/// summary does not give is left out: the run has succeeded whatever this line can say.
fn run_line(scenario: &Scenario, out: &Path, summary_only: bool, took: &str) -> String {
    let mut summaries: Vec<(String, serde_json::Value)> = Vec::new();
    let read = |path: &Path| std::fs::read_to_string(path).ok().and_then(|text| serde_json::from_str::<serde_json::Value>(&text).ok());
    if let Some(summary) = read(&out.join("summary.json")) {
        summaries.push((String::new(), summary));
    } else {
        let mut folders: Vec<PathBuf> = std::fs::read_dir(out).map(|d| d.flatten().map(|e| e.path()).filter(|p| p.is_dir()).collect()).unwrap_or_default();
        folders.sort();
        for folder in folders {
            if let Some(summary) = read(&folder.join("summary.json")) {
                summaries.push((folder.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default(), summary));
            }
        }
    }
    let written = match (&scenario.sweep, summary_only) {
        (None, true) => format!("wrote {}", out.join("summary.json").display()),
        (Some((parameter, _)), _) => format!("wrote {} (a sweep of {parameter}): {}", out.display(), files_written(out)),
        (None, false) => format!("wrote {}: {}", out.display(), files_written(out)),
    };
    let mut line = written;
    let scheme = summaries.first().and_then(|(_, s)| s["scheme"].as_str().map(str::to_owned));
    let samples: Vec<u64> = summaries.iter().filter_map(|(_, s)| s["samples"].as_u64()).collect();
    let mut facts = Vec::new();
    if let Some(scheme) = &scheme {
        facts.push(format!("scheme {scheme}"));
    }
    match samples.as_slice() {
        [] => {}
        [one] => facts.push(format!("{one} samples")),
        [first, rest @ ..] if rest.iter().all(|n| n == first) => facts.push(format!("{} × {first} samples", samples.len())),
        many => facts.push(format!("{} samples", many.iter().sum::<u64>())),
    }
    line += &format!("; {} in {took}", facts.join(", "));
    let case_of = |label: &str| if label.is_empty() { String::new() } else { format!(", {label}") };
    // The largest leg force in magnitude, with its sign, leg and time.
    let legs = scenario.parameters.platform_kind.leg_force_columns();
    let peak = summaries
        .iter()
        .flat_map(|(label, s)| legs.iter().filter_map(move |leg| Some((label, *leg, s["forces"][leg]["peak"].as_f64()?, s["forces"][leg]["time_of_peak"].as_f64()))))
        .max_by(|a, b| a.2.abs().total_cmp(&b.2.abs()));
    if let Some((label, leg, force, time)) = peak {
        let at = time.map(|t| format!(" at t = {} s", significant(t, 4))).unwrap_or_default();
        line += &format!("; peak leg force {} N ({leg}{at}{})", significant(force, 4), case_of(label));
    }
    let tip = summaries
        .iter()
        .filter_map(|(label, s)| Some((label, s["compensation"][s["scheme"].as_str()?]["tip_error"]["norm"]["max"].as_f64()?)))
        .max_by(|a, b| a.1.total_cmp(&b.1));
    if let Some((label, error)) = tip {
        let case = if summaries.len() > 1 { format!(" ({})", label) } else { String::new() };
        line += &format!(", largest tip error {} m{case}", significant(error, 3));
    }
    line
}

/// `gangway duty`: the series' columns read and checked, their duty written into `out` whole.
fn duty_of_series(series: &Path, columns: &[String], settings: Option<&Path>, out: &Path, report: &Report) -> Result<(), Failure> {
    let inputs: Vec<PathBuf> = std::iter::once(series).chain(settings).map(Path::to_path_buf).collect();
    gangway::io::check_output_directory(out, &inputs)?;
    let (result, samples) = duty::duty_of_series_file(series, columns, settings)?;
    gangway::io::write_whole(out, &inputs, |staging| duty::write_duty(staging, &result).map_err(Failure::from))?;
    let largest = result.actuators.iter().max_by(|a, b| a.largest_range.total_cmp(&b.largest_range));
    let largest = largest.map(|a| format!("; largest range {} {} ({})", significant(a.largest_range, 4), a.unit, a.name)).unwrap_or_default();
    report.line(&format!(
        "wrote {}: {}; {} column{} over {} samples ({} s) in {}{largest}",
        out.display(),
        files_written(out),
        result.actuators.len(),
        if result.actuators.len() == 1 { "" } else { "s" },
        samples,
        significant(result.duration, 4),
        report.elapsed()
    ));
    Ok(())
}

/// `gangway vessel show` and `gangway vessel import-wamit`.
fn vessel_command(action: VesselAction, report: &Report) -> Result<(), Failure> {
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
            // The vessel's own texts may hold any character: none may drive the terminal.
            print_on_stdout(&printable(&out))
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
            let text = gangway::machine::read_text_file(&file, gangway::vessel::MAX_VESSEL_BYTES).map_err(|e| format!("{}: {e}", file.display()))?;
            let settings = WamitImport { name, ulen, port_starboard_symmetric, reference_point: [point[0], point[1], point[2]], water_depth };
            let (vessel, left_out) = import_wamit(&file.display().to_string(), &text, &settings)?;
            gangway::vessel::check_vessel_output(&out, std::slice::from_ref(&file))?;
            vessel.write(&out)?;
            report.line(&format!(
                "wrote {} and {} ({} frequencies, {} headings; {left_out} lines at zero or infinite frequency left out) in {}",
                out.display(),
                out.with_extension("csv").display(),
                vessel.table.frequencies().len(),
                vessel.table.headings().len(),
                report.elapsed()
            ));
            Ok(())
        }
    }
}

/// `text` with its control characters escaped (`\u{1b}`), line breaks and tabs kept: a
/// message that quotes a binary input must not drive the terminal.
fn printable(text: &str) -> String {
    text.chars().map(|c| if c.is_control() && c != '\n' && c != '\t' { c.escape_default().to_string() } else { c.to_string() }).collect()
}

/// The command line parsed; help and the version printed (exit 0, or 1 when standard output
/// cannot take them), a usage error reported (exit 2).
fn parsed() -> Result<Command, ExitCode> {
    use clap::error::ErrorKind;
    let error = match Command::try_parse() {
        Ok(command) => return Ok(command),
        Err(error) => error,
    };
    let printed = match error.kind() {
        // Help and the version go to standard output, which must take them whole.
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
            print_on_stdout(&error.render().to_string()).map_err(|e| e.to_string())
        }
        _ => error.print().map_err(|e| e.to_string()),
    };
    match printed {
        Ok(()) => Err(ExitCode::from(error.exit_code().clamp(0, 255) as u8)),
        Err(message) => {
            eprintln!("error: {}", printable(&message));
            Err(ExitCode::FAILURE)
        }
    }
}

fn main() -> ExitCode {
    gangway::io::remove_partials_on_interrupt();
    let command = match parsed() {
        Ok(command) => command,
        Err(code) => return code,
    };
    match run(command) {
        Ok(()) => ExitCode::SUCCESS,
        // A reader that closed standard output (`gangway solve --out - | head`) has what it
        // wanted: no message, and success.
        Err(failure) if matches!(failure.downcast_ref::<gangway::io::TableError>(), Some(gangway::io::TableError::ClosedOutput)) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {}", printable(&message.to_string()));
            ExitCode::FAILURE
        }
    }
}
