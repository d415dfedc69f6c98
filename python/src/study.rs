//! Operability studies: run whole as `gangway operability` runs them, or split into cells (a
//! [`StudyPlan`]) that run anywhere (a Dask worker) and come back to be written as the command
//! line writes them.

use std::path::PathBuf;

use pyo3::prelude::*;

use crate::errors::{raise, OperabilityError, StudyError};
use gangway::operability::{cells, checked_outcome, evaluate, outcome_record, write_operability, Cell, Method, Study, StudyOptions, StudyResult};
use gangway::Machine;

fn method(name: Option<&str>) -> PyResult<Option<Method>> {
    name.map(|n| n.parse::<Method>().map_err(raise::<StudyError>)).transpose()
}

fn operability_error(error: gangway::operability::OperabilityError) -> PyErr {
    match error {
        gangway::operability::OperabilityError::Study(e) => raise::<StudyError>(e),
        other => raise::<OperabilityError>(other),
    }
}

/// Runs the study file `study` into `out` as `gangway operability` does, on `threads` threads
/// (all cores when None). The GIL is released while it runs.
#[pyfunction]
#[pyo3(signature = (study, out, method = None, threads = None, resume = false))]
pub fn run_operability(py: Python<'_>, study: PathBuf, out: PathBuf, method: Option<&str>, threads: Option<usize>, resume: bool) -> PyResult<()> {
    let options = StudyOptions { threads, resume, method: self::method(method)? };
    py.detach(|| gangway::operability::run_study_file(&study, &out, options)).map(|_| ()).map_err(operability_error)
}

/// A study split into its cells: each machine's (one for a study of one machine, each of
/// `[[machines]]` otherwise) cells in the order the command line evaluates and writes them.
#[pyclass(frozen, module = "gangway._native")]
pub struct StudyPlan {
    study: Study,
    study_file: PathBuf,
    /// Each machine's name (None for a study of one machine), study, cells and bins of zero
    /// occurrence skipped per heading.
    variants: Vec<(Option<String>, Study, Vec<Cell>, usize)>,
}

#[pymethods]
impl StudyPlan {
    /// The study file `study` read and checked, with `method` overriding its own.
    #[new]
    #[pyo3(signature = (study, method = None))]
    fn new(study: PathBuf, method: Option<&str>) -> PyResult<StudyPlan> {
        let mut loaded = Study::load(&study).map_err(raise::<StudyError>)?;
        if let Some(method) = self::method(method)? {
            loaded.method = method;
        }
        let variants = loaded
            .variants()
            .into_iter()
            .map(|(name, variant)| {
                let (cells, skipped) = cells(&variant);
                (name, variant, cells, skipped)
            })
            .collect();
        Ok(StudyPlan { study: loaded, study_file: study, variants })
    }

    /// `time-domain` or `spectral`.
    #[getter]
    fn method(&self) -> &'static str {
        self.study.method.name()
    }

    /// Each machine's name, None for a study of one machine.
    #[getter]
    fn machines(&self) -> Vec<Option<String>> {
        self.variants.iter().map(|(name, ..)| name.clone()).collect()
    }

    /// Every cell: (machine index, cell index, heading (degrees, towards), Hs (m), the bin's
    /// period as the table gives it (s), Tp (s), probability).
    fn cells(&self) -> Vec<(usize, usize, f64, f64, f64, f64, f64)> {
        let mut all = Vec::new();
        for (m, (_, _, cells, _)) in self.variants.iter().enumerate() {
            all.extend(cells.iter().enumerate().map(|(k, c)| (m, k, c.heading_deg, c.hs, c.period, c.tp, c.probability)));
        }
        all
    }

    /// Every file the study was read from, as it named them (the study first).
    fn input_files(&self) -> Vec<String> {
        self.study.input_files(&self.study_file).iter().map(|p| p.display().to_string()).collect()
    }

    /// Refuses an output directory the study must not replace (as the command line does before
    /// it starts).
    fn check_output(&self, out: PathBuf) -> PyResult<()> {
        gangway::io::check_output_directory(&out, &self.study.input_files(&self.study_file)).map_err(raise::<OperabilityError>)
    }

    /// Simulates cell `cell` of machine `machine` in the time domain: its outcome as a record
    /// (JSON, every number as its bits). The GIL is released while it runs.
    fn evaluate(&self, py: Python<'_>, machine: usize, cell: usize) -> PyResult<String> {
        let (_, study, cells, _) = self.variants.get(machine).ok_or_else(|| raise::<OperabilityError>(format!("machine {machine}: the study has {}", self.variants.len())))?;
        let cell = cells.get(cell).ok_or_else(|| raise::<OperabilityError>(format!("cell {cell}: machine {machine} has {}", cells.len())))?;
        if study.method != Method::TimeDomain {
            return Err(raise::<OperabilityError>("cells are simulated one by one in the time domain; the spectral screening runs whole (run_operability)"));
        }
        Ok(py.detach(|| outcome_record(&evaluate(study, &Machine::new(study.parameters), cell)).to_string()))
    }

    /// Writes the study's outputs into `out` as the command line does, from each machine's
    /// records in the order of its cells ([`StudyPlan::evaluate`]'s, or a failure written as
    /// `{"not_evaluated": reason}`).
    fn write(&self, py: Python<'_>, out: PathBuf, records: Vec<Vec<String>>) -> PyResult<()> {
        if records.len() != self.variants.len() {
            return Err(raise::<OperabilityError>(format!("{} machines' records for a study of {}", records.len(), self.variants.len())));
        }
        let mut machines = Vec::new();
        for ((name, study, cells, skipped), records) in self.variants.iter().zip(&records) {
            if records.len() != cells.len() {
                return Err(raise::<OperabilityError>(format!("{} records for {} cells", records.len(), cells.len())));
            }
            let outcomes = records
                .iter()
                .enumerate()
                .map(|(k, r)| {
                    let value: serde_json::Value = serde_json::from_str(r).map_err(|e| format!("cell {k}: {e}"))?;
                    checked_outcome(study, &value).map_err(|e| format!("cell {k}: {e} (a worker with another study or version?)"))
                })
                .collect::<Result<Vec<_>, String>>()
                .map_err(raise::<OperabilityError>)?;
            machines.push((name.clone(), StudyResult { cells: cells.iter().copied().zip(outcomes).collect(), skipped_zero: *skipped }));
        }
        py.detach(|| write_operability(&self.study, &self.study_file, &out, &machines)).map_err(operability_error)
    }
}
