//! Vessel files and their import from WAMIT: the `.4` conversion settled by the long-wave
//! physics, the table read back at its nodes, and bad imports refused with the line.

use crate::common;
use crate::vessels;

use std::f64::consts::TAU;
use std::path::PathBuf;
use std::process::Command;

use gangway::vessel::{long_wave_checks, Vessel};
use vessels::hull_like;

fn scratch(case: &str) -> PathBuf {
    common::scratch("vessel", case)
}

fn gangway(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gangway")).args(args).output().expect("the binary runs")
}

/// A WAMIT `.4` text of the closed-form hull: periods decreasing (WAMIT's usual order), headings
/// 0° to 180°, rotations non-dimensional with `ulen` (ξ·L/A), the two limit periods 0 and −1.
fn wamit_text(ulen: f64, skip_mode: Option<usize>) -> String {
    let mut text = String::new();
    for period in [-1.0, 0.0] {
        for mode in 1..=6 {
            text.push_str(&format!("{period:12.5e} {:12.5e} {mode:5} 1.0 0.0 1.0 0.0\n", 0.0));
        }
    }
    let periods: Vec<f64> = (0..40).map(|i| TAU / (0.05 + 0.05 * i as f64)).collect();
    for period in &periods {
        for heading in (0..=12).map(|h| h as f64 * 15.0) {
            for mode in 1..=6 {
                if Some(mode) == skip_mode && heading == 90.0 {
                    continue;
                }
                let (re, im) = hull_like(TAU / period, heading.to_radians(), mode - 1);
                let scale = if mode >= 4 { ulen } else { 1.0 };
                let (re, im) = (re * scale, im * scale);
                let (modulus, phase) = ((re * re + im * im).sqrt(), im.atan2(re).to_degrees());
                text.push_str(&format!("{period:?} {heading:?} {mode} {modulus:?} {phase:?} {re:?} {im:?}\n"));
            }
        }
    }
    text
}

/// A `.4` text of the closed-form hull round the whole circle at `headings` (degrees, as the
/// file writes them), with `line` rewriting each line's seven fields before it is written.
fn wamit_circle(headings: &[f64], line: impl Fn(f64, usize, [f64; 4]) -> [f64; 4]) -> String {
    let mut text = String::new();
    for omega in (0..30).map(|i| 0.05 + 0.07 * i as f64) {
        let period = TAU / omega;
        for &heading in headings {
            for mode in 1..=6 {
                // The closed form at the heading folded into [0°, 360°): the same numbers for
                // two names of one heading.
                let (re, im) = hull_like(omega, heading.rem_euclid(360.0).to_radians(), mode - 1);
                let [modulus, phase, re, im] = line(heading, mode, [(re * re + im * im).sqrt(), im.atan2(re).to_degrees(), re, im]);
                text.push_str(&format!("{period:?} {heading:?} {mode} {modulus:?} {phase:?} {re:?} {im:?}\n"));
            }
        }
    }
    text
}

