//! Actuator duty: rainflow invariants on random series, `gangway duty` against the duty
//! `gangway run` reports for the same series, and every bad input refused with its place and no
//! output left behind.

use crate::common;

use std::process::{Command, Output};

use common::{path, Random};
use gangway::duty::{rainflow, Rainflow};

fn scratch(case: &str) -> std::path::PathBuf {
    common::scratch("duty", case)
}

fn gangway(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gangway")).args(args).output().expect("the binary runs")
}

/// A reproducible series of `n` samples: a random walk, rounded now and then so that equal
/// neighbours (plateaus) occur too.
fn random_series(seed: u64, n: usize) -> Vec<f64> {
    let mut random = Random::new(seed);
    let mut x = 0.0;
    (0..n)
        .map(|_| {
            x += random.uniform(-5.0, 5.0);
            if random.uniform(0.0, 1.0) < 0.1 {
                x = x.round();
            }
            x
        })
        .collect()
}

/// Over many random series: no counted range exceeds the series' range, the counts add up to
/// half the turning points less a half ((T − 1)/2: every full cycle closes two turning points,
/// every half one, the residual of r points leaves r − 1 halves), and a series and its negation
/// count the same ranges with negated means.
#[test]
fn rainflow_counts_obey_their_invariants_on_random_series() {
    for seed in 0..200 {
        let n = 2 + (seed as usize * 37) % 500;
        let series = random_series(seed, n);
        let mut cycles = Vec::new();
        let mut counter = Rainflow::new();
        let mut add = |c| cycles.push(c);
        for &x in &series {
            counter.push(x, &mut add);
        }
        let turning_points = counter.finish(&mut add);
        let (low, high) = series.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| (l.min(*x), h.max(*x)));
        for c in &cycles {
            assert!(c.range <= high - low, "seed {seed}: range {} beyond the series' {}", c.range, high - low);
            assert!(c.count == 1.0 || c.count == 0.5);
        }
        let total: f64 = cycles.iter().map(|c| c.count).sum();
        assert_eq!(total, (turning_points.max(1) - 1) as f64 / 2.0, "seed {seed}: {total} cycles for {turning_points} turning points");

        let negated: Vec<f64> = series.iter().map(|x| -x).collect();
        let mirror = rainflow(&negated);
        assert_eq!(mirror.len(), cycles.len(), "seed {seed}");
        for (a, b) in cycles.iter().zip(&mirror) {
            assert_eq!((a.range, a.count), (b.range, b.count), "seed {seed}");
            assert_eq!(a.mean, -b.mean, "seed {seed}");
        }
        let mut reference = astm_rainflow(&series);
        let mut counted = cycles.clone();
        let key = |c: &gangway::duty::Cycle| (c.range.to_bits(), c.mean.to_bits(), c.count.to_bits());
        reference.sort_by_key(key);
        counted.sort_by_key(key);
        assert_eq!(counted, reference, "seed {seed}: against a transcription of the standard's steps");
    }
}

/// ASTM E1049-85 §5.4.4 transcribed step by step over a list, written apart from the library's
/// streaming counter: the peaks and valleys first, then the standard's steps with its starting
/// point S kept as an index.
fn astm_rainflow(series: &[f64]) -> Vec<gangway::duty::Cycle> {
    // Peaks and valleys: the first and last samples, and every sample where the series turns.
    let mut distinct: Vec<f64> = Vec::new();
    for &x in series {
        if distinct.last() != Some(&x) {
            distinct.push(x);
        }
    }
    let mut points: Vec<f64> = Vec::new();
    for (k, &x) in distinct.iter().enumerate() {
        let turns = k == 0 || k + 1 == distinct.len() || (x - distinct[k - 1]) * (distinct[k + 1] - x) < 0.0;
        if turns {
            points.push(x);
        }
    }
    let cycle = |a: f64, b: f64, count: f64| gangway::duty::Cycle { range: (a - b).abs(), mean: (a + b) / 2.0, count };
    let mut out = Vec::new();
    let mut stack: Vec<f64> = Vec::new();
    let mut start = 0; // S: the index in `stack` of the starting point
    for point in points {
        // Step 1: read the next peak or valley.
        stack.push(point);
        // Steps 2–5.
        while stack.len() - start >= 3 {
            let n = stack.len();
            let x = (stack[n - 1] - stack[n - 2]).abs();
            let y = (stack[n - 2] - stack[n - 3]).abs();
            if x < y {
                break;
            }
            if n - 3 == start {
                // Y contains S: half a cycle; discard S, the next point becomes S.
                out.push(cycle(stack[n - 3], stack[n - 2], 0.5));
                start += 1;
            } else {
                // One cycle: discard Y's peak and valley.
                out.push(cycle(stack[n - 3], stack[n - 2], 1.0));
                stack.drain(n - 3..n - 1);
            }
        }
    }
    // Step 6: every range not counted is half a cycle.
    for k in start..stack.len().saturating_sub(1) {
        out.push(cycle(stack[k], stack[k + 1], 0.5));
    }
    out
}

