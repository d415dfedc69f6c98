//! Scenarios on the hexapod (platform_kind = "6ups"): the shipped transfer-hexapod.toml holds
//! its top platform still in the world, the tip on the landing point; the time series, summary,
//! duty and plots name six legs and agree with `gangway solve`; a hold beyond the strokes is
//! reduced and reported; `platform = "hold"` for the 3UPU/UP is refused naming the kind.

use crate::common;

use crate::forward_kinematics;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::{path, scratch};
use nalgebra::{Matrix3, Vector3};

fn gangway(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gangway")).args(args).output().expect("the binary runs")
}

/// The shipped hexapod transfer, shortened to 12 s with the person walking from 1 s.
fn short_transfer() -> String {
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("models/scenarios/transfer-hexapod.toml")).unwrap();
    assert!(text.contains("duration = 60.0") && text.contains("start_time = 10.0"));
    text.replace("duration = 60.0", "duration = 12.0").replace("start_time = 10.0", "start_time = 1.0")
}

fn run_scenario(case: &str, text: &str) -> (PathBuf, PathBuf) {
    let dir = scratch("hexapod-run", case);
    let file = dir.join("scenario.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.join("out");
    let run = gangway(&["run", path(&file), "--out", path(&out)]);
    assert!(run.status.success(), "{case}: {}", String::from_utf8_lossy(&run.stderr));
    (dir, out)
}

fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(str::to_owned).collect();
    (header, lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect())
}

fn summary_of(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
}

