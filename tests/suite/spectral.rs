//! Spectral screening of operability studies (`--method spectral`) on the shipped barge: the
//! linearisation's gradients against the exact rates of time jets, the response spectra's
//! variance against a simulated sea state's, the screened utilisations against the time domain
//! in the linear range, and the command line.

use crate::common;

use std::path::{Path, PathBuf};
use std::process::Command;

use gangway::machine::Machine;
use gangway::math::Trajectory;
use gangway::operability::{run_study, Cell, Channel, Criterion, Linearisation, Method, Outcome, SpectralModel, Study};
use gangway::scenario::{run_scenario_with, samples_on_decks, RunOptions, Scenario, Scheme, ShipMotion};
use gangway::sea::{deck_motion_and_rotation, VesselSample};

const BARGE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/models/vessels/barge-60m.toml");

fn scratch(case: &str) -> PathBuf {
    common::scratch("spectral", case)
}

/// A study on the shipped barge from one mean heading, long-crested, over the Hs and Tp of
/// `scatter` (its CSV text), `seeds` realisations of `duration` s at 0.1 s.
fn study_text(heading: f64, duration: f64, seeds: &str, extra: &str) -> String {
    format!(
        r#"description = "spectral against time domain"
vessel = "{BARGE}"
p_base = [20.0, -6.0, 4.0]
platform = "level"
gangway = "track"
load = "full"
landing = [2.3, 0.3, 1.0]
scatter = "scatter.csv"
scatter_periods = "tp"
headings_deg = [{heading}]
spectrum = "jonswap"
duration = {duration}
time_step = 0.1
seeds = {seeds}
frequencies = 256
max_tail_energy = 0.1
{extra}
[person]
mass = 80.0
start_time = 5.0
start = 0.2
end = 2.0
speed = 0.5

[limits]
leg_stroke = 1.0
leg_force = 3000.0
leg_speed = 0.5
slew_torque = 2000.0
luff_force = 40000.0
telescope_force = 3000.0
telescope_stroke = 1.0
tip_error = 0.05
"#
    )
}

fn study_in(dir: &Path, scatter: &str, text: &str) -> PathBuf {
    std::fs::write(dir.join("scatter.csv"), scatter).unwrap();
    let file = dir.join("study.toml");
    std::fs::write(&file, text).unwrap();
    file
}

const LINEAR_RANGE: &str = "# small seas\nhs,6.0,8.0,10.0,12.0\n0.25,1,1,1,1\n0.5,1,1,1,1\n";

#[test]
fn the_linearisations_length_gradients_are_the_exact_rates_of_time_jets() {
    // A leg's and the telescope's length rates on time jets are exactly Σ ∂l/∂ξ_k·ξ̇_k: with the
    // vessel in calm water moving at a unit rate of one motion, they are the gradients the
    // central differences give, to the differences' accuracy.
    let dir = scratch("gradients");
    let study = Study::load(&study_in(&dir, LINEAR_RANGE, &study_text(165.0, 600.0, "[1]", ""))).unwrap();
    let machine = Machine::new(study.parameters);
    let linearisation = Linearisation::new(&study, &machine).unwrap();
    let scenario = one_step_scenario(&study);
    let calm = deck_motion_and_rotation(&VesselSample { motion: [Trajectory::at_rest(0.0); 6], elevation: 0.0 }, &study.p_base);
    for k in 0..6 {
        let mut motion = [Trajectory::at_rest(0.0); 6];
        motion[k] = Trajectory::new(0.0, 1.0, 0.0);
        let moving = deck_motion_and_rotation(&VesselSample { motion, elevation: 0.0 }, &study.p_base);
        let (_, samples) = samples_on_decks(&scenario, &machine, Scheme::of(&scenario), study.duration, calm, &[moving]).unwrap();
        let forces = samples[0].forces.as_ref().unwrap();
        let mut checked = Vec::new();
        for leg in 0..3 {
            checked.push((linearisation.gradients[linearisation.index(Channel::LegLength(leg))][k][0], forces.leg_rates[leg]));
        }
        checked.push((linearisation.gradients[linearisation.index(Channel::TelescopeLength)][k][0], samples[0].state.gangway.l5.rate));
        for (gradient, rate) in checked {
            assert!((gradient - rate).abs() <= 1e-8 * rate.abs().max(1e-3), "motion {k}: gradient {gradient} against the jets' rate {rate}");
        }
    }
    // And the calm-water values are those of a still deck's solve: a leg force of the right size.
    let force = linearisation.mean[linearisation.index(Channel::LegForce(0))];
    assert!(force.is_finite() && force.abs() > 1.0);
}