/// `gangway duty` on a run's own time series reports the duty the run's summary reports for the
/// same actuators (the time series holds every number to round trip, so exactly).
#[test]
fn duty_of_a_runs_time_series_equals_the_runs_own_duty() {
    let dir = scratch("run");
    let scenario = std::fs::read_to_string("models/scenarios/transfer.toml").unwrap().replace("duration = 60.0", "duration = 12.0");
    let scenario_path = dir.join("short.toml");
    std::fs::write(&scenario_path, scenario).unwrap();
    let run = gangway(&["run", path(&scenario_path), "--out", path(&dir.join("run"))]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let series = dir.join("run/timeseries.csv");
    let out = dir.join("duty");
    let columns = ["F1:l1_d", "F2:l2_d", "F3:l3_d", "F4:l4_d", "F5:l5_d", "T1:gamma_d"];
    let mut args = vec!["duty", path(&series)];
    for c in &columns {
        args.extend(["--column", c]);
    }
    args.extend(["--out", path(&out)]);
    let duty = gangway(&args);
    assert!(duty.status.success(), "{}", String::from_utf8_lossy(&duty.stderr));
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("run/summary.json")).unwrap()).unwrap();
    let standalone: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("duty.json")).unwrap()).unwrap();
    for name in ["F1", "F2", "F3", "F4", "F5", "T1"] {
        assert_eq!(standalone["actuators"][name], summary["duty"]["actuators"][name], "{name}");
        assert!(out.join(format!("duty_{name}.svg")).is_file(), "{name}'s histogram");
    }
    // Without its speed a force has cycles and equivalent loads but no power.
    let only_force = dir.join("only-force");
    let run = gangway(&["duty", path(&series), "--column", "F2", "--out", path(&only_force)]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let f2: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(only_force.join("duty.json")).unwrap()).unwrap();
    assert_eq!(f2["actuators"]["F2"]["damage_equivalent_load"], summary["duty"]["actuators"]["F2"]["damage_equivalent_load"]);
    assert!(f2["actuators"]["F2"].get("power").is_none());
    for key in ["duration", "reference_cycles"] {
        assert_eq!(standalone[key], summary["duty"][key], "{key}");
    }
}

