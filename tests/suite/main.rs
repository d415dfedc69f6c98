//! Every integration test of the runtime crate in one binary: one link of the library and its
//! dependencies instead of one per file, which is most of a cold test build's time. Each file
//! is a module named as its file was; the independent references the tests share are declared
//! once here, under the names they use for each other.

#[path = "../common/mod.rs"]
mod common;
#[path = "../common/documented_ranges.rs"]
mod documented_ranges;
#[path = "../common/forward_kinematics.rs"]
mod forward_kinematics;
#[path = "../common/hexapod_newton_euler.rs"]
mod hexapod_newton_euler;
#[path = "../common/gangway_energy.rs"]
mod independent;
#[path = "../common/load_models.rs"]
mod load_models;
#[path = "../common/machine_trajectory.rs"]
mod machine_trajectory;
#[path = "../common/newton_euler.rs"]
mod newton_euler;
#[path = "../common/platform_energy.rs"]
mod platform_energy;
#[path = "../common/vessels.rs"]
mod vessels;

mod batched_solve;
mod cli;
mod columns;
mod duty;
mod gangway_dynamics;
mod generated_is_fresh;
mod guarantees;
mod hexapod;
mod hostile;
mod hexapod_cli;
mod hexapod_run;
mod operability;
mod platform;
mod properties;
mod replay;
mod run;
mod sea;
mod sensing;
mod spectral;
mod textbook_models;
mod vessel;
