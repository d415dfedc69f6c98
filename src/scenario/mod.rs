//! Scenarios: an operation described in a TOML file (the ship's motion, the landing point, the
//! person's walk), simulated under each compensation scheme, and reported (`gangway run`: time
//! series, summary, plots, sweeps).

mod plot;
mod progress;
mod report;
mod schema;
mod simulation;
mod summary;

pub use plot::{plot, PlotError, Series};
pub use report::{header, header_of, run_scenario, run_scenario_in_sequence, ReportError};
pub use schema::{duty_actuators, GangwayMode, LandingFrame, Motion, Person, PlatformMode, Scenario, ScenarioError, Sinusoid, SweepValueError, MAX_FILE_BYTES, MAX_SAMPLES, MAX_STEPS};
pub use simulation::{run_kinematics, run_with_forces, Limit, Limits, RunError, Sample, Scheme};
pub use summary::Statistics;
