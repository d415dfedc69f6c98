//! The motion reference unit the compensation acts through (`[sensing]`), each against a closed
//! form that shares no code with the time loop: a perfect unit changes nothing to the bit, a
//! latency τ on a sinusoidal heave leaves the sinusoid's change over τ, a sample-and-hold its
//! change over a hold, noise its standard deviation carried through the geometry; the noise is
//! the seed's; bad values are refused with the key and its line; a study's latency raises its
//! cells' tip error.

use crate::common;
use crate::vessels;

use std::f64::consts::TAU;
use std::path::{Path, PathBuf};

use gangway::operability::{run_study, CellCache, Criterion, Outcome, Study};
use gangway::scenario::{run_kinematics, run_scenario, run_with_forces, LandingFrame, Scenario, Scheme};
use gangway::Machine;
use nalgebra::Vector3;
use vessels::{frequencies, hull_like, sea_scenario, write_vessel};

fn scratch(case: &str) -> PathBuf {
    common::scratch("sensing", case)
}

/// The landing point of every scenario here, fixed in the world (m).
const LANDING: [f64; 3] = [2.3, 0.3, 1.0];

/// The hexapod's `[parameters]` (models/scenarios/transfer-hexapod.toml): legs with the stroke to
/// hold the deck's heave.
const HEXAPOD: &str = "[parameters]\nplatform_kind = \"6ups\"\nh0 = 1.2\nleg_min = 0.40\nleg_max = 2.05\n";

/// A scenario on `platform` ("level" or "hold") with the `[ship]` lines `ship`, more tables
/// `tables` (a `[sensing]`, `[parameters]`), `duration` s in steps of `time_step` s.
fn scenario_text(platform: &str, duration: f64, time_step: f64, ship: &str, tables: &str) -> String {
    format!(
        r#"description = "sensing"
duration = {duration}
time_step = {time_step}
platform = "{platform}"
gangway = "track"

[ship]
{ship}

[landing]
frame = "world"
position = [{}, {}, {}]

[person]
mass = 80.0
start_time = 1.0
start = 0.2
end = 2.0
speed = 0.5

{tables}
"#,
        LANDING[0], LANDING[1], LANDING[2]
    )
}

fn parse(text: &str) -> Scenario {
    Scenario::from_toml("scenario.toml", text).unwrap_or_else(|e| panic!("{e}"))
}

/// Every scheme's tip errors (m, in W) at every step, on plain kinematics.
fn tip_errors(scenario: &Scenario, schemes: &[Scheme]) -> Vec<Vec<Vector3<f64>>> {
    let machine = Machine::new(scenario.parameters);
    let mut errors = vec![Vec::new(); schemes.len()];
    run_kinematics(scenario, &machine, schemes, |k, sample| errors[k].push(sample.tip_error)).unwrap_or_else(|e| panic!("{e}"));
    errors
}

/// The platform kinds' `platform` keys and `[parameters]` tables.
const KINDS: [(&str, &str); 2] = [("level", ""), ("hold", HEXAPOD)];

#[test]
fn a_perfect_unit_leaves_the_full_schemes_tip_error_at_round_off() {
    // A unit sampling at the step rate without latency or noise reports the true motion: the
    // full scheme's tip stays on the landing point to round-off, forces and all, on both kinds.
    let ship = "heave = [{ amplitude = 0.6, period = 9.0 }]\nsway = [{ amplitude = 0.2, period = 11.0 }]\nroll = [{ amplitude_deg = 3.0, period = 8.0 }]\npitch = [{ amplitude_deg = 1.5, period = 7.0, phase_deg = 120.0 }]\nyaw = [{ amplitude_deg = 0.5, period = 12.0 }]";
    for (platform, parameters) in KINDS {
        let tables = format!("[sensing]\nsample_rate = 100.0\nlatency = 0.0\nnoise_position = 0.0\nseed = 4\n\n{parameters}");
        let scenario = parse(&scenario_text(platform, 20.0, 0.01, ship, &tables));
        let machine = Machine::new(scenario.parameters);
        let mut largest: f64 = 0.0;
        run_with_forces(&scenario, &machine, &[Scheme::Full], |_, sample| largest = largest.max(sample.tip_error.norm())).unwrap();
        assert!(largest < 1e-9, "{platform}: largest tip error {largest:e} m");
    }
}

