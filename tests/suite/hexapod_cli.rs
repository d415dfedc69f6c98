//! `gangway solve` and `gangway params` on the hexapod (platform_kind = "6ups"): the contract's
//! columns in order against the library, `--platform hold`, and every refusal of a motion one
//! platform kind cannot make: a clear error naming what and where, a non-zero exit, no output.

use crate::common;

use std::path::Path;
use std::process::{Command, Output};

use common::{path, scratch};
use gangway::machine::PlatformKind;
use gangway::{DeckMotion, GangwayState, LoadModel, Machine, Parameters, PlatformCommand, State, Trajectory};

const HEXAPOD: &str = "platform_kind = \"6ups\"\n";

fn gangway(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gangway")).args(args).output().expect("the binary runs")
}

/// Runs `solve` in a fresh directory with `states`, an optional parameter file and extra
/// arguments; returns the run and the directory.
fn solve(case: &str, states: &str, parameters: Option<&str>, extra: &[&str]) -> (Output, std::path::PathBuf) {
    let dir = scratch("hexapod-cli", case);
    let (input, output) = (dir.join("in.csv"), dir.join("out.csv"));
    std::fs::write(&input, states).unwrap();
    let mut args = vec!["solve", "--states", path(&input), "--out", path(&output)];
    let file = dir.join("p.toml");
    if let Some(text) = parameters {
        std::fs::write(&file, text).unwrap();
        args.extend(["--params", path(&file)]);
    }
    args.extend(extra);
    (gangway(&args), dir)
}

/// The rows of a CSV file: its header and its numbers.
fn read_rows(file: &Path) -> (String, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(file).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_owned();
    (header, lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect())
}

