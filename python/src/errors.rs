//! The `GangwayError` hierarchy: each of the crate's errors raised as the exception of its
//! kind, with the text the command line prints after `error: `.

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

create_exception!(gangway, GangwayError, PyException, "Any error of gangway: bad input or a computation that cannot be done. The text is the command line's.");
create_exception!(gangway, ParameterError, GangwayError, "A parameter file or value that is not a machine (gangway params).");
create_exception!(gangway, StatesError, GangwayError, "States that cannot be solved: a column, a value or a row (gangway solve).");
create_exception!(gangway, ScenarioError, GangwayError, "A scenario file that is not a scenario, or a run that cannot be done or written (gangway run).");
create_exception!(gangway, StudyError, GangwayError, "A study file, its scatter table or its machines (gangway operability).");
create_exception!(gangway, OperabilityError, GangwayError, "A study that cannot be run or written, or a distributed study's cells that cannot be gathered.");
create_exception!(gangway, VesselError, GangwayError, "A vessel file, its RAO table, or a WAMIT or Capytaine import.");
create_exception!(gangway, DutyError, GangwayError, "A series, its columns or duty settings that cannot be used (gangway duty).");

pub fn register(module: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = module.py();
    module.add("GangwayError", py.get_type::<GangwayError>())?;
    module.add("ParameterError", py.get_type::<ParameterError>())?;
    module.add("StatesError", py.get_type::<StatesError>())?;
    module.add("ScenarioError", py.get_type::<ScenarioError>())?;
    module.add("StudyError", py.get_type::<StudyError>())?;
    module.add("OperabilityError", py.get_type::<OperabilityError>())?;
    module.add("VesselError", py.get_type::<VesselError>())?;
    module.add("DutyError", py.get_type::<DutyError>())?;
    Ok(())
}

/// `error` raised as exception `E` with its text.
pub fn raise<E: pyo3::type_object::PyTypeInfo>(error: impl std::fmt::Display) -> PyErr {
    PyErr::new::<E, _>(error.to_string())
}