/// The study's scenario with a still ship, for evaluations on decks of one's own.
fn one_step_scenario(study: &Study) -> Scenario {
    let text = format!(
        "description = \"one step\"\nduration = {}\ntime_step = {}\nplatform = \"level\"\ngangway = \"track\"\nload = \"full\"\n[landing]\nframe = \"world\"\nposition = [2.3, 0.3, 1.0]\n[person]\nmass = 80.0\nstart_time = 5.0\nstart = 0.2\nend = 2.0\nspeed = 0.5\n",
        study.duration, study.time_step
    );
    let scenario = Scenario::from_toml("one-step.toml", &text).unwrap();
    assert!(matches!(scenario.ship, ShipMotion::Sinusoids(_)));
    scenario
}

#[test]
fn the_response_spectra_give_the_variance_of_a_simulated_sea_state() {
    // The same sea (Hs 0.5 m, Tp 8 s, 165°, long-crested) simulated for an hour, the person
    // standing where the study's walk ends: each force's variance (rms² − mean²) is the spectral
    // m₀ of its transfer function, to the few percent a one-hour record and the machine's small
    // non-linearity allow (three hours and three seeds measured 0.1 to 2.5 % apart).
    let dir = scratch("variance");
    let study = Study::load(&study_in(&dir, "# one cell\nhs,8.0\n0.5,1\n", &study_text(165.0, 3600.0, "[1]", ""))).unwrap();
    let machine = Machine::new(study.parameters);
    let model = SpectralModel::new(&study, Linearisation::new(&study, &machine).unwrap());
    let cell = Cell { heading_deg: 165.0, hs: 0.5, period: 8.0, tp: 8.0, probability: 1.0 };
    let moments = model.moments(&study, &cell).unwrap();
    let scenario_text = format!(
        r#"description = "the same sea"
duration = 3600.0
time_step = 0.1
platform = "level"
gangway = "track"
load = "full"

[sea]
vessel = "{BARGE}"
p_base = [20.0, -6.0, 4.0]
spectrum = "jonswap"
hs = 0.5
tp = 8.0
direction_deg = 165.0
seed = 1
frequencies = 256
max_tail_energy = 0.1

[landing]
frame = "world"
position = [2.3, 0.3, 1.0]

[person]
mass = 80.0
start_time = 5.0
start = 2.0
end = 2.0
speed = 0.5
"#
    );
    let scenario = Scenario::from_toml(&dir.join("sea.toml").display().to_string(), &scenario_text).unwrap();
    let out = dir.join("run");
    run_scenario_with(&scenario, &out, RunOptions { summary_only: true }).unwrap();
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let l = model.linearisation();
    for (name, channel) in [("F1", Channel::LegForce(0)), ("F2", Channel::LegForce(1)), ("F3", Channel::LegForce(2)), ("F4", Channel::LuffForce), ("T1", Channel::SlewTorque), ("F5", Channel::TelescopeForce)] {
        let statistics = &summary["forces"][name];
        let (mean, rms) = (statistics["mean"].as_f64().unwrap(), statistics["rms"].as_f64().unwrap());
        let simulated = (rms * rms - mean * mean).sqrt();
        let spectral = moments[l.index(channel)].m0.sqrt();
        assert!((simulated / spectral - 1.0).abs() < 0.03, "{name}: simulated σ {simulated} against spectral {spectral}");
        // The mean moves by the response's second-order part alone.
        assert!((mean - l.mean[l.index(channel)]).abs() < 0.25 * simulated, "{name}: simulated mean {mean} against calm water's {}", l.mean[l.index(channel)]);
    }
}

