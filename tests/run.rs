//! `gangway run`: tracking accuracy, agreement with `gangway solve`, the summary against its
//! time series, and bad scenarios that write nothing.

use std::path::{Path, PathBuf};
use std::process::Command;

fn scratch(case: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gangway-run-{}-{case}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn gangway(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gangway")).args(args).output().expect("the binary runs")
}

const SCENARIO: &str = r#"
description = "test"
duration = 8.0
time_step = 0.01
platform = "level"
gangway = "track"

[ship]
heave = [{ amplitude = 0.6, period = 9.0 }]
sway = [{ amplitude = 0.2, period = 11.0, phase_deg = 70.0 }]
roll = [{ amplitude_deg = 3.0, period = 8.0, phase_deg = 30.0 }]
pitch = [{ amplitude_deg = 1.5, period = 7.0 }]

[landing]
frame = "world"
position = [2.3, 0.3, 1.0]

[person]
mass = 80.0
start_time = 1.0
start = 0.2
end = 2.0
speed = 0.5
"#;

fn run_scenario(case: &str, text: &str) -> (PathBuf, PathBuf) {
    let dir = scratch(case);
    let file = dir.join("scenario.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.join("out");
    let run = gangway(&["run", file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(run.status.success(), "{case}: {}", String::from_utf8_lossy(&run.stderr));
    (dir, out)
}

fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(str::to_owned).collect();
    (header, lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect())
}

#[test]
fn full_tracking_holds_the_tip_on_the_landing_point_to_round_off() {
    let (dir, out) = run_scenario("tracking", SCENARIO);
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let full = &summary["compensation"]["full"];
    assert!(full["tip_error"]["norm"]["max"].as_f64().unwrap() < 1e-12, "{full}");
    assert!((full["ratio"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    let none = &summary["compensation"]["none"];
    assert!(none["tip_error"]["norm"]["max"].as_f64().unwrap() > 0.3, "without compensation the tip moves with the ship");
    let paper = summary["compensation"]["paper"]["ratio"].as_f64().unwrap();
    assert!(paper > 0.5 && paper < 1.0 - 1e-6, "the paper's scheme compensates most but not all: {paper}");
    assert_eq!(summary["saturations"].as_array().unwrap().len(), 0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_summary_matches_the_time_series_it_was_computed_from() {
    let (dir, out) = run_scenario("summary", SCENARIO);
    let (header, rows) = read_csv(&out.join("timeseries.csv"));
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(rows.len() as u64, summary["samples"].as_u64().unwrap());
    for force in ["T1", "T2", "F4", "F5", "F_pp", "F1", "F2", "F3", "load_fz", "load_my"] {
        let k = header.iter().position(|h| h == force).unwrap();
        let values: Vec<f64> = rows.iter().map(|r| r[k]).collect();
        let n = values.len() as f64;
        let s = &summary["forces"][force];
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
        assert!(close(s["min"].as_f64().unwrap(), values.iter().cloned().fold(f64::INFINITY, f64::min)), "{force} min");
        assert!(close(s["max"].as_f64().unwrap(), values.iter().cloned().fold(f64::NEG_INFINITY, f64::max)), "{force} max");
        assert!(close(s["mean"].as_f64().unwrap(), values.iter().sum::<f64>() / n), "{force} mean");
        assert!(close(s["rms"].as_f64().unwrap(), (values.iter().map(|v| v * v).sum::<f64>() / n).sqrt()), "{force} rms");
        let peak = values.iter().enumerate().max_by(|a, b| a.1.abs().total_cmp(&b.1.abs())).unwrap();
        assert!(close(s["time_of_peak"].as_f64().unwrap(), rows[peak.0][0]), "{force} time of peak");
    }
    // The tip error columns hold the scenario's own scheme (full): their statistics are the
    // summary's, and zero to round-off.
    for (axis, column) in [("x", "tip_error_x"), ("y", "tip_error_y"), ("z", "tip_error_z")] {
        let k = header.iter().position(|h| h == column).unwrap();
        let rms = (rows.iter().map(|r| r[k] * r[k]).sum::<f64>() / rows.len() as f64).sqrt();
        let max = rows.iter().map(|r| r[k].abs()).fold(0.0, f64::max);
        let summary_axis = &summary["compensation"]["full"]["tip_error"][axis];
        assert!((summary_axis["rms"].as_f64().unwrap() - rms).abs() <= 1e-9 * rms.max(1e-15) + 1e-18, "{axis} rms");
        assert_eq!(summary_axis["max"].as_f64().unwrap(), max, "{axis} max");
        assert!(max < 1e-12);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_constant_ship_state_reproduces_gangway_solve_on_the_same_states() {
    // A ship standing still at a list, a trim and a heave offset, the platform levelling: the
    // time series' state columns fed to `gangway solve` give its output columns exactly.
    let still = SCENARIO.replace(
        "heave = [{ amplitude = 0.6, period = 9.0 }]\nsway = [{ amplitude = 0.2, period = 11.0, phase_deg = 70.0 }]\nroll = [{ amplitude_deg = 3.0, period = 8.0, phase_deg = 30.0 }]\npitch = [{ amplitude_deg = 1.5, period = 7.0 }]\n",
        "heave = [{ constant = 0.4 }]\nroll = [{ constant_deg = 4.0 }]\npitch = [{ constant_deg = -2.0 }]\n",
    );
    assert_ne!(still, SCENARIO);
    let (dir, out) = run_scenario("still", &still);
    let (header, rows) = read_csv(&out.join("timeseries.csv"));
    let states = header.iter().position(|h| h == "T1").unwrap();
    let mut input = header[..states].join(",");
    input.push('\n');
    for r in &rows {
        input.push_str(&r[..states].iter().map(|v| v.to_string()).collect::<Vec<_>>().join(","));
        input.push('\n');
    }
    let (states_file, forces_file) = (dir.join("states.csv"), dir.join("forces.csv"));
    std::fs::write(&states_file, input).unwrap();
    let solved = gangway(&["solve", "--states", states_file.to_str().unwrap(), "--out", forces_file.to_str().unwrap()]);
    assert!(solved.status.success(), "{}", String::from_utf8_lossy(&solved.stderr));
    let (_, forces) = read_csv(&forces_file);
    for (run_row, solve_row) in rows.iter().zip(&forces) {
        assert_eq!(run_row[states..states + 17], solve_row[1..18]);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A bad scenario fails with `expected` in its message and writes nothing into DIR.
fn refused(case: &str, text: &str, expected: &str) {
    let dir = scratch(case);
    let file = dir.join("scenario.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("keep.txt"), "earlier").unwrap();
    let run = gangway(&["run", file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success(), "{case} ran");
    assert!(stderr.contains(expected), "{case}: `{expected}` not in {stderr}");
    let left: Vec<_> = std::fs::read_dir(&out).unwrap().flatten().map(|e| e.file_name()).collect();
    assert_eq!(left, vec![std::ffi::OsString::from("keep.txt")], "{case} wrote into DIR");
    let siblings: Vec<_> = std::fs::read_dir(&dir).unwrap().flatten().map(|e| e.file_name().to_string_lossy().into_owned()).collect();
    assert!(siblings.iter().all(|n| n == "scenario.toml" || n == "out"), "{case} left {siblings:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_scenarios_fail_with_a_clear_error_and_write_nothing() {
    refused("unknown-key", &SCENARIO.replace("speed = 0.5", "speed = 0.5\npace = 1"), "scenario.toml:24: unknown field `pace`");
    refused("negative-duration", &SCENARIO.replace("duration = 8.0", "duration = -8.0"), "`duration` must be positive");
    refused("time-step", &SCENARIO.replace("time_step = 0.01", "time_step = 0.03"), "does not divide `duration`");
    refused("bad-sweep", &format!("{SCENARIO}\n[sweep]\nm_people = [10, 40]\n"), "sweep over unknown name `m_people`");
    refused("reach", &SCENARIO.replace("position = [2.3, 0.3, 1.0]", "position = [5.0, 0.3, 1.0]"), "the landing point is out of reach");
}

#[test]
fn a_sweep_writes_one_folder_per_value() {
    let (dir, out) = run_scenario("sweep", &format!("{SCENARIO}\n[sweep]\nm_pp = [10, 70]\n"));
    for value in ["m_pp=10", "m_pp=70"] {
        assert!(out.join(value).join("summary.json").is_file(), "{value}");
    }
    let t2 = |value: &str| {
        let s: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join(value).join("summary.json")).unwrap()).unwrap();
        s["forces"]["T2"]["mean"].as_f64().unwrap()
    };
    assert!(t2("m_pp=70") > t2("m_pp=10"), "a heavier person needs more luffing torque");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn sweep_cases_in_parallel_write_the_same_files_as_in_sequence() {
    let dir = scratch("parallel");
    let scenario = gangway::scenario::Scenario::from_toml("s.toml", &format!("{SCENARIO}\n[sweep]\nm_pp = [10, 40, 100]\n")).unwrap();
    let (parallel, sequential) = (dir.join("parallel"), dir.join("sequential"));
    gangway::scenario::run_scenario(&scenario, &parallel).unwrap();
    gangway::scenario::run_scenario_in_sequence(&scenario, &sequential).unwrap();
    for case in ["m_pp=10", "m_pp=40", "m_pp=100"] {
        for file in ["timeseries.csv", "summary.json", "leg_forces.svg"] {
            let a = std::fs::read(parallel.join(case).join(file)).unwrap();
            let b = std::fs::read(sequential.join(case).join(file)).unwrap();
            assert!(a == b, "{case}/{file} differs");
        }
    }
    assert!(parallel.join("sweep_F1.svg").is_file());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_command_beyond_its_range_is_saturated_and_reported_with_its_time_span() {
    // The landing point sits just inside the telescope's reach and heaves out of it: l5 is held
    // at l5_max while the point is too far, and the summary says when.
    let far = SCENARIO.replace("position = [2.3, 0.3, 1.0]", "position = [2.75, 0.3, 1.0]").replace("start_time = 1.0", "start_time = 100.0");
    let (dir, out) = run_scenario("saturation", &far);
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let spans = summary["saturations"].as_array().unwrap();
    assert!(!spans.is_empty(), "{summary}");
    let (header, rows) = read_csv(&out.join("timeseries.csv"));
    let l5 = header.iter().position(|h| h == "l5").unwrap();
    let held = rows.iter().filter(|r| r[l5] == 2.8).count() as u64;
    let reported: u64 = spans.iter().filter(|s| s["limit"] == "l5 at l5_max").map(|s| s["samples"].as_u64().unwrap()).sum();
    assert!(held > 0, "the telescope reached its limit");
    assert_eq!(held, reported, "every sample held at l5_max is counted");
    // The spans cover exactly the held samples' times.
    let t_held: Vec<f64> = rows.iter().filter(|r| r[l5] == 2.8).map(|r| r[0]).collect();
    let inside = |t: f64| spans.iter().any(|s| s["limit"] == "l5 at l5_max" && s["start"].as_f64().unwrap() <= t && t <= s["end"].as_f64().unwrap());
    assert!(t_held.iter().all(|t| inside(*t)));
    for span in spans {
        assert!(span["start"].as_f64().unwrap() <= span["end"].as_f64().unwrap());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn optional_luff_and_slew_ranges_hold_the_joints_and_are_reported() {
    // The heave asks the luff to swing about ±0.3 rad; a 0.05 rad upper limit holds it.
    let limited = format!("{SCENARIO}\n[parameters]\nalpha_max = 0.05\ngamma_min = -1.0\n");
    let (dir, out) = run_scenario("luff-range", &limited);
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let spans = summary["saturations"].as_array().unwrap();
    assert!(spans.iter().any(|s| s["limit"] == "alpha at alpha_max"), "{spans:?}");
    let (header, rows) = read_csv(&out.join("timeseries.csv"));
    let alpha = header.iter().position(|h| h == "alpha").unwrap();
    assert!(rows.iter().all(|r| r[alpha] <= 0.05));
    assert_eq!(summary["parameters"]["alpha_max"], 0.05);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn comparison_schemes_on_plain_numbers_match_the_jets_sample_for_sample() {
    // Without forces the kinematics runs on plain numbers; every scheme's tip error and limits
    // must be those of the run on time jets, to the bit. A steep roll scales the levelling back at
    // the legs' strokes, and the landing point moves with the ship.
    let text = SCENARIO
        .replace("roll = [{ amplitude_deg = 3.0, period = 8.0, phase_deg = 30.0 }]", "roll = [{ amplitude_deg = 25.0, period = 8.0, phase_deg = 30.0 }]")
        .replace("frame = \"world\"\nposition = [2.3, 0.3, 1.0]", "frame = \"ship\"\nposition = [2.3, 0.3, 1.0]\nz = [{ amplitude = 0.1, period = 5.0 }]");
    let scenario = gangway::scenario::Scenario::from_toml("s.toml", &text).unwrap();
    let machine = gangway::Machine::new(scenario.parameters);
    let schemes = gangway::scenario::Scheme::ALL;
    let (mut jets, mut plain) = (Vec::new(), Vec::new());
    gangway::scenario::run_with_forces(&scenario, &machine, &schemes, |index, s| jets.push((index, s.state.t, s.tip_error, s.limits))).unwrap();
    gangway::scenario::run_kinematics(&scenario, &machine, &schemes, |index, s| plain.push((index, s.state.t, s.tip_error, s.limits))).unwrap();
    assert_eq!(jets.len(), (scenario.steps as usize + 1) * schemes.len());
    let leg_stroke = gangway::scenario::Limit::LegStroke;
    assert!(jets.iter().any(|(_, _, _, limits)| limits.contains(leg_stroke)), "the legs' strokes scale the levelling back");
    assert_eq!(jets, plain);
}
