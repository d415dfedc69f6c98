//! Study files (docs/operability.md): a vessel, the gangway's base position on it, the machine,
//! a landing point fixed in the world, the compensation, the limits, a scatter table and the
//! headings, checked with errors that name the file, the key and its line.

use std::collections::BTreeMap;
use std::ops::Range;
use std::path::{Path, PathBuf};

use nalgebra::Vector3;
use serde::Deserialize;
use thiserror::Error;
use toml::Spanned;

use super::criteria::Criterion;
use super::scatter::{Scatter, ScatterPeriods};
use crate::machine::{read_text_file, LoadModel, Parameters, PlatformKind};
use crate::duty::{DutySettings, DutySpec};
use crate::scenario::{duty_actuators, LandingFrame, Scenario, ShipMotion, GangwayMode, Person, PlatformMode, Sensing, SensingSpec, MAX_FREQUENCIES, MAX_STEPS};
use crate::sea::{Amplitudes, SpectrumKind, Spreading};
use crate::vessel::Vessel;

/// A study file that cannot be used.
#[derive(Debug, Error, PartialEq)]
#[error("{file}:{line}: {message}")]
pub struct StudyError {
    pub file: String,
    pub line: usize,
    pub message: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PersonSpec {
    mass: f64,
    start_time: f64,
    start: f64,
    end: f64,
    speed: f64,
}

/// One machine of a study that compares several (`[[machines]]`).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MachineSpec {
    name: Spanned<String>,
    parameters: Spanned<String>,
    #[serde(default)]
    platform: Option<Spanned<PlatformMode>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StudySpec {
    description: String,
    vessel: Spanned<String>,
    p_base: Spanned<[f64; 3]>,
    #[serde(default)]
    parameters: Option<Spanned<toml::Table>>,
    #[serde(default)]
    load: Option<Spanned<String>>,
    platform: Spanned<PlatformMode>,
    gangway: GangwayMode,
    landing: Spanned<[f64; 3]>,
    #[serde(default)]
    person: Option<Spanned<PersonSpec>>,
    limits: Spanned<BTreeMap<String, Spanned<f64>>>,
    scatter: Spanned<String>,
    scatter_periods: Spanned<String>,
    headings_deg: Spanned<Vec<f64>>,
    spectrum: Spanned<String>,
    #[serde(default)]
    gamma: Option<Spanned<f64>>,
    #[serde(default)]
    spreading: Option<Spanned<f64>>,
    #[serde(default)]
    directions: Option<Spanned<i64>>,
    duration: Spanned<f64>,
    time_step: Spanned<f64>,
    seeds: Spanned<Vec<i64>>,
    #[serde(default)]
    frequencies: Option<Spanned<i64>>,
    #[serde(default)]
    max_tail_energy: Option<Spanned<f64>>,
    #[serde(default)]
    duty: Option<DutySpec>,
    #[serde(default)]
    hours_per_year: Option<Spanned<f64>>,
    #[serde(default)]
    method: Option<Spanned<String>>,
    #[serde(default)]
    sensing: Option<SensingSpec>,
    #[serde(default)]
    machines: Option<Spanned<Vec<MachineSpec>>>,
}

/// One of the machines a study compares: its name (a folder of the outputs) and its parameters.
#[derive(Clone, Debug, PartialEq)]
pub struct StudyMachine {
    pub name: String,
    /// The parameter file it was read from.
    pub file: PathBuf,
    pub parameters: Parameters,
    /// How its platform compensates (the study's `platform` unless the machine names its own:
    /// a hexapod may hold where a 3UPU/UP levels).
    pub platform: PlatformMode,
    /// The study's `[duty]` for this machine's platform kind.
    pub duty: DutySettings,
}

/// How a study evaluates its cells.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Each cell simulated over its realisations (the default).
    TimeDomain,
    /// Each cell screened from the machine linearised about its mean working state, the RAOs
    /// and the spectrum (docs/operability.md, "Spectral screening").
    Spectral,
}

impl Method {
    /// Its name in study files, on the command line and in `summary.json`.
    pub fn name(self) -> &'static str {
        match self {
            Method::TimeDomain => "time-domain",
            Method::Spectral => "spectral",
        }
    }
}