fn utilisation(study: &Study, outcome: &Outcome, criterion: Criterion) -> f64 {
    outcome.utilisation(study, criterion).unwrap_or_else(|| panic!("{criterion:?} of {outcome:?}"))
}

#[test]
fn spectral_screening_agrees_with_the_time_domain_in_the_linear_range() {
    // Four small seas (Hs 0.5 m, Tp 6 to 12 s, 165°; the responses scale with Hs there, so a
    // smaller Hs gives the same ratios), each simulated as four half-hour realisations of their
    // own, against the screening of one. A criterion dominated by its calm-water value (leg force
    // and stroke, luffing force) agrees with every realisation within 10 %. One dominated by its
    // oscillation (leg speed, slewing torque, telescoping force, the telescope's stroke) is a
    // realisation's maximum, which scatters about the most probable one by some 10 % (the Gumbel
    // spread σ/√(2·ln N) against √(2·ln N)·σ) and now and then more (seed 2 holds a 4.3σ wave):
    // the median of the four agrees within 10 % on average over the cells for the leg speed and
    // the telescoping force. Two part further, and within 20 %: the telescope's stroke (measured
    // 0.86–0.94), whose length is the norm of the aim vector, so that its curvature lengthens it
    // by a second-order amount the linearisation leaves out, and more as Hs grows; and the
    // slewing torque (0.75–0.92), whose σ and zero-crossing period agree within 2.3 % (the
    // variance test) while these realisations' maxima lie 10–33 % above their most probable
    // value, more than the leg speeds' of the same records.
    let dir = scratch("agreement");
    let scatter = "# small seas\nhs,6.0,8.0,10.0,12.0\n0.5,1,1,1,1\n";
    let mut spectral = Study::load(&study_in(&dir, scatter, &study_text(165.0, 1800.0, "[1]", ""))).unwrap();
    spectral.method = Method::Spectral;
    let screened = run_study(&spectral, Some(1), None, &|_| {}).unwrap();
    let realisations: Vec<_> = (1..=4)
        .map(|seed| {
            let study = Study::load(&study_in(&dir, scatter, &study_text(165.0, 1800.0, &format!("[{seed}]"), ""))).unwrap();
            let result = run_study(&study, Some(2), None, &|_| {}).unwrap();
            (study, result)
        })
        .collect();
    assert_eq!(screened.cells.len(), 4);
    for criterion in [Criterion::LegForce, Criterion::LegStroke, Criterion::LuffForce] {
        for (study, simulated) in &realisations {
            for ((cell, a), (_, b)) in simulated.cells.iter().zip(&screened.cells) {
                let (u_time, u_spectral) = (utilisation(study, a, criterion), utilisation(&spectral, b, criterion));
                assert!((u_spectral / u_time - 1.0).abs() < 0.1, "{} at Tp {} seed {:?}: spectral {u_spectral} against time domain {u_time}", criterion.name(), cell.tp, study.seeds);
            }
        }
    }
    for criterion in [Criterion::LegSpeed, Criterion::SlewTorque, Criterion::TelescopeForce, Criterion::TelescopeStroke] {
        let ratios: Vec<f64> = (0..4)
            .map(|c| {
                let mut maxima: Vec<f64> = realisations.iter().map(|(study, r)| utilisation(study, &r.cells[c].1, criterion)).collect();
                maxima.sort_by(f64::total_cmp);
                let median = 0.5 * (maxima[1] + maxima[2]);
                utilisation(&spectral, &screened.cells[c].1, criterion) / median
            })
            .collect();
        let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
        let tolerance = if matches!(criterion, Criterion::SlewTorque | Criterion::TelescopeStroke) { 0.2 } else { 0.1 };
        assert!((mean - 1.0).abs() < tolerance && ratios.iter().all(|r| (r - 1.0).abs() < 0.3), "{}: spectral over the realisations' median {mean} on average ({ratios:?})", criterion.name());
    }
    // Full compensation: the tip error is round-off either way, and the cells are operable alike.
    for (study, simulated) in &realisations {
        for ((_, a), (_, b)) in simulated.cells.iter().zip(&screened.cells) {
            assert!(utilisation(&spectral, b, Criterion::TipError) < 1e-6 && utilisation(study, a, Criterion::TipError) < 1e-6);
            assert_eq!(a.operable(), b.operable());
            assert!(matches!(b, Outcome::Evaluated { duty: None, .. }));
        }
    }
}