/// The files a run writes, by name, with their bytes.
fn run_files(dir: &Path, text: &str) -> Vec<(String, Vec<u8>)> {
    let file = dir.join("scenario.toml");
    std::fs::write(&file, text).unwrap();
    let scenario = Scenario::load(&file).unwrap_or_else(|e| panic!("{e}"));
    let out = dir.join("out");
    run_scenario(&scenario, &out).unwrap_or_else(|e| panic!("{e}"));
    let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(&out)
        .unwrap()
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().is_some_and(|e| e == "json" || e == "csv"))
        .map(|path| (path.file_name().unwrap().to_string_lossy().into_owned(), std::fs::read(&path).unwrap()))
        .collect();
    files.sort();
    files
}

#[test]
fn a_default_sensing_table_leaves_every_number_of_a_run_bit_identical() {
    // `[sensing]` at the step rate, without latency or noise, is the unit a scenario without the
    // table has: the summary and the time series are the same bytes, on sinusoids and on a sea.
    let dir = scratch("default");
    write_vessel(&dir, "hull", &frequencies(0.05, 6.0, 60), 30.0, hull_like);
    let sinusoids = scenario_text("level", 10.0, 0.01, "heave = [{ amplitude = 0.6, period = 9.0 }]\nroll = [{ amplitude_deg = 3.0, period = 8.0 }]", "");
    let sea = sea_scenario("hull.toml", 10.0, 0.01, "p_base = [5.0, -3.0, 4.0]\nspectrum = \"jonswap\"\nhs = 1.5\ntp = 8.0\ndirection_deg = 150.0\nfrequencies = 64\nmax_tail_energy = 0.05");
    let table = "\n[sensing]\nsample_rate = 100.0\nlatency = 0.0\nnoise_position = [0.0, 0.0, 0.0]\nnoise_angle_deg = 0.0\nnoise_velocity = 0.0\nseed = 12\n";
    for (name, text) in [("sinusoids", sinusoids), ("sea", sea)] {
        let (without, with) = (dir.join(format!("{name}-without")), dir.join(format!("{name}-with")));
        for d in [&without, &with] {
            std::fs::create_dir_all(d).unwrap();
            std::fs::copy(dir.join("hull.toml"), d.join("hull.toml")).unwrap();
            std::fs::copy(dir.join("hull.csv"), d.join("hull.csv")).unwrap();
        }
        let (plain, sensed) = (run_files(&without, &text), run_files(&with, &format!("{text}{table}")));
        assert!(plain.iter().any(|(file, _)| file == "summary.json") && plain.iter().any(|(file, _)| file == "timeseries.csv"), "{name}");
        assert_eq!(plain.len(), sensed.len(), "{name}");
        for ((file, a), (other, b)) in plain.iter().zip(&sensed) {
            assert_eq!(file, other);
            assert!(a == b, "{name}: {file} differs with a default [sensing] table");
        }
    }
    // A unit that is not perfect is in the summary, as checked.
    let late = dir.join("late");
    std::fs::create_dir_all(&late).unwrap();
    let text = scenario_text("level", 2.0, 0.01, "heave = [{ amplitude = 0.6, period = 9.0 }]", "[sensing]\nlatency = 0.05\nnoise_angle_deg = [0.1, 0.0, 0.0]\n");
    let files = run_files(&late, &text);
    let summary: serde_json::Value = serde_json::from_slice(&files.iter().find(|(file, _)| file == "summary.json").unwrap().1).unwrap();
    let sensing = &summary["sensing"];
    assert_eq!((sensing["sample_rate"].as_f64(), sensing["latency_steps"].as_u64(), sensing["seed"].as_u64()), (Some(100.0), Some(5), Some(1)), "{sensing}");
    assert!((sensing["noise"]["pose"][3].as_f64().unwrap() - 0.1f64.to_radians()).abs() < 1e-15, "{sensing}");
}

