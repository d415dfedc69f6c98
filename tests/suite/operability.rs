//! Operability studies: operable far inside the limits and not far outside, utilisation rising
//! with Hs, a limit removed removing its column, the same results on one and two threads, and
//! impossible studies refused with the key or the row.

use crate::common;
use crate::vessels;

use std::path::{Path, PathBuf};
use std::process::Command;

use gangway::operability::{run_study, Criterion, Outcome, Study};
use vessels::{frequencies, hull_like, write_vessel};

fn scratch(case: &str) -> PathBuf {
    common::scratch("operability", case)
}

const SCATTER: &str = "# A small test table (occurrences)\nhs,6.0,8.0,10.0\n0.02,5,10,5\n0.1,10,20,10\n0.4,5,10,5\n1.6,1,2,0\n";

const LIMITS: &str = "[limits]\nleg_stroke = 1.0\nleg_force = 3000.0\ntelescope_stroke = 1.0\ntip_error = 0.02\n";

fn study_text(limits: &str) -> String {
    format!(
        r#"description = "test study"
vessel = "hull.toml"
p_base = [0.0, 0.0, 0.0]
platform = "level"
gangway = "track"
landing = [2.3, 0.3, 1.0]
scatter = "scatter.csv"
scatter_periods = "tp"
headings_deg = [180.0, 210.0]
spectrum = "jonswap"
duration = 40.0
time_step = 0.05
seeds = [3]
frequencies = 64
max_tail_energy = 0.05

{limits}"#
    )
}

/// A study directory with the test vessel, the scatter `scatter` and the study `text`.
fn study_in(dir: &Path, scatter: &str, text: &str) -> PathBuf {
    write_vessel(dir, "hull", &frequencies(0.05, 6.0, 80), 15.0, hull_like);
    std::fs::write(dir.join("scatter.csv"), scatter).unwrap();
    let file = dir.join("study.toml");
    std::fs::write(&file, text).unwrap();
    file
}

/// A slope as the summary names it (`3`, `4.5`).
fn readable(m: f64) -> String {
    if m.fract() == 0.0 {
        format!("{m:.0}")
    } else {
        m.to_string()
    }
}

fn utilisation(study: &Study, outcome: &Outcome, criterion: Criterion) -> f64 {
    outcome.utilisation(study, criterion).unwrap_or_else(|| panic!("{criterion:?} of {outcome:?}"))
}

