//! The `gangway` command line: a round trip on a small CSV against the library, `params`, and
//! every bad input: a clear error naming the place, a non-zero exit, and no output file.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use gangway::{DeckMotion, GangwayState, LoadModel, Machine, Parameters, PlatformCommand, State};

fn scratch(case: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gangway-cli-{}-{case}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn gangway(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gangway")).args(args).output().expect("the binary runs")
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

const STATES: &str = "\
t,gamma,alpha,l5,l_pp,m_pp,roll,roll_d,roll_dd,heave,heave_dd,pitch_d,gamma_d,alpha_dd,l_pp_d
0.0,0.3,0.1,2.2,1.0,80,0.05,0.1,-0.2,0.3,0.5,0.02,0.05,0.1,0.8
0.1,0.31,0.1,2.2,1.08,80,0.06,0.09,-0.2,0.32,0.4,0.02,0.05,0.1,0.8
0.2,0.0,-0.05,1.9,0.0,0,0.0,0.0,0.0,0.0,0.0,0.0,0.0,0.0,0.0
";

#[test]
fn solve_round_trip_matches_the_library() {
    let dir = scratch("round-trip");
    let (input, output) = (dir.join("in.csv"), dir.join("out.csv"));
    std::fs::write(&input, STATES).unwrap();
    let run = gangway(&["solve", "--states", path(&input), "--out", path(&output), "--load", "full"]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let text = std::fs::read_to_string(&output).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,T1,T2,F4,F5,F_pp,F1,F2,F3,l1,l2,l3,load_fx,load_fy,load_fz,load_mx,load_my,load_mz"));
    let machine = Machine::new(Parameters::default());
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 3);
    // Row 1 by hand: the same state through the library.
    let state = State {
        t: 0.0,
        deck: DeckMotion {
            pose: [0.0, 0.0, 0.3, 0.05, 0.0, 0.0],
            rate: [0.0, 0.0, 0.0, 0.1, 0.02, 0.0],
            acceleration: [0.0, 0.0, 0.5, -0.2, 0.0, 0.0],
        },
        platform: PlatformCommand::Level { h: [0.65, 0.0, 0.0].into() },
        gangway: GangwayState {
            gamma: [0.3, 0.05, 0.0].into(),
            alpha: [0.1, 0.0, 0.1].into(),
            l5: [2.2, 0.0, 0.0].into(),
            l_pp: [1.0, 0.8, 0.0].into(),
            m_pp: 80.0,
        },
    };
    let f = machine.solve(&state, LoadModel::Full).unwrap();
    let expected = [
        f.t, f.T1, f.T2, f.F4, f.F5, f.F_pp, f.legs[0], f.legs[1], f.legs[2], f.leg_lengths[0], f.leg_lengths[1], f.leg_lengths[2],
        f.load.force.x, f.load.force.y, f.load.force.z, f.load.moment.x, f.load.moment.y, f.load.moment.z,
    ];
    for (got, want) in rows[0].iter().zip(expected) {
        assert_eq!(*got, want + 0.0, "the CSV holds the library's values exactly");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn params_prints_the_resolved_set_as_json() {
    let dir = scratch("params");
    let file = dir.join("p.toml");
    std::fs::write(&file, "h0 = 0.7\nm_main = 30.5\n").unwrap();
    let run = gangway(&["params", "--params", path(&file)]);
    assert!(run.status.success());
    let json: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
    assert_eq!(json["h0"], 0.7);
    assert_eq!(json["m_main"], 30.5);
    assert_eq!(json["r_top"], 0.4);
    assert_eq!(json["leg_angles_deg"], serde_json::json!([-150.0, -30.0, 90.0]));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Runs `solve` on `states` (and an optional parameter file) and expects a failure whose
/// message contains every one of `expected`, with no file left in the directory but the inputs.
fn refused(case: &str, states: &str, parameters: Option<&str>, expected: &[&str]) {
    let dir = scratch(case);
    let (input, output) = (dir.join("in.csv"), dir.join("out.csv"));
    std::fs::write(&input, states).unwrap();
    let mut args = vec!["solve".to_owned(), "--states".into(), path(&input).into(), "--out".into(), path(&output).into()];
    if let Some(text) = parameters {
        let file = dir.join("p.toml");
        std::fs::write(&file, text).unwrap();
        args.extend(["--params".to_owned(), path(&file).to_owned()]);
    }
    let run = Command::new(env!("CARGO_BIN_EXE_gangway")).args(&args).output().unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success(), "{case}: accepted");
    for e in expected {
        assert!(stderr.contains(e), "{case}: `{e}` missing from: {stderr}");
    }
    let mut left: Vec<String> = std::fs::read_dir(&dir).unwrap().flatten().map(|e| e.file_name().to_string_lossy().into_owned()).collect();
    left.sort();
    assert!(left.iter().all(|n| n == "in.csv" || n == "p.toml"), "{case}: left behind {left:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_leg_outside_its_stroke_names_the_row_and_the_leg() {
    refused("stroke", "gamma,alpha,l5,h\n0,0,2.2,0.65\n0,0,2.2,0.9\n", None, &["line 3 (row 2)", "leg 1", "outside its stroke"]);
}

#[test]
fn l5_outside_its_range_is_refused() {
    refused("l5", "gamma,alpha,l5\n0,0,3.5\n", None, &["row 1", "l5 = 3.5 m is outside [1.6, 2.8]"]);
}

#[test]
fn a_singular_actuator_jacobian_is_refused() {
    // Two legs at the same angle: two identical rows of J_q.
    refused("singular", "gamma,alpha,l5\n0,0,2.2\n", Some("leg_angles_deg = [0, 0, 90]\n"), &["row 1", "singular", "above 1e12"]);
}

#[test]
fn a_non_finite_value_is_refused() {
    refused("nan", "gamma,alpha,l5\n0,NaN,2.2\n", None, &["line 2 (row 1)", "column `alpha`", "non-finite value `NaN`"]);
}

#[test]
fn a_malformed_number_names_row_and_column() {
    refused("malformed", "gamma,alpha,l5,roll\n0,0,2.2,0\n0,0,2.2,0.1x\n", None, &["line 3 (row 2)", "column `roll`", "malformed number `0.1x`"]);
}

#[test]
fn a_missing_required_column_is_refused() {
    refused("missing", "gamma,l5\n0,2.2\n", None, &["missing required column `alpha`"]);
}

#[test]
fn an_unknown_column_is_refused() {
    refused("unknown", "gamma,alpha,l5,speed\n0,0,2.2,3\n", None, &["unknown column `speed` (column 4)"]);
}

#[test]
fn a_duplicate_column_is_refused() {
    refused("duplicate", "gamma,alpha,l5,alpha\n0,0,2.2,0\n", None, &["duplicate column `alpha`"]);
}

#[test]
fn an_unreadable_file_is_refused() {
    let dir = scratch("unreadable");
    let output = dir.join("out.csv");
    let run = gangway(&["solve", "--states", path(&dir.join("absent.csv")), "--out", path(&output)]);
    assert!(!run.status.success());
    assert!(String::from_utf8_lossy(&run.stderr).contains("absent.csv"));
    assert!(!output.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_bad_parameter_file_is_refused_with_the_key_named() {
    refused("unknown-key", "gamma,alpha,l5\n0,0,2.2\n", Some("h0 = 0.65\nmass = 3\n"), &["p.toml:2: unknown parameter `mass`"]);
    refused("negative-mass", "gamma,alpha,l5\n0,0,2.2\n", Some("m_top = -1\n"), &["parameter `m_top`: must not be negative"]);
    refused("stroke-order", "gamma,alpha,l5\n0,0,2.2\n", Some("leg_min = 0.8\nleg_max = 0.7\n"), &["leg_min = 0.8 is not below leg_max = 0.7"]);
}

#[test]
fn the_person_off_the_gangway_and_a_negative_mass_are_refused() {
    refused("person", "gamma,alpha,l5,l_pp\n0,0,2.2,2.5\n", None, &["row 1", "l_pp = 2.5 m is outside [0, l5 = 2.2]"]);
    refused("mass", "gamma,alpha,l5,m_pp\n0,0,2.2,-3\n", None, &["row 1", "m_pp = -3 kg is negative"]);
}

fn solve_csv(case: &str, states: &str, extra: &[&str]) -> Vec<Vec<f64>> {
    let dir = scratch(case);
    let (input, output) = (dir.join("in.csv"), dir.join("out.csv"));
    std::fs::write(&input, states).unwrap();
    let mut args = vec!["solve", "--states", path(&input), "--out", path(&output)];
    args.extend_from_slice(extra);
    let run = gangway(&args);
    assert!(run.status.success(), "{case}: {}", String::from_utf8_lossy(&run.stderr));
    let text = std::fs::read_to_string(&output).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    text.lines().skip(1).map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect()
}

#[test]
fn a_commanded_platform_without_b_or_h_uses_b_zero_and_h0() {
    // `a` present with `b` absent means b = 0; a missing `h` is h0.
    let rows = solve_csv("commanded", "gamma,alpha,l5,a,a_d,roll\n0.2,0.05,2.2,0.03,0.01,0.04\n", &[]);
    let machine = Machine::new(Parameters::default());
    let state = State {
        t: 0.0,
        deck: DeckMotion { pose: [0.0, 0.0, 0.0, 0.04, 0.0, 0.0], rate: [0.0; 6], acceleration: [0.0; 6] },
        platform: PlatformCommand::Commanded { h: [0.65, 0.0, 0.0].into(), a: [0.03, 0.01, 0.0].into(), b: [0.0; 3].into() },
        gangway: GangwayState { gamma: [0.2, 0.0, 0.0].into(), alpha: [0.05, 0.0, 0.0].into(), l5: [2.2, 0.0, 0.0].into(), ..Default::default() },
    };
    let f = machine.solve(&state, LoadModel::Full).unwrap();
    assert_eq!(rows[0][6..9], f.legs.map(|x| x + 0.0));
}

#[test]
fn stroke_and_range_limits_are_inclusive() {
    let rows = solve_csv("limits", "gamma,alpha,l5,l_pp\n0,0,2.8,2.8\n0,0,1.6,0\n", &[]);
    assert_eq!(rows.len(), 2);
}

#[test]
fn the_load_model_is_selectable() {
    // On a heaving, rolling deck the three load models give three different loads; the static
    // one has no moment.
    let states = "gamma,alpha,l5,l_pp,m_pp,heave_dd,roll,roll_dd\n0.3,0.1,2.2,1.2,80,1.5,0.05,0.3\n";
    let full = solve_csv("load-full", states, &["--load", "full"]);
    let cog = solve_csv("load-cog", states, &["--load", "equivalent-cog"]);
    let point = solve_csv("load-static", states, &["--load", "static"]);
    assert_eq!(full[0][1..6], cog[0][1..6], "the gangway's own forces do not depend on the load model");
    assert_ne!(full[0][12..18], cog[0][12..18]);
    assert_ne!(full[0][12..18], point[0][12..18]);
    assert_eq!(point[0][15..18], [0.0, 0.0, 0.0]);
}

#[test]
fn a_malformed_parameter_file_and_a_short_row_are_refused() {
    refused("params-syntax", "gamma,alpha,l5\n0,0,2.2\n", Some("h0 = = 1\n"), &["p.toml", "line 1"]);
    refused("short-row", "gamma,alpha,l5\n0,0,2.2\n0,0\n", None, &["line 3 (row 2)", "2 fields where the header has 3"]);
}