#[test]
fn a_pure_latency_on_a_heaving_deck_leaves_the_heaves_change_over_the_latency() {
    // Heave z = A·sin(ωt), reported τ late: the compensation puts the tip where the landing point
    // would be had the deck stayed at z(t − τ), so the tip error is z(t) − z(t − τ) =
    // 2A·sin(ωτ/2)·cos(ω(t − τ/2)) upwards, of amplitude 2A·|sin(ωτ/2)|, and nothing across.
    // Every tracking scheme (the comparison schemes too) sees the same unit; before t = τ the
    // unit reports the deck at t = 0 (the start transient, left out).
    let (amplitude, period, time_step) = (0.5, 8.0, 0.01);
    let omega = TAU / period;
    for latency_steps in [10u32, 25, 60] {
        let latency = f64::from(latency_steps) * time_step;
        let ship = format!("heave = [{{ amplitude = {amplitude}, period = {period} }}]");
        for (platform, parameters) in KINDS {
            let tables = format!("[sensing]\nlatency = {latency}\n\n{parameters}");
            let scenario = parse(&scenario_text(platform, 20.0, time_step, &ship, &tables));
            let schemes = [Scheme::Full, Scheme::GangwayOnly, Scheme::Paper];
            let amplitude_of_error = 2.0 * amplitude * (omega * latency / 2.0).sin().abs();
            for (scheme, errors) in schemes.iter().zip(tip_errors(&scenario, &schemes)) {
                let mut largest: f64 = 0.0;
                for (n, error) in errors.iter().enumerate().skip(latency_steps as usize) {
                    let t = n as f64 * time_step;
                    let expected = amplitude_of_error * (omega * (t - latency / 2.0)).cos();
                    assert!((error.z - expected).abs() < 1e-9, "{platform} {scheme:?} τ = {latency} s at t = {t} s: {} vs {expected}", error.z);
                    assert!(error.x.abs() < 1e-9 && error.y.abs() < 1e-9, "{platform} {scheme:?}: {error}");
                    largest = largest.max(error.z.abs());
                }
                // Over two and a half periods the samples come within a step's phase of the crest.
                let within = amplitude_of_error * (1.0 - (omega * time_step).cos());
                assert!(largest <= amplitude_of_error + 1e-12 && largest >= amplitude_of_error - within - 1e-12, "{platform} {scheme:?}: {largest} vs {amplitude_of_error}");
            }
        }
    }
}

#[test]
fn a_sample_and_hold_leaves_at_most_the_heaves_change_over_a_hold() {
    // Reports every T_s = 1/f_s, held in between: at step n the controller holds z(t_k), t_k the
    // last report's instant, and the tip error is z(t) − z(t_k) = 2A·sin(ω(t − t_k)/2)·
    // cos(ω(t + t_k)/2). A report lasts T_s − Δt at most before the next (the steps are Δt
    // apart), so |error| ≤ 2A·sin(ω(T_s − Δt)/2) (for ω·T_s < π), close to A·ω/f_s for small
    // ω/f_s, and reached where a hold spans a zero crossing of the heave.
    let (amplitude, period, time_step) = (0.5, 8.0, 0.01);
    let omega = TAU / period;
    for (sample_rate, steps_per_sample) in [(5.0, 20usize), (10.0, 10), (2.0, 50)] {
        let ship = format!("heave = [{{ amplitude = {amplitude}, period = {period} }}]");
        let scenario = parse(&scenario_text("level", 24.0, time_step, &ship, &format!("[sensing]\nsample_rate = {sample_rate}\n")));
        let errors = &tip_errors(&scenario, &[Scheme::Full])[0];
        let heave = |n: usize| amplitude * (omega * n as f64 * time_step).sin();
        let mut largest: f64 = 0.0;
        for (n, error) in errors.iter().enumerate() {
            let expected = heave(n) - heave(n / steps_per_sample * steps_per_sample);
            assert!((error.z - expected).abs() < 1e-9, "f_s = {sample_rate} Hz, step {n}: {} vs {expected}", error.z);
            assert!(error.x.abs() < 1e-9 && error.y.abs() < 1e-9);
            largest = largest.max(error.z.abs());
        }
        let hold = 1.0 / sample_rate - time_step;
        let bound = 2.0 * amplitude * (omega * hold / 2.0).sin();
        assert!(largest <= bound + 1e-12, "f_s = {sample_rate} Hz: {largest} above the bound {bound}");
        // A hold ending at a step within half a report of a zero crossing: cos(ω(t + t_k)/2) within
        // ω·T_s/2 of ±1.
        assert!(largest >= bound * (omega / sample_rate / 2.0).cos(), "f_s = {sample_rate} Hz: {largest} well below the bound {bound}");
        // The small-ω/f_s reading: in continuous time the bound is 2A·sin(ω/(2f_s)), below A·ω/f_s
        // by a share of at most x²/6, x = ω/(2f_s) (sin x ≥ x − x³/6).
        let (continuous, small, x) = (2.0 * amplitude * (omega / (2.0 * sample_rate)).sin(), amplitude * omega / sample_rate, omega / (2.0 * sample_rate));
        assert!(bound <= continuous && continuous <= small && (small - continuous) <= small * x * x / 6.0, "{bound} ≤ {continuous} ≤ A·ω/f_s = {small}");
    }
}