/// `solve` refused: a non-zero exit, every one of `expected` in its message, and nothing left
/// in the directory but the inputs.
fn refused(case: &str, states: &str, parameters: Option<&str>, extra: &[&str], expected: &[&str]) {
    let (run, dir) = solve(case, states, parameters, extra);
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

/// The values of one output row in the contract's order, from the library.
fn expected_row(machine: &Machine, state: &State) -> Vec<f64> {
    let f = machine.solve(state, LoadModel::Full).unwrap();
    let mut row = vec![f.t, f.T1, f.T2, f.F4, f.F5, f.F_pp];
    row.extend(f.legs.iter());
    row.extend(f.leg_lengths.iter());
    row.extend([f.load.force.x, f.load.force.y, f.load.force.z, f.load.moment.x, f.load.moment.y, f.load.moment.z]);
    row.into_iter().map(|x| x + 0.0).collect()
}

const HEADER: &str = "t,T1,T2,F4,F5,F_pp,F_leg1,F_leg2,F_leg3,F_leg4,F_leg5,F_leg6,l_leg1,l_leg2,l_leg3,l_leg4,l_leg5,l_leg6,load_fx,load_fy,load_fz,load_mx,load_my,load_mz";

#[test]
fn hexapod_solve_writes_six_legs_in_the_contract_order_and_the_librarys_numbers() {
    // tx, ty and c with their rates beside h, a, b: the platform commanded in six coordinates.
    let states = "\
t,gamma,alpha,l5,l_pp,m_pp,heave,roll_d,a,a_d,b,h,tx,tx_d,tx_dd,ty,c,c_dd
0.0,0.3,0.1,2.2,1.0,80,0.3,0.1,0.02,0.1,-0.03,0.66,0.02,0.1,-0.3,-0.01,0.05,0.2
0.1,0.0,-0.05,1.9,0.0,0,0.0,0.0,0.0,0.0,0.0,0.65,0.0,0.0,0.0,0.0,0.0,0.0
";
    let (run, dir) = solve("columns", states, Some(HEXAPOD), &[]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let (header, rows) = read_rows(&dir.join("out.csv"));
    assert_eq!(header, HEADER);
    let machine = Machine::new(Parameters { platform_kind: PlatformKind::Hexapod, ..Parameters::default() });
    let gangway = GangwayState { gamma: [0.3, 0.0, 0.0].into(), alpha: [0.1, 0.0, 0.0].into(), l5: [2.2, 0.0, 0.0].into(), l_pp: [1.0, 0.0, 0.0].into(), m_pp: 80.0 };
    let state = State {
        t: 0.0,
        deck: DeckMotion { pose: [0.0, 0.0, 0.3, 0.0, 0.0, 0.0], rate: [0.0, 0.0, 0.0, 0.1, 0.0, 0.0], acceleration: [0.0; 6] },
        platform: PlatformCommand::CommandedPose {
            tx: [0.02, 0.1, -0.3].into(),
            ty: Trajectory::at_rest(-0.01),
            h: Trajectory::at_rest(0.66),
            a: [0.02, 0.1, 0.0].into(),
            b: Trajectory::at_rest(-0.03),
            c: [0.05, 0.0, 0.2].into(),
        },
        gangway,
    };
    assert_eq!(rows[0], expected_row(&machine, &state), "the CSV holds the library's values exactly");
    assert_eq!(rows.len(), 2);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn hexapod_solve_levels_without_a_and_holds_with_platform_hold() {
    // Without `a` the hexapod levels (tx = ty = c = 0); with --platform hold it holds T still in
    // the world, so its legs take up the deck's heave while the gangway sees a still base.
    let states = "gamma,alpha,l5,heave,pitch,roll\n0.2,0.1,2.2,0.05,0.03,-0.02\n";
    let machine = Machine::new(Parameters { platform_kind: PlatformKind::Hexapod, ..Parameters::default() });
    let gangway = GangwayState { gamma: [0.2, 0.0, 0.0].into(), alpha: [0.1, 0.0, 0.0].into(), l5: [2.2, 0.0, 0.0].into(), ..Default::default() };
    let deck = DeckMotion { pose: [0.0, 0.0, 0.05, -0.02, 0.03, 0.0], rate: [0.0; 6], acceleration: [0.0; 6] };
    for (case, extra, platform) in [
        ("level", &[][..], PlatformCommand::Level { h: Trajectory::at_rest(0.65) }),
        ("hold", &["--platform", "hold"][..], PlatformCommand::Hold),
    ] {
        let (run, dir) = solve(case, states, Some(HEXAPOD), extra);
        assert!(run.status.success(), "{case}: {}", String::from_utf8_lossy(&run.stderr));
        let (header, rows) = read_rows(&dir.join("out.csv"));
        assert_eq!(header, HEADER);
        let state = State { t: 0.0, deck, platform, gangway };
        assert_eq!(rows[0], expected_row(&machine, &state), "{case}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[test]
fn params_reports_the_platform_kind_and_the_hexapods_dimensions_for_either_kind() {
    let dir = scratch("hexapod-cli", "params");
    let file = dir.join("p.toml");
    for (text, kind) in [("hex_r_top = 0.35\n", "3upu-up"), ("platform_kind = \"6ups\"\nhex_r_top = 0.35\n", "6ups")] {
        std::fs::write(&file, text).unwrap();
        let run = gangway(&["params", "--params", path(&file)]);
        assert!(run.status.success());
        let json: serde_json::Value = serde_json::from_slice(&run.stdout).unwrap();
        assert_eq!(json["platform_kind"], kind);
        assert_eq!(json["hex_r_top"].as_f64(), Some(0.35));
        for (key, default) in [("hex_r_base", 0.5), ("hex_beta_base_deg", 20.0), ("hex_beta_top_deg", 20.0)] {
            assert_eq!(json[key].as_f64(), Some(default), "{key}");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn hexapod_coordinates_for_the_3upu_up_are_refused_naming_the_kind() {
    for column in ["tx", "ty_d", "c"] {
        let states = format!("gamma,alpha,l5,a,{column}\n0,0,2.2,0,0\n");
        refused(column, &states, None, &[], &["in.csv: header", &format!("column `{column}` is a coordinate of the 6ups hexapod"), "the 3upu-up platform"]);
    }
}

#[test]
fn platform_hold_for_the_3upu_up_is_refused_naming_the_kind() {
    refused("hold-3upu", "gamma,alpha,l5\n0,0,2.2\n", None, &["--platform", "hold"], &["--platform hold", "the 3upu-up platform (platform_kind) cannot move so"]);
    refused("hold-unknown", "gamma,alpha,l5\n0,0,2.2\n", Some(HEXAPOD), &["--platform", "level"], &["invalid value 'level'"]);
}

#[test]
fn platform_hold_with_a_platform_column_is_refused_naming_the_column() {
    for column in ["h", "a", "b_dd", "tx", "c_d"] {
        let states = format!("gamma,alpha,l5,{column}\n0,0,2.2,0\n");
        refused(&format!("hold-{column}"), &states, Some(HEXAPOD), &["--platform", "hold"], &[&format!("column `{column}` with --platform hold")]);
    }
}

#[test]
fn hexapod_coordinates_without_a_are_refused_since_the_platform_then_levels() {
    for column in ["tx", "ty", "c_dd"] {
        let states = format!("gamma,alpha,l5,{column}\n0,0,2.2,0\n");
        refused(&format!("orphan-{column}"), &states, Some(HEXAPOD), &[], &[&format!("column `{column}` without `a`")]);
    }
}

#[test]
fn a_hexapod_leg_outside_its_stroke_names_the_row_and_the_leg() {
    // Shifted 0.25 m towards −x, legs 1 and 2 (base joints at ∓10°) are the longest: leg 1 is named.
    let states = "gamma,alpha,l5,a,tx\n0,0,2.2,0,0\n0,0,2.2,0,-0.25\n";
    refused("stroke", states, Some(HEXAPOD), &[], &["line 3 (row 2)", "leg 1 is", "outside its stroke [0.55, 0.8] m"]);
    // Held on a deck that heaves 0.3 m, every leg shortens out of its stroke.
    refused("held-stroke", "gamma,alpha,l5,heave\n0,0,2.2,0.3\n", Some(HEXAPOD), &["--platform", "hold"], &["line 2 (row 1)", "leg 1 is", "outside its stroke"]);
}

#[test]
fn a_hexapod_that_cannot_stand_at_rest_is_refused_naming_its_parameters() {
    let states = "gamma,alpha,l5\n0,0,2.2\n";
    refused("coincident", states, Some("platform_kind = \"6ups\"\nhex_beta_base_deg = 0\n"), &[], &["p.toml:2", "`hex_beta_base_deg`", "coincide"]);
    refused("stroke-at-rest", states, Some("platform_kind = \"6ups\"\nleg_max = 0.7\n"), &[], &["p.toml:2", "`leg_min`", "the legs at rest are"]);
    refused("kind", states, Some("platform_kind = \"stewart\"\n"), &[], &["p.toml:1", "`platform_kind`", "unknown platform kind `stewart`"]);
}
