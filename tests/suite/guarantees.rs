//! What a run guarantees (README): every number written is finite or the run is refused with
//! the place named; the run touches only the output it was asked for; an interrupted run leaves
//! nothing behind; an output directory holds one run, whole; a ratio without meaning is null with
//! its reason. Each case runs the `gangway` binary as a user would (signals are sent to it as a
//! child process).

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

use gangway::scenario::Statistics;

fn scratch(case: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gangway-guarantees-{}-{case}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn gangway(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gangway")).args(args).stdin(Stdio::null()).output().expect("the binary runs")
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The names in `dir`, sorted.
fn names_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir).unwrap().flatten().map(|e| e.file_name().to_string_lossy().into_owned()).collect();
    names.sort();
    names
}

/// Every file below `dir`, relative to it, sorted.
fn tree(dir: &Path) -> Vec<String> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<String>) {
        for entry in std::fs::read_dir(dir).unwrap().flatten() {
            let p = entry.path();
            if p.is_dir() {
                walk(root, &p, out);
            } else {
                out.push(p.strip_prefix(root).unwrap().to_string_lossy().into_owned());
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.sort();
    out
}

use crate::common::SHORT_SCENARIO as SCENARIO;

/// Runs `solve` on `states` and expects a refusal whose message holds every one of `expected`,
/// with nothing written beside the input.
fn solve_refused(case: &str, states: &str, parameters: Option<&str>, expected: &[&str]) {
    let dir = scratch(case);
    let (input, output) = (dir.join("in.csv"), dir.join("out.csv"));
    std::fs::write(&input, states).unwrap();
    let mut args = vec!["solve", "--states", path(&input), "--out", path(&output)];
    let file = dir.join("p.toml");
    if let Some(text) = parameters {
        std::fs::write(&file, text).unwrap();
        args.extend(["--params", path(&file)]);
    }
    let run = gangway(&args);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success(), "{case}: accepted");
    for e in expected {
        assert!(stderr.contains(e), "{case}: `{e}` missing from: {stderr}");
    }
    assert!(names_in(&dir).iter().all(|n| n == "in.csv" || n == "p.toml"), "{case}: left {:?}", names_in(&dir));
    std::fs::remove_dir_all(&dir).unwrap();
}

// ---------------------------------------------------------------------------------------------
// 1. Finite or refused

#[test]
fn extreme_finite_states_are_refused_with_the_row_and_the_first_non_finite_output() {
    // Finite inputs whose forces overflow: the row, the output that is not finite, and the input
    // that made it so are named; no file is written.
    solve_refused("h-d", "gamma,alpha,l5,h_d\n0,0,2.2,0\n0,0,2.2,1e154\n", None, &["line 3 (row 2)", "`F1` is not finite", "`h_d` = 1e154"]);
    solve_refused("alpha-dd", "gamma,alpha,l5,alpha_dd\n0,0,2.2,1e306\n", None, &["line 2 (row 1)", "`F4` is not finite", "`alpha_dd` = 1e306"]);
    solve_refused("heave-dd", "gamma,alpha,l5,heave_dd\n0,0,2.2,1e306\n", None, &["line 2 (row 1)", "is not finite", "`heave_dd` = 1e306"]);
    solve_refused("heave-dd-max", "gamma,alpha,l5,heave_dd\n0,0,2.2,1e308\n", None, &["line 2 (row 1)", "is not finite", "`heave_dd` = 1e308"]);
}

#[test]
fn implausible_parameters_are_refused_with_key_line_and_range() {
    // Not gangways: a 1e308 kg top, a 100 m platform height, three legs at one angle, ψ_c = 1e300.
    let states = "gamma,alpha,l5\n0,0,2.2\n";
    solve_refused("m-top", states, Some("h0 = 0.65\nm_top = 1e308\n"), &["p.toml:2", "`m_top`", "1e308 kg is outside the plausible range [0, 100000] kg"]);
    solve_refused("h0", states, Some("h0 = 100\n"), &["p.toml:1", "`h0`", "100 m is outside the plausible range [0.001, 10] m"]);
    solve_refused("legs", states, Some("\nleg_angles_deg = [90, 90, 90]\n"), &["p.toml:2", "`leg_angles_deg`", "0° apart", "[10, 180]°"]);
    solve_refused("psi-c", states, Some("psi_c = 1e300\n"), &["p.toml:1", "`psi_c`", "1e300 rad is outside the plausible range"]);
    // The same bounds in a scenario's [parameters], on the key's own line.
    let dir = scratch("scenario-parameters");
    let file = dir.join("s.toml");
    let text = format!("{SCENARIO}\n[parameters]\nh0 = 0.65\nm_top = 1e308\n");
    let line = text.lines().position(|l| l.starts_with("m_top")).unwrap() + 1;
    std::fs::write(&file, &text).unwrap();
    let run = gangway(&["run", path(&file), "--out", path(&dir.join("out"))]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success());
    assert!(stderr.contains(&format!("s.toml:{line}: [parameters]: parameter `m_top`: 1e308 kg is outside")), "{stderr}");
    assert_eq!(names_in(&dir), ["s.toml"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_defaults_and_every_shipped_file_are_plausible() {
    // docs/model.md's defaults, written out as a parameter file, and every scenario under models/
    // pass the plausibility bounds.
    let defaults = toml::to_string(&gangway::Parameters::default()).unwrap();
    assert_eq!(gangway::Parameters::from_toml("defaults.toml", &defaults).unwrap(), gangway::Parameters::default());
    let scenarios = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/scenarios");
    let mut count = 0;
    for entry in std::fs::read_dir(&scenarios).unwrap().flatten() {
        gangway::scenario::Scenario::load(&entry.path()).unwrap_or_else(|e| panic!("{}: {e}", entry.path().display()));
        count += 1;
    }
    assert!(count >= 7, "{count} shipped scenarios");
    // Every shipped study, with its machines' parameter files.
    let studies = Path::new(env!("CARGO_MANIFEST_DIR")).join("models/studies");
    let mut count = 0;
    for path in std::fs::read_dir(&studies).unwrap().flatten().map(|e| e.path()).filter(|p| p.extension().is_some_and(|e| e == "toml")) {
        gangway::operability::Study::load(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        count += 1;
    }
    assert!(count >= 2, "{count} shipped studies");
}

#[test]
fn statistics_of_any_finite_series_are_finite() {
    // Squares of 1e200 overflow an f64, and so does the sum of 1e308 and 1e308: the summary's
    // accumulators neither overflow nor lose the answer. Closed forms: mean and RMS of ±x.
    let mut s = Statistics::default();
    for k in 0..1000 {
        s.add(k as f64, if k % 2 == 0 { 1e308 } else { -1e308 });
    }
    assert!(s.mean().abs() <= 1e293, "mean {}", s.mean());
    assert!((s.rms() / 1e308 - 1.0).abs() < 1e-12, "rms {}", s.rms());
    let mut same = Statistics::default();
    for k in 0..1000 {
        same.add(k as f64, f64::MAX);
    }
    assert!(same.mean().is_finite() && (same.mean() / f64::MAX - 1.0).abs() < 1e-12, "mean {}", same.mean());
    assert!(same.rms().is_finite() && (same.rms() / f64::MAX - 1.0).abs() < 1e-12, "rms {}", same.rms());
    // Small values keep their precision beside one large one.
    let mut mixed = Statistics::default();
    for (t, x) in [(0.0, 3.0), (1.0, 4.0), (2.0, 0.0), (3.0, 0.0)] {
        mixed.add(t, x);
    }
    assert!((mixed.rms() - 2.5).abs() < 1e-15 && (mixed.mean() - 1.75).abs() < 1e-15);
}

#[test]
fn statistics_of_a_whole_series_equal_those_added_one_by_one() {
    // The run forms its forces' statistics from their stored series at the end: the minimum,
    // maximum and peak are those of adding value by value to the bit, the mean and RMS to
    // round-off; and they stay finite where the squares overflow.
    let mut random = Mutator(0x5eed_0f_5e41e5);
    let mut series: Vec<Vec<f64>> = vec![
        (0..1000).map(|k| if k % 2 == 0 { 1e308 } else { -1e308 }).collect(),
        vec![f64::MAX; 1000],
        vec![3.0, 4.0, 0.0, 0.0],
        vec![0.0; 7],
        vec![-2.5],
    ];
    series.push((0..5000).map(|_| ((random.next() >> 11) as f64 / (1u64 << 53) as f64 - 0.3) * 1e4).collect());
    for values in &series {
        let time: Vec<f64> = (0..values.len()).map(|k| 0.01 * k as f64).collect();
        let mut one_by_one = Statistics::default();
        for (t, x) in time.iter().zip(values) {
            one_by_one.add(*t, *x);
        }
        let whole = Statistics::of_series(&time, values);
        assert_eq!((whole.count, whole.min, whole.max, whole.peak, whole.peak_time), (one_by_one.count, one_by_one.min, one_by_one.max, one_by_one.peak, one_by_one.peak_time));
        let mean_scale = values.iter().fold(0.0, |m: f64, x| m.max(x.abs()));
        assert!((whole.mean() - one_by_one.mean()).abs() <= 1e-14 * mean_scale, "{} vs {}", whole.mean(), one_by_one.mean());
        assert!(whole.rms().is_finite() && (whole.rms() - one_by_one.rms()).abs() <= 1e-14 * one_by_one.rms(), "{} vs {}", whole.rms(), one_by_one.rms());
    }
    assert_eq!(Statistics::of_series(&[], &[]).count, 0);
}

/// Every null in `value` is a compensation ratio with its reason beside it; every number is
/// finite (serde_json writes NaN and infinity as null).
fn assert_no_null_but_explained_ratios(value: &serde_json::Value, place: &str) {
    match value {
        serde_json::Value::Object(map) => {
            for (key, v) in map {
                if v.is_null() {
                    assert!(key.starts_with("ratio") && map.contains_key(&format!("{key}_reason")), "{place}.{key} is null without a reason");
                } else {
                    assert_no_null_but_explained_ratios(v, &format!("{place}.{key}"));
                }
            }
        }
        serde_json::Value::Array(items) => {
            for (k, v) in items.iter().enumerate() {
                assert!(!v.is_null(), "{place}[{k}] is null");
                assert_no_null_but_explained_ratios(v, &format!("{place}[{k}]"));
            }
        }
        serde_json::Value::Number(n) => assert!(n.as_f64().is_some_and(f64::is_finite), "{place}: {n}"),
        _ => {}
    }
}

#[test]
fn a_sweep_over_an_enormous_person_writes_finite_statistics_in_a_short_folder() {
    // m_pp = 1e154 makes forces of 1e156, whose squares overflow: the RMS is still a number,
    // every number of the summary and the series is finite, and the case folder is named
    // m_pp=1e154 (a 1e300 value would otherwise be a 300-digit name, too long for a folder).
    let dir = scratch("enormous-person");
    let file = dir.join("s.toml");
    std::fs::write(&file, format!("{SCENARIO}\n[sweep]\nm_pp = [80, 1e154]\n")).unwrap();
    let out = dir.join("out");
    let run = gangway(&["run", path(&file), "--out", path(&out)]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    assert_eq!(names_in(&out).iter().filter(|n| n.starts_with("m_pp=")).collect::<Vec<_>>(), ["m_pp=1e154", "m_pp=80"]);
    let case = out.join("m_pp=1e154");
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(case.join("summary.json")).unwrap()).unwrap();
    assert_no_null_but_explained_ratios(&summary, "summary");
    let rms = summary["forces"]["F2"]["rms"].as_f64().unwrap();
    assert!(rms > 1e150 && rms.is_finite(), "F2 rms {rms}");
    let text = std::fs::read_to_string(case.join("timeseries.csv")).unwrap();
    for line in text.lines().skip(1) {
        assert!(line.split(',').all(|v| v.parse::<f64>().is_ok_and(f64::is_finite)), "{line}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_scenario_whose_motion_would_overflow_is_refused_at_its_key() {
    // A heave of 1e300 m every 1e-300 s would overflow its accelerations at the first step: the
    // motion's sizes are bounded, so the file's key and line are named instead of a step.
    let dir = scratch("overflowing-motion");
    let file = dir.join("s.toml");
    for (motion, expected) in [
        ("heave = [{ amplitude = 1e300, period = 9.0 }]", "`ship.heave`: `amplitude` must be within ±1000 m, found 1e300"),
        ("heave = [{ amplitude = 0.6, period = 1e-300 }]", "`ship.heave`: `period` must be from 0.001 s to 1000000 s, found 1e-300"),
        ("heave = [{ constant = -1e308 }]", "`ship.heave`: `constant` must be within ±1000 m, found -1e308"),
    ] {
        std::fs::write(&file, SCENARIO.replace("heave = [{ amplitude = 0.6, period = 9.0 }]", motion)).unwrap();
        let run = gangway(&["run", path(&file), "--out", path(&dir.join("out"))]);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success(), "ran");
        assert!(stderr.contains(&format!("{}:", path(&file))) && stderr.contains(expected), "{stderr}");
        assert_eq!(names_in(&dir), ["s.toml"]);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

// ---------------------------------------------------------------------------------------------
// 2. Never touch what was not asked for

const STATES: &str = "gamma,alpha,l5,roll\n0,0,2.2,0.02\n0.1,0.05,2.0,0.01\n";

#[test]
fn solve_never_replaces_its_input_a_link_or_a_special_file() {
    let dir = scratch("never-replaced");
    let input = dir.join("in.csv");
    std::fs::write(&input, STATES).unwrap();
    std::fs::create_dir(dir.join("sub")).unwrap();
    std::os::unix::fs::symlink(&input, dir.join("link.csv")).unwrap();
    std::fs::hard_link(&input, dir.join("hard.csv")).unwrap();
    let fifo = dir.join("fifo");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let same = [
        path(&input).to_owned(),
        format!("{}/./in.csv", path(&dir)),
        format!("{}/sub/../in.csv", path(&dir)),
        path(&dir.join("link.csv")).to_owned(),
        path(&dir.join("hard.csv")).to_owned(),
    ];
    for out in &same {
        let run = gangway(&["solve", "--states", path(&input), "--out", out]);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success() && stderr.contains("is the input `--states` itself: not replaced"), "{out}: {stderr}");
    }
    // A link to another file, a FIFO, a device, a directory: refused, left as they were.
    let other = dir.join("other.csv");
    std::fs::write(&other, "keep").unwrap();
    std::os::unix::fs::symlink(&other, dir.join("other-link.csv")).unwrap();
    for (out, reason) in [
        (dir.join("other-link.csv"), "symbolic link"),
        (fifo.clone(), "not a regular file"),
        (PathBuf::from("/dev/null"), "not a regular file"),
        (dir.join("sub"), "a directory"),
    ] {
        let run = gangway(&["solve", "--states", path(&input), "--out", path(&out)]);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success() && stderr.contains(reason) && stderr.contains("not replaced"), "{}: {stderr}", out.display());
    }
    assert_eq!(std::fs::read_to_string(&input).unwrap(), STATES, "the input is as it was");
    assert_eq!(std::fs::read_to_string(&other).unwrap(), "keep");
    assert!(std::fs::symlink_metadata(dir.join("other-link.csv")).unwrap().file_type().is_symlink());
    {
        use std::os::unix::fs::FileTypeExt;
        assert!(std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
        assert!(std::fs::symlink_metadata("/dev/null").unwrap().file_type().is_char_device());
    }
    assert_eq!(names_in(&dir), ["fifo", "hard.csv", "in.csv", "link.csv", "other-link.csv", "other.csv", "sub"], "nothing left behind");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn solve_writes_to_standard_output_on_request_and_keeps_an_outputs_permissions() {
    use std::os::unix::fs::PermissionsExt;
    let dir = scratch("stdout");
    let (input, output) = (dir.join("in.csv"), dir.join("out.csv"));
    std::fs::write(&input, STATES).unwrap();
    let run = gangway(&["solve", "--states", path(&input), "--out", "-"]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let printed = String::from_utf8(run.stdout).unwrap();
    assert_eq!(printed.lines().count(), 3);
    assert!(printed.starts_with("t,T1,T2,F4"));
    std::fs::write(&output, "old").unwrap();
    std::fs::set_permissions(&output, std::fs::Permissions::from_mode(0o640)).unwrap();
    let run = gangway(&["solve", "--states", path(&input), "--out", path(&output)]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    assert_eq!(std::fs::read_to_string(&output).unwrap(), printed, "the file holds what standard output did");
    assert_eq!(std::fs::metadata(&output).unwrap().permissions().mode() & 0o777, 0o640);
    std::fs::remove_dir_all(&dir).unwrap();
}

// ---------------------------------------------------------------------------------------------
// 3. Interrupted runs leave nothing behind

/// Waits until `found` holds or `limit` passes.
fn wait_for(limit: Duration, mut found: impl FnMut() -> bool) -> bool {
    let start = Instant::now();
    while start.elapsed() < limit {
        if found() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    false
}

fn send(child: &Child, signal: &str) {
    assert!(Command::new("kill").args([&format!("-{signal}"), &child.id().to_string()]).status().unwrap().success());
}

/// A partial output (`.NAME.partial-PID`) in `dir`.
fn partial_in(dir: &Path) -> bool {
    names_in(dir).iter().any(|n| n.contains(".partial-"))
}

/// Waits for `child` to end and returns its status code and standard error.
fn ended(child: Child) -> (Option<i32>, String) {
    let output = child.wait_with_output().unwrap();
    (output.status.code(), String::from_utf8_lossy(&output.stderr).into_owned())
}

#[test]
fn an_interrupted_solve_removes_its_partial_output_and_exits_130_or_143() {
    // The states come through a FIFO that stays open: `solve` has made its partial output and
    // waits for rows when the signal comes.
    for (signal, code) in [("INT", 130), ("TERM", 143)] {
        let dir = scratch(&format!("interrupted-solve-{signal}"));
        let fifo = dir.join("states.fifo");
        assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
        let out = dir.join("out.csv");
        let child = Command::new(env!("CARGO_BIN_EXE_gangway"))
            .args(["solve", "--states", path(&fifo), "--out", path(&out)])
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut writer = std::fs::OpenOptions::new().write(true).open(&fifo).unwrap();
        std::io::Write::write_all(&mut writer, b"gamma,alpha,l5\n0,0,2.2\n").unwrap();
        assert!(wait_for(Duration::from_secs(20), || partial_in(&dir)), "no partial output appeared");
        send(&child, signal);
        let (status, stderr) = ended(child);
        drop(writer);
        assert_eq!(status, Some(code), "SIGNAL {signal}: {stderr}");
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(stderr.contains(&format!("interrupted by SIG{signal}: nothing was written")), "{stderr}");
        assert_eq!(names_in(&dir), ["states.fifo"], "SIG{signal} left files behind");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[test]
fn an_interrupted_run_removes_its_partial_directory_and_exits_130_or_143() {
    // An hour at 10 ms: the run is still writing when the signal comes.
    for (signal, code) in [("INT", 130), ("TERM", 143)] {
        let dir = scratch(&format!("interrupted-run-{signal}"));
        let file = dir.join("s.toml");
        std::fs::write(&file, SCENARIO.replace("duration = 1.0", "duration = 3600.0")).unwrap();
        let out = dir.join("out");
        let child = Command::new(env!("CARGO_BIN_EXE_gangway"))
            .args(["run", path(&file), "--out", path(&out)])
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let writing = || {
            names_in(&dir).iter().find(|n| n.contains(".partial-")).is_some_and(|p| dir.join(p).join("timeseries.csv").exists())
        };
        assert!(wait_for(Duration::from_secs(60), writing), "no partial time series appeared");
        std::thread::sleep(Duration::from_millis(200));
        send(&child, signal);
        let (status, stderr) = ended(child);
        assert_eq!(status, Some(code), "SIG{signal}: {stderr}");
        assert!(stderr.trim_end().lines().last().unwrap_or("").contains(&format!("interrupted by SIG{signal}: nothing was written")), "{stderr}");
        assert_eq!(names_in(&dir), ["s.toml"], "SIG{signal} left files behind");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[test]
fn stale_partials_of_dead_processes_are_removed_by_the_next_run() {
    // What a SIGKILL leaves: partials named for a process that is gone (no PID is this large).
    let dir = scratch("stale");
    let input = dir.join("in.csv");
    std::fs::write(&input, STATES).unwrap();
    std::fs::write(dir.join(".out.csv.partial-4000000000"), "half a file").unwrap();
    std::fs::create_dir_all(dir.join(".out.partial-4000000001").join("m_pp=10")).unwrap();
    std::fs::create_dir_all(dir.join(".out.old-4000000002-0")).unwrap();
    // Another output's partial and a live process's are not ours to remove.
    std::fs::write(dir.join(".other.csv.partial-4000000000"), "not ours").unwrap();
    let live = format!(".out.csv.partial-{}", std::process::id());
    std::fs::write(dir.join(&live), "alive").unwrap();
    let run = gangway(&["solve", "--states", path(&input), "--out", path(&dir.join("out.csv"))]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let scenario = dir.join("s.toml");
    std::fs::write(&scenario, SCENARIO).unwrap();
    let run = gangway(&["run", path(&scenario), "--out", path(&dir.join("out"))]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let mut expected = vec![live.as_str(), ".other.csv.partial-4000000000", "in.csv", "out", "out.csv", "s.toml"];
    expected.sort();
    assert_eq!(names_in(&dir), expected);
    std::fs::remove_dir_all(&dir).unwrap();
}

// ---------------------------------------------------------------------------------------------
// 4. Output directories hold one run

#[test]
fn a_run_replaces_an_earlier_run_whole() {
    // An earlier sweep (case folders, overlay plots) in DIR, then a run without a sweep: DIR holds
    // exactly the files a run into a new directory writes, none of the sweep's.
    let dir = scratch("replaced");
    let (sweep, plain) = (dir.join("sweep.toml"), dir.join("plain.toml"));
    std::fs::write(&sweep, format!("{SCENARIO}\n[sweep]\nm_pp = [10, 70]\n")).unwrap();
    std::fs::write(&plain, SCENARIO).unwrap();
    let (out, fresh) = (dir.join("out"), dir.join("fresh"));
    assert!(gangway(&["run", path(&sweep), "--out", path(&out)]).status.success());
    assert!(names_in(&out).iter().any(|n| n.starts_with("sweep_")));
    let run = gangway(&["run", path(&plain), "--out", path(&out)]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    assert!(gangway(&["run", path(&plain), "--out", path(&fresh)]).status.success());
    assert_eq!(tree(&out), tree(&fresh), "a file of the earlier run survived");
    assert_eq!(names_in(&dir), ["fresh", "out", "plain.toml", "sweep.toml"], "nothing beside");
    // `run --help` says so.
    let help = String::from_utf8(gangway(&["run", "--help"]).stdout).unwrap();
    assert!(help.contains("DIR is replaced whole") && help.contains("no file of it") && help.contains("refused"), "{help}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_run_refuses_an_output_that_is_not_a_run_directory_and_leaves_nothing() {
    // A regular file, a link, a directory of other things: refused before the run, as they were.
    let dir = scratch("not-a-run-directory");
    let file = dir.join("s.toml");
    std::fs::write(&file, SCENARIO).unwrap();
    std::fs::write(dir.join("file"), "a file").unwrap();
    std::fs::create_dir(dir.join("documents")).unwrap();
    std::fs::write(dir.join("documents").join("letter.txt"), "keep").unwrap();
    std::os::unix::fs::symlink(dir.join("documents"), dir.join("link")).unwrap();
    for (out, reason) in [("file", "is not a directory"), ("link", "symbolic link"), ("documents", "no `.gangway-output`")] {
        let run = gangway(&["run", path(&file), "--out", path(&dir.join(out))]);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success() && stderr.contains(reason) && stderr.contains("not replaced"), "{out}: {stderr}");
        assert!(stderr.contains(path(&dir.join(out))), "the error names the path: {stderr}");
    }
    assert_eq!(names_in(&dir), ["documents", "file", "link", "s.toml"]);
    assert_eq!(names_in(&dir.join("documents")), ["letter.txt"]);
    assert_eq!(std::fs::read_to_string(dir.join("file")).unwrap(), "a file");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn two_runs_into_one_directory_at_once_leave_one_whole_run() {
    // A sweep and a plain run started together into one DIR, 20 times: each ends cleanly (the
    // later to land replaces the earlier), and DIR holds exactly one of the two runs' files,
    // nothing beside it.
    let dir = scratch("concurrent");
    let (sweep, plain) = (dir.join("sweep.toml"), dir.join("plain.toml"));
    std::fs::write(&sweep, format!("{SCENARIO}\n[sweep]\nm_pp = [10, 70]\n")).unwrap();
    std::fs::write(&plain, SCENARIO).unwrap();
    let (sweep_fresh, plain_fresh) = (dir.join("sweep-fresh"), dir.join("plain-fresh"));
    assert!(gangway(&["run", path(&sweep), "--out", path(&sweep_fresh)]).status.success());
    assert!(gangway(&["run", path(&plain), "--out", path(&plain_fresh)]).status.success());
    let layouts = [tree(&sweep_fresh), tree(&plain_fresh)];
    let out = dir.join("out");
    for attempt in 0..20 {
        let start = |scenario: &Path| {
            Command::new(env!("CARGO_BIN_EXE_gangway")).args(["run", path(scenario), "--out", path(&out)]).stderr(Stdio::piped()).spawn().unwrap()
        };
        let (a, b) = (start(&sweep), start(&plain));
        let results = [ended(a), ended(b)];
        for (status, stderr) in &results {
            assert!(*status == Some(0) || (*status == Some(1) && stderr.starts_with("error: ")), "attempt {attempt}: {status:?} {stderr}");
        }
        assert!(results.iter().any(|(status, _)| *status == Some(0)), "attempt {attempt}: neither landed: {results:?}");
        let landed = tree(&out);
        assert!(layouts.contains(&landed), "attempt {attempt}: DIR holds a mix: {landed:?}");
        let summary = std::fs::read_to_string(out.join(if landed == layouts[0] { "m_pp=70/summary.json" } else { "summary.json" })).unwrap();
        assert!(serde_json::from_str::<serde_json::Value>(&summary).is_ok(), "attempt {attempt}: a summary cut short");
        assert_eq!(names_in(&dir), ["out", "plain-fresh", "plain.toml", "sweep-fresh", "sweep.toml"], "attempt {attempt}: left behind");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

// ---------------------------------------------------------------------------------------------
// 5. No number without meaning

#[test]
fn a_ratio_of_round_off_is_null_with_its_reason_and_the_tip_errors_stay() {
    // paper-4.1 lands on a point fixed to the ship with the gangway frozen on a levelled
    // platform: the uncompensated tip error is round-off, so no ratio means anything.
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("models/scenarios/paper-4.1-static-load.toml")).unwrap();
    let dir = scratch("round-off-ratio");
    let file = dir.join("s.toml");
    std::fs::write(&file, text.replace("duration = 30.0", "duration = 2.0")).unwrap();
    let out = dir.join("out");
    let run = gangway(&["run", path(&file), "--out", path(&out)]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let none_rms = summary["compensation"]["none"]["tip_error"]["norm"]["rms"].as_f64().unwrap();
    let tolerance = summary["compensation"]["none"]["ratio_tolerance"].as_f64().unwrap();
    assert!(none_rms < tolerance, "uncompensated error {none_rms} m, tolerance {tolerance} m");
    for scheme in ["full", "paper", "none", "platform-only", "gangway-only"] {
        let entry = &summary["compensation"][scheme];
        assert!(entry["ratio"].is_null(), "{scheme}: ratio {}", entry["ratio"]);
        assert!(entry["ratio_reason"].as_str().unwrap().contains("below the tolerance"), "{scheme}");
        assert!(entry["tip_error"]["norm"]["rms"].as_f64().is_some(), "{scheme}: the tip error is still reported");
    }
    assert_no_null_but_explained_ratios(&summary, "summary");
    std::fs::remove_dir_all(&dir).unwrap();
}

// ---------------------------------------------------------------------------------------------
// 6. Messages

#[test]
fn messages_name_the_line_and_escape_control_bytes() {
    // An [extra] table in a parameter file: its line.
    solve_refused("extra-table", "gamma,alpha,l5\n0,0,2.2\n", Some("h0 = 0.65\n\n[extra]\nx = 1\n"), &["p.toml:3: unknown parameter `extra`"]);
    // Control bytes of a binary input are escaped, never sent raw to the terminal.
    let dir = scratch("control-bytes");
    let input = dir.join("in.csv");
    std::fs::write(&input, b"gamma,alpha,l5\n0,\x1b[31m\x07,2.2\n").unwrap();
    let run = gangway(&["solve", "--states", path(&input), "--out", path(&dir.join("out.csv"))]);
    assert!(!run.status.success());
    assert!(!run.stderr.iter().any(|b| *b == 0x1b || *b == 0x07), "raw control bytes: {:?}", String::from_utf8_lossy(&run.stderr));
    assert!(String::from_utf8_lossy(&run.stderr).contains("\\u{1b}[31m\\u{7}"), "{}", String::from_utf8_lossy(&run.stderr));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_sea_states_example_refuses_a_row_count_that_is_not_one() {
    // `cargo test` (without `--test`) builds the examples beside the test binaries
    // (target/…/examples); `cargo test --test suite guarantees::` alone may find an older build.
    let deps = std::env::current_exe().unwrap();
    let example = deps.parent().unwrap().parent().unwrap().join("examples").join("sea_states");
    assert!(example.exists(), "{} not built", example.display());
    for bad in ["abc", "-5", "1.5"] {
        let output = Command::new(&example).arg(bad).output().unwrap();
        assert_eq!(output.status.code(), Some(2), "{bad} accepted");
        assert!(String::from_utf8_lossy(&output.stderr).contains(&format!("found `{bad}`")), "{bad}");
        assert!(output.stdout.is_empty(), "{bad}: rows written");
    }
    let output = Command::new(&example).arg("3").output().unwrap();
    assert!(output.status.success());
    assert_eq!(String::from_utf8_lossy(&output.stdout).lines().count(), 4, "a header and three rows");
}

// ---------------------------------------------------------------------------------------------
// 7. Bounded memory on hostile input

#[test]
fn a_line_longer_than_the_cap_is_refused_before_it_is_read_whole() {
    // An endless line through a FIFO: `solve` stops after the cap (1 MiB), naming it, instead of
    // reading on; the writer sees the pipe close long before 64 MiB.
    let dir = scratch("long-line");
    let fifo = dir.join("states.fifo");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let out = dir.join("out.csv");
    let child = Command::new(env!("CARGO_BIN_EXE_gangway"))
        .args(["solve", "--states", path(&fifo), "--out", path(&out)])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut writer = std::fs::OpenOptions::new().write(true).open(&fifo).unwrap();
    let chunk = vec![b'x'; 1 << 16];
    let mut written = 0usize;
    while written < 64 << 20 {
        match std::io::Write::write_all(&mut writer, &chunk) {
            Ok(()) => written += chunk.len(),
            Err(_) => break,
        }
    }
    drop(writer);
    let (status, stderr) = ended(child);
    assert_eq!(status, Some(1), "{stderr}");
    assert!(stderr.contains("line 1 is longer than 1048576 bytes"), "{stderr}");
    assert!(written < 16 << 20, "{written} bytes were read before the refusal");
    assert_eq!(names_in(&dir), ["states.fifo"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_sweep_beyond_the_total_sample_budget_and_an_oversized_file_are_refused() {
    // 11 one-hour cases at 100 Hz: 3 960 011 samples, beyond the 3 600 001 a run computes.
    let dir = scratch("budget");
    let file = dir.join("s.toml");
    let values: Vec<String> = (0..11).map(|k| (10 * k).to_string()).collect();
    std::fs::write(&file, format!("{}\n[sweep]\nm_pp = [{}]\n", SCENARIO.replace("duration = 1.0", "duration = 3600.0"), values.join(", "))).unwrap();
    let run = gangway(&["run", path(&file), "--out", path(&dir.join("out"))]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success());
    assert!(stderr.contains("11 cases of 360001 samples make 3960011 samples; a run computes at most 3600001 in all"), "{stderr}");
    // A parameter file of 2 MiB is refused without being read whole.
    let parameters = dir.join("p.toml");
    std::fs::write(&parameters, format!("# {}\n", "x".repeat(2 << 20))).unwrap();
    let run = gangway(&["params", "--params", path(&parameters)]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success() && stderr.contains("longer than 1048576 bytes"), "{stderr}");
    assert_eq!(names_in(&dir), ["p.toml", "s.toml"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

// ---------------------------------------------------------------------------------------------
// Hostile inputs: a seeded corpus of mutants of every parser's input, replayed as a test
// (`cargo fuzz` needs a nightly toolchain; this runs on stable, the same inputs every time).

/// xorshift64*: the same mutants on every machine.
struct Mutator(u64);

impl Mutator {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }

    /// A number of `text` (a token starting with a digit) replaced by one of `by`.
    fn replace_a_number(&mut self, text: &mut Vec<u8>, by: &[&str]) {
        let starts: Vec<usize> = (0..text.len()).filter(|&k| text[k].is_ascii_digit() && (k == 0 || !text[k - 1].is_ascii_alphanumeric())).collect();
        if let Some(&start) = starts.get(self.below(starts.len())) {
            let end = (start..text.len()).find(|&k| !(text[k].is_ascii_alphanumeric() || text[k] == b'.' || text[k] == b'-')).unwrap_or(text.len());
            let with = by[self.below(by.len())].as_bytes();
            text.splice(start..end, with.iter().copied());
        }
    }

    /// One mutant of `seed`: an extreme or malformed number in place of one, a byte changed, a
    /// range deleted, a line repeated, or the text cut short; one to three of them.
    fn mutant(&mut self, seed: &[u8]) -> Vec<u8> {
        const HOSTILE: [&str; 14] =
            ["1e308", "-1e308", "1e154", "NaN", "inf", "-inf", "1e-320", "-0", "99999999999999999999999", "1e300", "\"x\"", "[]", "", "0x10"];
        let mut text = seed.to_vec();
        for _ in 0..1 + self.below(3) {
            match self.below(5) {
                0 => self.replace_a_number(&mut text, &HOSTILE),
                1 if !text.is_empty() => {
                    let k = self.below(text.len());
                    text[k] = self.next() as u8;
                }
                2 if !text.is_empty() => {
                    let start = self.below(text.len());
                    let end = (start + 1 + self.below(16)).min(text.len());
                    text.drain(start..end);
                }
                3 => {
                    let lines: Vec<&[u8]> = text.split_inclusive(|b| *b == b'\n').collect();
                    if !lines.is_empty() {
                        let line = lines[self.below(lines.len())].to_vec();
                        let at = self.below(text.len());
                        text.splice(at..at, line);
                    }
                }
                _ => {
                    let keep = self.below(text.len() + 1);
                    text.truncate(keep);
                }
            }
        }
        text
    }
}

/// Runs `check` on `input`; a panic fails the test with the input shown.
fn survives(what: &str, input: &[u8], check: impl FnOnce() + std::panic::UnwindSafe) {
    if std::panic::catch_unwind(check).is_err() {
        panic!("{what} panicked on {:?}", String::from_utf8_lossy(input));
    }
}

#[test]
fn mutated_inputs_of_every_parser_are_refused_or_give_finite_numbers() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let machine = gangway::Machine::new(gangway::Parameters::default());
    let mut mutator = Mutator(0x9e37_79b9_7f4a_7c15);
    // CSV states: solved or refused; every number written is finite.
    let states = b"t,gamma,alpha,l5,l_pp,m_pp,roll,roll_d,roll_dd,heave,heave_dd,h_d,alpha_dd\n0,0.3,0.1,2.2,1.0,80,0.05,0.1,-0.2,0.3,0.5,0.01,0.1\n0.1,0.31,0.1,2.2,1.08,80,0.06,0.09,-0.2,0.32,0.4,0,0\n";
    for _ in 0..5000 {
        let input = mutator.mutant(states);
        let machine = &machine;
        survives("solve", &input, std::panic::AssertUnwindSafe(|| {
            let mut out = Vec::new();
            if gangway::io::solve_stream(machine, gangway::LoadModel::Full, "in.csv", input.as_slice(), &mut out).is_ok() {
                let text = String::from_utf8(out).unwrap();
                for line in text.lines().skip(1) {
                    assert!(line.split(',').all(|v| v.parse::<f64>().is_ok_and(f64::is_finite)), "{line}");
                }
            }
        }));
    }
    // Parameter files: refused, or a machine that solves a plain state to finite forces or refuses it.
    let parameters = toml::to_string(&gangway::Parameters::default()).unwrap();
    for _ in 0..2000 {
        let input = mutator.mutant(parameters.as_bytes());
        survives("parameters", &input, || {
            if let Ok(p) = gangway::Parameters::from_toml("p.toml", &String::from_utf8_lossy(&input)) {
                let gangway_state = gangway::GangwayState { l5: [2.2, 0.0, 0.0].into(), l_pp: [1.0, 0.0, 0.0].into(), m_pp: 80.0, ..Default::default() };
                if let Ok(f) = gangway::Machine::new(p).solve(&gangway::State::still(p.h0, gangway_state), gangway::LoadModel::Full) {
                    assert_eq!(f.first_non_finite(), None);
                }
            }
        });
    }
    // Scenarios: every shipped one mutated is refused or parses.
    for entry in std::fs::read_dir(root.join("models/scenarios")).unwrap().flatten() {
        let seed = std::fs::read(entry.path()).unwrap();
        for _ in 0..150 {
            let input = mutator.mutant(&seed);
            survives("scenario", &input, || {
                let _ = gangway::scenario::Scenario::from_toml("s.toml", &String::from_utf8_lossy(&input));
            });
        }
    }
    // Model files: refused with an error, or loaded.
    for name in ["gangway.toml", "pendulum.toml", "cart_pole.toml"] {
        let seed = std::fs::read(root.join("models").join(name)).unwrap();
        for _ in 0..150 {
            let input = mutator.mutant(&seed);
            survives("model", &input, || {
                let _ = gangway_codegen::front::model::LoadedModel::from_source("models/m.toml", String::from_utf8_lossy(&input).into_owned());
            });
        }
    }
}

#[test]
fn mutated_short_scenarios_run_to_finite_outputs_or_are_refused() {
    // Runs of the short scenario's mutants: whole output with every number finite, or an error
    // and nothing written.
    let dir = scratch("mutated-runs");
    let mut mutator = Mutator(0x2545_f491_4f6c_dd1d);
    let (mut ran, mut landed) = (0, 0);
    for k in 0..60 {
        // Numbers only, extreme but well formed, so that most mutants parse and run.
        let mut input = SCENARIO.as_bytes().to_vec();
        for _ in 0..1 + mutator.below(2) {
            mutator.replace_a_number(&mut input, &["1e308", "1e154", "1e-300", "0", "1e6", "-1e6", "1e30", "7.5", "0.001"]);
        }
        let Ok(scenario) = gangway::scenario::Scenario::from_toml("s.toml", &String::from_utf8_lossy(&input)) else { continue };
        if scenario.steps > 400 || scenario.sweep.as_ref().is_some_and(|(_, v)| v.len() > 3) {
            continue;
        }
        let out = dir.join(format!("run-{k}"));
        ran += 1;
        survives("run", &input, std::panic::AssertUnwindSafe(|| match gangway::scenario::run_scenario(&scenario, &out) {
            Ok(()) => {
                landed += 1;
                for file in tree(&out).iter().filter(|f| f.ends_with(".csv")) {
                    let text = std::fs::read_to_string(out.join(file)).unwrap();
                    for line in text.lines().skip(1) {
                        assert!(line.split(',').all(|v| v.parse::<f64>().is_ok_and(f64::is_finite)), "{file}: {line}");
                    }
                }
                for file in tree(&out).iter().filter(|f| f.ends_with("summary.json")) {
                    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join(file)).unwrap()).unwrap();
                    assert_no_null_but_explained_ratios(&summary, file);
                }
            }
            Err(_) => assert!(!out.exists(), "a failed run left {}", out.display()),
        }));
    }
    assert!(ran >= 10 && landed >= 5, "{ran} mutants ran, {landed} landed: the corpus tests little");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn random_states_within_the_documented_ranges_solve_to_finite_forces() {
    // Property: a state inside docs/model.md's ranges (deck attitude within ±0.2 rad, rates and
    // accelerations of a ship at sea, joints within their strokes, a person of up to 200 kg on
    // the gangway) is either solved to finite forces or refused for a reason of the machine
    // (a leg beyond its stroke); never a number that is not finite.
    let machine = gangway::Machine::new(gangway::Parameters::default());
    let mut random = Mutator(0x1234_5678_9abc_def1);
    let mut uniform = |low: f64, high: f64| low + (high - low) * (random.next() >> 11) as f64 / (1u64 << 53) as f64;
    let mut solved = 0;
    for _ in 0..3000 {
        let mut deck = gangway::DeckMotion::still();
        for k in 0..6 {
            let angle = k >= 3;
            deck.pose[k] = if angle { uniform(-0.2, 0.2) } else { uniform(-2.0, 2.0) };
            deck.rate[k] = if angle { uniform(-0.3, 0.3) } else { uniform(-1.5, 1.5) };
            deck.acceleration[k] = if angle { uniform(-0.5, 0.5) } else { uniform(-3.0, 3.0) };
        }
        let l5 = uniform(1.6, 2.8);
        let mut joint = |low: f64, high: f64, rate: f64| gangway::Trajectory::new(uniform(low, high), uniform(-rate, rate), uniform(-2.0 * rate, 2.0 * rate));
        let gangway_state = gangway::GangwayState {
            gamma: joint(-3.1, 3.1, 0.3),
            alpha: joint(-0.4, 0.4, 0.2),
            l5: gangway::Trajectory::new(l5, 0.1, -0.05),
            l_pp: gangway::Trajectory::new(l5 / 2.0, 0.5, 0.0),
            m_pp: 150.0,
        };
        let state = gangway::State {
            t: 0.0,
            deck,
            platform: gangway::PlatformCommand::Level { h: gangway::Trajectory::new(0.65, 0.0, 0.0) },
            gangway: gangway_state,
        };
        match machine.solve(&state, gangway::LoadModel::Full) {
            Ok(f) => {
                assert_eq!(f.first_non_finite(), None, "{state:?}");
                solved += 1;
            }
            Err(e) => assert!(matches!(e, gangway::SolveError::LegOutOfStroke { .. }), "{e} for {state:?}"),
        }
    }
    assert!(solved > 1000, "only {solved} of 3000 states solved");
}

#[test]
fn a_duty_whose_power_overflows_is_refused_by_name_and_writes_nothing() {
    // Forces and speeds of 1e200 are finite; their product is not: `duty` names the quantity
    // instead of writing null into duty.json.
    let dir = scratch("duty-overflow");
    let series = dir.join("series.csv");
    std::fs::write(&series, "t,F,v\n0,0,0\n0.1,1e200,1e200\n0.2,-1e200,-1e200\n0.3,0,0\n").unwrap();
    let out = dir.join("out");
    let run = gangway(&["duty", path(&series), "--column", "F:v", "--out", path(&out)]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success(), "written");
    assert!(stderr.contains("duty `F.power.") && stderr.contains("is not finite") && stderr.contains("nothing was written"), "{stderr}");
    assert_eq!(names_in(&dir), ["series.csv"]);
    // The same series with plain numbers lands, every number finite.
    std::fs::write(&series, "t,F,v\n0,0,0\n0.1,1e3,0.2\n0.2,-1e3,-0.2\n0.3,0,0\n").unwrap();
    let run = gangway(&["duty", path(&series), "--column", "F:v", "--out", path(&out)]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let duty: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("duty.json")).unwrap()).unwrap();
    assert_no_null_but_explained_ratios(&duty, "duty");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_output_that_cannot_be_written_names_the_operation_and_the_path() {
    // /proc takes no new files or folders: the error says what was being done and where,
    // not a bare "os error".
    let dir = scratch("unwritable-place");
    let input = dir.join("in.csv");
    std::fs::write(&input, STATES).unwrap();
    let run = gangway(&["solve", "--states", path(&input), "--out", "/proc/gangway-out.csv"]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success() && stderr.contains("/proc/gangway-out.csv: creating the output:"), "{stderr}");
    let scenario = dir.join("s.toml");
    std::fs::write(&scenario, SCENARIO).unwrap();
    let run = gangway(&["run", path(&scenario), "--out", "/proc/gangway-out"]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success() && stderr.contains("creating the directory /proc/.gangway-out.partial-"), "{stderr}");
    let run = gangway(&["solve", "--states", path(&dir.join("missing.csv")), "--out", path(&dir.join("out.csv"))]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success() && stderr.contains("missing.csv: opening the states:"), "{stderr}");
    assert_eq!(names_in(&dir), ["in.csv", "s.toml"]);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_duty_series_line_longer_than_the_cap_is_refused() {
    // `gangway duty` reads its series under the same 1 MiB line cap as `solve`.
    let dir = scratch("duty-long-line");
    let series = dir.join("series.csv");
    std::fs::write(&series, format!("t,F\n0,{}\n", "1".repeat(2 << 20))).unwrap();
    let run = gangway(&["duty", path(&series), "--column", "F", "--out", path(&dir.join("out"))]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success() && stderr.contains("line 2 is longer than 1048576 bytes"), "{stderr}");
    assert_eq!(names_in(&dir), ["series.csv"]);
    std::fs::remove_dir_all(&dir).unwrap();
}