#[test]
fn a_landing_point_on_the_ship_is_reached_whatever_the_units_latency() {
    // A landing point moving with the ship is known relative to the deck (its motion there is
    // the scenario's): the controller carries it with the reported deck, and the true tip,
    // carried by the true deck, lands on it; the unit's latency and hold move the levelling
    // alone. Under the full scheme on the 3UPU/UP the aim is R_STᵀ·(r − h·z) for the point r
    // relative to the deck whatever deck is reported, so the true tip p + R·(h·z + R_ST·aim) =
    // p + R·r is the landing point.
    let ship = "heave = [{ amplitude = 0.5, period = 8.0 }]\nroll = [{ amplitude_deg = 3.0, period = 8.0 }]\npitch = [{ amplitude_deg = 2.0, period = 6.0, phase_deg = 45.0 }]";
    let text = scenario_text("level", 20.0, 0.01, ship, "[sensing]\nsample_rate = 10.0\nlatency = 0.2\n")
        .replace("frame = \"world\"", "frame = \"ship\"\nx = [{ amplitude = 0.25, period = 10.0 }]");
    let scenario = parse(&text);
    assert_eq!(scenario.landing_frame, LandingFrame::Ship);
    let errors = &tip_errors(&scenario, &[Scheme::Full])[0];
    let largest = errors.iter().map(|e| e.norm()).fold(0.0, f64::max);
    assert!(largest < 1e-9, "largest tip error {largest:e} m");
}

/// The root mean square of `values`.
fn rms(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, count) = values.fold((0.0, 0usize), |(s, c), v| (s + v * v, c + 1));
    (sum / count as f64).sqrt()
}

#[test]
fn heave_noise_on_a_still_deck_gives_its_standard_deviation_at_the_tip() {
    // A still deck reported with white heave noise of σ: the compensation lifts the tip by the
    // noise, so the tip error is the noise's negative, upwards only: its RMS over N independent
    // reports is σ within the sample's own spread (a relative standard error of 1/√(2N), 0.7 %
    // for N = 10,001; a tolerance of 3 %), and its mean within 4σ/√N of 0.
    let sigma = 0.01;
    for (platform, parameters) in KINDS {
        let tables = format!("[sensing]\nnoise_position = [0.0, 0.0, {sigma}]\nseed = 11\n\n{parameters}");
        let scenario = parse(&scenario_text(platform, 100.0, 0.01, "", &tables));
        let errors = &tip_errors(&scenario, &[Scheme::Full])[0];
        let count = errors.len() as f64;
        let vertical = rms(errors.iter().map(|e| e.z));
        assert!((vertical / sigma - 1.0).abs() < 0.03, "{platform}: vertical RMS {vertical} vs σ = {sigma}");
        let mean = errors.iter().map(|e| e.z).sum::<f64>() / count;
        assert!(mean.abs() < 4.0 * sigma / count.sqrt(), "{platform}: mean {mean}");
        assert!(errors.iter().all(|e| e.x.abs() < 1e-12 && e.y.abs() < 1e-12), "{platform}: no noise across");
    }
}