impl std::str::FromStr for Method {
    type Err = String;

    fn from_str(name: &str) -> Result<Method, String> {
        match name {
            "time-domain" => Ok(Method::TimeDomain),
            "spectral" => Ok(Method::Spectral),
            other => Err(format!("method `{other}`: use \"time-domain\" or \"spectral\"")),
        }
    }
}

/// A checked study.
#[derive(Clone, Debug)]
pub struct Study {
    pub description: String,
    pub vessel: Vessel,
    pub vessel_file: PathBuf,
    /// The gangway's base position on the vessel (m, in V).
    pub p_base: Vector3<f64>,
    pub parameters: Parameters,
    pub load: LoadModel,
    pub platform: PlatformMode,
    pub gangway: GangwayMode,
    /// The landing point (m, in W; W's origin is the deck's mean position).
    pub landing: [f64; 3],
    pub person: Person,
    /// The criteria checked and their limits, in [`Criterion::ALL`]'s order.
    pub limits: Vec<(Criterion, f64)>,
    pub scatter: Scatter,
    pub scatter_file: PathBuf,
    /// Mean wave directions (degrees, towards).
    pub headings_deg: Vec<f64>,
    pub spectrum: SpectrumKind,
    pub gamma: Option<f64>,
    pub spreading: Spreading,
    /// Each realisation's duration (s), time step (s) and steps.
    pub duration: f64,
    pub time_step: f64,
    pub steps: u64,
    pub seeds: Vec<u64>,
    pub frequencies: usize,
    pub amplitudes: Amplitudes,
    pub max_tail_energy: f64,
    /// What each cell's actuator duty uses (`[duty]`, as in scenarios).
    pub duty: DutySettings,
    /// The hours a year the table's occurrences share (8766: 365.25 days).
    pub hours_per_year: f64,
    /// How the cells are evaluated (`method`; the command line's `--method` overrides it).
    pub method: Method,
    /// The machines compared side by side (`[[machines]]`), each over the same cells; empty
    /// for a study of one machine (`parameters`). With several, `parameters` is the first's.
    pub machines: Vec<StudyMachine>,
    /// The motion reference unit every cell's compensation acts through (`[sensing]`, as in
    /// scenarios).
    pub sensing: Sensing,
}

struct Text<'a> {
    file: &'a str,
    text: &'a str,
}

impl Text<'_> {
    fn error(&self, span: Range<usize>, message: String) -> StudyError {
        let line = self.text[..span.start.min(self.text.len())].matches('\n').count() + 1;
        StudyError { file: self.file.to_owned(), line, message }
    }

    fn positive(&self, value: &Spanned<f64>, key: &str) -> Result<f64, StudyError> {
        let v = *value.get_ref();
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.error(value.span(), format!("`{key}` must be positive and finite, found {}", crate::machine::readable_number(v))))
        }
    }
}

impl Study {
    /// The scenario a cell of this study runs, given its ship motion `ship`: the same machine,
    /// scheme, landing point, person and sensing.
    pub fn scenario(&self, ship: ShipMotion) -> Scenario {
        Scenario {
            description: String::new(),
            duration: self.duration,
            time_step: self.time_step,
            steps: self.steps,
            load: self.load,
            platform: self.platform,
            gangway: self.gangway,
            ship,
            landing_frame: LandingFrame::World,
            landing_position: self.landing,
            landing_motion: Default::default(),
            person: self.person,
            parameters: self.parameters,
            sweep: None,
            duty: Default::default(),
            sensing: self.sensing,
            inputs: Vec::new(),
        }
    }

    /// The study of `machine` alone: this one with its parameters and no other machine.
    pub fn for_machine(&self, machine: &StudyMachine) -> Study {
        Study { parameters: machine.parameters, platform: machine.platform, duty: machine.duty.clone(), machines: Vec::new(), ..self.clone() }
    }

    /// The studies of each machine: for a study of one machine itself (unnamed), otherwise each
    /// of `[[machines]]` by [`Study::for_machine`], with its name.
    pub fn variants(&self) -> Vec<(Option<String>, Study)> {
        match self.machines.is_empty() {
            true => vec![(None, self.clone())],
            false => self.machines.iter().map(|m| (Some(m.name.clone()), self.for_machine(m))).collect(),
        }
    }

