//! Hostile input, as a careless or hostile user would give it: output directories that hold a
//! user's files or the command's own inputs, tampered caches, values at the edges of f64,
//! absurd thread counts, closed pipes. Each case runs the `gangway` binary and checks that it
//! refuses with the place named, exits non-zero and touches nothing, or does the right thing.

use crate::common;
use crate::vessels;

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

use vessels::{frequencies, hull_like, write_vessel};

fn scratch(case: &str) -> PathBuf {
    common::scratch("hostile", case)
}

fn gangway(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gangway")).args(args).stdin(Stdio::null()).output().expect("the binary runs")
}

fn path(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// Every file and folder below `dir` with its contents (folders as `None`), sorted: what a test
/// compares before and after a command that must touch nothing.
fn snapshot(dir: &Path) -> Vec<(String, Option<Vec<u8>>)> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<(String, Option<Vec<u8>>)>) {
        for entry in std::fs::read_dir(dir).unwrap().flatten() {
            let p = entry.path();
            let name = p.strip_prefix(root).unwrap().to_string_lossy().into_owned();
            let kind = entry.file_type().unwrap();
            if kind.is_symlink() {
                out.push((format!("{name} -> {}", std::fs::read_link(&p).unwrap().display()), None));
            } else if kind.is_dir() {
                out.push((format!("{name}/"), None));
                walk(root, &p, out);
            } else {
                out.push((name, Some(std::fs::read(&p).unwrap())));
            }
        }
    }
    let mut out = Vec::new();
    walk(dir, dir, &mut out);
    out.sort();
    out
}

use common::SHORT_SCENARIO as SCENARIO;

const SCATTER: &str = "hs,6.0,8.0\n0.5,5,10\n1.0,10,20\n";

/// A small study screened spectrally (seconds), its vessel and scatter table beside it in `dir`.
fn study_in(dir: &Path, extra: &str) -> PathBuf {
    write_vessel(dir, "hull", &frequencies(0.05, 6.0, 60), 15.0, hull_like);
    std::fs::write(dir.join("scatter.csv"), SCATTER).unwrap();
    let text = format!(
        r#"description = "hostile study"
vessel = "hull.toml"
p_base = [0.0, 0.0, 0.0]
platform = "level"
gangway = "track"
landing = [2.3, 0.3, 1.0]
scatter = "scatter.csv"
scatter_periods = "tp"
headings_deg = [180.0]
spectrum = "jonswap"
duration = 40.0
time_step = 0.05
seeds = [3]
frequencies = 64
max_tail_energy = 0.05
{extra}
[limits]
leg_stroke = 1.0
telescope_stroke = 1.0
"#
    );
    let file = dir.join("study.toml");
    std::fs::write(&file, text).unwrap();
    file
}

/// Asserts that `output` is a refusal that names `out` and says `reason`, and that `dir` is as
/// `before` holds it.
fn refused_untouched(output: &Output, out: &Path, reason: &str, dir: &Path, before: &[(String, Option<Vec<u8>>)]) {
    let message = stderr(output);
    assert!(!output.status.success(), "{}: not refused: {message}", out.display());
    assert!(message.contains(reason) && message.contains("not replaced"), "{}: `{reason}` not in {message}", out.display());
    assert!(message.contains(path(out).trim_end_matches('/')), "the message names the output: {message}");
    assert_eq!(snapshot(dir), before, "{}: something was touched", out.display());
}

// ---------------------------------------------------------------------------------------------
// Output directories: replaced only when provably this tool's own earlier output