#[test]
fn roll_noise_on_a_still_deck_turns_the_landing_point_about_the_deck_origin() {
    // A still deck reported rolled by φ (white, σ_φ): whatever the platform does, the controller
    // aims where the landing point L would lie on a deck rolled by φ, so the true tip is at
    // R_x(φ)ᵀ·L and |tip error| = 2·|sin(φ/2)|·√(L_y² + L_z²): its RMS is σ_φ·√(L_y² + L_z²) to
    // first order, within the sample's spread (3 %). Nothing moves along x.
    let sigma = 0.005;
    let lever = (LANDING[1] * LANDING[1] + LANDING[2] * LANDING[2]).sqrt();
    for (platform, parameters) in KINDS {
        let tables = format!("[sensing]\nnoise_angle = [{sigma}, 0.0, 0.0]\nseed = 5\n\n{parameters}");
        let scenario = parse(&scenario_text(platform, 100.0, 0.01, "", &tables));
        let errors = &tip_errors(&scenario, &[Scheme::Full])[0];
        let norm = rms(errors.iter().map(|e| e.norm()));
        assert!((norm / (sigma * lever) - 1.0).abs() < 0.03, "{platform}: RMS {norm} vs σ·lever = {}", sigma * lever);
        assert!(errors.iter().all(|e| e.x.abs() < 1e-9), "{platform}: nothing along the roll axis");
    }
}

#[test]
fn the_noise_is_the_seeds_the_same_seed_gives_the_same_bits_and_another_differs() {
    // Noise on every quantity: the forces' run and the kinematics' see the same reports; a seed
    // gives its run to the bit, another seed another run. Rate and acceleration noise leave the
    // tip alone (it follows the pose) but move the forces.
    let ship = "heave = [{ amplitude = 0.4, period = 7.0 }]\nroll = [{ amplitude_deg = 2.0, period = 9.0 }]";
    let tables = |seed: u64, pose: f64| {
        format!("[sensing]\nsample_rate = 20.0\nlatency = 0.02\nnoise_position = {pose}\nnoise_angle_deg = {}\nnoise_velocity = 0.01\nnoise_angular_rate_deg = 0.05\nnoise_acceleration = 0.05\nnoise_angular_acceleration = 0.002\nseed = {seed}\n", pose * 10.0)
    };
    let run = |text: &str| {
        let scenario = parse(text);
        let machine = Machine::new(scenario.parameters);
        let mut samples = Vec::new();
        run_with_forces(&scenario, &machine, &[Scheme::Full], |_, sample| samples.push((sample.tip_error, sample.forces.as_ref().unwrap().legs.iter().copied().collect::<Vec<f64>>()))).unwrap();
        let kinematic = tip_errors(&scenario, &[Scheme::Full]).remove(0);
        assert!(kinematic.iter().zip(&samples).all(|(k, (e, _))| k == e), "the kinematics' tip errors are the forces' run's");
        samples
    };
    let first = run(&scenario_text("level", 10.0, 0.01, ship, &tables(3, 0.002)));
    assert_eq!(first, run(&scenario_text("level", 10.0, 0.01, ship, &tables(3, 0.002))), "the same seed, the same bits");
    let other = run(&scenario_text("level", 10.0, 0.01, ship, &tables(4, 0.002)));
    assert!(first.iter().zip(&other).filter(|(a, b)| a.0 != b.0).count() > first.len() / 2, "another seed, other tip errors");
    // Without pose noise the tip errors are those of the latency and hold alone, the forces not.
    let rates_only = run(&scenario_text("level", 10.0, 0.01, ship, &tables(3, 0.0)));
    let no_noise = run(&scenario_text("level", 10.0, 0.01, ship, "[sensing]\nsample_rate = 20.0\nlatency = 0.02\n"));
    assert!(rates_only.iter().zip(&no_noise).all(|(a, b)| a.0 == b.0), "rate noise leaves the tip");
    assert!(rates_only.iter().zip(&no_noise).any(|(a, b)| a.1 != b.1), "rate noise moves the forces");
}

