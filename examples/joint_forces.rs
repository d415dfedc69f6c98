//! Prints the gangway's joint forces and its load on the top platform for the shipped state
//! `models/states/example.toml` (or the state file given as the first argument).
//!
//! ```text
//! cargo run --release --example joint_forces [STATE.toml]
//! ```

use std::process::ExitCode;

use gangway::machine::{GangwayDynamics, GangwayParameters, GangwayState};
use gangway::math::FrameMotion;
use nalgebra::Vector3;
use serde::Deserialize;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StateFile {
    gangway: Joints,
    platform: Platform,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Joints {
    gamma: f64,
    gamma_d: f64,
    gamma_dd: f64,
    alpha: f64,
    alpha_d: f64,
    alpha_dd: f64,
    l5: f64,
    l5_d: f64,
    l5_dd: f64,
    l_pp: f64,
    l_pp_d: f64,
    l_pp_dd: f64,
    m_pp: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Platform {
    velocity: [f64; 3],
    angular_velocity: [f64; 3],
    acceleration: [f64; 3],
    angular_acceleration: [f64; 3],
    gravity: [f64; 3],
}

fn main() -> ExitCode {
    let path = std::env::args().nth(1).unwrap_or_else(|| concat!(env!("CARGO_MANIFEST_DIR"), "/models/states/example.toml").to_owned());
    let text = match std::fs::read_to_string(&path) {
        Ok(text) => text,
        Err(e) => {
            eprintln!("error: {path}: {e}");
            return ExitCode::FAILURE;
        }
    };
    let file: StateFile = match toml::from_str(&text) {
        Ok(file) => file,
        Err(e) => {
            eprintln!("error: {path}: {e}");
            return ExitCode::FAILURE;
        }
    };
    let j = &file.gangway;
    let state = GangwayState {
        gamma: [j.gamma, j.gamma_d, j.gamma_dd].into(),
        alpha: [j.alpha, j.alpha_d, j.alpha_dd].into(),
        l5: [j.l5, j.l5_d, j.l5_dd].into(),
        l_pp: [j.l_pp, j.l_pp_d, j.l_pp_dd].into(),
        m_pp: j.m_pp,
    };
    let p = &file.platform;
    let base = FrameMotion {
        velocity: Vector3::from(p.velocity),
        angular_velocity: Vector3::from(p.angular_velocity),
        acceleration: Vector3::from(p.acceleration),
        angular_acceleration: Vector3::from(p.angular_acceleration),
    };
    let dynamics = GangwayDynamics::new(GangwayParameters::default());
    let f = match dynamics.forces(&state, &base, &Vector3::from(p.gravity)) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("error: {path}: {e}");
            return ExitCode::FAILURE;
        }
    };
    println!("state: {path}");
    println!("T1   slewing torque        {:>12.3} N·m", f.slewing_torque);
    println!("T2   luffing torque        {:>12.3} N·m", f.luffing_torque);
    println!("F4   luffing cylinder      {:>12.3} N", f.cylinder_force);
    println!("F5   telescoping force     {:>12.3} N", f.telescoping_force);
    println!("F_pp force on the person   {:>12.3} N", f.person_force);
    println!("load force on T  (x, y, z) {:>12.3} {:>12.3} {:>12.3} N", f.load_force.x, f.load_force.y, f.load_force.z);
    println!("load moment on T (x, y, z) {:>12.3} {:>12.3} {:>12.3} N·m", f.load_moment.x, f.load_moment.y, f.load_moment.z);
    ExitCode::SUCCESS
}