#[test]
fn an_operability_output_over_its_own_study_folder_is_refused_and_nothing_is_touched() {
    // `gangway operability ws/study.toml --out ws`: ws holds the study, its vessel, its scatter
    // table and a notes file, and (as before, when a summary.json sat in it) an earlier run's
    // summary. Nothing of it may go.
    let dir = scratch("study-over-its-folder");
    let ws = dir.join("ws");
    std::fs::create_dir(&ws).unwrap();
    let study = study_in(&ws, "method = \"spectral\"");
    std::fs::write(ws.join("notes.txt"), "my notes").unwrap();
    std::fs::write(ws.join("summary.json"), "{}").unwrap();
    let before = snapshot(&dir);
    let run = gangway(&["operability", path(&study), "--out", path(&ws)]);
    refused_untouched(&run, &ws, "an input of this command", &dir, &before);
    // The same study into a folder of its own works, and the folder is then replaceable.
    let out = dir.join("out");
    for _ in 0..2 {
        let run = gangway(&["operability", path(&study), "--out", path(&out)]);
        assert!(run.status.success(), "{}", stderr(&run));
    }
    assert!(out.join(".gangway-output").is_file());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_run_or_a_duty_into_a_folder_holding_its_input_is_refused() {
    // `run` into the folder of its own scenario, `duty` into the earlier run whose series it
    // reads (that folder is the tool's own output, but it holds the input).
    let dir = scratch("holds-input");
    let scenario = dir.join("s.toml");
    std::fs::write(&scenario, SCENARIO).unwrap();
    let before = snapshot(&dir);
    refused_untouched(&gangway(&["run", path(&scenario), "--out", path(&dir)]), &dir, "an input of this command", &dir, &before);
    let out = dir.join("out");
    assert!(gangway(&["run", path(&scenario), "--out", path(&out)]).status.success());
    let before = snapshot(&dir);
    let series = out.join("timeseries.csv");
    let duty = gangway(&["duty", path(&series), "--column", "F1", "--out", path(&out)]);
    refused_untouched(&duty, &out, "an input of this command", &dir, &before);
    // Through a symbolic link to the folder, and by `..`, the folder is still the input's.
    std::os::unix::fs::symlink(&out, dir.join("alias")).unwrap();
    let before = snapshot(&dir);
    let by_dots = format!("{}/out/../out/timeseries.csv", path(&dir));
    let duty = gangway(&["duty", &by_dots, "--column", "F1", "--out", path(&out)]);
    refused_untouched(&duty, &out, "an input of this command", &dir, &before);
    let through_link = format!("{}/alias/timeseries.csv", path(&dir));
    let duty = gangway(&["duty", &through_link, "--column", "F1", "--out", path(&out)]);
    refused_untouched(&duty, &out, "an input of this command", &dir, &before);
    // Into a folder of its own, the duty of the run's series works.
    let duty = gangway(&["duty", path(&series), "--column", "F1", "--out", path(&dir.join("duty"))]);
    assert!(duty.status.success(), "{}", stderr(&duty));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_folder_with_a_summary_json_but_no_marker_is_not_taken_for_an_earlier_run() {
    // A repository with results/summary.json (and a .git beside), a folder with a duty.json a
    // folder down: neither is this tool's output, and neither is replaced.
    let dir = scratch("no-marker");
    let scenario = dir.join("s.toml");
    std::fs::write(&scenario, SCENARIO).unwrap();
    let repository = dir.join("repository");
    std::fs::create_dir_all(repository.join(".git/objects")).unwrap();
    std::fs::write(repository.join(".git/HEAD"), "ref: refs/heads/main\n").unwrap();
    std::fs::create_dir_all(repository.join("results")).unwrap();
    std::fs::write(repository.join("results/summary.json"), "{}").unwrap();
    std::fs::write(repository.join("summary.json"), "{}").unwrap();
    let nested = dir.join("nested");
    std::fs::create_dir_all(nested.join("case")).unwrap();
    std::fs::write(nested.join("case/duty.json"), "{}").unwrap();
    let before = snapshot(&dir);
    for out in [&repository, &nested] {
        let run = gangway(&["run", path(&scenario), "--out", path(out)]);
        refused_untouched(&run, out, "no `.gangway-output`", &dir, &before);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_earlier_output_with_a_foreign_file_or_a_link_added_is_refused() {
    // A real earlier run, then a user's file put into it, or a link to a folder outside (which
    // a replacement would have followed), or a forged marker: refused, nothing touched.
    let dir = scratch("foreign-added");
    let scenario = dir.join("s.toml");
    std::fs::write(&scenario, SCENARIO).unwrap();
    let out = dir.join("out");
    assert!(gangway(&["run", path(&scenario), "--out", path(&out)]).status.success());
    let marker = std::fs::read_to_string(out.join(".gangway-output")).unwrap();
    let listed = |name: &str| marker.lines().any(|l| l.split('\t').next() == Some(name) && l.split('\t').count() == 3);
    assert!(listed("summary.json") && listed("timeseries.csv"), "each file with its size and time: {marker}");
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let before = snapshot(&dir);
    refused_untouched(&gangway(&["run", path(&scenario), "--out", path(&out)]), &out, "`notes.txt`", &dir, &before);
    std::fs::remove_file(out.join("notes.txt")).unwrap();
    let outside = dir.join("outside");
    std::fs::create_dir(&outside).unwrap();
    std::fs::write(outside.join("keep.txt"), "keep").unwrap();
    std::os::unix::fs::symlink(&outside, out.join("link")).unwrap();
    let before = snapshot(&dir);
    refused_untouched(&gangway(&["run", path(&scenario), "--out", path(&out)]), &out, "symbolic link `link`", &dir, &before);
    std::fs::remove_file(out.join("link")).unwrap();
    // A marker that is not this tool's (its first line changed) proves nothing.
    std::fs::write(out.join(".gangway-output"), marker.replacen("gangway output directory", "some directory", 1)).unwrap();
    let before = snapshot(&dir);
    refused_untouched(&gangway(&["run", path(&scenario), "--out", path(&out)]), &out, "no `.gangway-output`", &dir, &before);
    // Restored, the earlier run is replaced whole.
    std::fs::write(out.join(".gangway-output"), &marker).unwrap();
    let run = gangway(&["run", path(&scenario), "--out", path(&out)]);
    assert!(run.status.success(), "{}", stderr(&run));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_output_named_dot_or_dot_dot_is_refused() {
    let dir = scratch("dots");
    let scenario = dir.join("s.toml");
    std::fs::write(&scenario, SCENARIO).unwrap();
    let before = snapshot(&dir);
    for out in [format!("{}/.", path(&dir)), format!("{}/sub/..", path(&dir)), "/".to_owned()] {
        let run = gangway(&["run", path(&scenario), "--out", &out]);
        let message = stderr(&run);
        assert!(!run.status.success() && message.contains("not replaced"), "{out}: {message}");
    }
    assert_eq!(snapshot(&dir), before);
    std::fs::remove_dir_all(&dir).unwrap();
}

// ---------------------------------------------------------------------------------------------
// The `--resume` cache: a cached cell is taken only when it proves to be its cell's outcome

/// The cache files of a resumed study's `out`, sorted.
fn cache_files(out: &Path) -> Vec<PathBuf> {
    let cache = out.with_file_name(format!("{}.cells", out.file_name().unwrap().to_string_lossy()));
    let mut files: Vec<PathBuf> = std::fs::read_dir(&cache).unwrap().flatten().map(|e| e.path()).collect();
    files.sort();
    files
}

#[test]
fn tampered_swapped_or_truncated_cache_cells_are_computed_again_and_the_results_are_unchanged() {
    // A resumed study whose cache was tampered with: a cell's utilisations cut to one, a NaN, a
    // negative value, two cells' files swapped, one emptied. Each such cell is computed again
    // (the closing lines say how many), and the study's files are those of a run without cache.
    let dir = scratch("cache");
    let study = study_in(&dir, "");
    let plain = dir.join("plain");
    let run = gangway(&["operability", path(&study), "--out", path(&plain)]);
    assert!(run.status.success(), "{}", stderr(&run));
    let files = |out: &Path| ["operability.csv", "duty_cells.csv", "summary.json"].map(|f| std::fs::read(out.join(f)).unwrap());
    let out = dir.join("resumed");
    let resumed = |expected: &str| {
        let run = gangway(&["operability", path(&study), "--out", path(&out), "--resume"]);
        let message = stderr(&run);
        assert!(run.status.success(), "{message}");
        assert!(message.contains(expected), "`{expected}` not in {message}");
        assert_eq!(files(&out), files(&plain), "a tampered cache changed the results");
        message
    };
    resumed("0 of 4 cells taken from");
    let cells = cache_files(&out);
    assert_eq!(cells.len(), 4, "{cells:?}");
    let record = |file: &Path| -> serde_json::Value { serde_json::from_str(&std::fs::read_to_string(file).unwrap()).unwrap() };
    let write = |file: &Path, value: &serde_json::Value| std::fs::write(file, value.to_string()).unwrap();
    // Utilisations cut to one, a NaN, a negative maximum (as bits, the cache's form), an empty file.
    let mut cut = record(&cells[0]);
    let utilisations = cut["outcome"]["utilisations"].as_array_mut().expect("an evaluated cell");
    utilisations.truncate(1);
    write(&cells[0], &cut);
    let mut not_a_number = record(&cells[1]);
    not_a_number["outcome"]["utilisations"][0] = serde_json::json!(f64::NAN.to_bits());
    write(&cells[1], &not_a_number);
    let mut negative = record(&cells[2]);
    negative["outcome"]["maxima"][0] = serde_json::json!((-1.0f64).to_bits());
    write(&cells[2], &negative);
    std::fs::write(&cells[3], "").unwrap();
    resumed("4 cached cells were not taken");
    resumed("4 of 4 cells taken from");
    // Two cells' files swapped: each is another cell's.
    let (a, b) = (std::fs::read(&cells[0]).unwrap(), std::fs::read(&cells[1]).unwrap());
    std::fs::write(&cells[0], &b).unwrap();
    std::fs::write(&cells[1], &a).unwrap();
    resumed("2 cached cells were not taken");
    // A cell whose utilisation no longer is its maximum over its limit.
    let mut forged = record(&cells[0]);
    forged["outcome"]["utilisations"][0] = serde_json::json!(0.5f64.to_bits());
    write(&cells[0], &forged);
    resumed("1 cached cell was not taken");
    std::fs::remove_dir_all(&dir).unwrap();
}

// ---------------------------------------------------------------------------------------------
// Values at the edges of f64, repeated names, thread counts

#[test]
fn a_duty_series_with_a_column_twice_or_ranges_beyond_f64_is_refused_by_name() {
    // Two `F1` columns: which one is the series? A range from −1e308 to 1e308 overflows f64.
    let dir = scratch("duty-edges");
    let series = dir.join("series.csv");
    let out = dir.join("out");
    let refused = |text: &str, expected: &str| {
        std::fs::write(&series, text).unwrap();
        let run = gangway(&["duty", path(&series), "--column", "F1", "--out", path(&out)]);
        let message = stderr(&run);
        assert!(!run.status.success() && message.contains(expected), "`{expected}` not in {message}");
        assert!(!out.exists(), "nothing is written");
    };
    refused("t,F1,F1\n0,1,5\n1,2,6\n2,1,5\n", "column `F1` appears twice (columns 2 and 3)");
    refused("t,F1\n0,0\n1,1e308\n2,-1e308\n3,0\n", "a range beyond the largest number");
    refused("t,F1\n0,0\n1,1.7e308\n2,-1.7e308\n3,1.7e308\n", "F1");
    // Near the edge but within it, the duty is written, every number finite.
    std::fs::write(&series, "t,F1\n0,0\n1,8e307\n2,-8e307\n3,0\n").unwrap();
    let run = gangway(&["duty", path(&series), "--column", "F1", "--out", path(&out)]);
    assert!(run.status.success(), "{}", stderr(&run));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_study_refuses_repeated_seeds_directions_without_spreading_and_gamma_beyond_seven() {
    let dir = scratch("study-edges");
    let cases = [
        ("seeds = [3]", "seeds = [1, 1]", "`seeds` gives seed 1 twice"),
        ("seeds = [3]", "seeds = [3]\ndirections = 5", "`directions` needs a `spreading` exponent above 0"),
        ("seeds = [3]", "seeds = [3]\nspreading = 1e308", "`spreading` (the cos^n exponent) must be finite and from 0 to 100, found 1e308"),
        ("seeds = [3]", "seeds = [3]\ngamma = 15.0", "`gamma` must be from 1 (Pierson–Moskowitz) to 7, found 15"),
    ];
    for (from, to, expected) in cases {
        let study = study_in(&dir, "method = \"spectral\"");
        std::fs::write(&study, std::fs::read_to_string(&study).unwrap().replace(from, to)).unwrap();
        let run = gangway(&["operability", path(&study), "--out", path(&dir.join("out"))]);
        let message = stderr(&run);
        assert!(!run.status.success() && message.contains(expected) && message.contains("study.toml:"), "`{expected}` not in {message}");
        assert!(!dir.join("out").exists());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn scatter_tables_with_values_off_any_sea_are_refused_with_the_line_and_a_bom_is_read() {
    // An Hs of 1e308 or a period of 1.7e308 (whose heat map never finished drawing), a table of
    // a million bins; a byte order mark, as spreadsheets write, is not part of the header.
    let dir = scratch("scatter-edges");
    let study = study_in(&dir, "method = \"spectral\"");
    let out = dir.join("out");
    let run_with = |table: &str| {
        std::fs::write(dir.join("scatter.csv"), table).unwrap();
        gangway(&["operability", path(&study), "--out", path(&out)])
    };
    for (table, expected) in [
        ("hs,6.0,8.0\n0.5,5,10\n1e308,10,20\n", "scatter.csv:3: hs = 1e308 m: a sea's Hs is from 0.001 m to 30 m"),
        ("hs,6.0,1.7e308\n0.5,5,10\n", "scatter.csv:1: period 1.7e308 s is longer than 60 s"),
        ("hs,6.0,8.0\n1e-200,5,10\n", "hs = 1e-200 m"),
        ("hs,6.0\n0.5,1e308\n1.0,1e308\n", "the occurrences sum to inf"),
    ] {
        let run = run_with(table);
        let message = stderr(&run);
        assert!(!run.status.success() && message.contains(expected), "`{expected}` not in {message}");
        assert!(!out.exists());
    }
    let mut large = String::from("hs");
    for j in 0..200 {
        large += &format!(",{}", 3.0 + 0.1 * j as f64);
    }
    large.push('\n');
    for i in 0..100 {
        large += &format!("{}{}\n", 0.1 + 0.1 * i as f64, ",1".repeat(200));
    }
    let run = run_with(&large);
    assert!(!run.status.success() && stderr(&run).contains("100 Hs rows × 200 periods make 20000 bins, more than the 10000"), "{}", stderr(&run));
    let run = run_with(&format!("\u{feff}{SCATTER}"));
    assert!(run.status.success(), "a byte order mark: {}", stderr(&run));
    let run = run_with(&SCATTER.replace("hs,", "height,"));
    assert!(!run.status.success() && stderr(&run).contains("found `height`"), "{}", stderr(&run));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn thread_counts_of_zero_or_beyond_the_cap_are_refused_before_anything_starts() {
    let dir = scratch("threads");
    let states = dir.join("states.csv");
    std::fs::write(&states, "gamma,alpha,l5\n0,0,2.2\n").unwrap();
    let study = study_in(&dir, "method = \"spectral\"");
    for threads in ["0", "257", "100000", "18446744073709551615"] {
        let solve = gangway(&["solve", "--states", path(&states), "--out", path(&dir.join("forces.csv")), "--threads", threads]);
        assert!(!solve.status.success() && stderr(&solve).contains(&format!("--threads {threads}")), "{}", stderr(&solve));
        let study = gangway(&["operability", path(&study), "--out", path(&dir.join("out")), "--threads", threads]);
        assert!(!study.status.success() && stderr(&study).contains(&format!("--threads {threads}")), "{}", stderr(&study));
    }
    assert!(!dir.join("forces.csv").exists() && !dir.join("out").exists());
    let solve = gangway(&["solve", "--states", path(&states), "--out", path(&dir.join("forces.csv")), "--threads", "256"]);
    assert!(solve.status.success(), "{}", stderr(&solve));
    std::fs::remove_dir_all(&dir).unwrap();
}

// ---------------------------------------------------------------------------------------------
// Closed pipes, full disks, binary input

#[test]
fn a_closed_pipe_ends_solve_quietly_and_a_full_standard_output_is_an_error() {
    // `gangway solve --out - | head -1`: the reader has what it wanted; no message, success.
    // Standard output on a full device (/dev/full): an error that names standard output, not
    // the input, as `--help` and `params` do too.
    let dir = scratch("pipes");
    let states = dir.join("in.csv");
    let mut text = String::from("gamma,alpha,l5\n");
    for k in 0..50_000 {
        text += &format!("{},0.1,2.2\n", 0.001 * (k % 100) as f64);
    }
    std::fs::write(&states, text).unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_gangway"))
        .args(["solve", "--states", path(&states), "--out", "-"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    {
        use std::io::BufRead;
        let mut first = String::new();
        std::io::BufReader::new(child.stdout.take().unwrap()).read_line(&mut first).unwrap();
        assert!(first.starts_with("t,"), "{first}");
        // The reader closes its end here.
    }
    let ended = child.wait_with_output().unwrap();
    assert!(ended.status.success(), "exit {:?}: {}", ended.status, stderr(&ended));
    assert_eq!(stderr(&ended), "", "a closed pipe is no error");
    if Path::new("/dev/full").exists() {
        let full = || std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
        for args in [&["solve", "--states", path(&states), "--out", "-"][..], &["--help"], &["params"], &["solve", "--help"]] {
            let run = Command::new(env!("CARGO_BIN_EXE_gangway")).args(args).stdout(full()).stderr(Stdio::piped()).output().unwrap();
            let message = stderr(&run);
            assert!(!run.status.success(), "{args:?} succeeded on a full device");
            assert!(message.contains("standard output") && !message.contains("in.csv"), "{args:?}: {message}");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_binary_file_given_as_csv_is_refused_without_its_bytes_in_the_message() {
    let dir = scratch("binary");
    let binary = dir.join("program.csv");
    let bytes: Vec<u8> = std::fs::read(env!("CARGO_BIN_EXE_gangway")).unwrap().into_iter().take(4096).collect();
    std::fs::write(&binary, &bytes).unwrap();
    for args in [
        vec!["solve", "--states", path(&binary), "--out", "-"],
        vec!["duty", path(&binary), "--column", "F1", "--out", path(&dir.join("out"))],
    ] {
        let run = gangway(&args);
        let message = stderr(&run);
        assert!(!run.status.success() && message.contains("is not a CSV header") && message.len() < 300, "{message}");
        assert!(!message.contains("ELF"), "{message}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_vessel_name_with_an_escape_byte_does_not_reach_the_terminal_raw() {
    let dir = scratch("vessel-escape");
    write_vessel(&dir, "hull", &frequencies(0.05, 4.0, 20), 15.0, hull_like);
    let toml = dir.join("hull.toml");
    let text = std::fs::read_to_string(&toml).unwrap().replace("name = \"hull\"", "name = \"hull\\u001b[2J\"");
    std::fs::write(&toml, text).unwrap();
    let shown = gangway(&["vessel", "show", path(&toml)]);
    let out = String::from_utf8_lossy(&shown.stdout);
    assert!(shown.status.success(), "{}", stderr(&shown));
    assert!(!out.contains('\u{1b}') && out.contains("hull\\u{1b}[2J"), "{out}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_vessel_import_never_writes_over_its_input_or_a_file_it_did_not_write() {
    // `vessel import-wamit hull.4 --out hull.4` (the table would go to hull.csv, the vessel over
    // the input), over a hand-written vessel file or table: refused, nothing touched. Over its
    // own earlier import: replaced.
    let dir = scratch("vessel-import");
    let mut text = String::new();
    for period in [20.0, 10.0, 6.0, 4.0] {
        for heading in [0.0, 90.0, 180.0, 270.0] {
            for mode in 1..=6 {
                let value = if mode == 3 { 1.0 } else { 0.0 };
                text += &format!("{period} {heading} {mode} {value} 0.0 {value} 0.0\n");
            }
        }
    }
    let input = dir.join("hull.4");
    std::fs::write(&input, &text).unwrap();
    let import = |out: &Path| gangway(&["vessel", "import-wamit", path(&input), "--ulen", "1", "--name", "hull", "--out", path(out)]);
    let before = snapshot(&dir);
    let over_input = import(&input);
    assert!(!over_input.status.success() && stderr(&over_input).contains("is an input of this command: not replaced"), "{}", stderr(&over_input));
    assert_eq!(snapshot(&dir), before);
    // A hand-written vessel file, and a table of someone else's beside a new name.
    std::fs::write(dir.join("mine.toml"), "name = \"mine\"\n").unwrap();
    std::fs::write(dir.join("other.csv"), "my table\n").unwrap();
    let before = snapshot(&dir);
    for (out, reason) in [("mine.toml", "was not written by an import"), ("other.toml", "is not the table of a vessel file this tool wrote")] {
        let run = import(&dir.join(out));
        assert!(!run.status.success() && stderr(&run).contains(reason) && stderr(&run).contains("not replaced"), "{out}: {}", stderr(&run));
        assert_eq!(snapshot(&dir), before, "{out}");
    }
    // Its own import, twice into one name: the second replaces the first.
    let out = dir.join("hull.toml");
    for _ in 0..2 {
        let run = import(&out);
        assert!(run.status.success(), "{}", stderr(&run));
    }
    assert!(std::fs::read_to_string(&out).unwrap().starts_with("# Written by gangway"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_earlier_output_whose_file_was_edited_or_named_with_a_slash_or_dot_is_handled() {
    // A user's notes written into an earlier run's summary.json (its size and time no longer
    // the ones the marker lists): refused, so the edit is not lost. `out/` is `out`; `out/.`
    // names no directory of its own, even when empty.
    let dir = scratch("edited");
    let scenario = dir.join("s.toml");
    std::fs::write(&scenario, SCENARIO).unwrap();
    let out = dir.join("out");
    assert!(gangway(&["run", path(&scenario), "--out", path(&out)]).status.success());
    let with_slash = format!("{}/", path(&out));
    let run = gangway(&["run", path(&scenario), "--out", &with_slash]);
    assert!(run.status.success(), "`out/` replaces `out`: {}", stderr(&run));
    let summary = out.join("summary.json");
    let mut text = std::fs::read_to_string(&summary).unwrap();
    text.push_str("\nmy notes on this run\n");
    std::fs::write(&summary, text).unwrap();
    let before = snapshot(&dir);
    refused_untouched(&gangway(&["run", path(&scenario), "--out", path(&out)]), &out, "`summary.json`, changed since the earlier output wrote it", &dir, &before);
    let empty = dir.join("empty");
    std::fs::create_dir(&empty).unwrap();
    for named in [format!("{}/.", path(&empty)), format!("{}/./", path(&empty)), format!("{}/sub/..", path(&empty))] {
        let run = gangway(&["run", path(&scenario), "--out", &named]);
        assert!(!run.status.success() && stderr(&run).contains("names no directory of its own"), "{named}: {}", stderr(&run));
    }
    // A link given with a slash is still a link.
    std::os::unix::fs::symlink(&empty, dir.join("link")).unwrap();
    let run = gangway(&["run", path(&scenario), "--out", &format!("{}/", path(&dir.join("link")))]);
    assert!(!run.status.success() && stderr(&run).contains("symbolic link"), "{}", stderr(&run));
    assert!(std::fs::read_dir(&empty).unwrap().next().is_none(), "nothing written through the link");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_output_whose_name_is_not_utf8_is_checked_as_named() {
    // A directory named with bytes that are not UTF-8, holding a user's file: refused, as any
    // other name would be, with or without a trailing slash.
    use std::os::unix::ffi::OsStrExt;
    let dir = scratch("not-utf8-name");
    let scenario = dir.join("s.toml");
    std::fs::write(&scenario, SCENARIO).unwrap();
    let name = std::ffi::OsStr::from_bytes(b"out\xff");
    let out = dir.join(name);
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("letter.txt"), "keep").unwrap();
    for slash in ["", "/"] {
        let mut given = out.clone().into_os_string();
        given.push(slash);
        let run = Command::new(env!("CARGO_BIN_EXE_gangway")).arg("run").arg(&scenario).arg("--out").arg(&given).output().unwrap();
        assert!(!run.status.success() && stderr(&run).contains("not replaced"), "{}", stderr(&run));
        assert_eq!(std::fs::read_to_string(out.join("letter.txt")).unwrap(), "keep");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
