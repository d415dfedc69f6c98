//! `gangway._native`: the gangway crate for Python. The `gangway` package (python/gangway/)
//! wraps it with numpy and pandas; every computation here is the crate's own, the same code the
//! `gangway` command line runs, so the numbers are the same to the bit.
//!
//! Arrays cross as `bytes` of native-endian f64 (numpy's `tobytes()` in, `frombuffer` on a
//! bytearray out): a copy or two in, one out, and no Python work per row. Long calls release the
//! GIL.

mod columns;
mod duty;
mod errors;
mod machine;
mod parameters;
mod scenario;
mod study;
mod toml_text;
mod vessel;

use pyo3::prelude::*;

#[pymodule]
fn _native(module: &Bound<'_, PyModule>) -> PyResult<()> {
    errors::register(module)?;
    module.add_class::<parameters::Parameters>()?;
    module.add_class::<machine::Machine>()?;
    module.add_class::<study::StudyPlan>()?;
    module.add_function(wrap_pyfunction!(columns::read_numeric_csv, module)?)?;
    module.add_function(wrap_pyfunction!(scenario::run_scenario, module)?)?;
    module.add_function(wrap_pyfunction!(duty::duty_of_series, module)?)?;
    module.add_function(wrap_pyfunction!(duty::duty_of_columns, module)?)?;
    module.add_function(wrap_pyfunction!(vessel::import_wamit, module)?)?;
    module.add_function(wrap_pyfunction!(vessel::vessel_from_table, module)?)?;
    module.add_function(wrap_pyfunction!(vessel::show_vessel, module)?)?;
    module.add_function(wrap_pyfunction!(toml_text::json_to_toml, module)?)?;
    module.add_function(wrap_pyfunction!(study::run_operability, module)?)?;
    module.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
