//! `gangway run`: tracking accuracy, agreement with `gangway solve`, the summary against its
//! time series, and bad scenarios that write nothing.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::forward_kinematics;

use nalgebra::Vector3;

fn scratch(case: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gangway-run-{}-{case}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn gangway(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gangway")).args(args).output().expect("the binary runs")
}

/// Eight seconds of heave, sway, roll and pitch; the person walks from t = 1 s to t = 4.6 s.
pub(crate) const SCENARIO: &str = r#"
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
        assert!((summary_axis["max"].as_f64().unwrap() - max).abs() <= 1e-9 * max.max(1e-15) + 1e-18, "{axis} max");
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
    // An earlier run's summary, listed in the marker that makes DIR replaceable.
    std::fs::write(out.join("summary.json"), "earlier").unwrap();
    let written = std::fs::metadata(out.join("summary.json")).unwrap();
    let modified = written.modified().unwrap().duration_since(std::time::UNIX_EPOCH).unwrap().as_nanos();
    std::fs::write(out.join(".gangway-output"), format!("gangway output directory, version 1\nsummary.json\t{}\t{modified}\n", written.len())).unwrap();
    let run = gangway(&["run", file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success(), "{case} ran");
    assert!(stderr.contains(expected), "{case}: `{expected}` not in {stderr}");
    let mut left: Vec<_> = std::fs::read_dir(&out).unwrap().flatten().map(|e| e.file_name()).collect();
    left.sort();
    assert_eq!(left, [".gangway-output", "summary.json"].map(std::ffi::OsString::from), "{case} wrote into DIR");
    assert_eq!(std::fs::read_to_string(out.join("summary.json")).unwrap(), "earlier", "{case} replaced the earlier run");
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
    let at_limit = |r: &&Vec<f64>| (r[l5] - 2.8).abs() <= 1e-12;
    let held = rows.iter().filter(at_limit).count() as u64;
    let reported: u64 = spans.iter().filter(|s| s["limit"] == "l5 at l5_max").map(|s| s["samples"].as_u64().unwrap()).sum();
    assert!(held > 0, "the telescope reached its limit");
    assert_eq!(held, reported, "every sample held at l5_max is counted");
    // The spans cover exactly the held samples' times.
    let t_held: Vec<f64> = rows.iter().filter(at_limit).map(|r| r[0]).collect();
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
    assert!((summary["parameters"]["alpha_max"].as_f64().unwrap() - 0.05).abs() <= 1e-15);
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

/// Reads `summary.json` of a run.
fn summary_of(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

/// Column `name` of `row` of a time series with `header`.
fn column<'a>(header: &'a [String], row: &'a [f64]) -> impl Fn(&str) -> f64 + 'a {
    move |name| row[header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column `{name}`"))]
}

/// The tip in W rebuilt from one row of a time series alone, by the forward kinematics written
/// from docs/model.md (tests/common/forward_kinematics.rs).
fn tip_from_row(value: &dyn Fn(&str) -> f64, h_b: f64) -> Vector3<f64> {
    let pose = ["surge", "sway", "heave", "roll", "pitch", "yaw"].map(value);
    forward_kinematics::tip_in_world(&pose, ["h", "a", "b"].map(value), h_b, ["gamma", "alpha", "l5"].map(value))
}

/// The deck pose `[surge, sway, heave, roll, pitch, yaw]` of a state.
fn pose_of(state: &gangway::State) -> [f64; 6] {
    state.deck.pose
}

/// The tip in W of a state, by the forward kinematics written from docs/model.md.
fn tip_from_state(state: &gangway::State, h_b: f64) -> Vector3<f64> {
    let gangway::PlatformCommand::Commanded { h, a, b } = state.platform else { panic!("a scenario commands its platform") };
    let g = &state.gangway;
    forward_kinematics::tip_in_world(&pose_of(state), [h.value, a.value, b.value], h_b, [g.gamma.value, g.alpha.value, g.l5.value])
}

#[test]
fn the_tip_rebuilt_from_the_time_series_is_on_the_landing_point_for_every_tracking_scheme() {
    // Forward kinematics from docs/model.md (deck pose → T origin and R_S·Rx(a)·Ry(b) → pitch axis →
    // tip), fed only the time series' columns: a scheme that tracks (level + track, locked +
    // track) puts the tip on the fixed landing point to round-off, and the reported tip error is
    // that rebuilt tip minus the landing point. A frame error in the simulation's aim cannot
    // cancel here: nothing of the simulation's kinematics is reused.
    let h_b = gangway::Parameters::default().gangway.h_b;
    let landing = Vector3::new(2.3, 0.3, 1.0);
    for (case, text) in [("track-level", SCENARIO.to_owned()), ("track-locked", SCENARIO.replace("platform = \"level\"", "platform = \"locked\""))] {
        let (dir, out) = run_scenario(case, &text);
        let summary = summary_of(&out);
        assert_eq!(summary["saturations"].as_array().unwrap().len(), 0, "{case}: nothing saturates, so the scheme claims to track");
        let (header, rows) = read_csv(&out.join("timeseries.csv"));
        let mut largest_tilt: f64 = 0.0;
        for row in &rows {
            let value = column(&header, row);
            let error = tip_from_row(&value, h_b) - landing;
            let reported = Vector3::new(value("tip_error_x"), value("tip_error_y"), value("tip_error_z"));
            assert!(error.norm() <= 1e-12, "{case} t = {}: the rebuilt tip is {error} from the landing point", value("t"));
            assert!((reported - error).norm() <= 1e-12, "{case} t = {}: reported tip error {reported} vs rebuilt {error}", value("t"));
            largest_tilt = largest_tilt.max(value("a").abs() + value("b").abs());
        }
        if case == "track-level" {
            assert!(largest_tilt > 0.03, "the platform levels against roll and pitch: {largest_tilt}");
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[test]
fn every_schemes_reported_tip_error_is_the_forward_kinematics_of_its_own_states() {
    // All five schemes on a landing point fixed on the ship, on time jets and on plain numbers:
    // each sample's tip error equals the docs/model.md forward kinematics of that sample's state minus
    // the landing point p_S + R_S·p (written here), and the two tracking schemes (full and
    // gangway-only) hold it to round-off wherever no limit applies.
    let text = SCENARIO.replace("frame = \"world\"", "frame = \"ship\"").replace("position = [2.3, 0.3, 1.0]", "position = [2.3, 0.3, 0.35]");
    let scenario = gangway::scenario::Scenario::from_toml("s.toml", &text).unwrap();
    let machine = gangway::Machine::new(scenario.parameters);
    let h_b = scenario.parameters.gangway.h_b;
    let schemes = gangway::scenario::Scheme::ALL;
    let mut tracked = [0usize; 5];
    let mut check = |index: usize, s: &gangway::scenario::Sample| {
        let (deck_position, deck_rotation) = forward_kinematics::deck_pose(&pose_of(&s.state));
        let landing = deck_position + deck_rotation * Vector3::new(2.3, 0.3, 0.35);
        let error = tip_from_state(&s.state, h_b) - landing;
        let name = schemes[index].name();
        assert!((s.tip_error - error).norm() <= 1e-12, "{name} t = {}: reported {} vs rebuilt {error}", s.state.t, s.tip_error);
        let tracks = matches!(schemes[index], gangway::scenario::Scheme::Full | gangway::scenario::Scheme::GangwayOnly);
        if tracks && s.limits.is_empty() {
            assert!(error.norm() <= 1e-12, "{name} t = {}: the rebuilt tip is {error} from the landing point", s.state.t);
            tracked[index] += 1;
        }
    };
    gangway::scenario::run_with_forces(&scenario, &machine, &schemes, &mut check).unwrap();
    gangway::scenario::run_kinematics(&scenario, &machine, &schemes, &mut check).unwrap();
    let samples = 2 * (scenario.steps as usize + 1);
    assert_eq!([tracked[2], tracked[4]], [samples, samples], "every sample of the tracking schemes was checked");
}

#[test]
fn a_locked_platform_and_a_frozen_gangway_under_the_static_load_run_as_the_scenarios_own_scheme() {
    // platform = "locked", gangway = "frozen", load = "static": T stays parallel to the deck at
    // h0, the joints keep their first values at rest, the tip error columns are that scheme's
    // (the rebuilt tip moves with the ship), and the load columns are docs/model.md's static load:
    // the total mass at the T origin, m·(g − a_T) in T with a_T the T origin's acceleration
    // (differentiated here from the deck columns), and no moment.
    let text = SCENARIO.replace("platform = \"level\"\ngangway = \"track\"", "platform = \"locked\"\ngangway = \"frozen\"\nload = \"static\"");
    assert_ne!(text, SCENARIO);
    let (dir, out) = run_scenario("locked-frozen-static", &text);
    let summary = summary_of(&out);
    assert_eq!((summary["scheme"].as_str(), summary["load"].as_str()), (Some("none"), Some("static")));
    let (header, rows) = read_csv(&out.join("timeseries.csv"));
    let p = gangway::Parameters::default();
    let g = &p.gangway;
    let h_b = g.h_b;
    let landing = Vector3::new(2.3, 0.3, 1.0);
    let first = column(&header, &rows[0]);
    let frozen = ["gamma", "alpha", "l5"].map(&first);
    let mut largest_error: f64 = 0.0;
    for row in &rows {
        let value = column(&header, row);
        let t = value("t");
        for name in ["a", "a_d", "a_dd", "b", "b_d", "b_dd", "h_d", "h_dd", "gamma_d", "gamma_dd", "alpha_d", "alpha_dd", "l5_d", "l5_dd"] {
            assert_eq!(value(name), 0.0, "t = {t}: `{name}` of a locked platform and a frozen gangway");
        }
        assert_eq!((value("h"), ["gamma", "alpha", "l5"].map(&value)), (p.h0, frozen), "t = {t}");
        // The tip error is the frozen gangway's, carried by the ship.
        let error = tip_from_row(&value, h_b) - landing;
        let reported = Vector3::new(value("tip_error_x"), value("tip_error_y"), value("tip_error_z"));
        assert!((reported - error).norm() <= 1e-12, "t = {t}: reported {reported} vs rebuilt {error}");
        largest_error = largest_error.max(error.norm());
        // The static load.
        let pose = ["surge", "sway", "heave", "roll", "pitch", "yaw"].map(&value);
        let rate = ["surge_d", "sway_d", "heave_d", "roll_d", "pitch_d", "yaw_d"].map(&value);
        let acceleration = ["surge_dd", "sway_dd", "heave_dd", "roll_dd", "pitch_dd", "yaw_dd"].map(&value);
        let (a_w, r_t) = forward_kinematics::top_origin_acceleration(&pose, &rate, &acceleration, [[p.h0, 0.0, 0.0], [0.0; 3], [0.0; 3]]);
        let mass = g.m_slew + g.m_main + g.m_tele + g.m_cyl_barrel + g.m_cyl_rod + value("m_pp");
        let expected = mass * (r_t.transpose() * (Vector3::new(0.0, 0.0, -p.g) - a_w));
        let force = Vector3::new(value("load_fx"), value("load_fy"), value("load_fz"));
        assert!((force - expected).norm() <= 1e-10 * expected.norm(), "t = {t}: static load {force} vs m·(g − a_T) {expected}");
        assert_eq!([value("load_mx"), value("load_my"), value("load_mz")], [0.0; 3], "t = {t}: the static load has no moment");
    }
    assert!(largest_error > 0.3, "without compensation the tip moves with the ship: {largest_error}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The samples of `rows` where `held` is true, and the samples the summary reports under `limit`.
fn held_and_reported(summary: &serde_json::Value, rows: &[Vec<f64>], limit: &str, held: impl Fn(&[f64]) -> bool) -> (u64, u64) {
    let spans = summary["saturations"].as_array().unwrap();
    let reported = spans.iter().filter(|s| s["limit"] == limit).map(|s| s["samples"].as_u64().unwrap()).sum();
    let times: Vec<f64> = rows.iter().filter(|r| held(r)).map(|r| r[0]).collect();
    let inside = |t: f64| {
        spans.iter().any(|s| s["limit"] == limit && s["start"].as_f64().unwrap() - 1e-9 <= t && t <= s["end"].as_f64().unwrap() + 1e-9)
    };
    assert!(times.iter().all(|t| inside(*t)), "every held sample lies in a reported span of `{limit}`");
    (times.len() as u64, reported)
}

#[test]
fn a_landing_point_inside_the_shortest_telescope_holds_l5_at_l5_min_and_is_reported() {
    // The landing point heaves to within 1.55 m of the pitch axis, inside l5_min = 1.6 m: l5 is
    // held still at l5_min for exactly the samples the summary counts, and the tip misses by
    // the shortfall, measured by the forward kinematics of the time series.
    let close = SCENARIO.replace("position = [2.3, 0.3, 1.0]", "position = [1.55, 0.0, 1.55]").replace("start_time = 1.0", "start_time = 100.0");
    let (dir, out) = run_scenario("l5-min", &close);
    let summary = summary_of(&out);
    let (header, rows) = read_csv(&out.join("timeseries.csv"));
    let at_min = |r: &[f64]| (column(&header, r)("l5") - 1.6).abs() <= 1e-12;
    let (held, reported) = held_and_reported(&summary, &rows, "l5 at l5_min", at_min);
    assert!(held > 0, "the telescope reached l5_min: {summary}");
    assert_eq!(held, reported, "every sample held at l5_min is counted");
    let h_b = gangway::Parameters::default().gangway.h_b;
    for row in rows.iter().filter(|r| at_min(r)) {
        let value = column(&header, row);
        assert_eq!([value("l5_d"), value("l5_dd")], [0.0, 0.0], "held still at the limit");
        let miss = (tip_from_row(&value, h_b) - Vector3::new(1.55, 0.0, 1.55)).norm();
        assert!(miss > 0.0 && miss < 0.1, "t = {}: the tip misses by the shortfall, {miss} m", value("t"));
    }
    assert!(rows.iter().all(|r| column(&header, r)("l5") >= 1.6));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_person_walking_beyond_the_tip_is_held_at_the_tip_and_reported() {
    // The walk ends 3 m out, beyond l5 ≈ 2.3 m: from where the person reaches the tip on, l_pp
    // follows l5 with its rate and acceleration, for exactly the samples the summary counts.
    let far = SCENARIO.replace("end = 2.0", "end = 3.0");
    let (dir, out) = run_scenario("person-at-tip", &far);
    let summary = summary_of(&out);
    let (header, rows) = read_csv(&out.join("timeseries.csv"));
    let at_tip = |r: &[f64]| {
        let value = column(&header, r);
        value("l_pp") == value("l5") && value("t") > 1.0
    };
    let (held, reported) = held_and_reported(&summary, &rows, "person held at the tip (l_pp = l5)", at_tip);
    assert!(held > 100, "the person reached the tip: {summary}");
    assert_eq!(held, reported, "every sample with the person held at the tip is counted");
    for row in rows.iter().filter(|r| at_tip(r)) {
        let value = column(&header, row);
        assert_eq!([value("l_pp_d"), value("l_pp_dd")], [value("l5_d"), value("l5_dd")], "the person moves with the tip");
    }
    assert!(rows.iter().all(|r| column(&header, r)("l_pp") <= column(&header, r)("l5")), "never beyond the tip");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn slew_limits_that_are_reached_hold_gamma_still_and_are_reported() {
    // The sway swings the slew between about 0.04 and 0.2 rad; a range [0.06, 0.1] is reached at
    // both ends: γ is held still at each limit for exactly the samples the summary counts.
    let limited = format!("{SCENARIO}\n[parameters]\ngamma_min = 0.06\ngamma_max = 0.1\n");
    let (dir, out) = run_scenario("slew-range", &limited);
    let summary = summary_of(&out);
    let (header, rows) = read_csv(&out.join("timeseries.csv"));
    for (limit, bound) in [("gamma at gamma_min", 0.06), ("gamma at gamma_max", 0.1)] {
        let at_bound = |r: &[f64]| (column(&header, r)("gamma") - bound).abs() <= 1e-12;
        let (held, reported) = held_and_reported(&summary, &rows, limit, at_bound);
        assert!(held > 0, "`{limit}` reached: {summary}");
        assert_eq!(held, reported, "every sample at `{limit}` is counted");
        for row in rows.iter().filter(|r| at_bound(r)) {
            let value = column(&header, row);
            assert_eq!([value("gamma_d"), value("gamma_dd")], [0.0, 0.0], "held still at `{limit}`");
        }
    }
    assert!(rows.iter().all(|r| (0.06 - 1e-12..=0.1 + 1e-12).contains(&column(&header, r)("gamma"))));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_inverted_deck_and_an_unwritable_output_stop_the_run_and_write_nothing() {
    // A deck rolled by 1.6 rad (beyond a right angle) cannot be levelled: the run stops with that
    // reason, not with a leg or reach error.
    let inverted = SCENARIO.replace("roll = [{ amplitude_deg = 3.0, period = 8.0, phase_deg = 30.0 }]", "roll = [{ constant = 1.6 }]");
    assert_ne!(inverted, SCENARIO);
    refused("inverted", &inverted, "the deck is tilted by 90° or more: the platform cannot level");
    // An output directory below a regular file cannot be made: an error naming it, the file
    // left as it was, nothing beside it.
    let dir = scratch("unwritable");
    let file = dir.join("scenario.toml");
    std::fs::write(&file, SCENARIO).unwrap();
    let blocker = dir.join("blocker");
    std::fs::write(&blocker, "a file").unwrap();
    let out = blocker.join("out");
    let run = gangway(&["run", file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(!run.status.success(), "a run into a path below a file succeeded");
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("blocker"), "the error names the place: {stderr}");
    assert_eq!(std::fs::read_to_string(&blocker).unwrap(), "a file");
    let mut left: Vec<String> = std::fs::read_dir(&dir).unwrap().flatten().map(|e| e.file_name().to_string_lossy().into_owned()).collect();
    left.sort();
    assert_eq!(left, ["blocker", "scenario.toml"], "nothing else was written");
    std::fs::remove_dir_all(&dir).unwrap();
}