#[test]
fn the_hexapod_holding_is_linearised_with_its_six_legs() {
    // Holding the top still in the world, each leg follows the deck's heave: its length's
    // gradient with respect to heave is the (negative) vertical share of its axis, the leg
    // getting shorter as the deck rises, and the jets' exact rates agree with it.
    let dir = scratch("hexapod");
    let text = study_text(165.0, 600.0, "[1]", "").replace("platform = \"level\"", "platform = \"hold\"").replace("[person]", "[parameters]\nplatform_kind = \"6ups\"\n\n[person]");
    let study = Study::load(&study_in(&dir, LINEAR_RANGE, &text)).unwrap();
    let machine = Machine::new(study.parameters);
    let linearisation = Linearisation::new(&study, &machine).unwrap();
    assert_eq!(linearisation.legs, 6);
    for leg in 0..6 {
        let heave = linearisation.gradients[linearisation.index(Channel::LegLength(leg))][2][0];
        assert!(heave < -0.5 && heave > -1.0, "leg {}: ∂l/∂heave = {heave}", leg + 1);
        let force = linearisation.mean[linearisation.index(Channel::LegForce(leg))];
        assert!(force.is_finite());
    }
    let model = SpectralModel::new(&study, linearisation);
    let cell = Cell { heading_deg: 165.0, hs: 0.25, period: 8.0, tp: 8.0, probability: 1.0 };
    assert!(matches!(model.evaluate(&study, &cell), Outcome::Evaluated { .. }));
}

#[test]
fn a_machine_at_a_limit_in_calm_water_cannot_be_linearised() {
    // A landing point beyond the telescope's reach holds it at the end of its stroke in calm water.
    let dir = scratch("at-a-limit");
    let text = study_text(165.0, 600.0, "[1]", "").replace("landing = [2.3, 0.3, 1.0]", "landing = [4.5, 0.3, 1.0]");
    let study = Study::load(&study_in(&dir, LINEAR_RANGE, &text)).unwrap();
    let error = Linearisation::new(&study, &Machine::new(study.parameters)).unwrap_err();
    assert!(error.contains("already at a limit") && error.contains("l5 at l5_max"), "{error}");
}

fn gangway() -> Command {
    Command::new(env!("CARGO_BIN_EXE_gangway"))
}