fn column<'a>(header: &'a [String], row: &'a [f64]) -> impl Fn(&str) -> f64 + 'a {
    move |name| row[header.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column `{name}`"))]
}

const LEGS: [&str; 6] = ["F_leg1", "F_leg2", "F_leg3", "F_leg4", "F_leg5", "F_leg6"];

#[test]
fn the_held_hexapod_keeps_its_top_platform_still_in_the_world_and_the_tip_on_the_landing_point() {
    // Forward kinematics from docs/model.md fed only the time series' columns (deck pose, tx, ty,
    // h, a, b, c, the joints): T stays at (0, 0, h0) in W with W's axes, the tip on the landing
    // point, while the legs take up the deck's motion; the gangway, on a still base, does not slew.
    let (dir, out) = run_scenario("transfer", &short_transfer());
    let summary = summary_of(&out);
    assert_eq!(summary["scheme"], "full");
    assert_eq!(summary["parameters"]["platform_kind"], "6ups");
    assert_eq!(summary["saturations"].as_array().unwrap().len(), 0, "the strokes hold the sea");
    let h_b = gangway::Parameters::default().gangway.h_b;
    let landing = Vector3::new(2.3, 0.3, 1.0);
    let (header, rows) = read_csv(&out.join("timeseries.csv"));
    for name in LEGS.iter().chain(&["l_leg1", "l_leg6", "l_leg1_d", "l_leg6_d", "tx", "ty_dd", "c_d", "l4_d"]) {
        assert!(header.iter().any(|h| h == name), "no column `{name}`");
    }
    assert!(!header.iter().any(|h| ["F1", "l1", "l1_d"].contains(&h.as_str())), "{header:?}");
    let mut heave_taken: f64 = 0.0;
    for row in &rows {
        let value = column(&header, row);
        let pose = ["surge", "sway", "heave", "roll", "pitch", "yaw"].map(&value);
        let x = ["tx", "ty", "h", "a", "b", "c"].map(&value);
        let (origin, rotation) = forward_kinematics::hexapod_top_pose(&pose, &x);
        assert!((origin - Vector3::new(0.0, 0.0, 1.2)).norm() < 1e-12, "t = {}: T's origin {origin}", value("t"));
        assert!((rotation - Matrix3::identity()).norm() < 1e-12, "t = {}: T's orientation {rotation}", value("t"));
        let tip = forward_kinematics::hexapod_tip_in_world(&pose, &x, h_b, ["gamma", "alpha", "l5"].map(&value));
        assert!((tip - landing).norm() < 1e-12, "t = {}: the tip is {} m off", value("t"), (tip - landing).norm());
        assert!(value("T1").abs() < 1e-9 && value("gamma_d").abs() < 1e-12, "t = {}: T1 = {}", value("t"), value("T1"));
        heave_taken = heave_taken.max((value("h") - 1.2).abs());
    }
    assert!(heave_taken > 0.5, "the legs take up the heave: {heave_taken}");
    // The hexapod's own compensation alone keeps the tip still: the frozen gangway meets the
    // landing point as well as the tracking one.
    for scheme in ["full", "platform-only"] {
        let error = summary["compensation"][scheme]["tip_error"]["norm"]["max"].as_f64().unwrap();
        assert!(error < 1e-12, "{scheme}: {error}");
    }
    assert!(summary["compensation"]["none"]["tip_error"]["norm"]["max"].as_f64().unwrap() > 0.5);
    // Summary, duty and plots name six legs.
    for leg in LEGS {
        assert!(summary["forces"][leg]["peak"].as_f64().unwrap().abs() > 0.0, "{leg}");
        assert_eq!(summary["duty"]["actuators"][leg]["speed"], format!("l_leg{}_d", &leg[5..]));
        assert!(out.join(format!("duty_{leg}.svg")).exists());
    }
    assert!(summary["forces"]["F1"].is_null() && summary["duty"]["actuators"]["F1"].is_null());
    let plot = std::fs::read_to_string(out.join("leg_forces.svg")).unwrap();
    assert!(LEGS.iter().all(|leg| plot.contains(leg)), "leg_forces.svg names six legs");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_hexapod_runs_forces_are_gangway_solves_on_the_same_states() {
    // The time series' input columns, solved again by `gangway solve` with the scenario's
    // parameters, give its output columns to the bit.
    let (dir, out) = run_scenario("solve", &short_transfer());
    let (header, rows) = read_csv(&out.join("timeseries.csv"));
    let inputs = gangway::io::input_columns_of(gangway::machine::PlatformKind::Hexapod);
    let outputs = gangway::io::HEXAPOD_OUTPUT_COLUMNS;
    let picked: Vec<&Vec<f64>> = rows.iter().step_by(37).collect();
    let mut states = inputs.join(",") + "\n";
    for row in &picked {
        let value = column(&header, row);
        states += &(inputs.iter().map(|name| format!("{:?}", value(name))).collect::<Vec<_>>().join(",") + "\n");
    }
    std::fs::write(dir.join("states.csv"), states).unwrap();
    std::fs::write(dir.join("p.toml"), "platform_kind = \"6ups\"\nh0 = 1.2\nleg_min = 0.40\nleg_max = 2.05\n").unwrap();
    let run = gangway(&["solve", "--params", path(&dir.join("p.toml")), "--states", path(&dir.join("states.csv")), "--out", path(&dir.join("forces.csv"))]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let (solved_header, solved) = read_csv(&dir.join("forces.csv"));
    assert_eq!(solved_header, outputs);
    for (row, again) in picked.iter().zip(&solved) {
        let value = column(&header, row);
        for (name, x) in outputs.iter().zip(again) {
            assert_eq!(value(name), *x, "t = {}: `{name}`", value("t"));
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_hold_beyond_the_strokes_is_reduced_towards_rest_and_reported() {
    // Legs of at most 1.7 m cannot hold T still against the crests of the heave: the hold is
    // reduced there, the legs stay within their strokes, and the spans are reported.
    let text = short_transfer().replace("leg_max = 2.05", "leg_max = 1.7");
    let (dir, out) = run_scenario("stroke", &text);
    let summary = summary_of(&out);
    let spans = summary["saturations"].as_array().unwrap();
    assert!(!spans.is_empty() && spans.iter().all(|s| s["limit"] == "hold reduced to keep the legs in their strokes"), "{spans:?}");
    let (header, rows) = read_csv(&out.join("timeseries.csv"));
    let longest = rows.iter().flat_map(|row| (1..=6).map(|i| column(&header, row)(&format!("l_leg{i}")))).fold(0.0, f64::max);
    assert!(longest <= 1.7 && longest > 1.69, "longest leg {longest} m");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_levelling_hexapod_runs_its_own_scheme_levelled() {
    // `platform = "level"` on the hexapod: tx = ty = c = 0 in every row, a and b level z_T, and
    // the tracking gangway still meets the landing point.
    let text = short_transfer().replace("platform = \"hold\"", "platform = \"level\"").replace("h0 = 1.2", "h0 = 1.0");
    let (dir, out) = run_scenario("level", &text);
    let (header, rows) = read_csv(&out.join("timeseries.csv"));
    for row in &rows {
        let value = column(&header, row);
        assert_eq!([value("tx"), value("ty"), value("c"), value("h")], [0.0, 0.0, 0.0, 1.0]);
        let pose = ["surge", "sway", "heave", "roll", "pitch", "yaw"].map(&value);
        let x = ["tx", "ty", "h", "a", "b", "c"].map(&value);
        let (_, rotation) = forward_kinematics::hexapod_top_pose(&pose, &x);
        assert!((rotation.column(2) - Vector3::z()).norm() < 1e-12, "z_T is vertical");
        let tip = forward_kinematics::hexapod_tip_in_world(&pose, &x, gangway::Parameters::default().gangway.h_b, ["gamma", "alpha", "l5"].map(&value));
        assert!((tip - Vector3::new(2.3, 0.3, 1.0)).norm() < 1e-12);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn platform_hold_for_the_3upu_up_is_refused_naming_the_kind_and_writes_nothing() {
    let text = short_transfer().replace("platform_kind = \"6ups\"\n", "");
    let dir = scratch("hexapod-run", "refused");
    let file = dir.join("scenario.toml");
    std::fs::write(&file, &text).unwrap();
    let run = gangway(&["run", path(&file), "--out", path(&dir.join("out"))]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success());
    let line = text.lines().position(|l| l.starts_with("platform = ")).unwrap() + 1;
    assert!(stderr.contains(&format!("scenario.toml:{line}: `platform = \"hold\"`")), "{stderr}");
    assert!(stderr.contains("the 3upu-up platform (platform_kind) cannot move so"), "{stderr}");
    assert!(!dir.join("out").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