#[test]
fn small_seas_are_operable_large_ones_are_not_and_utilisation_rises_with_hs() {
    let dir = scratch("column");
    let study = Study::load(&study_in(&dir, SCATTER, &study_text(LIMITS))).unwrap();
    let result = run_study(&study, Some(2), None, &|_| {}).unwrap();
    assert_eq!(result.skipped_zero, 1);
    let at = |heading: f64, hs: f64, tp: f64| &result.cells.iter().find(|(c, _)| c.heading_deg == heading && c.hs == hs && c.tp == tp).unwrap().1;
    assert!(at(180.0, 0.02, 8.0).operable(), "{:?}", at(180.0, 0.02, 8.0));
    assert!(!at(210.0, 1.6, 8.0).operable());
    // Up a column (Tp 8 s, 210°) the utilisations rise with Hs (the tip error of full
    // compensation stays round-off there).
    for criterion in [Criterion::LegStroke, Criterion::LegForce, Criterion::TelescopeStroke] {
        let column: Vec<f64> = [0.02, 0.1, 0.4].iter().map(|hs| utilisation(&study, at(210.0, *hs, 8.0), criterion)).collect();
        assert!(column.windows(2).all(|w| w[1] > w[0]), "{criterion:?}: {column:?}");
    }
    // Workability: the operable cells' occurrence over the table's total (98).
    let operable: f64 = result.cells.iter().filter(|(c, o)| c.heading_deg == 180.0 && o.operable()).map(|(c, _)| c.probability).sum();
    assert!((result.workability(180.0) - operable).abs() < 1e-15 && operable > 0.0 && operable < 1.0);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_hexapods_hold_beyond_its_strokes_is_its_leg_stroke_utilisation_above_one() {
    // The hexapod holding its top still in the world: in small seas its legs stay within their
    // strokes; in large ones the hold is reduced to keep them there, and `leg_stroke` reads the
    // legs the full hold would need, beyond 1, rising with Hs, while the cell is still evaluated.
    let dir = scratch("hexapod-hold");
    let limits = format!("[parameters]\nplatform_kind = \"6ups\"\n\n{LIMITS}");
    let text = study_text(&limits).replace("platform = \"level\"", "platform = \"hold\"");
    let scatter = "# seas\nhs,8.0\n0.02,1\n0.4,1\n3.0,1\n6.0,1\n";
    let study = Study::load(&study_in(&dir, scatter, &text)).unwrap();
    let result = run_study(&study, Some(2), None, &|_| {}).unwrap();
    let column: Vec<f64> = [0.02, 0.4, 3.0, 6.0]
        .iter()
        .map(|hs| utilisation(&study, &result.cells.iter().find(|(c, _)| c.heading_deg == 210.0 && c.hs == *hs).unwrap().1, Criterion::LegStroke))
        .collect();
    assert!(column[0] < 1.0 && column[3] > 1.0, "{column:?}");
    assert!(column.windows(2).all(|w| w[1] > w[0]), "{column:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_same_study_gives_the_same_numbers_on_one_and_two_threads() {
    let dir = scratch("threads");
    let study = Study::load(&study_in(&dir, SCATTER, &study_text(LIMITS))).unwrap();
    let (one, two) = (run_study(&study, Some(1), None, &|_| {}).unwrap(), run_study(&study, Some(2), None, &|_| {}).unwrap());
    assert_eq!(one.cells, two.cells);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_command_writes_its_outputs_and_a_limit_removed_removes_its_column() {
    let dir = scratch("outputs");
    let file = study_in(&dir, SCATTER, &study_text(LIMITS));
    let out = dir.join("out");
    let run = Command::new(env!("CARGO_BIN_EXE_gangway")).args(["operability", file.to_str().unwrap(), "--out", out.to_str().unwrap()]).output().unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    for name in ["operability.csv", "duty_cells.csv", "summary.json", "operability_180.svg", "operability_210.svg", "workability.svg"] {
        assert!(out.join(name).is_file(), "{name}");
    }
    let csv = std::fs::read_to_string(out.join("operability.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert_eq!(header, "heading_deg,hs,tp,probability,operable,binding,utilisation_leg_stroke,utilisation_leg_force,utilisation_telescope_stroke,utilisation_tip_error");
    assert_eq!(csv.lines().count(), 1 + 2 * 11);
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert!(summary["workability"]["best"].as_f64().unwrap() >= summary["workability"]["210"].as_f64().unwrap());
    assert_eq!(summary["inputs"]["scatter_source"], "A small test table (occurrences)");
    // A year's DEL is (Σ p·DELᵐ)^(1/m) over the cells, from each cell's own DEL.
    let duty = std::fs::read_to_string(out.join("duty_cells.csv")).unwrap();
    let mut lines = duty.lines();
    let names: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 22);
    for (column, key) in [("del_F4_m3", "F4"), ("del_F2_m10", "F2")] {
        let j = names.iter().position(|n| *n == column).unwrap();
        let m: f64 = column.rsplit("_m").next().unwrap().parse().unwrap();
        let sum: f64 = rows.iter().filter(|r| r[0] == 180.0).map(|r| r[3] * r[j].powf(m)).sum();
        let reported = summary["duty"]["annual"]["180"]["all_sea_states"]["actuators"][key]["damage_equivalent_load"][format!("m{m}")].as_f64().unwrap();
        assert!((reported / sum.powf(1.0 / m) - 1.0).abs() < 1e-12, "{column}: {reported} against {}", sum.powf(1.0 / m));
    }
    // Without leg_force, its column is gone and nothing else changes.
    std::fs::write(&file, study_text(&LIMITS.replace("leg_force = 3000.0\n", ""))).unwrap();
    let out2 = dir.join("out2");
    let run = Command::new(env!("CARGO_BIN_EXE_gangway")).args(["operability", file.to_str().unwrap(), "--out", out2.to_str().unwrap()]).output().unwrap();
    assert!(run.status.success());
    let without = std::fs::read_to_string(out2.join("operability.csv")).unwrap();
    assert_eq!(without.lines().next().unwrap(), header.replace(",utilisation_leg_force", ""));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn several_machines_are_studied_side_by_side_each_as_its_own_study() {
    // The 3UPU/UP levelling and the hexapod holding over the same cells: each machine's folder
    // holds to the byte what a study of that machine alone writes, and the top level compares
    // their workability.
    let dir = scratch("machines");
    std::fs::write(dir.join("three-legs.toml"), "# the default machine\n").unwrap();
    std::fs::write(dir.join("six-legs.toml"), "platform_kind = \"6ups\"\n").unwrap();
    let machines = "[[machines]]\nname = \"three-legs\"\nparameters = \"three-legs.toml\"\n\n[[machines]]\nname = \"six-legs\"\nparameters = \"six-legs.toml\"\nplatform = \"hold\"\n\n";
    let file = study_in(&dir, SCATTER, &study_text(&format!("{machines}{LIMITS}")));
    let out = dir.join("out");
    let run = Command::new(env!("CARGO_BIN_EXE_gangway")).args(["operability", file.to_str().unwrap(), "--out", out.to_str().unwrap()]).output().unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("three-legs: heading 180°: workability") && stderr.contains("six-legs: heading 210°: workability"), "{stderr}");
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let table = std::fs::read_to_string(out.join("workability.csv")).unwrap();
    assert_eq!(table.lines().next().unwrap(), "heading_deg,three-legs,six-legs");
    assert!(out.join("workability.svg").is_file());
    for (name, parameters, platform) in [("three-legs", "# the default machine\n", "level"), ("six-legs", "platform_kind = \"6ups\"\n", "hold")] {
        // The same machine alone, as `[parameters]`, with its own platform mode.
        let alone_dir = scratch(&format!("machines-{name}"));
        let text = study_text(&format!("[parameters]\n{parameters}\n{LIMITS}")).replace("platform = \"level\"", &format!("platform = \"{platform}\""));
        let alone = study_in(&alone_dir, SCATTER, &text);
        let alone_out = alone_dir.join("out");
        let run = Command::new(env!("CARGO_BIN_EXE_gangway")).args(["operability", alone.to_str().unwrap(), "--out", alone_out.to_str().unwrap()]).output().unwrap();
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
        for output in ["operability.csv", "duty_cells.csv"] {
            assert_eq!(std::fs::read_to_string(out.join(name).join(output)).unwrap(), std::fs::read_to_string(alone_out.join(output)).unwrap(), "{name}/{output}");
        }
        let own: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join(name).join("summary.json")).unwrap()).unwrap();
        assert_eq!(summary["machines"][name]["workability"], own["workability"]);
        let w180 = own["workability"]["180"].as_f64().unwrap();
        let row = table.lines().find(|l| l.starts_with("180")).unwrap();
        let column = if name == "three-legs" { 1 } else { 2 };
        assert_eq!(row.split(',').nth(column).unwrap().parse::<f64>().unwrap(), w180);
        std::fs::remove_dir_all(&alone_dir).unwrap();
    }
    assert_eq!(summary["machines"]["six-legs"]["platform_kind"], "6ups");
    let hexapod_duty = std::fs::read_to_string(out.join("six-legs").join("duty_cells.csv")).unwrap();
    assert!(hexapod_duty.lines().next().unwrap().contains("del_F_leg6_m3"));
    // Refused: both ways of naming the machine, a name twice, a name that is not a folder's, a
    // hold for a machine that cannot hold.
    let refused = |text: &str| Study::load(&study_in(&dir, SCATTER, text)).unwrap_err().to_string();
    let both = study_text(&format!("[parameters]\ng = 9.81\n\n{machines}{LIMITS}"));
    assert!(refused(&both).contains("by `[parameters]` or several by `[[machines]]`, not both"), "{}", refused(&both));
    let twice = study_text(&format!("{}{LIMITS}", machines.replace("six-legs\"\nparameters", "three-legs\"\nparameters")));
    assert!(refused(&twice).contains("machine `three-legs` is named twice"), "{}", refused(&twice));
    let folder = study_text(&format!("{}{LIMITS}", machines.replace("name = \"six-legs\"", "name = \"../six\"")));
    assert!(refused(&folder).contains("machine name `../six`"), "{}", refused(&folder));
    let hold = study_text(&format!("{machines}{LIMITS}")).replace("platform = \"level\"", "platform = \"hold\"");
    assert!(refused(&hold).contains("(machine `three-legs`) cannot hold"), "{}", refused(&hold));
    assert!(refused(&hold).starts_with(&format!("{}:4:", dir.join("study.toml").display())), "{}", refused(&hold));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn impossible_studies_are_refused_with_the_key_or_the_row() {
    let dir = scratch("bad");
    let error = |scatter: &str, text: &str| Study::load(&study_in(&dir, scatter, text)).unwrap_err().to_string();
    let good = study_text(LIMITS);
    assert!(error(&SCATTER.replace("0.1,10,20,10", "0.1,10,-20,10"), &good).contains("scatter.csv:4: occurrence -20 at period 8 s is negative"));
    assert!(error("hs,6.0,8.0\n0.1,0,0\n0.2,0,0\n", &good).contains("the occurrences sum to 0"));
    assert!(error(&SCATTER.replace("0.4,5,10,5", "0.05,5,10,5"), &good).contains("scatter.csv:5: hs = 0.05 m: the Hs column must be positive and increasing"));
    assert!(error("hs,8.0,6.0\n0.1,1,1\n", &good).contains("scatter.csv:1: the periods"));
    assert!(error(SCATTER, &good.replace("[180.0, 210.0]", "[180.0, 360.0]")).contains("study.toml:9: heading 360° is outside [0, 360)"));
    assert!(error(SCATTER, &good.replace("leg_force = 3000.0", "leg_force = 0.0")).contains("study.toml:19: `limits.leg_force` must be positive"));
    assert!(error(SCATTER, &good.replace("leg_force = 3000.0", "leg_grip = 3.0")).contains("unknown criterion `leg_grip`"));
    assert!(error(SCATTER, &good.replace("platform = \"level\"", "platform = \"hold\"")).contains("study.toml:4: `platform = \"hold\"` is the 6ups hexapod's"));
    assert!(error(SCATTER, &good.replace("seeds = [3]", "seeds = []")).contains("`seeds` needs one or more seeds"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_cells_damage_equivalent_loads_are_those_of_the_same_sea_run_as_a_scenario() {
    let dir = scratch("duty");
    let one = "# one cell\nhs,8.0\n0.1,1\n";
    let file = study_in(&dir, one, &study_text(LIMITS).replace("[180.0, 210.0]", "[210.0]"));
    let study = Study::load(&file).unwrap();
    let result = run_study(&study, Some(1), None, &|_| {}).unwrap();
    let Outcome::Evaluated { duty: Some(duty), .. } = &result.cells[0].1 else { panic!("simulated, with its duty") };
    // The same sea, machine and landing point as a scenario, run for its summary's duty.
    let scenario = format!(
        r#"description = "the study's cell"
duration = 40.0
time_step = 0.05
platform = "level"
gangway = "track"

[sea]
vessel = "hull.toml"
p_base = [0.0, 0.0, 0.0]
spectrum = "jonswap"
hs = 0.1
tp = 8.0
direction_deg = 210.0
seed = 3
frequencies = 64
max_tail_energy = 0.05

[landing]
frame = "world"
position = [2.3, 0.3, 1.0]

[person]
mass = 0.0
start_time = 0.0
start = 0.0
end = 0.0
speed = 1.0
"#
    );
    std::fs::write(dir.join("cell.toml"), scenario).unwrap();
    let out = dir.join("run");
    let run = Command::new(env!("CARGO_BIN_EXE_gangway")).args(["run", dir.join("cell.toml").to_str().unwrap(), "--out", out.to_str().unwrap(), "--summary-only"]).output().unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let slopes = &study.duty.slopes;
    for (a, name) in ["F1", "F2", "F3", "F4", "F5", "T1"].iter().enumerate() {
        let actuator = &summary["duty"]["actuators"][*name];
        for (k, m) in slopes.iter().enumerate() {
            let from_run = actuator["damage_equivalent_load"][readable(*m)].as_f64().unwrap_or_else(|| panic!("{name} m = {m}: {actuator}"));
            let from_cell = duty.damage_equivalent_load(a, slopes, k);
            assert!((from_cell - from_run).abs() <= 1e-9 * from_run.abs().max(1e-12), "{name} m = {m}: {from_cell} against {from_run}");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_resumed_study_takes_its_finished_cells_and_gives_the_same_files() {
    let dir = scratch("resume");
    let file = study_in(&dir, SCATTER, &study_text(LIMITS));
    let run = |out: &Path, extra: &[&str]| {
        let mut args = vec!["operability", file.to_str().unwrap(), "--out", out.to_str().unwrap()];
        args.extend(extra);
        let output = Command::new(env!("CARGO_BIN_EXE_gangway")).args(&args).output().unwrap();
        assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
        String::from_utf8_lossy(&output.stderr).into_owned()
    };
    let (plain, first, second) = (dir.join("plain"), dir.join("resumed"), dir.join("resumed"));
    run(&plain, &[]);
    assert!(!dir.join("plain.cells").exists(), "no cache without --resume");
    assert!(run(&first, &["--resume"]).contains("0 of 22 cells taken from"));
    let files = |out: &Path| ["operability.csv", "duty_cells.csv", "summary.json"].map(|f| std::fs::read(out.join(f)).unwrap());
    let before = files(&first);
    assert!(run(&second, &["--resume"]).contains("22 of 22 cells taken from"));
    assert_eq!(files(&second), before);
    assert_eq!(files(&plain), before);
    // A changed limit changes every cell's key: nothing is taken.
    std::fs::write(&file, study_text(&LIMITS.replace("tip_error = 0.02", "tip_error = 0.03"))).unwrap();
    assert!(run(&second, &["--resume"]).contains("0 of 22 cells taken from"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn cells_evaluated_one_by_one_and_written_from_their_records_give_the_commands_files() {
    // What a distributed study does: each cell evaluated on its own, its outcome carried as a
    // record (every number as its bits) and written back by write_operability.
    use gangway::operability::{cells, evaluate, outcome_from_record, outcome_record, write_operability, StudyResult};
    let dir = scratch("records");
    let file = study_in(&dir, SCATTER, &study_text(LIMITS));
    let out = dir.join("out");
    let run = Command::new(env!("CARGO_BIN_EXE_gangway")).args(["operability", file.to_str().unwrap(), "--out", out.to_str().unwrap()]).output().unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let study = Study::load(&file).unwrap();
    // The files a study travels with: itself, its vessel and the vessel's table, its scatter.
    let inputs: Vec<String> = study.input_files(&file).iter().map(|p| p.file_name().unwrap().to_string_lossy().into_owned()).collect();
    assert_eq!(inputs, ["study.toml", "hull.toml", "hull.csv", "scatter.csv"]);
    let machine = gangway::Machine::new(study.parameters);
    let (planned, skipped) = cells(&study);
    let mut outcomes = Vec::new();
    for cell in &planned {
        let outcome = evaluate(&study, &machine, cell);
        let record = outcome_record(&outcome).to_string();
        let back = outcome_from_record(&serde_json::from_str(&record).unwrap()).unwrap();
        assert_eq!(back, outcome);
        outcomes.push(back);
    }
    assert!(outcomes.iter().any(|o| matches!(o, Outcome::Evaluated { duty: Some(_), .. })));
    let result = StudyResult { cells: planned.into_iter().zip(outcomes).collect(), skipped_zero: skipped };
    let written = dir.join("written");
    write_operability(&study, &file, &written, &[(None, result)]).unwrap();
    for entry in std::fs::read_dir(&out).unwrap() {
        let name = entry.unwrap().file_name();
        let read = |dir: &Path| std::fs::read(dir.join(&name)).unwrap();
        if name == ".gangway-output" {
            // The same files and sizes; their modification times are the runs' own.
            let listed = |dir: &Path| -> Vec<String> { String::from_utf8(read(dir)).unwrap().lines().map(|l| l.rsplitn(2, '\t').last().unwrap().to_owned()).collect() };
            assert_eq!(listed(&out), listed(&written));
        } else {
            assert_eq!(read(&out), read(&written), "{name:?}");
        }
    }
    assert_eq!(std::fs::read_dir(&out).unwrap().count(), std::fs::read_dir(&written).unwrap().count());
    // A record that is not one is refused, not half read.
    assert_eq!(outcome_from_record(&serde_json::json!({ "maxima": [1, 2] })), None);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn workability_and_what_binds_recomputed_by_hand_from_the_table_and_the_cells() {
    // From the scatter table's own text and the cells' utilisations in operability.csv alone:
    // a cell is operable when every utilisation is at most 1, binds by its largest utilisation,
    // and a heading's workability is the occurrence of its operable cells over the whole table's
    // (zero bins and cells not evaluated included). summary.json must say the same, and the
    // binding shares of the non-operable cells must be their probabilities' shares.
    let dir = scratch("by-hand");
    let limits = "[limits]\nleg_stroke = 0.5\nleg_force = 1200.0\ntelescope_stroke = 0.6\ntip_error = 0.02\n";
    let file = study_in(&dir, SCATTER, &format!("method = \"spectral\"\n{}", study_text(limits)));
    let out = dir.join("out");
    let run = Command::new(env!("CARGO_BIN_EXE_gangway")).args(["operability", common::path(&file), "--out", common::path(&out)]).output().unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    // The table: occurrence by (hs, period) and its total, read from its text.
    let mut lines = SCATTER.lines().filter(|l| !l.starts_with('#'));
    let periods: Vec<f64> = lines.next().unwrap().split(',').skip(1).map(|p| p.parse().unwrap()).collect();
    let mut occurrence = Vec::new();
    for line in lines {
        let fields: Vec<f64> = line.split(',').map(|f| f.parse().unwrap()).collect();
        for (period, count) in periods.iter().zip(&fields[1..]) {
            occurrence.push((fields[0], *period, *count));
        }
    }
    let total: f64 = occurrence.iter().map(|(_, _, c)| c).sum();
    // The cells.
    let csv = std::fs::read_to_string(out.join("operability.csv")).unwrap();
    let mut rows = csv.lines();
    let header: Vec<&str> = rows.next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let criteria: Vec<(usize, &str)> = header.iter().enumerate().filter_map(|(k, h)| h.strip_prefix("utilisation_").map(|c| (k, c))).collect();
    assert_eq!(criteria.len(), 4, "{header:?}");
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let mut by_heading: std::collections::BTreeMap<String, (f64, f64, std::collections::BTreeMap<String, f64>)> = Default::default();
    let (mut failing, mut bindings) = (0, std::collections::BTreeSet::new());
    for row in rows {
        let fields: Vec<&str> = row.split(',').collect();
        let (heading, hs, tp): (f64, f64, f64) = (fields[column("heading_deg")].parse().unwrap(), fields[column("hs")].parse().unwrap(), fields[column("tp")].parse().unwrap());
        let count = occurrence.iter().find(|(h, p, _)| *h == hs && *p == tp).map(|(_, _, c)| *c).unwrap();
        let probability: f64 = fields[column("probability")].parse().unwrap();
        assert!((probability - count / total).abs() <= 1e-15, "probability of ({hs}, {tp}) over the whole table");
        let utilisations: Vec<(f64, &str)> = criteria.iter().map(|(k, name)| (fields[*k].parse::<f64>().unwrap(), *name)).collect();
        let (largest, binds) = utilisations.iter().copied().fold((f64::NEG_INFINITY, ""), |best, (u, name)| if u > best.0 { (u, name) } else { best });
        assert_eq!(fields[column("binding")], binds, "({heading}, {hs}, {tp}): the largest utilisation binds: {utilisations:?}");
        let operable = largest <= 1.0;
        assert_eq!(fields[column("operable")], operable.to_string(), "({heading}, {hs}, {tp})");
        bindings.insert(binds);
        let entry = by_heading.entry(format!("{heading}")).or_default();
        if operable {
            entry.0 += count;
        } else {
            failing += 1;
            entry.1 += count;
            *entry.2.entry(binds.to_owned()).or_default() += count;
        }
    }
    assert!(failing > 0 && bindings.len() > 1, "a meaningful study: {failing} failing cells, bindings {bindings:?}:\n{csv}");
    for (heading, (operable, not_operable, shares)) in &by_heading {
        let key = heading.trim_end_matches(".0").to_owned();
        let written = summary["workability"][&key].as_f64().unwrap_or_else(|| panic!("{key}: {}", summary["workability"]));
        assert!((written - operable / total).abs() < 1e-12, "heading {key}: workability {written} against {} by hand", operable / total);
        for (name, count) in shares {
            let share = summary["binding_share_of_non_operable"][&key][name].as_f64().unwrap();
            assert!((share - count / not_operable).abs() < 1e-12, "heading {key}, {name}: {share} against {}", count / not_operable);
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
