//! Scenarios: an operation described in a TOML file (the ship's motion as sinusoids or a sea on
//! a vessel, the landing point, the person's walk, the motion reference unit the compensation
//! acts through), simulated under each compensation scheme, and reported (`gangway run`: time
//! series, summary, plots, a 3D replay, sweeps).

mod plot;
mod progress;
mod replay;
mod report;
mod schema;
mod sea_table;
mod sensing;
mod ship_motion;
mod simulation;
mod sinusoids;
mod source;
mod summary;

pub use plot::{line_colour, plot, Panel, PlotError, Series, PALETTE};
pub use report::{header, header_of, run_scenario, run_scenario_in_sequence, run_scenario_with, ReportError, RunOptions};
pub use schema::{duty_actuators, GangwayMode, LandingFrame, Person, PlatformMode, Scenario, ScenarioError, SweepValueError, MAX_FILE_BYTES, MAX_SAMPLES, MAX_STEPS};
pub use sea_table::{MAX_DIRECTIONS, MAX_FREQUENCIES};
pub use sensing::{Noise, Sensing, SensingSpec};
pub use ship_motion::{SeaMotion, ShipMotion};
pub use sinusoids::{Motion, Sinusoid};
pub use simulation::{run_kinematics, run_with_forces, samples_on_decks, Limit, Limits, RunError, Sample, Scheme};
pub use summary::Statistics;
