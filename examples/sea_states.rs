//! Writes a CSV of gangway states for `gangway solve`: a ship rolling, pitching and heaving in
//! a regular sea at 100 Hz, the gangway slewing and luffing slowly, a person walking across.
//!
//! ```text
//! cargo run --release --example sea_states -- ROWS > states.csv
//! ```

use std::io::Write;

fn main() -> std::process::ExitCode {
    // ROWS is a whole number of rows; anything else (`abc`, `-5`) is refused, not ignored.
    let rows: u64 = match std::env::args().nth(1) {
        None => 1000,
        Some(text) => match text.parse() {
            Ok(rows) => rows,
            Err(_) => {
                eprintln!("error: ROWS must be a whole number of rows (0 or more), found `{}`", text.escape_debug());
                eprintln!("usage: sea_states [ROWS] > states.csv");
                return std::process::ExitCode::from(2);
            }
        },
    };
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    let header = "t,heave,heave_d,heave_dd,roll,roll_d,roll_dd,pitch,pitch_d,pitch_dd,gamma,gamma_d,gamma_dd,alpha,alpha_d,alpha_dd,l5,l_pp,l_pp_d,m_pp";
    if writeln!(out, "{header}").is_err() {
        return std::process::ExitCode::SUCCESS;
    }
    // Amplitude (m or rad) and angular frequency (rad/s) of each motion.
    let wave = |amplitude: f64, frequency: f64, t: f64| {
        let (s, c) = (frequency * t).sin_cos();
        [amplitude * s, amplitude * frequency * c, -amplitude * frequency * frequency * s]
    };
    for k in 0..rows {
        let t = k as f64 * 0.01;
        let heave = wave(0.8, 0.6, t);
        let roll = wave(0.05, 0.5, t);
        let pitch = wave(0.03, 0.7, t);
        let gamma = wave(0.2, 0.1, t);
        let alpha = wave(0.1, 0.2, t);
        // The person walks 0.5 m/s across 2 m of gangway and back.
        let cycle = (t * 0.5) % 4.0;
        let (l_pp, l_pp_d) = if cycle < 2.0 { (0.2 + cycle * 0.9, 0.45) } else { (0.2 + (4.0 - cycle) * 0.9, -0.45) };
        let line = format!(
            "{t},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},2.2,{l_pp},{l_pp_d},80",
            heave[0], heave[1], heave[2], roll[0], roll[1], roll[2], pitch[0], pitch[1], pitch[2],
            0.3 + gamma[0], gamma[1], gamma[2], 0.05 + alpha[0], alpha[1], alpha[2]
        );
        if writeln!(out, "{line}").is_err() {
            return std::process::ExitCode::SUCCESS;
        }
    }
    std::process::ExitCode::SUCCESS
}