#[test]
fn equivalent_wamit_headings_import_equal_and_minus_180_and_180_must_agree() {
    // −180° to 180° inclusive (a common WAMIT setup, 180° twice), and −90° for 270°: the same
    // headings as 0° to 345°, so the same vessel, to the bit.
    let dir = scratch("equivalent-headings");
    let import = |name: &str, text: &str| {
        let (file, out) = (dir.join(format!("{name}.4")), dir.join(format!("{name}.toml")));
        std::fs::write(&file, text).unwrap();
        let run = gangway(&["vessel", "import-wamit", file.to_str().unwrap(), "--ulen", "1", "--name", "hull", "--out", out.to_str().unwrap()]);
        (run.status.success(), String::from_utf8_lossy(&run.stderr).into_owned(), out)
    };
    let same = |_: f64, _: usize, fields: [f64; 4]| fields;
    let plain: Vec<f64> = (0..24).map(|k| 15.0 * k as f64).collect();
    let signed: Vec<f64> = (-12..=12).map(|k| 15.0 * k as f64).collect();
    let (ok, message, plain_out) = import("plain", &wamit_circle(&plain, same));
    assert!(ok, "{message}");
    let (ok, message, signed_out) = import("signed", &wamit_circle(&signed, same));
    assert!(ok, "−180° and 180° refused: {message}");
    let (a, b) = (Vessel::load(&plain_out).unwrap(), Vessel::load(&signed_out).unwrap());
    assert!(a.table == b.table, "equivalent headings import to the same table");
    for heading in [0.0, 90.0, 180.0, 270.0, 345.0] {
        assert_eq!(a.table.at(0.6, f64::to_radians(heading)), b.table.at(0.6, f64::to_radians(heading)));
    }
    // −180° and 180° that disagree are refused, naming both lines.
    let differ = |heading: f64, _: usize, [m, p, re, im]: [f64; 4]| if heading == 180.0 { [m * 2.0, p, re * 2.0, im * 2.0] } else { [m, p, re, im] };
    let (ok, message, _) = import("differ", &wamit_circle(&signed, differ));
    assert!(!ok && message.contains("heading 180° is heading -180° of line") && message.contains("their RAOs differ"), "{message}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_wamit_line_whose_modulus_or_phase_disagrees_with_re_and_im_is_refused() {
    // WAMIT writes |ξ| and the phase (degrees) beside Re and Im: a line whose four disagree (a
    // shifted column, NaN, a phase in radians) is refused with its line, not read half-right.
    let dir = scratch("modulus-phase");
    let file = dir.join("hull.4");
    let out = dir.join("hull.toml");
    let headings: Vec<f64> = (0..24).map(|k| 15.0 * k as f64).collect();
    let refused = |text: String| {
        std::fs::write(&file, text).unwrap();
        let run = gangway(&["vessel", "import-wamit", file.to_str().unwrap(), "--ulen", "1", "--name", "hull", "--out", out.to_str().unwrap()]);
        assert!(!run.status.success() && !out.exists());
        String::from_utf8_lossy(&run.stderr).into_owned()
    };
    let at = |target: (f64, usize), change: fn([f64; 4]) -> [f64; 4]| {
        wamit_circle(&headings, move |heading, mode, fields| if (heading, mode) == target { change(fields) } else { fields })
    };
    let modulus = refused(at((90.0, 3), |[_, p, re, im]| [123.0, p, re, im]));
    assert!(modulus.contains("hull.4:") && modulus.contains("|ξ| = 123 but Re and Im"), "{modulus}");
    let not_a_number = refused(at((90.0, 3), |[_, p, re, im]| [f64::NAN, p, re, im]));
    assert!(not_a_number.contains("|ξ| `NaN` is not a finite number"), "{not_a_number}");
    let radians = refused(at((90.0, 3), |[m, p, re, im]| [m, p.to_radians(), re, im]));
    assert!(radians.contains("phase") && radians.contains("WAMIT writes the phase in degrees"), "{radians}");
    // Rounded to the four significant digits some post-processors write, a file still passes.
    let rounded = wamit_circle(&headings, |_, _, [m, p, re, im]| [format!("{m:.3e}").parse().unwrap(), format!("{p:.1}").parse().unwrap(), re, im]);
    std::fs::write(&file, rounded).unwrap();
    let run = gangway(&["vessel", "import-wamit", file.to_str().unwrap(), "--ulen", "1", "--name", "hull", "--out", out.to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_vessel_file_without_symmetry_whose_headings_stop_at_180_is_refused() {
    // heading_symmetry = "none" with headings 0° to 180° only: refused as the importer refuses
    // it, naming the gap, instead of making beam seas from starboard a blend of 0° and 180°.
    let dir = scratch("half-circle");
    vessels::write_vessel(&dir, "hull", &vessels::frequencies(0.05, 4.0, 20), 15.0, hull_like);
    let (toml, csv) = (dir.join("hull.toml"), dir.join("hull.csv"));
    assert!(Vessel::load(&toml).is_ok(), "the whole circle is taken");
    let table = std::fs::read_to_string(&csv).unwrap();
    let half: Vec<&str> = table.lines().filter(|l| l.split(',').nth(1).and_then(|h| h.parse::<f64>().ok()).is_none_or(|h| h <= 180.0)).collect();
    std::fs::write(&csv, half.join("\n") + "\n").unwrap();
    let error = Vessel::load(&toml).unwrap_err().to_string();
    assert!(error.contains("no heading between 180° and 0°") && error.contains("hull"), "{error}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_wamit_file_with_ulen_other_than_one_imports_into_a_vessel_that_passes_the_long_wave_checks() {
    let dir = scratch("import");
    let file = dir.join("hull.4");
    std::fs::write(&file, wamit_text(30.0, None)).unwrap();
    let out = dir.join("hull.toml");
    let import = |ulen: &str| {
        gangway(&["vessel", "import-wamit", file.to_str().unwrap(), "--ulen", ulen, "--name", "hull", "--port-starboard-symmetric", "--out", out.to_str().unwrap()])
    };
    let imported = import("30");
    assert!(imported.status.success(), "{}", String::from_utf8_lossy(&imported.stderr));
    assert!(String::from_utf8_lossy(&imported.stderr).contains("12 lines at zero or infinite frequency left out"));
    let vessel = Vessel::load(&out).unwrap();
    for check in long_wave_checks(&vessel) {
        assert!((check.amplitude_ratio() - 1.0).abs() < 0.02, "{check:?}");
        assert!(check.phase_error_deg().abs() < 2.0, "{check:?}");
    }
    // Read back at its nodes, the table is the closed form (rotations in rad/m), and its mirror
    // side follows the symmetry.
    for (omega, heading) in [(0.05, 0.0), (0.6, 90.0), (1.2, 135.0), (2.0, 180.0), (0.6, 270.0)] {
        let h = vessel.table.at(omega, f64::to_radians(heading)).unwrap();
        for (k, value) in h.iter().enumerate() {
            let (re, im) = hull_like(omega, f64::to_radians(heading), k);
            assert!((value.re - re).abs() < 1e-12 && (value.im - im).abs() < 1e-12, "ω {omega}, β {heading}, dof {k}");
        }
    }
    // The same file taken as if its ULEN were 1: pitch comes out 30 times its long-wave limit.
    assert!(import("1").status.success());
    let wrong = Vessel::load(&out).unwrap();
    let pitch = long_wave_checks(&wrong).into_iter().find(|c| c.dof == "pitch").unwrap();
    assert!((pitch.amplitude_ratio() - 30.0).abs() < 1.0, "{pitch:?}");
    // `gangway vessel show` prints the ranges and the checks.
    let shown = gangway(&["vessel", "show", out.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&shown.stdout);
    assert!(shown.status.success() && text.contains("frequencies: 40 from 0.05 to 2") && text.contains("pitch  at   180°"), "{text}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_wamit_files_are_refused_with_the_line_and_write_nothing() {
    let dir = scratch("bad");
    let file = dir.join("hull.4");
    let out = dir.join("hull.toml");
    let refused = |text: String, extra: &[&str]| {
        std::fs::write(&file, text).unwrap();
        let mut args = vec!["vessel", "import-wamit", file.to_str().unwrap(), "--ulen", "30", "--name", "hull", "--out", out.to_str().unwrap()];
        args.extend(extra);
        let output = gangway(&args);
        assert!(!output.status.success());
        assert!(!out.exists() && !dir.join("hull.csv").exists(), "nothing is written");
        String::from_utf8_lossy(&output.stderr).into_owned()
    };
    let symmetric = ["--port-starboard-symmetric"];
    assert!(refused(wamit_text(30.0, Some(4)), &symmetric).contains("heading 90°, mode 4: the table must be complete"));
    assert!(refused(wamit_text(30.0, None), &[]).contains("the headings cover only 0° to 180°: declare the hull port–starboard symmetric"));
    let line = wamit_text(30.0, None).lines().count() + 1;
    let seventh = wamit_text(30.0, None) + "6.0 0.0 7 1 0 1 0\n";
    assert!(refused(seventh, &symmetric).contains(&format!("hull.4:{line}: mode I = 7")));
    let nan = wamit_text(30.0, None).replacen(" 1.0 0.0 1.0 0.0", " 1.0 0.0 NaN 0.0", 1);
    assert!(refused(nan, &symmetric).contains("hull.4:1: Re `NaN` is not a finite number"));
    let short = wamit_text(30.0, None) + "6.0 0.0 1\n";
    assert!(refused(short, &symmetric).contains("3 fields where a motion line has 7"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The shipped vessel: computed by `scripts/capytaine_vessel.py`, in this project's conventions.
fn shipped() -> Vessel {
    Vessel::load(&PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/models/vessels/barge-60m.toml"))).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn the_shipped_vessel_passes_the_long_wave_checks() {
    let vessel = shipped();
    let checks = long_wave_checks(&vessel);
    assert_eq!(checks.len(), 6);
    for check in checks {
        // At the table's lowest frequency, 0.1 rad/s (a 6 km wave on a 60 m hull).
        assert!((check.amplitude_ratio() - 1.0).abs() < 0.01, "{check:?}");
        assert!(check.phase_error_deg().abs() < 1.0, "{check:?}");
    }
}

#[test]
fn the_shipped_vessel_neither_sways_rolls_nor_yaws_in_head_or_following_seas() {
    let vessel = shipped();
    for &omega in vessel.table.frequencies() {
        for heading in [0.0, 180.0] {
            let h = vessel.table.at(omega, f64::to_radians(heading)).unwrap();
            // The symmetric motions' size at this node, and the antisymmetric ones against it.
            let scale = [h[0], h[2], h[4]].iter().map(|x| x.norm()).fold(0.0, f64::max);
            for (dof, value) in [("sway", h[1]), ("roll", h[3]), ("yaw", h[5])] {
                assert!(value.norm() <= 1e-6 * scale, "{dof} at ω = {omega} rad/s, β = {heading}°: {value} against {scale}");
            }
        }
    }
}

#[test]
fn water_depth_is_infinite_or_a_positive_depth_and_the_table_is_named_beside_the_file() {
    // "infinite", 50.0 and 50 are depths; 0, −3, "deep" are not. The RAO table a vessel file
    // names is found beside it (a run's and a study's inputs include it).
    let dir = scratch("depth");
    vessels::write_vessel(&dir, "hull", &vessels::frequencies(0.05, 4.0, 20), 15.0, hull_like);
    let toml = dir.join("hull.toml");
    let text = std::fs::read_to_string(&toml).unwrap();
    let with_depth = |depth: &str| {
        std::fs::write(&toml, text.replace("water_depth = \"infinite\"", &format!("water_depth = {depth}"))).unwrap();
        Vessel::load(&toml)
    };
    assert_eq!(with_depth("\"infinite\"").unwrap().water_depth, gangway::vessel::WaterDepth::Infinite);
    assert_eq!(with_depth("50.0").unwrap().water_depth, gangway::vessel::WaterDepth::Finite(50.0));
    assert_eq!(with_depth("50").unwrap().water_depth, gangway::vessel::WaterDepth::Finite(50.0));
    for bad in ["0", "0.0", "-3", "-3.5", "nan", "inf", "\"deep\""] {
        let error = with_depth(bad).unwrap_err().to_string();
        assert!(error.contains("`water_depth` must be \"infinite\" or a positive depth"), "{bad}: {error}");
    }
    assert_eq!(gangway::vessel::rao_table_file(&toml), Some(dir.join("hull.csv")));
    assert_eq!(gangway::vessel::rao_table_file(&dir.join("absent.toml")), None);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_vessel_is_not_written_through_a_link_or_over_a_directory() {
    // `--out` a symbolic link to a vessel file, or a directory named like the table: refused,
    // the link and the directory left as they were.
    let dir = scratch("vessel-links");
    vessels::write_vessel(&dir, "hull", &vessels::frequencies(0.05, 4.0, 20), 15.0, hull_like);
    let vessel = Vessel::load(&dir.join("hull.toml")).unwrap();
    std::os::unix::fs::symlink(dir.join("hull.toml"), dir.join("link.toml")).unwrap();
    let error = gangway::vessel::check_vessel_output(&dir.join("link.toml"), &[]).unwrap_err().to_string();
    assert!(error.contains("is a symbolic link: not replaced"), "{error}");
    std::fs::create_dir(dir.join("folder.csv")).unwrap();
    let error = vessel.write(&dir.join("folder.toml")).unwrap_err().to_string();
    assert!(error.contains("exists and is not a regular file: not replaced"), "{error}");
    assert!(std::fs::symlink_metadata(dir.join("link.toml")).unwrap().file_type().is_symlink() && dir.join("folder.csv").is_dir());
    // A new name is written.
    vessel.write(&dir.join("new.toml")).unwrap();
    assert!(Vessel::load(&dir.join("new.toml")).is_ok());
    std::fs::remove_dir_all(&dir).unwrap();
}