/// The actuators' speeds in the time series are the rates of their lengths: the cylinder's power
/// F4·l̇4 is the luffing torque's T2·α̇ (F4 = T2/(∂l4/∂α), l̇4 = (∂l4/∂α)·α̇), and each leg's rate
/// agrees with central differences of its length.
#[test]
fn the_actuator_speeds_are_the_rates_of_their_lengths() {
    let dir = scratch("speeds");
    let scenario = std::fs::read_to_string("models/scenarios/transfer.toml").unwrap().replace("duration = 60.0", "duration = 8.0");
    let scenario_path = dir.join("short.toml");
    std::fs::write(&scenario_path, scenario).unwrap();
    let run = gangway(&["run", path(&scenario_path), "--out", path(&dir.join("run"))]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let text = std::fs::read_to_string(dir.join("run/timeseries.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).unwrap_or_else(|| panic!("no column {name}"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|x| x.parse().unwrap()).collect()).collect();
    let (f4, l4_d, t2, alpha_d) = (column("F4"), column("l4_d"), column("T2"), column("alpha_d"));
    for row in &rows {
        let (cylinder, torque) = (row[f4] * row[l4_d], row[t2] * row[alpha_d]);
        assert!((cylinder - torque).abs() <= 1e-9 * torque.abs().max(1e-6), "F4·l̇4 = {cylinder} against T2·α̇ = {torque}");
    }
    let (t, step) = (column("t"), 0.01);
    for leg in ["1", "2", "3"] {
        let (length, rate) = (column(&format!("l{leg}")), column(&format!("l{leg}_d")));
        let largest = rows.iter().map(|r| r[rate].abs()).fold(0.0, f64::max);
        assert!(largest > 1e-3, "leg {leg} moves");
        for k in 1..rows.len() - 1 {
            assert!((rows[k + 1][t] - rows[k - 1][t] - 2.0 * step).abs() < 1e-9);
            let difference = (rows[k + 1][length] - rows[k - 1][length]) / (2.0 * step);
            // Central differences are second order: step² times the length's third derivative.
            assert!((difference - rows[k][rate]).abs() < 1e-3 * largest, "leg {leg} at {}: {difference} against {}", rows[k][t], rows[k][rate]);
        }
    }
}

/// Settings change what is reported: N_ref and the slopes set the equivalent loads, an S–N
/// curve adds Miner's damage, and a cylinder's areas its flow; each against its definition
/// worked by hand for a sinusoid.
#[test]
fn duty_settings_set_slopes_damage_and_flow() {
    let dir = scratch("settings");
    let series = dir.join("series.csv");
    // F = 1000·sin(2πt), v = 0.1·cos(2πt) over 10 s at 100 Hz.
    let mut text = String::from("t,F,v\n");
    for k in 0..=1000 {
        let t = k as f64 * 0.01;
        let w = 2.0 * std::f64::consts::PI * t;
        text.push_str(&format!("{t},{},{}\n", 1000.0 * w.sin(), 0.1 * w.cos()));
    }
    std::fs::write(&series, text).unwrap();
    let settings = dir.join("duty.toml");
    std::fs::write(
        &settings,
        "slopes = [4]\nreference_cycles = 10\nsn_curves = { F = { k = 1e16, m = 4 } }\n[hydraulics]\nsupply_pressure = 2e7\ncylinders = { F = { piston_area = 0.01, rod_side_area = 0.005 } }\n",
    )
    .unwrap();
    let out = dir.join("out");
    let run = gangway(&["duty", path(&series), "--column", "F:v", "--settings", path(&settings), "--out", path(&out)]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let duty: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("duty.json")).unwrap()).unwrap();
    let f = &duty["actuators"]["F"];
    // Turning points 0, ±1000 ten times each, 0 (the peaks sampled at t = k/4): the first and last
    // quarter periods are half cycles of range 1000, the rest 19 half cycles of 2000. So
    // Σ n·S⁴ = 9.5·2000⁴ + 1000⁴, DEL = (Σ/10)^¼ and D = Σ/K.
    let sum = 9.5 * 2000f64.powi(4) + 1000f64.powi(4);
    let del = f["damage_equivalent_load"]["4"].as_f64().unwrap();
    assert!((del - (sum / 10.0).powf(0.25)).abs() < 1e-9 * del, "{del}");
    assert_eq!(f["cycles"].as_f64().unwrap(), 10.5);
    let damage = f["damage"].as_f64().unwrap();
    assert!((damage - sum / 1e16).abs() < 1e-9 * damage, "{damage}");
    // v > 0 half the time at 0.01 m² and v < 0 the other half at 0.005 m²: mean flow
    // (0.01 + 0.005)·0.1/π; trapezoids over 100 samples a period cut the kinks where v changes
    // sign by a few parts in 10⁴.
    let mean_flow = f["hydraulic"]["mean_flow"].as_f64().unwrap();
    let by_hand = 0.015 * 0.1 / std::f64::consts::PI;
    assert!((mean_flow - by_hand).abs() < 1e-3 * by_hand, "{mean_flow} against {by_hand}");
    assert_eq!(f["hydraulic"]["peak_supply_power"].as_f64().unwrap(), 2e7 * f["hydraulic"]["peak_flow"].as_f64().unwrap());
}

/// Every bad input is refused with its place (file, line, row, column or key), exit non-zero,
/// and no output directory.
#[test]
fn bad_duty_inputs_are_refused_with_their_place_and_leave_nothing() {
    let dir = scratch("bad");
    let series = |name: &str, text: &str| {
        let p = dir.join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let good = series("good.csv", "t,F,v\n0,1,0.1\n0.1,3,0.2\n0.2,-1,0.1\n");
    let cases: Vec<(Vec<String>, &str)> = vec![
        (vec![path(&series("nan.csv", "t,F\n0,1\n0.1,NaN\n")).into(), "--column".into(), "F".into()], "line 3 (row 2): column `F`: non-finite value `NaN`"),
        (vec![path(&series("text.csv", "t,F\n0,1\n0.1,x\n")).into(), "--column".into(), "F".into()], "column `F`: malformed number `x`"),
        (vec![path(&series("one.csv", "t,F\n0,1\n")).into(), "--column".into(), "F".into()], "1 sample(s): a duty analysis needs at least two"),
        (vec![path(&series("back.csv", "t,F\n0,1\n0.2,2\n0.1,3\n")).into(), "--column".into(), "F".into()], "line 4 (row 3): column `t`: time 0.1 s does not increase"),
        // The line a row is on, with \r\n line ends and after an empty line, as `gangway solve` says it.
        (vec![path(&series("crlf.csv", "t,F\r\n0,1\r\n\r\n0.2,2\r\n0.1,3\r\n")).into(), "--column".into(), "F".into()], "line 5 (row 3): column `t`: time 0.1 s does not increase"),
        (vec![path(&series("short.csv", "t,F,v\n0,1,0.1\n0.1,3\n")).into(), "--column".into(), "F".into()], "line 3 (row 2): column `*`: 2 fields where the header has 3"),
        (vec![path(&good).into(), "--column".into(), "G".into()], "no column `G`"),
        (vec![path(&good).into(), "--column".into(), "F:".into()], "`--column F:`"),
        (vec![path(&series("no-time.csv", "time,F\n0,1\n1,2\n")).into(), "--column".into(), "F".into()], "no column `t`"),
        (vec![path(&good).into(), "--column".into(), "F".into(), "--column".into(), "F:v".into()], "`--column F` is given twice"),
        (vec![path(&good).into(), "--column".into(), "F".into(), "--settings".into(), path(&dir.join("missing.toml")).into()], "missing.toml"),
    ];
    let settings_cases = [
        ("slopes = [3, 0]\n", "1: `slopes` must be positive and finite, found 0"),
        ("\nsn_curves = { F = { k = -1e12, m = 3 } }\n", "2: `sn_curves.F.k` must be positive and finite, found -1000000000000"),
        ("bins = 0\n", "1: `bins` must be from 1 to 10000, found 0"),
        ("sn_curves = { G = { k = 1, m = 3 } }\n", "unknown actuator `G`"),
        ("slope = [3]\n", "unknown field `slope`"),
        ("[hydraulics]\ncylinders = { F = { piston_area = 0.01, rod_side_area = 0.02 } }\n", "2: `hydraulics.cylinders.F`: the rod side's annulus must be smaller"),
        ("slopes = [3, 4, 3.0]\n", "1: `slopes` repeats a slope"),
        ("[hydraulics]\nmotors = { F = { displacement = 1e-4 } }\n", "`F` is a force: a linear actuator is a cylinder"),
    ];
    let mut all = cases;
    let no_speed = dir.join("no-speed.toml");
    std::fs::write(&no_speed, "[hydraulics]\ncylinders = { F = { piston_area = 0.01, rod_side_area = 0.005 } }\n").unwrap();
    all.push((vec![path(&good).into(), "--column".into(), "F".into(), "--settings".into(), path(&no_speed).into()], "hydraulics for `F` need its speed"));
    for (k, (text, expected)) in settings_cases.iter().enumerate() {
        let settings = dir.join(format!("settings-{k}.toml"));
        std::fs::write(&settings, text).unwrap();
        all.push((vec![path(&good).into(), "--column".into(), "F:v".into(), "--settings".into(), path(&settings).into()], expected));
    }
    for (k, (arguments, expected)) in all.iter().enumerate() {
        let out = dir.join(format!("out-{k}"));
        let mut args: Vec<&str> = vec!["duty"];
        args.extend(arguments.iter().map(String::as_str));
        args.extend(["--out", path(&out)]);
        let run = gangway(&args);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert!(!run.status.success(), "{args:?} succeeded");
        assert!(stderr.contains(expected), "{args:?}: expected `{expected}` in: {stderr}");
        assert!(!out.exists(), "{args:?} left {}", out.display());
    }
    let leftovers: Vec<_> = std::fs::read_dir(&dir).unwrap().flatten().filter(|e| e.file_name().to_string_lossy().contains("partial")).collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

/// A scenario's `[duty]` table is checked like the rest of the file: the key and its line.
#[test]
fn a_bad_duty_table_in_a_scenario_names_its_key_and_line() {
    let text = std::fs::read_to_string("models/scenarios/transfer.toml").unwrap();
    for (table, expected) in [
        ("[duty]\nslopes = [-3]\n", "`duty.slopes` must be positive"),
        ("[duty]\nsn_curves = { F9 = { k = 1e12, m = 3 } }\n", "`duty.sn_curves`: unknown actuator `F9`: use F1, F2, F3, F4, F5, T1, legs"),
        ("[duty]\nreference_cycles = 0\n", "`duty.reference_cycles` must be positive"),
        ("[duty]\nhydraulics = { cylinders = { T1 = { piston_area = 0.01, rod_side_area = 0.005 } } }\n", "`T1` is a torque: a rotary actuator is a motor"),
    ] {
        let source = format!("{text}\n{table}");
        let line = source.lines().count();
        let error = gangway::scenario::Scenario::from_toml("s.toml", &source).expect_err(table).to_string();
        assert!(error.contains(expected), "{error}");
        assert!(error.starts_with(&format!("s.toml:{line}:")), "{error} (expected line {line})");
    }
    // `legs` stands for the three legs.
    let source = format!("{text}\n[duty]\nsn_curves = {{ legs = {{ k = 1e20, m = 4 }} }}\n");
    let scenario = gangway::scenario::Scenario::from_toml("s.toml", &source).unwrap();
    assert_eq!(scenario.duty.sn_curves.keys().collect::<Vec<_>>(), ["F1", "F2", "F3"]);
}

#[test]
fn a_series_given_as_columns_has_the_duty_of_the_same_series_as_a_file() {
    use gangway::duty::{duty_of_columns, duty_of_series_file};
    let dir = scratch("columns");
    let series = dir.join("series.csv");
    let force = random_series(11, 400);
    let speed = random_series(12, 400);
    let time: Vec<f64> = (0..400).map(|k| 0.05 * k as f64).collect();
    let mut text = String::from("t,F4,l4_d\n");
    for k in 0..400 {
        text += &format!("{:?},{:?},{:?}\n", time[k], force[k], speed[k]);
    }
    std::fs::write(&series, text).unwrap();
    let asked = ["F4:l4_d".to_owned()];
    let (from_file, samples) = duty_of_series_file(&series, &asked, None).unwrap();
    let names = ["t".to_owned(), "F4".to_owned(), "l4_d".to_owned()];
    let (from_columns, same) = duty_of_columns(&names, &[&time, &force, &speed], &asked, None).unwrap();
    assert_eq!((samples, from_file.json()), (same, from_columns.json()));
    // The file's checks, naming the row and column.
    let mut late = time.clone();
    late[9] = late[8];
    let error = duty_of_columns(&names, &[&late, &force, &speed], &asked, None).unwrap_err().to_string();
    assert_eq!(error, format!("series: row 10: column `t`: time {} s does not increase (the row before is at {} s)", late[9], late[8]));
    let mut broken = force.clone();
    broken[3] = f64::NAN;
    let error = duty_of_columns(&names, &[&time, &broken, &speed], &asked, None).unwrap_err().to_string();
    assert_eq!(error, "series: row 4: column `F4`: non-finite value `NaN`");
    let error = duty_of_columns(&names[..2], &[&time, &force], &asked, None).unwrap_err().to_string();
    assert_eq!(error, "series: no column `l4_d` (the series has t, F4)");
    let error = duty_of_columns(&names, &[&time[..1], &force[..1], &speed[..1]], &asked, None).unwrap_err().to_string();
    assert!(error.contains("a duty analysis needs at least two"), "{error}");
    std::fs::remove_dir_all(&dir).unwrap();
}
