//! `gangway run`: a scenario's time series, its summary, and the compensation of every scheme,
//! written into an output directory only when the whole run succeeds.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use thiserror::Error;

use super::plot::{write_run_plots, write_sweep_plots, PlotError, Series};
use super::progress::Progress;
use super::replay::{replay_html, ReplayRecorder};
use super::schema::{duty_actuators, Scenario, SweepValueError};
use super::simulation::{run_kinematics, run_with_forces, RunError, Sample, Scheme};
use super::summary::{forces_of, summary_json, SchemeRecord, Statistics};
use crate::duty::{duty, force_unit, write_histograms, ActuatorSeries, Duty, DutyError};
use crate::io::{input_columns_of, output_columns, NumberRows, StagingError, write_whole};
use crate::machine::{readable_number, Forces, Machine, PlatformCommand, PlatformKind};
use crate::math::Trajectory;

/// A run that could not be completed or written; nothing is left in the output directory.
#[derive(Debug, Error)]
pub enum ReportError {
    /// A file or folder of the run could not be written: the path and the system's message.
    #[error("writing {}: {source}", path.display())]
    Output { path: PathBuf, source: std::io::Error },
    /// The scenario's own scheme stopped.
    #[error(transparent)]
    Run(#[from] RunError),
    /// A comparison scheme stopped.
    #[error("comparison schemes: {0}")]
    Comparison(RunError),
    #[error("a comparison run panicked")]
    ComparisonPanicked,
    #[error(transparent)]
    Summary(#[from] serde_json::Error),
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// The duty histograms could not be drawn.
    #[error(transparent)]
    Duty(#[from] DutyError),
    /// The temporary directory or the output directory could not be written.
    #[error(transparent)]
    Staging(#[from] StagingError),
    #[error(transparent)]
    SweepValue(#[from] SweepValueError),
    /// The replay's page could not be formed: the vendored three.js has no export list to bind,
    /// or the page's script cannot stand inline (unit tests of `replay.rs` catch both).
    #[error("replay.html: the embedded three.js or the page's script cannot be inlined")]
    Replay,
    /// One case of a sweep failed.
    #[error("sweep {label}: {source}")]
    SweepCase { label: String, source: Box<ReportError> },
}

fn output(path: &Path) -> impl FnOnce(std::io::Error) -> ReportError + '_ {
    move |source| ReportError::Output { path: path.to_path_buf(), source }
}

/// Every value of a sample in the order of the time series' columns ([`header_of`] its
/// platform kind's); `elevation` is the wave elevation of a sea-state run (m).
fn fill_row(sample: &Sample, f: &Forces, elevation: Option<f64>, values: &mut Vec<f64>) {
    values.clear();
    let s = &sample.state;
    let at_rest = |k: usize| Trajectory::at_rest(f.platform_pose[k]);
    let zero = Trajectory::at_rest(0.0);
    let [tx, ty, h, a, b, c] = match s.platform {
        PlatformCommand::Commanded { h, a, b } => [zero, zero, h, a, b, zero],
        PlatformCommand::Level { h } => [zero, zero, h, Trajectory::at_rest(f.platform_angles[0]), Trajectory::at_rest(f.platform_angles[1]), zero],
        PlatformCommand::CommandedPose { tx, ty, h, a, b, c } => [tx, ty, h, a, b, c],
        PlatformCommand::Hold => std::array::from_fn(at_rest),
    };
    let g = &s.gangway;
    values.extend([s.t, g.m_pp]);
    for k in 0..6 {
        values.extend([s.deck.pose[k], s.deck.rate[k], s.deck.acceleration[k]]);
    }
    for coordinate in [h, a, b, g.gamma, g.alpha, g.l5, g.l_pp] {
        values.extend(coordinate.to_array());
    }
    let hexapod = f.kind() == PlatformKind::Hexapod;
    if hexapod {
        for coordinate in [tx, ty, c] {
            values.extend(coordinate.to_array());
        }
    }
    values.extend([f.T1, f.T2, f.F4, f.F5, f.F_pp]);
    values.extend(f.legs.iter().chain(f.leg_lengths.iter()));
    values.extend([f.load.force.x, f.load.force.y, f.load.force.z, f.load.moment.x, f.load.moment.y, f.load.moment.z]);
    values.extend([sample.tip_error.x, sample.tip_error.y, sample.tip_error.z]);
    values.extend(f.leg_rates.iter());
    values.push(f.cylinder_rate);
    values.extend(elevation);
}

/// The 3UPU/UP's time-series header ([`header_of`]).
pub fn header() -> Vec<String> {
    header_of(PlatformKind::ThreeUpuUp)
}

/// The time series' header of `scenario` run on the platform `kind`: [`header_of`], and for a
/// sea-state run the wave elevation at O.
fn header_for(scenario: &Scenario, kind: PlatformKind) -> Vec<String> {
    let mut names = header_of(kind);
    if scenario.ship.sea().is_some() {
        names.push("wave_elevation".to_owned());
    }
    names
}

/// The time series' header on the platform `kind`: the input columns of `gangway solve`, its
/// output columns, the tip error, and the legs' and the luffing cylinder's extension rates (m/s,
/// the speeds of the legs' actuators and of F4), in the order the rows are written.
pub fn header_of(kind: PlatformKind) -> Vec<String> {
    let mut names = input_columns_of(kind);
    names.extend(output_columns(kind).iter().skip(1).map(|s| (*s).to_owned()));
    names.extend(["tip_error_x", "tip_error_y", "tip_error_z"].map(str::to_owned));
    names.extend(kind.leg_rate_columns().iter().map(|s| (*s).to_owned()));
    names.push("l4_d".to_owned());
    names
}

/// `timeseries.csv` being written: one row per sample of the scenario's own scheme. A failed
/// write is kept and reported when the file is finished, after the run's own errors.
struct TimeSeriesFile {
    path: PathBuf,
    out: BufWriter<File>,
    rows: NumberRows,
    failed: Option<std::io::Error>,
}

impl TimeSeriesFile {
    /// Creates the file and writes its header.
    fn create(path: PathBuf, header: &[String]) -> Result<TimeSeriesFile, ReportError> {
        let file = File::create(&path).map_err(output(&path))?;
        let mut out = BufWriter::with_capacity(1 << 16, file);
        writeln!(out, "{}", header.join(",")).map_err(output(&path))?;
        Ok(TimeSeriesFile { rows: NumberRows::new(header.len()), path, out, failed: None })
    }

    fn write(&mut self, values: &[f64]) {
        if let Err(e) = self.rows.write(&mut self.out, values) {
            self.failed.get_or_insert(e);
        }
    }

    /// The first failed write, or the flush's error.
    fn finish(mut self) -> Result<(), ReportError> {
        if let Some(e) = self.failed.take() {
            return Err(output(&self.path)(e));
        }
        self.out.flush().map_err(output(&self.path))
    }
}

/// What the scenario's own scheme records: the statistics and the series of every force the
/// summary names ([`forces_of`] its platform kind), the times, and its tip errors and saturations.
struct MainRecord {
    /// The forces' names, in the order of `force_series`.
    forces: Vec<&'static str>,
    /// Each duty actuator's speed (m/s or rad/s), in the order of [`duty_actuators`].
    speeds: Vec<Vec<f64>>,
    /// Each force's column in the time series, in the order of `forces`.
    columns: Vec<usize>,
    /// Each force's values, in the order of `forces` (their statistics formed at the end).
    force_series: Vec<Vec<f64>>,
    time: Vec<f64>,
    scheme: SchemeRecord,
    /// The deck's six pose coordinates (m, rad).
    deck: [Statistics; 6],
}

impl MainRecord {
    fn new(kind: PlatformKind, header: &[String], samples: usize) -> MainRecord {
        let index: BTreeMap<&str, usize> = header.iter().enumerate().map(|(k, n)| (n.as_str(), k)).collect();
        let forces = forces_of(kind).to_vec();
        let columns: Vec<usize> = forces.iter().map(|name| index[name]).collect();
        MainRecord {
            speeds: vec![Vec::with_capacity(samples); duty_actuators(kind).len()],
            force_series: vec![Vec::with_capacity(samples); columns.len()],
            columns,
            forces,
            time: Vec::with_capacity(samples),
            scheme: SchemeRecord::with_capacity(samples),
            deck: Default::default(),
        }
    }

    /// Records one sample whose time-series row is `values` and whose forces are `forces`.
    fn add(&mut self, sample: &Sample, forces: &Forces, values: &[f64], time_step: f64) {
        self.time.push(sample.state.t);
        // The speeds of the legs, F4, F5, T1: the legs', the luffing cylinder's, the telescope's
        // extension rates and the slewing rate.
        let g = &sample.state.gangway;
        let speeds = forces.leg_rates.iter().copied().chain([forces.cylinder_rate, g.l5.rate, g.gamma.rate]);
        for (line, speed) in self.speeds.iter_mut().zip(speeds) {
            line.push(speed);
        }
        for (column, line) in self.columns.iter().zip(self.force_series.iter_mut()) {
            line.push(values[*column]);
        }
        self.scheme.add(sample, time_step);
        for (statistics, value) in self.deck.iter_mut().zip(sample.state.deck.pose) {
            statistics.add(sample.state.t, value);
        }
    }
}

/// The scenario's own scheme with its forces, each sample written to `table` and recorded.
/// With `replay`, its frames are taken from the samples as well.
fn run_main(
    scenario: &Scenario,
    machine: &Machine,
    main: Scheme,
    mut table: Option<&mut TimeSeriesFile>,
    mut replay: Option<&mut ReplayRecorder>,
    header: &[String],
    progress: &Progress,
) -> Result<MainRecord, RunError> {
    let samples = scenario.steps as usize + 1;
    let mut record = MainRecord::new(machine.kind(), header, samples);
    let mut values = Vec::with_capacity(64);
    let sea = scenario.ship.sea();
    run_with_forces(scenario, machine, &[main], |_, sample| {
        let Some(f) = &sample.forces else { return };
        let elevation = sea.map(|sea| sea.elevation((sample.state.t / scenario.time_step).round() as u64));
        fill_row(sample, f, elevation, &mut values);
        if let Some(table) = table.as_deref_mut() {
            table.write(&values);
        }
        record.add(sample, f, &values, scenario.time_step);
        if let Some(replay) = replay.as_deref_mut() {
            replay.add(machine, sample, f, elevation);
        }
        progress.tick();
    })?;
    Ok(record)
}

/// Every scheme but `main`, kinematics only: their tip errors and saturations.
fn run_comparisons(scenario: &Scenario, machine: &Machine, main: Scheme, progress: &Progress) -> Result<Vec<(Scheme, SchemeRecord)>, RunError> {
    let schemes: Vec<Scheme> = Scheme::ALL.into_iter().filter(|s| *s != main).collect();
    let samples = scenario.steps as usize + 1;
    let mut records: Vec<(Scheme, SchemeRecord)> = schemes.iter().map(|s| (*s, SchemeRecord::with_capacity(samples))).collect();
    run_kinematics(scenario, machine, &schemes, |index, sample| {
        records[index].1.add(sample, scenario.time_step);
        progress.tick();
    })?;
    Ok(records)
}

/// What a run writes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RunOptions {
    /// Only `summary.json`, of the scenario's own scheme alone: no time series, no comparison
    /// schemes (so no compensation ratios), no plots or histograms.
    pub summary_only: bool,
}

/// What a plot's title says of its run: the scenario's description (its first 70 characters)
/// and the scheme whose forces it draws.
fn plot_context(scenario: &Scenario, scheme: Option<Scheme>) -> String {
    let mut description: String = scenario.description.chars().take(70).collect();
    if scenario.description.chars().count() > 70 {
        description.push('…');
    }
    let scheme = scheme.map_or(String::new(), |s| format!("{} scheme", s.name()));
    [description, scheme].into_iter().filter(|s| !s.is_empty()).collect::<Vec<_>>().join(", ")
}

/// Runs the scenario with `machine` and writes `timeseries.csv`, `summary.json`, the plots and
/// `replay.html` into `directory` (only `summary.json` with `options.summary_only`); returns the series for
/// overlays. The comparison schemes need only the tip: they run on a second thread beside the
/// scenario's own scheme.
fn write_run(scenario: &Scenario, machine: &Machine, directory: &Path, progress: &Progress, options: RunOptions) -> Result<Series, ReportError> {
    let main = Scheme::of(scenario);
    let header = header_for(scenario, machine.kind());
    let mut table = if options.summary_only { None } else { Some(TimeSeriesFile::create(directory.join("timeseries.csv"), &header)?) };
    let mut replay = (!options.summary_only).then(|| ReplayRecorder::new(scenario));
    let (main_record, comparisons) = std::thread::scope(|scope| {
        let comparisons = (!options.summary_only).then(|| scope.spawn(|| run_comparisons(scenario, machine, main, progress)));
        let main_record = run_main(scenario, machine, main, table.as_mut(), replay.as_mut(), &header, progress);
        (main_record, comparisons.map(|c| c.join()))
    });
    let main_record = main_record?;
    if let Some(table) = table {
        table.finish()?;
    }
    let comparisons = match comparisons {
        Some(joined) => joined.map_err(|_| ReportError::ComparisonPanicked)?.map_err(ReportError::Comparison)?,
        None => Vec::new(),
    };

    let MainRecord { forces, force_series, speeds, time, scheme, deck, .. } = main_record;
    let mut schemes: BTreeMap<Scheme, SchemeRecord> = comparisons.into_iter().collect();
    schemes.insert(main, scheme);
    let statistics: BTreeMap<&'static str, Statistics> = forces.iter().zip(&force_series).map(|(name, line)| (*name, Statistics::of_series(&time, line))).collect();
    let series: BTreeMap<&'static str, Vec<f64>> = forces.into_iter().zip(force_series).collect();
    let duty = actuator_duty(scenario, machine.kind(), &time, &series, &speeds)?;
    if let Some(quantity) = duty.first_non_finite() {
        return Err(DutyError::NonFinite(format!("{quantity}` of scheme `{}", main.name())).into());
    }
    let summary = summary_json(scenario, machine.parameters(), main, &statistics, &schemes, &duty, &deck);
    let summary_path = directory.join("summary.json");
    std::fs::write(&summary_path, serde_json::to_string_pretty(&summary)? + "\n").map_err(output(&summary_path))?;
    let series = Series { time, forces: series, tip_errors: schemes.into_iter().map(|(scheme, record)| (scheme, record.tip_norms)).collect() };
    if !options.summary_only {
        write_histograms(directory, &duty)?;
        write_run_plots(directory, machine.kind(), &plot_context(scenario, Some(main)), &series)?;
    }
    if let Some(replay) = replay {
        let path = directory.join("replay.html");
        let page = replay_html(scenario, machine, &replay).ok_or(ReportError::Replay)?;
        std::fs::write(&path, page).map_err(output(&path))?;
    }
    Ok(series)
}

/// The duty of the scenario's own scheme: every actuator of [`duty_actuators`] with its speed.
fn actuator_duty(
    scenario: &Scenario,
    kind: PlatformKind,
    time: &[f64],
    forces: &BTreeMap<&'static str, Vec<f64>>,
    speeds: &[Vec<f64>],
) -> Result<Duty, DutyError> {
    let speed_names = kind.leg_rate_columns().iter().copied().chain(["l4_d", "l5_d", "gamma_d"]);
    let actuators: Vec<ActuatorSeries> = duty_actuators(kind)
        .iter()
        .zip(speed_names)
        .zip(speeds)
        .map(|((name, speed_name), speed)| ActuatorSeries { name, unit: force_unit(name), force: &forces[name], speed: Some((speed_name, speed)) })
        .collect();
    duty(time, &actuators, &scenario.duty)
}

/// One case of a run: the sweep's label (`name=value`) and the scenario with that value, or
/// the scenario itself without a sweep.
type Case = (Option<String>, Scenario);

/// The cases of `scenario`: one per value of its sweep, or itself.
fn cases(scenario: &Scenario) -> Result<Vec<Case>, SweepValueError> {
    match &scenario.sweep {
        None => Ok(vec![(None, scenario.clone())]),
        Some((parameter, values)) => values
            .iter()
            .map(|value| scenario.with_value(parameter, *value).map(|case| (Some(format!("{parameter}={}", readable_number(*value))), case)))
            .collect(),
    }
}

/// How the cases of a sweep are run.
#[derive(Clone, Copy)]
enum CaseOrder {
    /// On every core at once.
    Parallel,
    /// One after the other.
    Sequential,
}

/// Runs one case into its folder of `staging` (the staging directory itself without a sweep).
fn run_case((label, case): &Case, staging: &Path, progress: &Progress, options: RunOptions) -> Result<(String, Series), ReportError> {
    let directory = match label {
        Some(label) => staging.join(label),
        None => staging.to_path_buf(),
    };
    if label.is_some() {
        // Not create_dir_all: an interrupt may have removed the staging directory, which must
        // not come back.
        std::fs::create_dir(&directory).map_err(output(&directory))?;
    }
    let series = write_run(case, &Machine::new(case.parameters), &directory, progress, options).map_err(|e| match label {
        Some(label) => ReportError::SweepCase { label: label.clone(), source: Box::new(e) },
        None => e,
    })?;
    Ok((label.clone().unwrap_or_default(), series))
}

/// Runs every case in `order` into `staging`, then the sweep's overlay plots.
fn run_cases(scenario: &Scenario, cases: &[Case], order: CaseOrder, staging: &Path, options: RunOptions) -> Result<(), ReportError> {
    use rayon::prelude::*;
    let schemes = if options.summary_only { 1 } else { 5 };
    let samples_per_case = schemes * (scenario.steps + 1);
    let progress = Progress::new(samples_per_case * cases.len() as u64);
    let one = |case: &Case| run_case(case, staging, &progress, options);
    let results: Vec<Result<(String, Series), ReportError>> = match order {
        CaseOrder::Parallel => cases.par_iter().map(one).collect(),
        CaseOrder::Sequential => cases.iter().map(one).collect(),
    };
    progress.finish();
    let runs = results.into_iter().collect::<Result<Vec<_>, ReportError>>()?;
    if scenario.sweep.is_some() && !options.summary_only {
        write_sweep_plots(staging, scenario.parameters.platform_kind, &plot_context(scenario, None), &runs)?;
    }
    Ok(())
}

fn run_scenario_in(scenario: &Scenario, out: &Path, order: CaseOrder, options: RunOptions) -> Result<(), ReportError> {
    let cases = cases(scenario)?;
    write_whole(out, &scenario.inputs, |staging| run_cases(scenario, &cases, order, staging, options))
}

/// Runs `scenario` (and each value of its sweep) into `out`: everything is written into a
/// temporary directory beside `out` and moved into `out` only when every run succeeded. Sweep
/// cases run in parallel; each case's files are those [`run_scenario_in_sequence`] writes.
pub fn run_scenario(scenario: &Scenario, out: &Path) -> Result<(), ReportError> {
    run_scenario_in(scenario, out, CaseOrder::Parallel, RunOptions::default())
}

/// [`run_scenario`] writing what `options` asks for.
pub fn run_scenario_with(scenario: &Scenario, out: &Path, options: RunOptions) -> Result<(), ReportError> {
    run_scenario_in(scenario, out, CaseOrder::Parallel, options)
}

/// [`run_scenario`] with the sweep's cases run one after the other.
pub fn run_scenario_in_sequence(scenario: &Scenario, out: &Path) -> Result<(), ReportError> {
    run_scenario_in(scenario, out, CaseOrder::Sequential, RunOptions::default())
}
