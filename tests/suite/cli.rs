//! The `gangway` command line: a round trip on a small CSV against the library, `params`, and
//! every bad input: a clear error naming the place, a non-zero exit, and no output file.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use gangway::{DeckMotion, GangwayState, LoadModel, Machine, Parameters, PlatformCommand, State};

use crate::load_models;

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
    // Numbers printed and parsed back are compared to a tolerance, not to the bit.
    let close = |key: &str, expected: f64| {
        let got = json[key].as_f64().unwrap_or_else(|| panic!("`{key}` is not a number: {json}"));
        assert!((got - expected).abs() <= 1e-15 * expected.abs(), "`{key}` = {got}, expected {expected}");
    };
    close("h0", 0.7);
    close("m_main", 30.5);
    close("r_top", 0.4);
    let angles: Vec<f64> = json["leg_angles_deg"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    assert_eq!(angles.len(), 3);
    for (got, expected) in angles.iter().zip([-150.0, -30.0, 90.0]) {
        assert!((got - expected).abs() <= 1e-13, "leg_angles_deg {angles:?}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Runs `solve` on `states` (and an optional parameter file) and expects a failure whose
/// message contains every one of `expected`, with no file left in the directory but the inputs.
fn refused(case: &str, states: &str, parameters: Option<&str>, expected: &[&str]) {
    refused_bytes(case, states.as_bytes(), parameters, expected);
}

/// [`refused`] for input that need not be text.
fn refused_bytes(case: &str, states: &[u8], parameters: Option<&str>, expected: &[&str]) {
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
fn an_error_names_the_line_the_row_is_on_after_empty_lines_and_in_windows_line_ends() {
    // Line 5 after two empty lines; line 4 of a file with \r\n line ends (each record's line,
    // not the count of line ends read before it); line 5 after a quoted header field spanning
    // two lines.
    refused("after-empty-lines", "gamma,alpha,l5,roll\n0,0,2.2,0\n\n\n0,0,2.2,0.1x\n", None, &["line 5 (row 2)", "column `roll`"]);
    refused("crlf", "gamma,alpha,l5,roll\r\n0,0,2.2,0\r\n0,0,2.2,0\r\n0,0,2.2,x\r\n", None, &["line 4 (row 3)", "malformed number `x`"]);
    // A quoted header field spanning two lines is no column name: refused, its column named.
    refused("quoted", "gamma,\"alpha\",l5,\"ro\nll\"\n0,0,2.2,0\n0,0,2.2,0\n0,0,2.2,1.6\n", None, &["line 1 is not a CSV header: column 4"]);
    refused("quoted-header", "gamma,\"alpha\",l5,\"roll\"\n0,0,2.2,0\n0,0,2.2,0\n0,0,2.2,1.6x\n", None, &["line 4 (row 3)", "column `roll`"]);
    refused("quoted-rows", "gamma,alpha,l5,roll\n\"0\",0,2.2,0\n0,\"0\",2.2,\" 0.1 \"\n0,0,\"2.2\",y\n", None, &["line 4 (row 3)", "malformed number `y`"]);
}

#[test]
fn l5_outside_its_range_is_refused() {
    refused("l5", "gamma,alpha,l5\n0,0,3.5\n", None, &["row 1", "l5 = 3.5 m is outside [1.6, 2.8]"]);
}

#[test]
fn a_singular_actuator_jacobian_is_refused() {
    // Two legs at the same angle: two identical rows of J_q. A parameter file cannot say so any
    // more (legs closer than 10° are no platform: refused with the key, line and range) ...
    refused("singular", "gamma,alpha,l5\n0,0,2.2\n", Some("leg_angles_deg = [0, 0, 90]\n"), &["p.toml:1", "leg_angles_deg", "legs 1 and 2 are 0° apart", "[10, 180]"]);
    // ... and the solve still refuses the singular J_q of parameters built in code.
    let machine = Machine::new(Parameters { leg_angles_deg: [0.0, 0.0, 90.0], ..Parameters::default() });
    let gangway = GangwayState { l5: [2.2, 0.0, 0.0].into(), ..Default::default() };
    let error = machine.solve(&State::still(0.65, gangway), LoadModel::Full).unwrap_err().to_string();
    assert!(error.contains("singular") && error.contains("above 1e12"), "{error}");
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
    // docs/model.md: a leg in [leg_min, leg_max], l5 in [l5_min, l5_max] and l_pp in [0, l5], limits
    // included. With the base and top circles of one radius and the platform level, every leg is
    // vertical and exactly h long, so h = leg_max and h = leg_min put all three legs on their
    // limits to the bit; 1e-9 m beyond either limit is refused with the leg named.
    let equal_circles = "r_base = 0.4\nr_top = 0.4\n";
    let dir = scratch("limits");
    let (input, output, parameters) = (dir.join("in.csv"), dir.join("out.csv"), dir.join("p.toml"));
    std::fs::write(&parameters, equal_circles).unwrap();
    std::fs::write(&input, "gamma,alpha,l5,l_pp,h\n0,0,2.8,2.8,0.8\n0,0,1.6,0,0.55\n").unwrap();
    let run = gangway(&["solve", "--params", path(&parameters), "--states", path(&input), "--out", path(&output)]);
    assert!(run.status.success(), "limits refused: {}", String::from_utf8_lossy(&run.stderr));
    let text = std::fs::read_to_string(&output).unwrap();
    let rows: Vec<Vec<f64>> = text.lines().skip(1).map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 2);
    for (row, length) in rows.iter().zip([0.8, 0.55]) {
        for leg in &row[9..12] {
            assert!((leg - length).abs() <= 1e-15, "legs {:?}, expected {length} m each", &row[9..12]);
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
    let nine = |h: &str| format!("gamma,alpha,l5,h\n0,0,2.2,0.65\n0,0,2.2,{h}\n");
    refused("leg-max", &nine("0.800000001"), Some(equal_circles), &["line 3 (row 2)", "leg 1 is 0.800000001 m long, outside its stroke [0.55, 0.8] m"]);
    refused("leg-min", &nine("0.549999999"), Some(equal_circles), &["line 3 (row 2)", "leg 1 is 0.549999999 m long, outside its stroke [0.55, 0.8] m"]);
    refused("l5-max", "gamma,alpha,l5\n0,0,2.800000001\n", None, &["row 1", "l5 = 2.800000001 m is outside [1.6, 2.8] m"]);
    refused("l5-min", "gamma,alpha,l5\n0,0,1.599999999\n", None, &["row 1", "l5 = 1.599999999 m is outside [1.6, 2.8] m"]);
    refused("l-pp-negative", "gamma,alpha,l5,l_pp\n0,0,2.2,-0.000000001\n", None, &["row 1", "is outside [0, l5 = 2.2] m"]);
}

/// The load columns of an output row: force and moment.
fn load_of(row: &[f64]) -> (nalgebra::Vector3<f64>, nalgebra::Vector3<f64>) {
    (nalgebra::Vector3::new(row[12], row[13], row[14]), nalgebra::Vector3::new(row[15], row[16], row[17]))
}

fn assert_load_close(what: &str, row: &[f64], expected: &gangway::machine::Wrench) {
    let (force, moment) = load_of(row);
    let scale = expected.force.norm().max(expected.moment.norm());
    assert!((force - expected.force).norm() <= 1e-12 * scale, "{what}: force {force} vs {}", expected.force);
    assert!((moment - expected.moment).norm() <= 1e-12 * scale, "{what}: moment {moment} vs {}", expected.moment);
}

#[test]
fn the_load_model_is_selectable() {
    // Each `--load` gives its own load, checked against docs/model.md's definition written out in
    // tests/common/load_models.rs: static is m·(g − a_T) at the T origin with no moment,
    // equivalent-cog the weight along the true gravity in T at the combined centre of gravity,
    // full neither (its moment holds the gangway's inertial forces). First on a heaving, rolling
    // deck with the platform levelling; then on a rolled, yawed, heaving deck with the platform
    // commanded to a moving tilt of its own, where gravity in T is far from −z_T. The gangway's own
    // forces do not depend on the load model.
    let p = Parameters::default();
    let gangway = GangwayState { gamma: [0.3, 0.0, 0.0].into(), alpha: [0.1, 0.0, 0.0].into(), l5: [2.2, 0.0, 0.0].into(), l_pp: [1.2, 0.0, 0.0].into(), m_pp: 80.0 };
    let levelling_deck = DeckMotion { pose: [0.0, 0.0, 0.0, 0.05, 0.0, 0.0], rate: [0.0; 6], acceleration: [0.0, 0.0, 1.5, 0.3, 0.0, 0.0] };
    let tilted_deck = DeckMotion { pose: [0.0, 0.0, 0.2, 0.1, 0.0, 0.6], rate: [0.0, 0.0, 0.3, 0.05, 0.0, 0.1], acceleration: [0.0, 0.0, 1.5, 0.3, 0.0, 0.0] };
    let cases = [
        ("levelled", "gamma,alpha,l5,l_pp,m_pp,heave_dd,roll,roll_dd\n0.3,0.1,2.2,1.2,80,1.5,0.05,0.3\n", levelling_deck, load_models::levelled(&levelling_deck, [p.h0, 0.0, 0.0])),
        (
            "commanded",
            "gamma,alpha,l5,l_pp,m_pp,heave,heave_d,heave_dd,roll,roll_d,roll_dd,yaw,yaw_d,a,a_d,a_dd,b,b_d,b_dd\n0.3,0.1,2.2,1.2,80,0.2,0.3,1.5,0.1,0.05,0.3,0.6,0.1,0.08,0.1,-0.2,-0.05,0.05,0.3\n",
            tilted_deck,
            [[p.h0, 0.0, 0.0], [0.08, 0.1, -0.2], [-0.05, 0.05, 0.3]],
        ),
    ];
    for (case, states, deck, x) in cases {
        let full = solve_csv(&format!("load-full-{case}"), states, &["--load", "full"]);
        let cog = solve_csv(&format!("load-cog-{case}"), states, &["--load", "equivalent-cog"]);
        let point = solve_csv(&format!("load-static-{case}"), states, &["--load", "static"]);
        let expected_static = load_models::static_load(&p, &deck, x, 80.0);
        assert_load_close(&format!("{case} static"), &point[0], &expected_static);
        assert_eq!(point[0][15..18], [0.0, 0.0, 0.0], "{case}: the static load has no moment");
        let expected_cog = load_models::equivalent_cog_load(&p, &deck, x, &gangway);
        assert_load_close(&format!("{case} equivalent-cog"), &cog[0], &expected_cog);
        let ((full_force, full_moment), (cog_force, cog_moment)) = (load_of(&full[0]), load_of(&cog[0]));
        assert!((full_force - cog_force).norm() > 100.0 && (full_moment - cog_moment).norm() > 10.0, "{case}: the full load holds the inertial forces");
        if case == "levelled" {
            // T is level: the heave's inertial force is along −z_T.
            let heave = load_models::gangway_mass(&p, 80.0) * 1.5;
            assert!((expected_static.force.z + load_models::gangway_mass(&p, 80.0) * p.g + heave).abs() < 0.05 * heave, "the heave is in the static load");
            // The platform levels the roll away, so T only translates and the gangway is still:
            // the full force is the point mass's too (its moment is not).
            assert!((full_force - expected_static.force).norm() <= 1e-12 * expected_static.force.norm(), "full force {full_force}");
        } else {
            assert!(expected_cog.force.xy().norm() > 0.1 * expected_cog.force.norm(), "gravity in T is tilted: {}", expected_cog.force);
        }
        assert_eq!(full[0][1..6], cog[0][1..6], "{case}: the gangway's own forces do not depend on the load model");
        assert_eq!(full[0][1..6], point[0][1..6], "{case}: the gangway's own forces do not depend on the load model");
    }
}

#[test]
fn a_malformed_parameter_file_and_a_short_row_are_refused() {
    refused("params-syntax", "gamma,alpha,l5\n0,0,2.2\n", Some("h0 = = 1\n"), &["p.toml", "line 1"]);
    refused("short-row", "gamma,alpha,l5\n0,0,2.2\n0,0\n", None, &["line 3 (row 2)", "2 fields where the header has 3"]);
}

#[test]
fn an_inverted_deck_is_refused_with_its_own_reason() {
    // Rolled by 1.6 rad, beyond a right angle, the deck cannot be levelled: that is the error, not
    // a leg out of its stroke or a singular Jacobian.
    refused("inverted", "gamma,alpha,l5,roll\n0,0,2.2,0\n0,0,2.2,1.6\n", None, &["line 3 (row 2)", "the deck is tilted by 90° or more: the platform cannot level"]);
    refused("inverted-pitch", "gamma,alpha,l5,pitch\n0,0,2.2,-1.6\n", None, &["row 1", "the deck is tilted by 90° or more"]);
}

#[test]
fn the_luffing_cylinder_at_its_dead_point_is_refused_and_near_it_carries_the_luffing_torque() {
    // With σ = π/2 the cylinder is in line with its lever at α = ±π/2 (∂l4/∂α = l_b1·l_b2·sin(α +
    // σ)/l4 = 0): its force is unbounded, and the row is refused. A milliradian away it is not,
    // and F4·∂l4/∂α = T2 with the lever written here from docs/model.md's l4.
    let half_pi = std::f64::consts::FRAC_PI_2;
    for alpha in [half_pi, -half_pi] {
        refused("dead-point", &format!("gamma,alpha,l5\n0,{alpha},2.2\n"), None, &["row 1", "the luffing cylinder is at its dead point"]);
    }
    let alpha = half_pi - 1e-3;
    let rows = solve_csv("near-dead-point", &format!("gamma,alpha,l5\n0,{alpha},2.2\n"), &[]);
    let g = Parameters::default().gangway;
    let angle = alpha + g.sigma;
    let l4 = (g.l_b1 * g.l_b1 + g.l_b2 * g.l_b2 - 2.0 * g.l_b1 * g.l_b2 * angle.cos()).sqrt();
    let lever = g.l_b1 * g.l_b2 * angle.sin() / l4;
    let (t2, f4) = (rows[0][2], rows[0][3]);
    assert!((f4 * lever - t2).abs() <= 1e-9 * t2.abs(), "F4 {f4} N over the lever {lever} m/rad vs T2 {t2} N·m");
    assert!(f4.abs() > 1e4, "near the dead point the cylinder force is large: {f4}");
}

#[test]
fn a_platform_rate_without_its_angle_is_refused() {
    // Without `a` the platform levels: an `a_d`, `a_dd` or `b` column would be ignored silently.
    for orphan in ["a_d", "a_dd", "b", "b_d"] {
        refused("orphan", &format!("gamma,alpha,l5,{orphan}\n0,0,2.2,0.1\n"), None, &[&format!("column `{orphan}` without `a`")]);
    }
}

#[test]
fn input_that_is_not_utf8_is_refused_with_the_place_named() {
    // A value with bytes that are not UTF-8 text names its row and column; a header with them
    // is no CSV header (a binary file given as CSV), its column named and its bytes not quoted.
    refused_bytes("not-utf8", b"gamma,alpha,l5\n0,0\xff\xfe,2.2\n", None, &["line 2 (row 1)", "column `alpha`", "not UTF-8 text"]);
    refused_bytes("not-utf8-header", b"gamma,alpha,l5,\xffroll\n0,0,2.2,0\n", None, &["line 1 is not a CSV header: column 4 holds bytes that are not text"]);
}

#[test]
fn an_output_that_cannot_be_written_is_an_error_that_leaves_nothing_behind() {
    // Into a folder that does not exist, and onto a path that is a folder (the results are
    // written, then cannot take the output's name): an error naming the output, a non-zero exit,
    // no partial file left, the folder as it was.
    let dir = scratch("unwritable");
    let input = dir.join("in.csv");
    std::fs::write(&input, STATES).unwrap();
    let missing = dir.join("missing").join("out.csv");
    let occupied = dir.join("occupied");
    std::fs::create_dir_all(&occupied).unwrap();
    for out in [&missing, &occupied] {
        let run = gangway(&["solve", "--states", path(&input), "--out", path(out)]);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success(), "{}: written", out.display());
        assert!(stderr.contains(path(out)), "the error names {}: {stderr}", out.display());
        let mut left: Vec<String> = std::fs::read_dir(&dir).unwrap().flatten().map(|e| e.file_name().to_string_lossy().into_owned()).collect();
        left.sort();
        assert_eq!(left, ["in.csv", "occupied"], "{}: left behind {left:?}", out.display());
        assert_eq!(std::fs::read_dir(&occupied).unwrap().count(), 0, "the folder is as it was");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

// What a user sees: one line on stderr when a command succeeds, nothing with `--quiet`, standard
// output kept to what was asked for, and help that lists what the parsers and writers use.

/// The binary's stdout and stderr as text, after checking that it succeeded.
fn succeeded(args: &[&str]) -> (String, String) {
    let run = gangway(args);
    let (stdout, stderr) = (String::from_utf8_lossy(&run.stdout).into_owned(), String::from_utf8_lossy(&run.stderr).into_owned());
    assert!(run.status.success(), "{args:?}: {stderr}");
    (stdout, stderr)
}

/// The one line on stderr, checked to be one line.
fn one_line(stderr: &str) -> &str {
    assert_eq!(stderr.lines().count(), 1, "one line on stderr: {stderr:?}");
    stderr.trim_end()
}

/// `args` with `--quiet` before the command and after it: each succeeds with nothing on stderr
/// and nothing on stdout. `fresh` gives each run its own arguments (a new output path).
fn quiet_in_either_place(fresh: impl Fn(&str) -> Vec<String>) {
    for (k, place) in ["before", "after"].into_iter().enumerate() {
        let mut args = fresh(&format!("quiet-{k}"));
        match place {
            "before" => args.insert(0, "--quiet".to_owned()),
            _ => args.push("-q".to_owned()),
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (stdout, stderr) = succeeded(&args);
        assert!(stderr.is_empty() && stdout.is_empty(), "{args:?} --quiet {place} the command printed: {stdout:?} {stderr:?}");
    }
}

#[test]
fn solve_reports_its_rows_and_output_in_one_line_and_quiet_silences_it() {
    let dir = scratch("solve-line");
    let (input, output) = (dir.join("in.csv"), dir.join("out.csv"));
    std::fs::write(&input, STATES).unwrap();
    let (stdout, stderr) = succeeded(&["solve", "--states", path(&input), "--out", path(&output)]);
    assert!(stdout.is_empty(), "solve --out FILE prints nothing on stdout: {stdout}");
    let line = one_line(&stderr);
    assert!(line.starts_with(&format!("wrote {}: 3 rows solved in ", path(&output))) && line.ends_with(" rows/s)"), "{line}");
    let written = std::fs::read_to_string(&output).unwrap();
    // To standard output: the CSV alone on stdout, byte for byte the file's, the line on stderr.
    let (stdout, stderr) = succeeded(&["solve", "--states", path(&input), "--out", "-"]);
    assert_eq!(stdout, written, "stdout holds the CSV and nothing else");
    assert!(one_line(&stderr).starts_with("wrote standard output: 3 rows solved in "), "{stderr}");
    let (stdout, stderr) = succeeded(&["solve", "--quiet", "--states", path(&input), "--out", "-"]);
    assert_eq!((stdout.as_str(), stderr.as_str()), (written.as_str(), ""), "--quiet leaves the CSV alone on stdout");
    quiet_in_either_place(|case| ["solve", "--states", path(&input), "--out", path(&dir.join(format!("{case}.csv")))].map(str::to_owned).to_vec());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The default transfer scenario over two seconds: 201 samples.
fn short_scenario(dir: &Path) -> PathBuf {
    let text = include_str!("../../models/scenarios/transfer.toml");
    assert!(text.contains("\nduration = 60.0\n"));
    let file = dir.join("short.toml");
    std::fs::write(&file, text.replace("\nduration = 60.0\n", "\nduration = 2.0\n")).unwrap();
    file
}

/// The number after `label` in `line` (`peak leg force 1678 N` → 1678).
fn figure_after(line: &str, label: &str) -> f64 {
    let rest = &line[line.find(label).unwrap_or_else(|| panic!("`{label}` missing from: {line}")) + label.len()..];
    rest.split_whitespace().next().unwrap().trim_end_matches([',', ';']).parse().unwrap_or_else(|_| panic!("no number after `{label}` in: {line}"))
}

#[test]
fn run_reports_its_files_scheme_samples_peak_leg_force_and_tip_error_in_one_line() {
    // The peak leg force of the line is checked against timeseries.csv, the largest |F1|, |F2|,
    // |F3| of its rows (not against the summary the line is made from); its tip error against
    // the time series' tip_error_x/y/z.
    let dir = scratch("run-line");
    let scenario = short_scenario(&dir);
    let out = dir.join("out");
    let (stdout, stderr) = succeeded(&["run", path(&scenario), "--out", path(&out)]);
    assert!(stdout.is_empty(), "{stdout}");
    let line = one_line(&stderr);
    assert!(line.starts_with(&format!("wrote {}: timeseries.csv, replay.html, summary.json and 10 SVGs; scheme full, 201 samples in ", path(&out))), "{line}");
    let table = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let header: Vec<&str> = table.lines().next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|c| *c == name).unwrap_or_else(|| panic!("no column {name}"));
    let rows: Vec<Vec<f64>> = table.lines().skip(1).map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 201);
    let peak = rows.iter().flat_map(|r| ["F1", "F2", "F3"].map(|leg| r[column(leg)])).fold(0.0_f64, |m, f| if f.abs() > m.abs() { f } else { m });
    let reported = figure_after(line, "peak leg force ");
    assert!((reported - peak).abs() <= 5e-4 * peak.abs(), "the line's peak leg force {reported} N against the time series' {peak} N");
    let tip = rows.iter().map(|r| (r[column("tip_error_x")].powi(2) + r[column("tip_error_y")].powi(2) + r[column("tip_error_z")].powi(2)).sqrt()).fold(0.0, f64::max);
    let reported = figure_after(line, "largest tip error ");
    assert!((reported - tip).abs() <= 1e-2 * tip.max(1e-300) + 1e-16, "the line's tip error {reported} m against the time series' {tip} m");
    // --summary-only names the one file it wrote.
    let (_, stderr) = succeeded(&["run", path(&scenario), "--out", path(&dir.join("summary")), "--summary-only"]);
    assert!(one_line(&stderr).starts_with(&format!("wrote {}; scheme full, 201 samples in ", path(&dir.join("summary").join("summary.json")))), "{stderr}");
    quiet_in_either_place(|case| ["run", path(&scenario), "--out", path(&dir.join(case))].map(str::to_owned).to_vec());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_sweep_reports_its_case_folders_and_the_case_of_its_peak() {
    // Two values of the person's mass: the heavier person gives the larger peak leg force.
    let dir = scratch("sweep-line");
    let scenario = short_scenario(&dir);
    let text = std::fs::read_to_string(&scenario).unwrap().replace("start_time = 10.0", "start_time = 0.0") + "\n[sweep]\nm_pp = [0, 200]\n";
    std::fs::write(&scenario, text).unwrap();
    let out = dir.join("out");
    let (_, stderr) = succeeded(&["run", path(&scenario), "--out", path(&out)]);
    let line = one_line(&stderr);
    assert!(line.starts_with(&format!("wrote {} (a sweep of m_pp): 2 case folders and ", path(&out))), "{line}");
    assert!(line.contains("scheme full, 2 × 201 samples in ") && line.contains(", m_pp=200)"), "{line}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn duty_reports_its_files_samples_and_largest_range_in_one_line() {
    // F = 1000·sin(2πt) over 2 s at 100 Hz: its largest range is 2000 N.
    let dir = scratch("duty-line");
    let series = dir.join("series.csv");
    let mut text = String::from("t,F\n");
    for k in 0..=200 {
        let t = k as f64 * 0.01;
        text.push_str(&format!("{t},{}\n", 1000.0 * (2.0 * std::f64::consts::PI * t + 0.5).sin()));
    }
    std::fs::write(&series, text).unwrap();
    let out = dir.join("out");
    let (stdout, stderr) = succeeded(&["duty", path(&series), "--column", "F", "--out", path(&out)]);
    assert!(stdout.is_empty(), "{stdout}");
    let line = one_line(&stderr);
    assert!(line.starts_with(&format!("wrote {}: duty.json and 1 SVG; 1 column over 201 samples (2 s) in ", path(&out))), "{line}");
    let range = figure_after(line, "largest range ");
    assert!((range - 2000.0).abs() < 1.0 && line.ends_with(" N (F)"), "{line}");
    quiet_in_either_place(|case| ["duty", path(&series), "--column", "F", "--out", path(&dir.join(case))].map(str::to_owned).to_vec());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn operability_keeps_its_workability_lines_adds_one_closing_line_and_quiet_silences_all() {
    // The shipped study screened spectrally (seconds): one line per heading, then the closing
    // line with as many cells as operability.csv has rows.
    let dir = scratch("operability-line");
    let study = concat!(env!("CARGO_MANIFEST_DIR"), "/models/studies/north-atlantic.toml");
    let out = dir.join("out");
    let (stdout, stderr) = succeeded(&["operability", study, "--out", path(&out), "--method", "spectral"]);
    assert!(stdout.is_empty(), "{stdout}");
    let lines: Vec<&str> = stderr.lines().collect();
    let headings = lines.len() - 1;
    assert!(headings >= 1 && lines[..headings].iter().all(|l| l.starts_with("heading ") && l.contains("workability")), "{stderr}");
    let cells = std::fs::read_to_string(out.join("operability.csv")).unwrap().lines().count() - 1;
    let last = lines[headings];
    let expected = format!("wrote {}: operability.csv, summary.json and {} SVGs; {cells} cells at {headings} headings (spectral) in ", path(&out), headings + 1);
    assert!(last.starts_with(&expected), "{last}\nexpected it to start with {expected}");
    quiet_in_either_place(|case| ["operability", study, "--out", path(&dir.join(case)), "--method", "spectral"].map(str::to_owned).to_vec());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_imported_vessel_names_both_files_in_one_line_and_quiet_silences_it() {
    // Three periods at 0°, 90° and 180° of a symmetric hull, each mode 0.5∠−90°.
    let dir = scratch("wamit-line");
    let mut text = String::new();
    for period in [-1.0, 0.0] {
        for mode in 1..=6 {
            text.push_str(&format!("{period} 0.0 {mode} 1.0 0.0 1.0 0.0\n"));
        }
    }
    for period in [20.0, 10.0, 5.0] {
        for heading in [0.0, 90.0, 180.0] {
            for mode in 1..=6 {
                text.push_str(&format!("{period} {heading} {mode} 0.5 -90.0 0.0 -0.5\n"));
            }
        }
    }
    let file = dir.join("hull.4");
    std::fs::write(&file, text).unwrap();
    let import = |out: &Path| ["vessel", "import-wamit", path(&file), "--ulen", "1", "--name", "hull", "--port-starboard-symmetric", "--out", path(out)].map(str::to_owned).to_vec();
    let out = dir.join("hull.toml");
    let args = import(&out);
    let (stdout, stderr) = succeeded(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(stdout.is_empty(), "{stdout}");
    let line = one_line(&stderr);
    let expected = format!("wrote {} and {} (3 frequencies, 4 headings; 12 lines at zero or infinite frequency left out) in ", path(&out), path(&dir.join("hull.csv")));
    assert!(line.starts_with(&expected), "{line}");
    quiet_in_either_place(|case| import(&dir.join(format!("{case}.toml"))));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `gangway ARGS --help` (the long help).
fn help(args: &[&str]) -> String {
    let mut args = args.to_vec();
    args.push("--help");
    let (stdout, stderr) = succeeded(&args);
    assert!(stderr.is_empty(), "{stderr}");
    stdout
}

#[test]
fn solves_help_lists_every_column_the_parser_and_writer_know_with_its_unit() {
    use gangway::io::{input_columns_of, HEXAPOD_OUTPUT_COLUMNS, OUTPUT_COLUMNS};
    use gangway::machine::PlatformKind;
    let text = help(&["solve"]);
    let words: Vec<&str> = text.split(|c: char| c.is_whitespace() || c == ',' || c == '.').collect();
    // Each input column is named, or its base with the `_d _dd` mark on the same line.
    let columns = input_columns_of(PlatformKind::Hexapod);
    for column in &columns {
        let base = column.strip_suffix("_dd").or_else(|| column.strip_suffix("_d")).filter(|b| columns.iter().any(|c| c == b)).unwrap_or(column);
        let listed = text.lines().any(|l| l.starts_with("  ") && l.split_whitespace().any(|w| w == base) && (base == column || l.contains("_d _dd")));
        assert!(listed, "input column `{column}` missing from solve --help:\n{text}");
    }
    for column in OUTPUT_COLUMNS.iter().chain(&HEXAPOD_OUTPUT_COLUMNS) {
        assert!(words.contains(column), "output column `{column}` missing from solve --help");
    }
    assert!(text.contains(&format!("  3upu-up: {}", OUTPUT_COLUMNS.join(" "))), "the 3UPU/UP's columns in order:\n{text}");
    for unit in [" m ", " rad ", " kg ", " s ", " N ", " N·m "] {
        assert!(text.contains(unit), "unit `{unit}` missing from solve --help");
    }
    assert!(!text.contains("(not described)") && !text.contains(" ? "), "a column without its unit or meaning:\n{text}");
    assert!(text.contains("Examples:\n  gangway solve"), "{text}");
}

#[test]
fn the_required_columns_in_solves_help_are_the_parsers() {
    // The help's `Required:` list against the parser: those columns alone solve, and each one
    // left out is refused as missing.
    let text = help(&["solve"]);
    let start = text.find("Required: ").expect("solve --help names the required columns") + "Required: ".len();
    let required: Vec<&str> = text[start..].split('.').next().unwrap().split_whitespace().collect();
    assert_eq!(required, ["gamma", "alpha", "l5"]);
    let values = |names: &[&str]| names.iter().map(|n| if *n == "l5" { "2.2" } else { "0" }).collect::<Vec<_>>().join(",");
    let rows = solve_csv("required-alone", &format!("{}\n{}\n", required.join(","), values(&required)), &[]);
    assert_eq!(rows.len(), 1);
    for left_out in &required {
        let rest: Vec<&str> = required.iter().copied().filter(|c| c != left_out).collect();
        refused("required-missing", &format!("{}\n{}\n", rest.join(","), values(&rest)), None, &[&format!("missing required column `{left_out}`")]);
    }
}

#[test]
fn runs_help_names_its_files_and_the_fate_of_an_existing_directory_and_they_are_what_a_run_writes() {
    let text = help(&["run"]);
    let plots = ["leg_forces.svg", "gangway_forces.svg", "gangway_torques.svg", "tip_error.svg"];
    for name in ["timeseries.csv", "summary.json", "duty_<actuator>.svg", "sweep_<force>.svg"].iter().chain(&plots) {
        assert!(text.contains(name), "`{name}` missing from run --help");
    }
    for promise in ["replaced whole", "refused before the run starts", ".gangway-output", "holds (or lies above) one of the command's inputs", "no file of it survives", "130 or 143", "--summary-only"] {
        assert!(text.contains(promise), "`{promise}` missing from run --help:\n{text}");
    }
    // The files the help names are the files a run writes.
    let dir = scratch("run-help");
    let out = dir.join("out");
    succeeded(&["run", "--quiet", path(&short_scenario(&dir)), "--out", path(&out)]);
    for name in ["timeseries.csv", "summary.json", "duty_F1.svg"].iter().chain(&plots) {
        assert!(out.join(name).is_file(), "run --help names {name}, which the run did not write");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn every_command_shows_an_example_in_its_help() {
    // Both the short (-h) and the long (--help) help.
    for command in [&["params"][..], &["run"], &["duty"], &["operability"], &["vessel"], &["vessel", "show"], &["vessel", "import-wamit"], &["solve"], &["completions"], &["man"], &[]] {
        for flag in ["-h", "--help"] {
            let mut args = command.to_vec();
            args.push(flag);
            let (stdout, _) = succeeded(&args);
            let example = format!("  gangway {}", command.first().copied().unwrap_or(""));
            assert!(stdout.contains("Example") && stdout.contains(&example), "{args:?} shows no example:\n{stdout}");
        }
    }
}

#[test]
fn completions_and_the_manual_page_come_from_the_command_line_itself() {
    let commands = ["params", "run", "duty", "operability", "vessel", "solve", "import-wamit", "completions", "man"];
    for shell in ["bash", "zsh", "fish", "elvish", "powershell"] {
        let (script, stderr) = succeeded(&["completions", shell]);
        assert!(stderr.is_empty(), "{stderr}");
        for command in commands {
            assert!(script.contains(command), "{shell} completions lack `{command}`");
        }
        assert!(script.contains("summary-only") && script.contains("quiet"), "{shell} completions lack the options");
    }
    let (page, _) = succeeded(&["man"]);
    assert!(page.contains(".TH gangway 1") && page.contains(".SH SUBCOMMANDS"), "{page}");
    for command in ["params", "run", "duty", "operability", "vessel", "solve"] {
        assert!(page.contains(&format!("gangway\\-{command}")) || page.contains(&format!("\\fB{command}\\fR")), "gangway(1) lacks {command}");
    }
    let (page, _) = succeeded(&["man", "solve"]);
    assert!(page.contains(".TH gangway-solve 1") && page.contains("load_mz") && page.contains("gamma"), "gangway-solve(1) lacks its columns");
    let (page, _) = succeeded(&["man", "vessel", "import-wamit"]);
    assert!(page.contains(".TH gangway-vessel-import-wamit 1"), "{page}");
    let unknown = gangway(&["man", "sail"]);
    assert!(!unknown.status.success() && String::from_utf8_lossy(&unknown.stderr).contains("no command `sail`"));
}

/// `rows` states of a slowly rolling deck with the gangway slewing, one per line; row `k`'s line
/// replaced by `bad(k)` where it gives one.
fn many_states(rows: usize, bad: impl Fn(usize) -> Option<String>) -> String {
    let mut text = String::from("t,gamma,alpha,l5,l_pp,m_pp,roll,roll_d,pitch,h\n");
    for k in 1..=rows {
        let t = k as f64 * 0.05;
        let line = bad(k).unwrap_or_else(|| format!("{t},{},{},2.2,1.0,80,{},{},{},0.65", 0.3 * t.sin(), 0.1 * t.cos(), 0.05 * (0.7 * t).sin(), 0.035 * (0.7 * t).cos(), 0.02 * t.cos()));
        text.push_str(&line);
        text.push('\n');
    }
    text
}

#[test]
fn any_number_of_threads_writes_the_same_output_and_stops_at_the_same_first_failing_row() {
    let dir = scratch("threads");
    let input = dir.join("in.csv");
    // Four batches of 1024 rows and a part: each thread solves several.
    std::fs::write(&input, many_states(5000, |_| None)).unwrap();
    let solve = |threads: Option<&str>, out: &Path| {
        let mut args = vec!["solve", "--states", path(&input), "--out", path(out)];
        args.extend(threads.map(|n| ["--threads", n]).into_iter().flatten());
        gangway(&args)
    };
    let reference = dir.join("default.csv");
    assert!(solve(None, &reference).status.success());
    let expected = std::fs::read(&reference).unwrap();
    assert_eq!(expected.iter().filter(|&&b| b == b'\n').count(), 5001, "the header and every row");
    for threads in ["1", "2", "3", "8"] {
        let out = dir.join(format!("threads-{threads}.csv"));
        let run = solve(Some(threads), &out);
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        assert!(std::fs::read(&out).unwrap() == expected, "--threads {threads}: the same bytes");
    }

    // The first failing row stops the run, whichever batch and thread it falls to: a leg out of
    // its stroke (h = 0.9) or a malformed number, the earlier of the two in the file.
    let stroke = |k: usize| format!("{},0.3,0.1,2.2,1.0,80,0,0,0,0.9", k as f64 * 0.05);
    let malformed = |k: usize| format!("{},0.3,0.1,2.2,1.0,80,0,0,0x,0.65", k as f64 * 0.05);
    let cases: [(usize, usize, &str); 4] = [
        (3500, 4200, "line 3501 (row 3500): leg"),
        (2600, 1500, "line 1501 (row 1500): column `pitch`: malformed number `0x`"),
        (2050, 2060, "line 2051 (row 2050): leg"),
        (2061, 2050, "line 2051 (row 2050): column `pitch`"),
    ];
    for (stroke_row, malformed_row, message) in cases {
        std::fs::write(&input, many_states(5000, |k| (k == stroke_row).then(|| stroke(k)).or_else(|| (k == malformed_row).then(|| malformed(k))))).unwrap();
        for threads in [None, Some("1"), Some("3")] {
            let out = dir.join("failed.csv");
            let run = solve(threads, &out);
            let stderr = String::from_utf8_lossy(&run.stderr);
            assert!(!run.status.success() && stderr.contains(message), "{threads:?}: `{message}` missing from: {stderr}");
            assert!(!out.exists(), "no output file after a failure");
        }
    }

    let run = solve(Some("0"), &dir.join("none.csv"));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success() && stderr.contains("--threads 0: give at least one thread"), "{stderr}");
    assert!(!dir.join("none.csv").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_bad_row_before_a_line_over_the_cap_is_the_one_reported_and_after_it_is_not() {
    // The reading thread refuses the long line; the solving threads find the malformed number.
    // Whichever comes first in the file is reported, in the same batch or an earlier one.
    let dir = scratch("bad-row-and-long-line");
    let input = dir.join("in.csv");
    let long = |_: usize| format!("0.1,0.3,0.1,2.2,1.0,80,0,0,{},0.65", "1".repeat(1 << 20));
    let malformed = |k: usize| format!("{},0.3,0.1,2.2,1.0,80,0,0,0x,0.65", k as f64 * 0.05);
    let cases: [(usize, usize, &str); 3] = [
        (5, 10, "line 6 (row 5): column `pitch`: malformed number `0x`"),
        (5, 2000, "line 6 (row 5): column `pitch`: malformed number `0x`"),
        (10, 5, "line 6 is longer than 1048576 bytes"),
    ];
    for (malformed_row, long_row, message) in cases {
        std::fs::write(&input, many_states(2100, |k| (k == malformed_row).then(|| malformed(k)).or_else(|| (k == long_row).then(|| long(k))))).unwrap();
        for threads in ["1", "3"] {
            let out = dir.join("out.csv");
            let run = gangway(&["solve", "--states", path(&input), "--out", path(&out), "--threads", threads]);
            let stderr = String::from_utf8_lossy(&run.stderr);
            assert!(!run.status.success() && stderr.contains(message), "--threads {threads}: `{message}` missing from: {stderr}");
            assert!(!out.exists(), "no output file after a failure");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
