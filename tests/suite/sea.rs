//! Sea states and vessel motion, each against a formulation that shares no code with the
//! synthesis: the spectrum's moments by quadrature, motion variances by ∫|H|²·S·D, closed-form
//! rigid-body transfers, a vessel that heaves with the water, and `gangway solve` on a sea-state
//! run's own time series.

use crate::common;
use crate::vessels;

use std::f64::consts::{PI, TAU};
use std::path::{Path, PathBuf};
use std::process::Command;

use gangway::math::Trajectory;
use gangway::scenario::{Scenario, ShipMotion};
use gangway::sea::{deck_motion, deck_motion_and_rotation, evaluate, spreading_density, Method, SeaRecord, Spectrum, SpectrumKind, VesselSample};
use gangway::vessel::Vessel;
use nalgebra::Vector3;
use vessels::{frequencies, heave_only, hull_like, sea_scenario, write_vessel};

fn scratch(case: &str) -> PathBuf {
    common::scratch("sea", case)
}

fn gangway(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_gangway")).args(args).output().expect("the binary runs")
}

/// The scenario `text` written into `dir` and read back (its vessel beside it).
fn scenario(dir: &Path, text: &str) -> Scenario {
    let file = dir.join("scenario.toml");
    std::fs::write(&file, text).unwrap();
    Scenario::load(&file).unwrap_or_else(|e| panic!("{e}"))
}

fn sea_of(s: &Scenario) -> &gangway::scenario::SeaMotion {
    match &s.ship {
        ShipMotion::Sea(sea) => sea,
        _ => panic!("a sea-state scenario"),
    }
}

fn variance(values: impl Iterator<Item = f64>) -> f64 {
    let values: Vec<f64> = values.collect();
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n
}