#[test]
fn bad_sensing_values_are_refused_with_the_key_and_its_line() {
    let good = scenario_text("level", 10.0, 0.01, "heave = [{ amplitude = 0.5, period = 8.0 }]", "[sensing]\nsample_rate = 20.0\nlatency = 0.05\nnoise_position = 0.01\nseed = 3\n");
    let line_of = |text: &str, key: &str| text.lines().position(|l| l.starts_with(key)).unwrap() + 1;
    let refused = |from: &str, to: &str| {
        let text = good.replace(from, to);
        let key = to.split(' ').next().unwrap();
        let message = Scenario::from_toml("scenario.toml", &text).unwrap_err().to_string();
        let prefix = format!("scenario.toml:{}: ", line_of(&text, key));
        assert!(message.starts_with(&prefix), "{message} (expected at {prefix})");
        message
    };
    assert!(refused("latency = 0.05", "latency = 0.055").contains("`sensing.latency` = 0.055 s is not a whole number of time steps of 0.01 s"));
    assert!(refused("latency = 0.05", "latency = -1.0").contains("`sensing.latency` must be finite and not negative"));
    assert!(refused("sample_rate = 20.0", "sample_rate = 30.0").contains("is not a whole number of time steps"));
    assert!(refused("sample_rate = 20.0", "sample_rate = 400.0").contains("faster than the time steps (100 Hz)"));
    assert!(refused("sample_rate = 20.0", "sample_rate = 0.0").contains("`sensing.sample_rate` must be positive"));
    assert!(refused("noise_position = 0.01", "noise_position = [0.01, nan, 0.0]").contains("`sensing.noise_position`: a standard deviation must be finite"));
    assert!(refused("seed = 3", "seed = -3").contains("`sensing.seed` must not be negative"));
    assert!(refused("seed = 3", "noise_heave = 3").contains("unknown field `noise_heave`"));
}

const SCATTER: &str = "# One sea state\nhs,8.0\n0.4,1\n";

fn study_text(sensing: &str) -> String {
    format!(
        r#"description = "sensing study"
vessel = "hull.toml"
p_base = [0.0, 0.0, 0.0]
platform = "level"
gangway = "track"
landing = [2.3, 0.3, 1.0]
scatter = "scatter.csv"
scatter_periods = "tp"
headings_deg = [210.0]
spectrum = "jonswap"
duration = 40.0
time_step = 0.05
seeds = [3]
frequencies = 64
max_tail_energy = 0.05

[limits]
tip_error = 0.02
leg_stroke = 1.0

{sensing}"#
    )
}

#[test]
fn a_studys_latency_raises_its_cells_tip_error_utilisation_monotonically() {
    // The study hands its `[sensing]` to every cell: without latency the full scheme's tip error
    // is round-off; a latency τ leaves the deck's change over τ, which grows with τ while ωτ < π.
    let dir = scratch("study");
    write_vessel(&dir, "hull", &frequencies(0.05, 6.0, 80), 15.0, hull_like);
    std::fs::write(dir.join("scatter.csv"), SCATTER).unwrap();
    let mut utilisations = Vec::new();
    for latency in [0.0, 0.05, 0.1, 0.2, 0.4] {
        let file = dir.join(format!("study-{latency}.toml"));
        std::fs::write(&file, study_text(&format!("[sensing]\nlatency = {latency}\n"))).unwrap();
        let study = Study::load(&file).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(study.sensing.latency_steps, (latency / 0.05_f64).round() as u64);
        let result = run_study(&study, Some(1), None, &|_| {}).unwrap();
        let [(_, Outcome::Evaluated { utilisations: u, .. })] = result.cells.as_slice() else { panic!("{:?}", result.cells) };
        utilisations.push(u[study.limits.iter().position(|(c, _)| *c == Criterion::TipError).unwrap()]);
    }
    assert!(utilisations[0] < 1e-6, "no latency: round-off, {}", utilisations[0]);
    assert!(utilisations.windows(2).all(|w| w[1] > w[0]), "rising with latency: {utilisations:?}");
    // A bad value in a study names the study file and the line.
    let file = dir.join("bad.toml");
    let text = study_text("[sensing]\nlatency = 0.07\n");
    std::fs::write(&file, &text).unwrap();
    let message = Study::load(&file).unwrap_err().to_string();
    let line = text.lines().position(|l| l.starts_with("latency")).unwrap() + 1;
    assert!(message.starts_with(&format!("{}:{line}: `sensing.latency` = 0.07 s is not a whole number", file.display())), "{message}");
}