    /// Every file the study at `study_file` was read from: the study itself, the vessel and its
    /// RAO table, the scatter table and each machine's parameter file; each once.
    pub fn input_files(&self, study_file: &Path) -> Vec<PathBuf> {
        let mut files = vec![study_file.to_path_buf(), self.vessel_file.clone()];
        files.extend(crate::vessel::rao_table_file(&self.vessel_file));
        files.push(self.scatter_file.clone());
        files.extend(self.machines.iter().map(|m| m.file.clone()));
        let mut seen = std::collections::BTreeSet::new();
        files.retain(|f| seen.insert(f.clone()));
        files
    }

    /// Reads and checks the study at `path`, with its vessel and scatter table (relative to it).
    pub fn load(path: &Path) -> Result<Study, StudyError> {
        let file = path.display().to_string();
        let source = read_text_file(path, 1 << 20).map_err(|message| StudyError { file: file.clone(), line: 0, message })?;
        let text = Text { file: &file, text: &source };
        let spec: StudySpec = toml::from_str(&source).map_err(|e| text.error(e.span().unwrap_or(0..0), e.message().to_owned()))?;
        let directory = path.parent().unwrap_or(Path::new(""));
        let vessel_file = directory.join(spec.vessel.get_ref());
        let vessel = Vessel::load(&vessel_file).map_err(|e| text.error(spec.vessel.span(), format!("`vessel`: {e}")))?;
        let p_base = *spec.p_base.get_ref();
        if p_base.iter().any(|x| !x.is_finite() || x.abs() > 1000.0) {
            return Err(text.error(spec.p_base.span(), format!("`p_base` must be three finite numbers within 1000 m of the reference point, found {p_base:?}")));
        }
        let landing = *spec.landing.get_ref();
        if landing.iter().any(|x| !x.is_finite() || x.abs() > 1000.0) {
            return Err(text.error(spec.landing.span(), format!("`landing` must be three finite numbers (m), found {landing:?}")));
        }
        let parameters = match &spec.parameters {
            None => Parameters::default(),
            Some(table) => {
                let toml_text = toml::to_string(table.get_ref()).map_err(|e| text.error(table.span(), e.to_string()))?;
                Parameters::from_toml(&file, &toml_text).map_err(|e| text.error(table.span(), format!("[parameters]: {e}")))?
            }
        };
        let mut machines = match &spec.machines {
            None => Vec::new(),
            Some(list) => {
                if let Some(table) = &spec.parameters {
                    return Err(text.error(table.span(), "a study names its one machine by `[parameters]` or several by `[[machines]]`, not both".to_owned()));
                }
                if list.get_ref().is_empty() {
                    return Err(text.error(list.span(), "`[[machines]]` names no machine".to_owned()));
                }
                let mut machines: Vec<StudyMachine> = Vec::new();
                for machine in list.get_ref() {
                    let name = machine.name.get_ref();
                    let safe = !name.is_empty() && name.len() <= 64 && name.chars().all(|c| c.is_ascii_alphanumeric() || "._-".contains(c)) && !name.starts_with('.');
                    if !safe {
                        return Err(text.error(machine.name.span(), format!("machine name `{}`: use 1 to 64 letters, digits, `.`, `_` or `-` (it names a folder), not starting with `.`", name.escape_debug())));
                    }
                    if ["summary.json", "workability.csv", "workability.svg"].contains(&name.as_str()) {
                        return Err(text.error(machine.name.span(), format!("machine name `{name}` is the name of a file the comparison writes: choose another")));
                    }
                    if machines.iter().any(|m| m.name == *name) {
                        return Err(text.error(machine.name.span(), format!("machine `{name}` is named twice")));
                    }
                    let file = directory.join(machine.parameters.get_ref());
                    let parameters = Parameters::load(&file).map_err(|e| text.error(machine.parameters.span(), format!("machine `{name}`: {e}")))?;
                    let (platform, span) = machine.platform.as_ref().map_or((*spec.platform.get_ref(), spec.platform.span()), |p| (*p.get_ref(), p.span()));
                    if platform == PlatformMode::Hold && parameters.platform_kind != PlatformKind::Hexapod {
                        let message = format!("`platform = \"hold\"` is the 6ups hexapod's: the {} platform (machine `{name}`) cannot hold its top still in the world", parameters.platform_kind);
                        return Err(text.error(span, message));
                    }
                    machines.push(StudyMachine { name: name.clone(), file, parameters, platform, duty: DutySettings::default() });
                }
                machines
            }
        };
        let parameters = machines.first().map_or(parameters, |m| m.parameters);
        let platform = machines.first().map_or(*spec.platform.get_ref(), |m| m.platform);
        if machines.is_empty() && platform == PlatformMode::Hold && parameters.platform_kind != PlatformKind::Hexapod {
            let message = format!("`platform = \"hold\"` is the 6ups hexapod's: the {} platform cannot hold its top still in the world", parameters.platform_kind);
            return Err(text.error(spec.platform.span(), message));
        }
        let load = match &spec.load {
            Some(name) => name.get_ref().parse().map_err(|e: crate::machine::UnknownLoadModel| text.error(name.span(), e.to_string()))?,
            None => LoadModel::Full,
        };
        let person = match &spec.person {
            None => Person { mass: 0.0, start_time: 0.0, start: 0.0, end: 0.0, speed: 1.0 },
            Some(p) => {
                let s = p.get_ref();
                let finite = [s.mass, s.start_time, s.start, s.end].iter().all(|x| x.is_finite() && *x >= 0.0) && s.speed.is_finite() && s.speed > 0.0;
                if !finite {
                    return Err(text.error(p.span(), "[person]: mass, start_time, start and end must not be negative, speed must be positive".to_owned()));
                }
                Person { mass: s.mass, start_time: s.start_time, start: s.start, end: s.end, speed: s.speed }
            }
        };
        let mut limits = Vec::new();
        for (name, value) in spec.limits.get_ref() {
            let criterion: Criterion = name.parse().map_err(|e: String| text.error(value.span(), format!("[limits]: {e}")))?;
            let limit = text.positive(value, &format!("limits.{name}"))?;
            limits.push((criterion, limit));
        }
        limits.sort_by_key(|(c, _)| *c);
        if limits.is_empty() {
            return Err(text.error(spec.limits.span(), "[limits] names no criterion: a study checks at least one".to_owned()));
        }
        let kind = match spec.scatter_periods.get_ref().as_str() {
            "tp" => ScatterPeriods::Peak,
            "tz" => ScatterPeriods::ZeroCrossing,
            other => return Err(text.error(spec.scatter_periods.span(), format!("`scatter_periods` = \"{other}\": use \"tp\" (peak) or \"tz\" (zero-crossing)"))),
        };
        let scatter_file = directory.join(spec.scatter.get_ref());
        let scatter = Scatter::load(&scatter_file, kind).map_err(|(line, message)| StudyError { file: scatter_file.display().to_string(), line, message })?;
        let headings = spec.headings_deg.get_ref().clone();
        if headings.is_empty() {
            return Err(text.error(spec.headings_deg.span(), "`headings_deg` needs at least one heading".to_owned()));
        }
        if let Some(bad) = headings.iter().find(|h| !(h.is_finite() && (0.0..360.0).contains(*h))) {
            return Err(text.error(spec.headings_deg.span(), format!("heading {bad}° is outside [0, 360)")));
        }
        let mut sorted = headings.clone();
        sorted.sort_by(f64::total_cmp);
        if sorted.windows(2).any(|w| w[0] == w[1]) {
            return Err(text.error(spec.headings_deg.span(), "`headings_deg` repeats a heading".to_owned()));
        }
        let spectrum: SpectrumKind = spec.spectrum.get_ref().parse().map_err(|e: String| text.error(spec.spectrum.span(), e))?;
        let gamma = match &spec.gamma {
            Some(g) if spectrum == SpectrumKind::PiersonMoskowitz => return Err(text.error(g.span(), "`gamma` is JONSWAP's".to_owned())),
            Some(g) => Some(crate::sea::check_peak_enhancement(*g.get_ref()).map_err(|e| text.error(g.span(), e.to_string()))?),
            None => None,
        };
        let spreading = Spreading::checked(spec.spreading.as_ref().map(|s| *s.get_ref()), spec.directions.as_ref().map(|d| *d.get_ref())).map_err(|e| {
            let span = match e.key() {
                "spreading" => spec.spreading.as_ref().map(Spanned::span),
                _ => spec.directions.as_ref().map(Spanned::span),
            };
            text.error(span.unwrap_or(0..0), e.to_string())
        })?;
        let duration = text.positive(&spec.duration, "duration")?;
        let time_step = text.positive(&spec.time_step, "time_step")?;
        let ratio = duration / time_step;
        if (ratio - ratio.round()).abs() > 1e-6 * ratio || ratio.round() < 1.0 || ratio.round() > MAX_STEPS as f64 {
            return Err(text.error(spec.time_step.span(), format!("`time_step` = {time_step} s must divide `duration` = {duration} s into 1 to {MAX_STEPS} steps")));
        }
        let seeds = spec.seeds.get_ref();
        if seeds.is_empty() || seeds.iter().any(|s| *s < 0) {
            return Err(text.error(spec.seeds.span(), "`seeds` needs one or more seeds, none negative".to_owned()));
        }
        // A seed given twice draws the same realisation twice: the cell would count its
        // duration twice over one sea.
        if let Some(repeated) = seeds.iter().enumerate().find_map(|(k, s)| seeds[..k].contains(s).then_some(*s)) {
            return Err(text.error(spec.seeds.span(), format!("`seeds` gives seed {repeated} twice: each realisation needs a seed of its own")));
        }
        let frequencies = match &spec.frequencies {
            Some(f) if !(16..=MAX_FREQUENCIES).contains(f.get_ref()) => return Err(text.error(f.span(), format!("`frequencies` must be from 16 to {MAX_FREQUENCIES}"))),
            Some(f) => *f.get_ref() as usize,
            None => 256,
        };
        let max_tail_energy = match &spec.max_tail_energy {
            Some(m) if !(*m.get_ref() > 0.0 && *m.get_ref() < 0.5) => return Err(text.error(m.span(), "`max_tail_energy` must be above 0 and below 0.5".to_owned())),
            Some(m) => *m.get_ref(),
            None => 0.02,
        };
        // The `[duty]` tables name actuators of the platform kind (`legs` its legs): checked, and
        // its settings formed, for each machine's kind.
        let duty_for = |kind: PlatformKind| -> Result<DutySettings, StudyError> {
            match &spec.duty {
                None => Ok(DutySettings::default()),
                Some(duty) => {
                    let actuators = duty_actuators(kind);
                    let place = |span: Range<usize>, message: String| text.error(span, message);
                    DutySettings::check(duty, "duty.", actuators, &actuators[..kind.leg_count()], &place)
                }
            }
        };
        let duty = duty_for(parameters.platform_kind)?;
        for machine in &mut machines {
            machine.duty = duty_for(machine.parameters.platform_kind)?;
        }
        let hours_per_year = match &spec.hours_per_year {
            Some(h) => text.positive(h, "hours_per_year")?,
            None => 8766.0,
        };
        let method = match &spec.method {
            Some(m) => m.get_ref().parse().map_err(|e: String| text.error(m.span(), e))?,
            None => Method::TimeDomain,
        };
        let sensing = match &spec.sensing {
            None => Sensing::default(),
            Some(sensing) => Sensing::check(sensing, "sensing.", time_step, &|span, message| text.error(span, message))?,
        };
        Ok(Study {
            method,
            machines,
            sensing,
            duty,
            hours_per_year,
            description: spec.description,
            vessel,
            vessel_file,
            p_base: Vector3::from(p_base),
            parameters,
            load,
            platform,
            gangway: spec.gangway,
            landing,
            person,
            limits,
            scatter,
            scatter_file,
            headings_deg: headings,
            spectrum,
            gamma,
            spreading,
            duration,
            time_step,
            steps: ratio.round() as u64,
            seeds: seeds.iter().map(|s| *s as u64).collect(),
            frequencies,
            amplitudes: Amplitudes::Deterministic,
            max_tail_energy,
        })
    }
}