#[test]
fn the_realised_elevation_holds_the_spectrums_energy_and_peaks_at_tp() {
    let dir = scratch("energy");
    write_vessel(&dir, "heave", &frequencies(0.05, 8.0, 80), 30.0, heave_only);
    for gamma in [1.0, 3.3, 5.0] {
        let seeds = 12;
        let mut m0 = 0.0;
        let mut spectrum_m0 = 0.0;
        for seed in 0..seeds {
            let text = sea_scenario(
                "heave.toml",
                3600.0,
                0.25,
                &format!("p_base = [0.0, 0.0, 0.0]\nspectrum = \"jonswap\"\nhs = 2.0\ntp = 9.0\ngamma = {gamma}\ndirection_deg = 180.0\nseed = {seed}\nmax_tail_energy = 0.002"),
            );
            let s = scenario(&dir, &text);
            let sea = sea_of(&s);
            m0 += variance(sea.record().elevations()) / seeds as f64;
            // The spectrum's own m₀ by an independent quadrature: Simpson on 0.001 rad/s steps.
            let spectrum = Spectrum::new(SpectrumKind::Jonswap, 2.0, 9.0, Some(gamma)).unwrap();
            let (h, n) = (0.001, 20_000);
            let simpson: f64 = (0..n).map(|i| h / 6.0 * (spectrum.density(i as f64 * h) + 4.0 * spectrum.density((i as f64 + 0.5) * h) + spectrum.density((i + 1) as f64 * h))).sum();
            spectrum_m0 = simpson;
            // Peaked at Tp within one frequency bin (the components' spacing).
            let (tp, band) = sea.realised_tp();
            assert!((TAU / tp - TAU / 9.0).abs() <= band, "γ = {gamma}, seed {seed}: peak {} rad/s, bands {band} rad/s", TAU / tp);
        }
        assert!((m0 / spectrum_m0 - 1.0).abs() < 0.01, "γ = {gamma}: realised m0 {m0} against the spectrum's {spectrum_m0}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn each_deck_motions_variance_is_the_integral_of_rao_squared_times_the_directional_spectrum() {
    let dir = scratch("variance");
    write_vessel(&dir, "hull", &frequencies(0.05, 4.0, 120), 15.0, hull_like);
    let (exponent, direction) = (2.0, 150f64.to_radians());
    let seeds = 12;
    let mut realised = [0.0; 6];
    let mut vessel = None;
    for seed in 0..seeds {
        let text = sea_scenario(
            "hull.toml",
            3600.0,
            0.25,
            &format!("p_base = [0.0, 0.0, 0.0]\nspectrum = \"jonswap\"\nhs = 2.0\ntp = 9.0\ndirection_deg = 150.0\nspreading = {exponent}\ndirections = 15\nseed = {seed}"),
        );
        let s = scenario(&dir, &text);
        let sea = sea_of(&s);
        let record = sea.record();
        for (k, total) in realised.iter_mut().enumerate() {
            *total += variance((0..record.len()).map(|n| record.sample(n).motion[k].value)) / seeds as f64;
        }
        vessel = Some(sea.vessel.clone());
    }
    let vessel: Vessel = vessel.unwrap();
    // ∫∫ |H_k(ω, β)|²·S(ω)·D(β) dβ dω by the midpoint rule on 0.002 rad/s × 0.5° over the
    // frequencies the synthesis keeps (its band) and the half circle about the mean.
    let spectrum = Spectrum::new(SpectrumKind::Jonswap, 2.0, 9.0, None).unwrap();
    let sea = sea_of(&scenario(&dir, &sea_scenario("hull.toml", 3600.0, 0.25, "p_base = [0.0, 0.0, 0.0]\nspectrum = \"jonswap\"\nhs = 2.0\ntp = 9.0\ndirection_deg = 150.0\nspreading = 2.0\ndirections = 15"))).components.clone();
    let (low, high) = sea.band;
    let (dw, db) = (0.002, 0.5f64.to_radians());
    let mut expected = [0.0; 6];
    let mut w = low + 0.5 * dw;
    while w < high {
        let s = spectrum.density(w);
        for j in 0..360 {
            let offset = -0.5 * PI + (j as f64 + 0.5) * db;
            let weight = spreading_density(exponent, offset) * s * dw * db;
            let h = vessel.table.at(w, direction + offset).unwrap();
            for k in 0..6 {
                expected[k] += h[k].norm_sqr() * weight;
            }
        }
        w += dw;
    }
    for k in 0..6 {
        let ratio = realised[k] / expected[k];
        assert!((ratio - 1.0).abs() < 0.03, "dof {k}: realised {} against {}", realised[k], expected[k]);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_fft_record_the_phasor_record_and_the_direct_sum_agree_to_round_off() {
    let dir = scratch("methods");
    write_vessel(&dir, "hull", &frequencies(0.05, 4.0, 60), 15.0, hull_like);
    let s = scenario(&dir, &sea_scenario("hull.toml", 600.0, 0.1, "p_base = [0.0, 0.0, 0.0]\nspectrum = \"jonswap\"\nhs = 2.5\ntp = 8.0\ndirection_deg = 150.0\nfrequencies = 200\nspreading = 4\namplitudes = \"random\""));
    let components = &sea_of(&s).components;
    let (fft, phasors) = (SeaRecord::synthesize_by(components, s.steps, Method::Fft), SeaRecord::synthesize_by(components, s.steps, Method::Phasors));
    let mut worst: f64 = 0.0;
    for n in (0..=s.steps as usize).step_by(97) {
        let direct = evaluate(components, n as f64 * s.time_step);
        for (a, b) in [(fft.sample(n), direct), (phasors.sample(n), direct)] {
            for k in 0..6 {
                let (x, y) = (a.motion[k].to_array(), b.motion[k].to_array());
                for i in 0..3 {
                    worst = worst.max((x[i] - y[i]).abs());
                }
            }
            worst = worst.max((a.elevation - b.elevation).abs());
        }
    }
    assert!(worst < 1e-11, "largest difference {worst}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_same_seed_draws_the_same_sea_on_every_machine() {
    let dir = scratch("seed");
    write_vessel(&dir, "heave", &frequencies(0.05, 8.0, 40), 30.0, heave_only);
    let text = |seed: u64| sea_scenario("heave.toml", 60.0, 0.1, &format!("p_base = [0.0, 0.0, 0.0]\nspectrum = \"jonswap\"\nhs = 2.0\ntp = 9.0\ndirection_deg = 180.0\nseed = {seed}"));
    let (a, b, c) = (scenario(&dir, &text(5)), scenario(&dir, &text(5)), scenario(&dir, &text(6)));
    assert_eq!(sea_of(&a).components, sea_of(&b).components);
    assert_ne!(sea_of(&a).components, sea_of(&c).components);
    // The first component's elevation phase for seed 5, pinned: SplitMix64's sequence, not a
    // platform's generator, decides it.
    let first = sea_of(&a).components.frequencies[0].response[6];
    assert_eq!(format!("{:.12}", first.arg()), "2.430135303813");
    // The record does not repeat within the run.
    assert!(sea_of(&a).components.record_period() >= 60.0);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A vessel sample with one rotation `angle` (rad, with rate and acceleration) about axis `axis`
/// (3 roll, 4 pitch, 5 yaw), no translation.
fn rotating(axis: usize, angle: Trajectory) -> VesselSample {
    let mut motion = [Trajectory::default(); 6];
    motion[axis] = angle;
    VesselSample { motion, elevation: 0.0 }
}

#[test]
fn the_rigid_body_transfer_to_the_deck_is_exact_off_the_reference_point() {
    let (x0, y0, z0) = (20.0, -6.0, 4.0);
    let p_base = Vector3::new(x0, y0, z0);
    let (phi, rate, acceleration) = (0.08, -0.05, 0.03);
    // Roll alone: the base turns about x in the y–z plane.
    let deck = deck_motion(&rotating(3, Trajectory::new(phi, rate, acceleration)), &p_base);
    let (c, s) = (phi.cos(), phi.sin());
    let (y, z) = (y0 * c - z0 * s, y0 * s + z0 * c);
    let expected_pose = [0.0, y - y0, z - z0];
    let expected_rate = [0.0, -z * rate, y * rate];
    let expected_acceleration = [0.0, -y * rate * rate - z * acceleration, -z * rate * rate + y * acceleration];
    for k in 0..3 {
        assert!((deck.pose[k] - expected_pose[k]).abs() < 1e-14, "pose {k}");
        assert!((deck.rate[k] - expected_rate[k]).abs() < 1e-14, "rate {k}");
        assert!((deck.acceleration[k] - expected_acceleration[k]).abs() < 1e-14, "acceleration {k}");
    }
    assert_eq!([deck.pose[3], deck.rate[3], deck.acceleration[3]], [phi, rate, acceleration]);
    // Pitch alone: positive pitch puts the bow down, x turns towards −z.
    let deck = deck_motion(&rotating(4, Trajectory::new(phi, rate, acceleration)), &p_base);
    let (x, z) = (x0 * c + z0 * s, -x0 * s + z0 * c);
    let expected = [[x - x0, 0.0, z - z0], [z * rate, 0.0, -x * rate], [z * acceleration - x * rate * rate, 0.0, -x * acceleration - z * rate * rate]];
    for k in 0..3 {
        assert!((deck.pose[k] - expected[0][k]).abs() < 1e-13);
        assert!((deck.rate[k] - expected[1][k]).abs() < 1e-13);
        assert!((deck.acceleration[k] - expected[2][k]).abs() < 1e-13);
    }
    // The rotation the transfer forms on the way is the deck's own, to the bit.
    let sample = VesselSample { motion: [0.1, -0.2, 0.3, 0.04, -0.03, 0.02].map(|x| Trajectory::new(x, 0.5 * x, -0.7 * x)), elevation: 0.0 };
    let (deck, rotation) = deck_motion_and_rotation(&sample, &p_base);
    assert_eq!(rotation, deck.rotation());
    // Yaw alone turns the base about z.
    let deck = deck_motion(&rotating(5, Trajectory::new(phi, rate, 0.0)), &p_base);
    let (x, y) = (x0 * c - y0 * s, x0 * s + y0 * c);
    assert!((deck.pose[0] - (x - x0)).abs() < 1e-13 && (deck.pose[1] - (y - y0)).abs() < 1e-13);
    assert!((deck.rate[0] + y * rate).abs() < 1e-13 && (deck.rate[1] - x * rate).abs() < 1e-13);
}

fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(str::to_owned).collect();
    (header, lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect())
}

#[test]
fn a_vessel_that_heaves_with_the_water_puts_the_deck_on_the_elevation_and_solve_agrees_with_the_run() {
    let dir = scratch("run");
    write_vessel(&dir, "heave", &frequencies(0.05, 8.0, 40), 30.0, heave_only);
    // A small sea the machine can follow: its heave is the elevation.
    let text = sea_scenario("heave.toml", 30.0, 0.01, "p_base = [5.0, 2.0, 1.0]\nspectrum = \"jonswap\"\nhs = 0.4\ntp = 6.0\ndirection_deg = 150.0");
    let file = dir.join("scenario.toml");
    std::fs::write(&file, text).unwrap();
    let out = dir.join("out");
    let run = gangway(&["run", file.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let (header, rows) = read_csv(&out.join("timeseries.csv"));
    let column = |name: &str| header.iter().position(|h| h == name).unwrap_or_else(|| panic!("{name}"));
    let (heave, elevation) = (column("heave"), column("wave_elevation"));
    for row in &rows {
        // The same sum, through FFTs that pair it with different series: equal to round-off.
        assert!((row[heave] - row[elevation]).abs() <= 1e-13, "{} against {}", row[heave], row[elevation]);
        // Nothing else moves: zero, to the round-off of the FFTs that pair each series with another.
        for other in ["surge", "sway", "roll", "pitch", "yaw", "roll_dd", "surge_d"] {
            assert!(row[column(other)].abs() <= 1e-13, "{other}: {}", row[column(other)]);
        }
    }
    // The run's states through `gangway solve` give its forces to round-off.
    let states = column("T1");
    let mut input = header[..states].join(",");
    input.push('\n');
    for r in &rows {
        input.push_str(&r[..states].iter().map(|v| format!("{v:?}")).collect::<Vec<_>>().join(","));
        input.push('\n');
    }
    let (states_file, forces_file) = (dir.join("states.csv"), dir.join("forces.csv"));
    std::fs::write(&states_file, input).unwrap();
    let solved = gangway(&["solve", "--states", states_file.to_str().unwrap(), "--out", forces_file.to_str().unwrap()]);
    assert!(solved.status.success(), "{}", String::from_utf8_lossy(&solved.stderr));
    let (_, forces) = read_csv(&forces_file);
    for (run_row, solve_row) in rows.iter().zip(&forces) {
        for (a, b) in run_row[states..states + 17].iter().zip(&solve_row[1..18]) {
            assert!((a - b).abs() <= 1e-9 * b.abs().max(1.0), "{a} against {b}");
        }
    }
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let realised = summary["sea"]["realised"]["hs"].as_f64().unwrap();
    assert!(realised > 0.2 && realised < 0.6, "{realised}");
    let significant = summary["deck_motion"]["heave"]["significant"].as_f64().unwrap();
    assert!((significant - realised).abs() < 1e-9 * realised, "heave {significant} against Hs {realised}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The error of loading `text` as a scenario in `dir`.
fn error(dir: &Path, text: &str) -> String {
    let file = dir.join("scenario.toml");
    std::fs::write(&file, text).unwrap();
    Scenario::load(&file).unwrap_err().to_string()
}

#[test]
fn bad_sea_and_vessel_input_is_refused_with_file_key_and_line() {
    let dir = scratch("bad");
    write_vessel(&dir, "hull", &frequencies(0.05, 4.0, 40), 15.0, hull_like);
    let good = "p_base = [0.0, 0.0, 0.0]\nspectrum = \"jonswap\"\nhs = 2.0\ntp = 9.0\ndirection_deg = 150.0";
    let file = dir.join("scenario.toml").display().to_string();
    let bad = |sea: &str| error(&dir, &sea_scenario("hull.toml", 60.0, 0.1, sea));
    assert!(bad(&good.replace("hs = 2.0", "hs = 0.0")).starts_with(&format!("{file}:11: [sea]: `hs` must be from 0.001 m to 30 m, found 0")));
    assert!(bad(&good.replace("hs = 2.0", "hs = nan")).contains("`hs` must be from 0.001 m to 30 m, found NaN"));
    // At the edges of f64: refused by the range, not a panic or a 309-digit number.
    assert!(bad(&good.replace("hs = 2.0", "hs = 1e-200")).contains("found 1e-200"));
    assert!(bad(&good.replace("hs = 2.0", "hs = 1e308")).contains("`hs` must be from 0.001 m to 30 m, found 1e308"));
    assert!(bad(&format!("{good}\ngamma = 1e308")).contains("`gamma` must be from 1 (Pierson–Moskowitz) to 7, found 1e308"));
    assert!(bad(&format!("{good}\ngamma = 15.0")).contains("`gamma` must be from 1 (Pierson–Moskowitz) to 7, found 15"));
    assert!(bad(&good.replace("tp = 9.0", "tp = 1.0")).starts_with(&format!("{file}:12: [sea]: hs = 2 m at tp = 1 s is steeper than waves break")));
    assert!(bad(&format!("{good}\nspreading = -1")).contains(":14: `sea.spreading` (the cos^n exponent) must be finite and from 0 to 100, found -1"));
    assert!(bad(&good.replace("direction_deg = 150.0", "direction_deg = 360.0")).contains(":13: `sea.direction_deg` must be in [0, 360)"));
    assert!(bad(&good.replace("jonswap", "bretschneider")).contains("unknown spectrum `bretschneider`"));
    assert!(bad(&format!("{good}\ngamma = 0.5")).contains(":14: [sea]: `gamma` must be from 1 (Pierson–Moskowitz) to 7, found 0.5"));
    assert!(bad(&format!("{good}\ncolour = 1")).contains("unknown field `colour`"));
    // A sea whose tail reaches beyond the table: the vessel, the frequency and the range.
    let short = bad(&good.replace("tp = 9.0", "tp = 3.0").replace("hs = 2.0", "hs = 0.5"));
    assert!(short.contains("vessel `hull`: the sea state needs frequencies up to") && short.contains("outside its RAO table's range [0.05, 4] rad/s"), "{short}");
    // Bad tables: a missing degree of freedom, a missing heading's frequency, frequencies out of
    // order, a NaN.
    let csv = std::fs::read_to_string(dir.join("hull.csv")).unwrap();
    let table_error = |text: String| {
        std::fs::write(dir.join("hull.csv"), text).unwrap();
        let e = bad(good);
        std::fs::write(dir.join("hull.csv"), &csv).unwrap();
        e
    };
    let lines: Vec<&str> = csv.lines().collect();
    let without_yaw: String = lines.iter().map(|l| l.rsplitn(3, ',').nth(2).unwrap().to_owned() + "\n").collect();
    assert!(table_error(without_yaw).contains("hull.csv:1: column `yaw_re` is missing"));
    let mut dropped = lines.clone();
    dropped.remove(45);
    let e = table_error(dropped.join("\n"));
    assert!(e.contains("hull.csv:") && e.contains("has frequencies") && e.contains("where the first heading has"), "{e}");
    let mut swapped = lines.clone();
    swapped.swap(3, 4);
    assert!(table_error(swapped.join("\n")).contains("hull.csv:5: frequency"));
    let mut with_nan = lines.clone();
    let fields: Vec<&str> = lines[7].split(',').collect();
    let broken = format!("{},{},NaN,{}", fields[0], fields[1], fields[3..].join(","));
    with_nan[7] = &broken;
    assert!(table_error(with_nan.join("\n")).contains("hull.csv:8: column `surge_re`: `NaN` is not a finite number"));
    // The sinusoids and a sea cannot both move the deck.
    let both = sea_scenario("hull.toml", 60.0, 0.1, good).replace("[landing]", "[ship]\nheave = [{ amplitude = 0.1, period = 5.0 }]\n\n[landing]");
    assert!(error(&dir, &both).contains("give the deck's motion as `[ship]` sinusoids or as a `[sea]`, not both"));
    let missing = error(&dir, &sea_scenario("nowhere.toml", 60.0, 0.1, good));
    assert!(missing.starts_with(&format!("{file}:8: `sea.vessel`:")) && missing.contains("nowhere.toml"), "{missing}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_summary_only_run_writes_the_summary_of_its_own_scheme_alone() {
    let dir = scratch("summary-only");
    write_vessel(&dir, "heave", &frequencies(0.05, 8.0, 40), 30.0, heave_only);
    let file = dir.join("scenario.toml");
    std::fs::write(&file, sea_scenario("heave.toml", 20.0, 0.01, "p_base = [0.0, 0.0, 0.0]\nspectrum = \"jonswap\"\nhs = 0.4\ntp = 6.0\ndirection_deg = 180.0")).unwrap();
    let (full, only) = (dir.join("full"), dir.join("only"));
    for (out, extra) in [(&full, None), (&only, Some("--summary-only"))] {
        let mut args = vec!["run", file.to_str().unwrap(), "--out", out.to_str().unwrap()];
        args.extend(extra);
        let run = gangway(&args);
        assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    }
    let files = |dir: &Path| {
        let mut names: Vec<String> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap()).collect();
        names.sort();
        names
    };
    assert_eq!(files(&only), [".gangway-output", "summary.json"]);
    assert!(files(&full).len() > 5);
    let read = |dir: &Path| -> serde_json::Value { serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap() };
    let (a, b) = (read(&full), read(&only));
    // The same forces, duty, sea and deck motion; only the scenario's own scheme is compared.
    for key in ["forces", "duty", "sea", "deck_motion", "saturations"] {
        assert_eq!(a[key], b[key], "{key}");
    }
    assert_eq!(b["compensation"].as_object().unwrap().keys().collect::<Vec<_>>(), ["full"]);
    assert_eq!(a["compensation"]["full"]["tip_error"], b["compensation"]["full"]["tip_error"]);
    assert!(b["compensation"]["full"].get("ratio").is_none() && a["compensation"]["full"].get("ratio").is_some());
    std::fs::remove_dir_all(&dir).unwrap();
}