#[test]
fn a_resumed_study_with_other_sensing_computes_its_cells_again() {
    // The cells kept for --resume are keyed by everything they were computed from, the unit too:
    // a latency added to a study does not take the cells computed without it.
    let dir = scratch("resume");
    write_vessel(&dir, "hull", &frequencies(0.05, 6.0, 80), 15.0, hull_like);
    std::fs::write(dir.join("scatter.csv"), SCATTER).unwrap();
    let cache_directory = dir.join("out.cells");
    let tip_error_of = |sensing: &str| {
        let file = dir.join("study.toml");
        std::fs::write(&file, study_text(sensing)).unwrap();
        let study = Study::load(&file).unwrap_or_else(|e| panic!("{e}"));
        let cache = CellCache::open(cache_directory.clone(), &study).unwrap();
        let result = run_study(&study, Some(1), Some(&cache), &|_| {}).unwrap();
        let [(_, Outcome::Evaluated { maxima, .. })] = result.cells.as_slice() else { panic!("{:?}", result.cells) };
        maxima.get(Criterion::TipError)
    };
    let exact = tip_error_of("");
    let late = tip_error_of("[sensing]\nlatency = 0.2\n");
    assert!(exact < 1e-9 && late > 1e-3, "{exact} then {late}: the cell was computed again");
    assert_eq!(tip_error_of("[sensing]\nlatency = 0.2\n"), late, "and is taken from the cache unchanged");
}

#[test]
fn the_noise_of_each_degree_of_freedom_is_independent_of_the_others() {
    // A still deck reported with white noise of the same σ on surge, sway and heave: the tip
    // error is the noise's negative along each axis, so any two of its components are
    // uncorrelated. Over N = 10,001 independent reports their sample correlation has a
    // standard error of 1/√N (0.01): below 0.05 it is independent, where one draw shared by
    // the degrees of freedom would make it 1.
    let sigma = 0.01;
    let tables = format!("[sensing]\nnoise_position = {sigma}\nseed = 7\n");
    let scenario = parse(&scenario_text("level", 100.0, 0.01, "", &tables));
    let errors = &tip_errors(&scenario, &[Scheme::Full])[0];
    let component = |k: usize| -> Vec<f64> { errors.iter().map(|e| e[k]).collect() };
    let correlation = |a: &[f64], b: &[f64]| {
        let n = a.len() as f64;
        let (mean_a, mean_b) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
        let covariance: f64 = a.iter().zip(b).map(|(x, y)| (x - mean_a) * (y - mean_b)).sum();
        let (var_a, var_b): (f64, f64) = (a.iter().map(|x| (x - mean_a).powi(2)).sum(), b.iter().map(|y| (y - mean_b).powi(2)).sum());
        covariance / (var_a * var_b).sqrt()
    };
    let (x, y, z) = (component(0), component(1), component(2));
    for (name, a, b) in [("x, y", &x, &y), ("y, z", &y, &z), ("x, z", &x, &z)] {
        assert!(rms(a.iter().copied()) > 0.5 * sigma && rms(b.iter().copied()) > 0.5 * sigma, "{name}: noise on both");
        let rho = correlation(a, b);
        assert!(rho.abs() < 0.05, "components {name} correlate by {rho}: the noise is shared across degrees of freedom");
    }
    // Nor is a report's noise correlated with the next's (white): lag-one correlation of z.
    let lagged = correlation(&z[..z.len() - 1], &z[1..]);
    assert!(lagged.abs() < 0.05, "heave noise correlates with the next report's by {lagged}");
}
