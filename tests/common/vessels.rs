//! Vessel files for the tests, written from closed-form RAOs in the project's conventions
//! (docs/vessels.md), and scenarios that put the machine on them.
#![allow(dead_code)]

use std::path::Path;

/// Complex number as (real, imaginary).
pub type Complex = (f64, f64);

/// Writes `NAME.toml` and `NAME.csv` into `dir`: frequencies `omegas` (rad/s), headings every
/// `heading_step_deg` over the full circle, `rao(ω, β (rad), dof)` the complex RAO.
pub fn write_vessel(dir: &Path, name: &str, omegas: &[f64], heading_step_deg: f64, rao: impl Fn(f64, f64, usize) -> Complex) {
    let mut csv = String::from("omega,heading_deg,surge_re,surge_im,sway_re,sway_im,heave_re,heave_im,roll_re,roll_im,pitch_re,pitch_im,yaw_re,yaw_im\n");
    let mut heading = 0.0;
    while heading < 360.0 - 1e-9 {
        for &w in omegas {
            csv.push_str(&format!("{w},{heading}"));
            for dof in 0..6 {
                let (re, im) = rao(w, f64::to_radians(heading), dof);
                csv.push_str(&format!(",{re:?},{im:?}"));
            }
            csv.push('\n');
        }
        heading += heading_step_deg;
    }
    std::fs::write(dir.join(format!("{name}.csv")), csv).unwrap();
    let toml = format!(
        "name = \"{name}\"\nsource = \"closed-form RAOs written by the tests\"\nconventions = \"gangway-1\"\nreference_point = [0.0, 0.0, 0.0]\nwater_depth = \"infinite\"\nheading_symmetry = \"none\"\nrao_table = \"{name}.csv\"\n"
    );
    std::fs::write(dir.join(format!("{name}.toml")), toml).unwrap();
}

/// `count` frequencies from `low` to `high` (rad/s), evenly spaced.
pub fn frequencies(low: f64, high: f64, count: usize) -> Vec<f64> {
    (0..count).map(|i| low + (high - low) * i as f64 / (count - 1) as f64).collect()
}

/// A vessel that heaves with the water and nothing else: heave RAO 1∠0°.
pub fn heave_only(_omega: f64, _heading: f64, dof: usize) -> Complex {
    if dof == 2 {
        (1.0, 0.0)
    } else {
        (0.0, 0.0)
    }
}

/// A hull-like vessel: heave, pitch and roll follow the surface in long waves (heave 1∠0°,
/// pitch i·k·cos β, roll −i·k·sin β, k = ω²/g) through a damped resonance each, small surge,
/// sway and yaw.
pub fn hull_like(omega: f64, heading: f64, dof: usize) -> Complex {
    let k = omega * omega / 9.81;
    let resonance = |natural: f64, damping: f64| {
        // 1 / (1 − r² + 2iζr)
        let r = omega / natural;
        let (re, im) = (1.0 - r * r, 2.0 * damping * r);
        let norm = re * re + im * im;
        (re / norm, -im / norm)
    };
    let times = |(a, b): Complex, (c, d): Complex| (a * c - b * d, a * d + b * c);
    match dof {
        0 => (0.0, -0.3 * heading.cos() / (1.0 + omega)),
        1 => (0.0, -0.3 * heading.sin() / (1.0 + omega)),
        2 => resonance(0.9, 0.2),
        3 => times((0.0, -k * heading.sin()), resonance(0.6, 0.1)),
        4 => times((0.0, k * heading.cos()), resonance(1.0, 0.2)),
        _ => (0.02 * k * (2.0 * heading).sin(), 0.0),
    }
}

/// A scenario on the vessel file `vessel` (relative to the scenario) with the `[sea]` lines
/// `sea` after its `vessel` key.
pub fn sea_scenario(vessel: &str, duration: f64, time_step: f64, sea: &str) -> String {
    format!(
        r#"description = "a sea state"
duration = {duration}
time_step = {time_step}
platform = "level"
gangway = "track"

[sea]
vessel = "{vessel}"
{sea}

[landing]
frame = "world"
position = [2.3, 0.3, 1.0]

[person]
mass = 80.0
start_time = 1.0
start = 0.2
end = 2.0
speed = 0.5
"#
    )
}