#[test]
fn the_command_screens_a_study_into_the_same_files_without_the_duty() {
    let dir = scratch("command");
    let study = study_in(&dir, LINEAR_RANGE, &study_text(165.0, 1800.0, "[1]", ""));
    let out = dir.join("out");
    let run = gangway().args(["operability", common::path(&study), "--out", common::path(&out), "--method", "spectral"]).output().unwrap();
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let table = std::fs::read_to_string(out.join("operability.csv")).unwrap();
    assert_eq!(table.lines().count(), 9);
    assert!(table.starts_with("heading_deg,hs,tp,probability,operable,binding,utilisation_leg_stroke"));
    let summary: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["method"], "spectral");
    assert!(summary["duty"]["not_computed"].as_str().unwrap().contains("time domain"));
    assert!(out.join("operability_165.svg").exists() && out.join("workability.svg").exists());
    assert!(!out.join("duty_cells.csv").exists());
    // A method the command does not know, and one a study file names, are refused by name.
    let bad = dir.join("bad");
    let run = gangway().args(["operability", common::path(&study), "--out", common::path(&bad), "--method", "fast"]).output().unwrap();
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.code() == Some(2) && stderr.contains("invalid value 'fast' for '--method <METHOD>'") && stderr.contains("time-domain, spectral"), "{stderr}");
    assert!(!bad.exists());
    // The screening keeps no cells, so --resume with it is refused, and so is a [sensing] unit.
    let run = gangway().args(["operability", common::path(&study), "--out", common::path(&bad), "--method", "spectral", "--resume"]).output().unwrap();
    assert!(!run.status.success() && String::from_utf8_lossy(&run.stderr).contains("--resume keeps the time domain's simulated cells"));
    assert!(!bad.exists() && !dir.join("bad.cells").exists());
    let sensing = study_in(&dir, LINEAR_RANGE, &study_text(165.0, 1800.0, "[1]", "method = \"spectral\"\n[sensing]\nlatency = 0.2\n"));
    let run = gangway().args(["operability", common::path(&sensing), "--out", common::path(&bad)]).output().unwrap();
    assert!(!run.status.success() && String::from_utf8_lossy(&run.stderr).contains("a study with `[sensing]`"), "{}", String::from_utf8_lossy(&run.stderr));
    assert!(!bad.exists());
    let misnamed = study_in(&dir, LINEAR_RANGE, &study_text(165.0, 1800.0, "[1]", "method = \"quick\"\n"));
    let error = Study::load(&misnamed).unwrap_err();
    assert!(error.message.contains("method `quick`") && error.line == 17, "{error}");
    // Named in the study file, the method needs no option.
    let named = study_in(&dir, LINEAR_RANGE, &study_text(165.0, 1800.0, "[1]", "method = \"spectral\"\n"));
    assert_eq!(Study::load(&named).unwrap().method, Method::Spectral);
}

#[test]
fn the_second_moment_of_a_length_is_the_zeroth_moment_of_its_speed() {
    // A leg's speed is its length's rate: its transfer function is iω times the length's, so
    // ∫ ω²·|T_length|²·S dω, the length's m₂, is ∫ |T_speed|²·S dω, the speed's m₀. The two come
    // from different gradients of the linearisation (motion against rate), so a wrong power of
    // ω in m₂ cannot agree with m₀. And the mean zero-up-crossing period 2π·√(m₀/m₂) of a
    // length lies inside the band the sea is drawn over.
    let dir = scratch("second-moment");
    let study = Study::load(&study_in(&dir, "# one cell\nhs,8.0\n0.5,1\n", &study_text(165.0, 3600.0, "[1]", ""))).unwrap();
    let machine = Machine::new(study.parameters);
    let model = SpectralModel::new(&study, Linearisation::new(&study, &machine).unwrap());
    let l = model.linearisation();
    for tp in [6.0, 8.0, 11.0] {
        let cell = Cell { heading_deg: 165.0, hs: 0.5, period: tp, tp, probability: 1.0 };
        let moments = model.moments(&study, &cell).unwrap();
        for leg in 0..l.legs {
            let (length, speed) = (moments[l.index(Channel::LegLength(leg))], moments[l.index(Channel::LegSpeed(leg))]);
            assert!(length.m0 > 0.0, "leg {leg} moves");
            assert!((length.m2 / speed.m0 - 1.0).abs() < 1e-6, "leg {leg} at Tp {tp} s: m₂ of the length {} against m₀ of the speed {}", length.m2, speed.m0);
            let tz = length.zero_crossing_period();
            assert!(tz > 0.3 * tp && tz < 1.2 * tp, "leg {leg}: Tz {tz} s at Tp {tp} s");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
