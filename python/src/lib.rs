//! `gangway._native`: the gangway crate for Python. The `gangway` package (python/gangway/)
//! wraps it with numpy and pandas; every computation here is the crate's own, the same code the
//! `gangway` command line runs, so the numbers are the same to the bit.
//!
//! Arrays cross as `bytes` of native-endian f64 (numpy's `tobytes()` and `frombuffer`): one copy
//! each way and no Python work per row. Long calls release the GIL.

mod columns;
mod errors;
mod machine;
mod parameters;
mod runs;
mod study;

use pyo3::prelude::*;

#[pymodule]
fn _native(module: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(module)?;
    module.add_class::<parameters::Parameters>()?;
    module.add_class::<machine::Machine>()?;
    module.add_class::<study::StudyPlan>()?;
    module.add_function(wrap_pyfunction!(columns::read_numeric_csv, module)?)?;
    module.add_function(wrap_pyfunction!(runs::run_scenario, module)?)?;
    module.add_function(wrap_pyfunction!(runs::duty_of_series, module)?)?;
    module.add_function(wrap_pyfunction!(runs::duty_of_columns, module)?)?;
    module.add_function(wrap_pyfunction!(runs::import_wamit, module)?)?;
    module.add_function(wrap_pyfunction!(runs::vessel_from_table, module)?)?;
    module.add_function(wrap_pyfunction!(runs::show_vessel, module)?)?;
    module.add_function(wrap_pyfunction!(runs::json_to_toml, module)?)?;
    module.add_function(wrap_pyfunction!(study::run_operability, module)?)?;
    module.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
