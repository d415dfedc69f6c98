//! `replay.html`: the scenario's own scheme replayed in 3D, one self-contained page that opens
//! from disk with no network: the deck, the platform with its legs coloured by their force, the
//! gangway (slew, luff, telescope) with its luffing cylinder, the person, the landing point and,
//! for a `[sea]`, the wave surface; play and pause, a time slider, a speed, and a readout of the
//! forces at the time shown. three.js r170 draws it (vendored, see `replay/README.md`); the
//! library, the page's script and the run's frames (JSON) are all inline.
//!
//! The frames are samples of the run, at most [`FRAME_RATE`] a second and [`MAX_FRAMES`] in all
//! (a longer run is decimated further), the last sample always among them. The geometry in them
//! is the machine's own kinematics, in docs/model.md's frames, so that the view is the model:
//!
//! - `deck`: S's origin in W (m) and `R_S` (S → W) as a unit quaternion (x, y, z, w);
//! - `top`: T's origin in S (m) and `R_ST` (T → S) as a quaternion, from the platform
//!   coordinates the run used through `Machine::geometry().poses` (3UPU/UP) or
//!   `Machine::hexapod().poses` (hexapod);
//! - `gangway`: γ, α (rad), l5 and l_pp (m): the page turns a slewing base about z_T by γ and
//!   the arm about its y by −α at P_b = (0, 0, h_b) in T (`R_TA = Rz(γ)·Ry(−α)`), the arm along x_A;
//! - the legs' forces (N, positive pushing) and lengths (m), T1 (N·m), F4 and F5 (N), the tip's
//!   error (tip minus landing point, in W, m), a landing point that moves with the ship (W, m),
//!   and with a sea the wave elevation at the vessel's reference point O (m, the run's record).
//!
//! The constant geometry (the joints `B_i` in S and `T_i` in T, `h_b`, the strokes, the luffing
//! cylinder's pivots) goes once. A sea goes as its wave components (all of them up to
//! [`MAX_WAVE_COMPONENTS`], else that many of the largest, the share of the elevation's variance
//! they hold stated on the page), each with its amplitude, phase at W's origin, frequency and
//! wave-number vector, which the page sums over a grid around the machine (the shipped sea-state
//! scenario's 2,304 components in some 100 kB); the calm waterline is at
//! z = −(`p_base`.z + the vessel's `reference_point`.z) in W.
//!
//! The page checks itself against the model: from its own scene graph it puts the tip in W and
//! every leg between its joints, compares them with landing point + tip error and with the
//! leg lengths of the run, sums its wave components at O and compares them with the run's
//! record of the elevation there, and writes the largest differences (mm) into
//! `data-tip-mismatch-mm`, `data-leg-mismatch-mm` and `data-sea-mismatch-mm` of `<body>`, beside
//! `data-status` (`ready`, or the first error).

use std::f64::consts::TAU;

use nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion, Vector3};
use serde_json::{json, Map, Value};

use super::schema::{LandingFrame, Scenario};
use super::simulation::{Sample, Scheme};
use crate::machine::{Forces, Machine, PlatformKind};
use crate::sea::FrequencyComponent;
use crate::vessel::wave_number;

/// The most frames a second the replay keeps (s⁻¹).
pub const FRAME_RATE: f64 = 25.0;
/// The most frames a replay keeps.
pub const MAX_FRAMES: u64 = 3000;
/// The most wave components a replay's sea keeps.
pub const MAX_WAVE_COMPONENTS: usize = 2400;

/// three.js as vendored (`replay/README.md`): the npm package three 0.170.0's
/// `build/three.module.min.js`, and its licence.
const THREE: &str = include_str!("replay/three.module.min.js");
const THREE_LICENSE: &str = include_str!("replay/LICENSE");
/// The page's own script and style.
const VIEW_JS: &str = include_str!("replay/view.js");
const VIEW_CSS: &str = include_str!("replay/view.css");

/// Decimal places kept: positions (m; 0.1 mm), unit quaternions (1e-5, some 0.03 mm over 3 m),
/// angles (rad), leg forces (N; T1, F4, F5 to one more), time (s).
const POSITION_DECIMALS: u32 = 4;
const QUATERNION_DECIMALS: u32 = 5;
const ANGLE_DECIMALS: u32 = 5;
const FORCE_DECIMALS: u32 = 0;
const TIME_DECIMALS: u32 = 3;

/// Flat arrays of numbers, one value per frame and component, each quantity rounded to its own
/// decimals when the page is written.
#[derive(Default)]
struct Frames {
    /// Time (s).
    t: Vec<f64>,
    /// S's origin in W (m) and `R_S` as (x, y, z, w): seven per frame.
    deck: Vec<f64>,
    /// T's origin in S (m) and `R_ST` as (x, y, z, w): seven per frame.
    top: Vec<f64>,
    /// γ, α (rad), l5, l_pp (m): four per frame.
    gangway: Vec<f64>,
    /// Leg forces (N), one per leg.
    legs: Vec<f64>,
    /// Leg lengths, joint to joint (m), one per leg.
    leg_lengths: Vec<f64>,
    /// T1 (N·m), F4, F5 (N).
    actuators: Vec<f64>,
    /// Tip minus landing point, in W (m).
    tip_error: Vec<f64>,
    /// The landing point in W (m), where it moves with the ship.
    landing: Vec<f64>,
    /// The wave elevation at the vessel's reference point O (m), with a sea.
    elevation: Vec<f64>,
}

/// The frames of a replay being taken from a run's samples.
pub(super) struct ReplayRecorder {
    /// Every `stride`-th step is a frame, and the last.
    stride: u64,
    steps: u64,
    time_step: f64,
    landing_moves: bool,
    frames: Frames,
    /// The previous frame's quaternions, whose hemisphere the next keep (so that the page can
    /// interpolate between frames component by component).
    previous: Option<[UnitQuaternion<f64>; 2]>,
}

/// Steps between frames for a run of `steps` steps of `time_step` (s): no more than
/// [`FRAME_RATE`] frames a second and [`MAX_FRAMES`] frames (the last step added to those).
fn frame_stride(steps: u64, time_step: f64) -> u64 {
    let by_rate = (1.0 / (FRAME_RATE * time_step)).ceil().max(1.0) as u64;
    let by_count = steps.div_ceil(MAX_FRAMES - 1).max(1);
    by_rate.max(by_count)
}

/// `rotation` as a unit quaternion in the hemisphere of `previous` (q and −q are one rotation).
fn quaternion_near(rotation: &Matrix3<f64>, previous: Option<&UnitQuaternion<f64>>) -> UnitQuaternion<f64> {
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*rotation));
    match previous {
        Some(p) if p.coords.dot(&q.coords) < 0.0 => UnitQuaternion::new_unchecked(Quaternion::from(-q.coords)),
        _ => q,
    }
}

impl ReplayRecorder {
    pub(super) fn new(scenario: &Scenario) -> ReplayRecorder {
        ReplayRecorder {
            stride: frame_stride(scenario.steps, scenario.time_step),
            steps: scenario.steps,
            time_step: scenario.time_step,
            landing_moves: scenario.landing_frame == LandingFrame::Ship,
            frames: Frames::default(),
            previous: None,
        }
    }

    /// Takes `sample` (solved into `forces` on `machine`; `elevation` the wave elevation at O (m)
    /// with a sea) as a frame if it is one.
    pub(super) fn add(&mut self, machine: &Machine, sample: &Sample, forces: &Forces, elevation: Option<f64>) {
        let step = (sample.state.t / self.time_step).round() as u64;
        if step % self.stride != 0 && step != self.steps {
            return;
        }
        let f = &mut self.frames;
        let deck = &sample.state.deck;
        let deck_position: Vector3<f64> = deck.position_as();
        let deck_rotation: Matrix3<f64> = deck.rotation_as();
        let [tx, ty, h, a, b, c] = forces.platform_pose;
        let top_rotation = match machine.kind() {
            PlatformKind::ThreeUpuUp => machine.geometry().poses(machine.parameters(), [h, a, b]).rotation,
            PlatformKind::Hexapod => machine.hexapod().poses(machine.parameters(), [tx, ty, h, a, b, c]).rotation,
        };
        let deck_q = quaternion_near(&deck_rotation, self.previous.as_ref().map(|p| &p[0]));
        let top_q = quaternion_near(&top_rotation, self.previous.as_ref().map(|p| &p[1]));
        self.previous = Some([deck_q, top_q]);
        f.t.push(sample.state.t);
        f.deck.extend(deck_position.iter().chain([deck_q.i, deck_q.j, deck_q.k, deck_q.w].iter()));
        f.top.extend([tx, ty, h, top_q.i, top_q.j, top_q.k, top_q.w]);
        let g = &sample.state.gangway;
        f.gangway.extend([g.gamma.value, g.alpha.value, g.l5.value, g.l_pp.value]);
        f.legs.extend(forces.legs.iter());
        f.leg_lengths.extend(forces.leg_lengths.iter());
        f.actuators.extend([forces.T1, forces.F4, forces.F5]);
        f.tip_error.extend(sample.tip_error.iter());
        f.elevation.extend(elevation);
        if self.landing_moves {
            let p = machine.parameters();
            let tip_t = crate::machine::tip_position(p.gangway.h_b, g.gamma.value, g.alpha.value, g.l5.value);
            let tip_w = deck_position + deck_rotation * (Vector3::new(tx, ty, h) + top_rotation * tip_t);
            f.landing.extend((tip_w - sample.tip_error).iter());
        }
    }
}

/// `x` rounded to `decimals` places as a JSON number (written as an integer when it is one),
/// without `-0`.
fn rounded(x: f64, decimals: u32) -> Value {
    let scale = 10f64.powi(decimals as i32);
    let r = (x * scale).round() / scale + 0.0;
    if r.fract() == 0.0 && r.abs() < 9.0e15 {
        Value::from(r as i64)
    } else {
        // A non-finite value cannot reach here: the run refuses one before its frames are written.
        serde_json::Number::from_f64(r).map_or(Value::Null, Value::Number)
    }
}

fn numbers(values: &[f64], decimals: u32) -> Value {
    Value::Array(values.iter().map(|x| rounded(*x, decimals)).collect())
}

/// `values` in groups of seven (position, then quaternion), each part rounded to its decimals.
fn poses(values: &[f64]) -> Value {
    let decimals = |k: usize| if k % 7 < 3 { POSITION_DECIMALS } else { QUATERNION_DECIMALS };
    Value::Array(values.iter().enumerate().map(|(k, x)| rounded(*x, decimals(k))).collect())
}

fn points(points: &[Vector3<f64>]) -> Value {
    Value::Array(points.iter().map(|p| numbers(p.as_slice(), POSITION_DECIMALS)).collect())
}

/// A wave component as the page sums it: η(x, y, t) = a·cos(ω·t + φ − kx·x − ky·y) at (x, y) in W.
struct Wave {
    amplitude: f64,
    /// Phase at W's origin (rad).
    phase: f64,
    omega: f64,
    /// The wave-number vector (rad/m), along the direction the component travels.
    k: [f64; 2],
}

/// The sea's largest wave components, in W, and the share of the elevation's variance they hold.
/// A component's elevation at O is Re(c·e^{iωt}) (its `response[6]`); at a point r of the vessel's
/// mean frame it is Re(c·e^{i(ωt − k·r)}); W's origin is where S rests, `p_base` in that frame.
fn waves(components: &[FrequencyComponent], p_base: &Vector3<f64>, depth: crate::vessel::WaterDepth) -> (Vec<Wave>, f64) {
    let mut all: Vec<Wave> = components
        .iter()
        .map(|c| {
            let elevation = c.response[6];
            let wave_number = wave_number(c.omega, depth);
            let k = [wave_number * c.direction.cos(), wave_number * c.direction.sin()];
            let phase = (elevation.arg() - k[0] * p_base.x - k[1] * p_base.y).rem_euclid(TAU);
            Wave { amplitude: elevation.norm(), phase, omega: c.omega, k }
        })
        .collect();
    let total: f64 = all.iter().map(|w| w.amplitude * w.amplitude).sum();
    all.sort_by(|x, y| y.amplitude.total_cmp(&x.amplitude));
    all.truncate(MAX_WAVE_COMPONENTS);
    let kept: f64 = all.iter().map(|w| w.amplitude * w.amplitude).sum();
    (all, if total > 0.0 { kept / total } else { 1.0 })
}

/// What the page shows of a `[sea]`, or `null`.
fn sea_json(scenario: &Scenario) -> Value {
    let Some(sea) = scenario.ship.sea() else { return Value::Null };
    let (waves, variance_kept) = waves(&sea.components.frequencies, &sea.p_base, sea.vessel.water_depth);
    let flat: Vec<Value> = waves
        .iter()
        // Frequencies to 1e-6 rad/s: a phase off by less than 0.011 rad after three hours.
        .flat_map(|w| [rounded(w.amplitude, 5), rounded(w.phase, 4), rounded(w.omega, 6), rounded(w.k[0], 5), rounded(w.k[1], 5)])
        .collect();
    json!({
        "waterline_z": rounded(-(sea.p_base.z + sea.vessel.reference_point[2]), POSITION_DECIMALS),
        "reference_point": numbers(&[-sea.p_base.x, -sea.p_base.y], POSITION_DECIMALS),
        "hs": sea.sea.spectrum.hs,
        "tp": sea.sea.spectrum.tp,
        "vessel": sea.vessel.name,
        "components": flat,
        "component_count": waves.len(),
        "all_components": sea.components.frequencies.len(),
        "variance_kept": rounded(variance_kept, 4),
    })
}

/// The replay's data: the machine's constant geometry, the frames and the sea.
fn replay_json(scenario: &Scenario, machine: &Machine, recorder: &ReplayRecorder) -> Value {
    let p = machine.parameters();
    let kind = machine.kind();
    let (base_joints, top_joints, r_base, r_top): (Vec<Vector3<f64>>, Vec<Vector3<f64>>, f64, f64) = match kind {
        PlatformKind::ThreeUpuUp => (machine.geometry().base_joints.to_vec(), machine.geometry().top_joints.to_vec(), p.r_base, p.r_top),
        PlatformKind::Hexapod => {
            let joints = &machine.hexapod().joints;
            (joints.base_joints.to_vec(), joints.top_joints.to_vec(), p.hex_r_base, p.hex_r_top)
        }
    };
    let g = &p.gangway;
    let f = &recorder.frames;
    let landing = match scenario.landing_frame {
        LandingFrame::World => json!({ "frame": "world", "fixed": numbers(&scenario.landing_position, POSITION_DECIMALS) }),
        LandingFrame::Ship => json!({ "frame": "ship", "fixed": Value::Null }),
    };
    let mut frames = Map::new();
    frames.insert("count".into(), Value::from(f.t.len()));
    frames.insert("t".into(), numbers(&f.t, TIME_DECIMALS));
    frames.insert("deck".into(), poses(&f.deck));
    frames.insert("top".into(), poses(&f.top));
    let gangway_decimals = |k: usize| if k % 4 < 2 { ANGLE_DECIMALS } else { POSITION_DECIMALS };
    frames.insert("gangway".into(), Value::Array(f.gangway.iter().enumerate().map(|(k, x)| rounded(*x, gangway_decimals(k))).collect()));
    frames.insert("legs".into(), numbers(&f.legs, FORCE_DECIMALS));
    frames.insert("leg_lengths".into(), numbers(&f.leg_lengths, POSITION_DECIMALS));
    // T1 is a few N·m on the shipped machine: one more place for the gangway's actuators.
    frames.insert("actuators".into(), numbers(&f.actuators, FORCE_DECIMALS + 1));
    frames.insert("tip_error".into(), numbers(&f.tip_error, POSITION_DECIMALS));
    frames.insert("landing".into(), numbers(&f.landing, POSITION_DECIMALS));
    frames.insert("elevation".into(), numbers(&f.elevation, POSITION_DECIMALS));
    let largest_leg_force = f.legs.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    json!({
        "format": "gangway-replay-1",
        "description": scenario.description,
        "scheme": Scheme::of(scenario).name(),
        "platform_kind": kind.name(),
        "leg_count": kind.leg_count(),
        "leg_force_columns": kind.leg_force_columns(),
        "duration": scenario.duration,
        "time_step": scenario.time_step,
        "frame_stride": recorder.stride,
        "person_mass": scenario.person.mass,
        "largest_leg_force": rounded(largest_leg_force, FORCE_DECIMALS),
        "geometry": {
            "base_joints": points(&base_joints),
            "top_joints": points(&top_joints),
            "r_base": r_base,
            "r_top": r_top,
            "h0": p.h0,
            "leg_min": p.leg_min,
            "leg_max": p.leg_max,
            "h_b": g.h_b,
            "l5_min": p.l5_min,
            "l5_max": p.l5_max,
            "l_b1": g.l_b1,
            "l_b2": g.l_b2,
            "psi_c": g.psi_c,
            "sigma": g.sigma,
        },
        "landing": landing,
        "frames": Value::Object(frames),
        "sea": sea_json(scenario),
    })
}

/// three.js's module as a script that binds its exports to `const THREE`: the module's last
/// statement, `export{a as B,…};`, becomes `const THREE={B:a,…};`.
fn three_as_namespace(module: &str) -> Option<String> {
    let start = module.rfind("export{")?;
    let tail = module[start..].trim_end();
    let list = tail.strip_prefix("export{")?.strip_suffix("};")?;
    let entries: Vec<String> = list
        .split(',')
        .map(|entry| match entry.split_once(" as ") {
            Some((local, exported)) => format!("{}:{}", exported.trim(), local.trim()),
            None => entry.trim().to_owned(),
        })
        .collect();
    Some(format!("{}const THREE={{{}}};", &module[..start], entries.join(",")))
}

/// The page's script as it may stand inside a `<script>` element: no `</script` (which would
/// close it, in any case) and no `<!--`. The script is ours, so it is refused rather than
/// rewritten: a rewrite could change what a regular expression or a string means.
fn script_safe(text: &str) -> Option<&str> {
    let lower = text.to_ascii_lowercase();
    (!lower.contains("</script") && !lower.contains("<!--")).then_some(text)
}

/// Minimal HTML escaping for text in an element.
fn escape_html(text: &str) -> String {
    text.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// The whole page. `None` if the vendored three.js no longer ends in one export list or the
/// page's script holds `</script` or `<!--` (unit tests catch both before a release).
pub(super) fn replay_html(scenario: &Scenario, machine: &Machine, recorder: &ReplayRecorder) -> Option<String> {
    let three = three_as_namespace(THREE)?;
    // The page's script goes in a block of its own: its names must not meet the library's
    // minified top-level names in the module's scope.
    // JSON inside a script element: `<` only ever appears inside strings, where \u003c is the same.
    let data = serde_json::to_string(&replay_json(scenario, machine, recorder)).ok()?.replace('<', "\\u003c");
    let title = escape_html(&format!("gangway replay: {}", scenario.description));
    let licence = THREE_LICENSE.replace("--", "- -");
    Some(format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
         <title>{title}</title>\n<style>\n{VIEW_CSS}</style>\n</head>\n<body data-status=\"loading\">\n\
         <div id=\"view\"></div>\n<div id=\"labels\"></div>\n<div id=\"panel\"></div>\n\
         <script type=\"application/json\" id=\"replay-data\">{data}</script>\n\
         <!-- three.js r170 (npm three 0.170.0, build/three.module.min.js), embedded under its licence:\n{licence}-->\n\
         <script type=\"module\">\n{three}\n{{\n{view}}}\n</script>\n</body>\n</html>\n",
        view = script_safe(VIEW_JS)?,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The vendored three.js is the release `replay/README.md` names, whole.
    #[test]
    fn vendored_three_is_release_170_whole() {
        assert!(THREE.contains("const t=\"170\""), "three.module.min.js is not r170: see src/scenario/replay/README.md");
        assert_eq!(THREE.len(), 691_648, "three.module.min.js changed: see src/scenario/replay/README.md");
        assert!(THREE_LICENSE.starts_with("The MIT License"));
        assert!(!THREE.contains("</script") && !THREE.contains("<!--"), "three.js cannot stand inline");
    }

    /// The page's own script may stand inline.
    #[test]
    fn the_view_script_stands_inline() {
        assert!(script_safe(VIEW_JS).is_some());
        assert!(script_safe("x = '</SCRIPT>'").is_none());
    }

    /// The export list becomes one object whose keys are the exported names.
    #[test]
    fn three_exports_become_one_namespace_object() {
        let namespace = three_as_namespace("const a=1,b=2;export{a as A,b};\n").unwrap();
        assert_eq!(namespace, "const a=1,b=2;const THREE={A:a,b};");
        let three = three_as_namespace(THREE).unwrap();
        assert!(!three.contains("export{"));
        for name in ["WebGLRenderer:", "PerspectiveCamera:", "Quaternion:", "MeshStandardMaterial:"] {
            assert!(three.contains(name), "{name} missing from the namespace");
        }
    }

    /// At most 25 frames a second and 3,000 frames, with the last step always a frame.
    #[test]
    fn frames_are_at_most_25_a_second_and_3000_in_all() {
        assert_eq!(frame_stride(6000, 0.01), 4);
        assert_eq!(frame_stride(216_000, 0.05), 73);
        for (steps, dt) in [(6000u64, 0.01), (216_000, 0.05), (1, 0.1), (100_000, 0.001), (2999, 1.0)] {
            let stride = frame_stride(steps, dt);
            let frames = steps / stride + 1 + u64::from(steps % stride != 0);
            assert!(frames <= MAX_FRAMES + 1, "{steps} steps of {dt} s: {frames} frames");
            assert!(stride as f64 * dt >= 1.0 / FRAME_RATE - 1e-12 || stride == 1 && dt >= 1.0 / FRAME_RATE);
        }
    }

    /// A quaternion keeps the hemisphere of its predecessor and is the rotation it came from.
    #[test]
    fn quaternions_keep_their_hemisphere_and_rotation() {
        let r = crate::math::rotation_zyx(3.0, 0.2, -0.1);
        let q = quaternion_near(&r, None);
        let flipped = UnitQuaternion::new_unchecked(Quaternion::from(-q.coords));
        let near = quaternion_near(&r, Some(&flipped));
        assert!(near.coords.dot(&flipped.coords) > 0.0);
        assert!((near.to_rotation_matrix().into_inner() - r).norm() < 1e-12);
    }

    /// A wave component's phase moved to W's origin: a·cos(ω·t + φ − k·x) at x = −p_base (the
    /// reference point O) is the component's own elevation at O, Re(c·e^{iωt}).
    #[test]
    fn a_wave_at_the_reference_point_is_its_elevation_there() {
        use rustfft::num_complex::Complex64;
        let c = Complex64::new(0.3, -0.4);
        let mut response = [Complex64::new(0.0, 0.0); 7];
        response[6] = c;
        let component = FrequencyComponent { omega: 0.8, grid_index: 1, direction: 2.6, response };
        let p_base = Vector3::new(20.0, -6.0, 4.0);
        let (waves, kept) = waves(&[component], &p_base, crate::vessel::WaterDepth::Infinite);
        assert_eq!(kept, 1.0);
        let w = &waves[0];
        for t in [0.0, 1.3, 7.9] {
            let at_o = w.amplitude * (w.omega * t + w.phase - w.k[0] * -p_base.x - w.k[1] * -p_base.y).cos();
            let expected = (c * Complex64::from_polar(1.0, 0.8 * t)).re;
            assert!((at_o - expected).abs() < 1e-12, "t = {t}: {at_o} vs {expected}");
        }
        let k = 0.8f64 * 0.8 / 9.81;
        assert!((w.k[0].hypot(w.k[1]) - k).abs() < 1e-9 * k);
    }

    /// A component travelling towards θ (from x_W towards y_W, as the scenario's
    /// `direction_deg`): its crests lie across ê = (cos θ, sin θ) and move along ê at the phase
    /// speed ω/k. The page's elevation at r + (ω/k)·τ·ê a time τ later is the one at r now, and
    /// along a crest (r + s·ê⊥) it does not change.
    #[test]
    fn a_waves_crest_moves_in_the_direction_it_travels_towards() {
        use rustfft::num_complex::Complex64;
        let p_base = Vector3::new(20.0, -6.0, 4.0);
        for direction in [0.0, 0.3, 1.2, 2.6, 4.0, 5.5] {
            let mut response = [Complex64::new(0.0, 0.0); 7];
            response[6] = Complex64::new(0.7, 0.2);
            let component = FrequencyComponent { omega: 0.9, grid_index: 1, direction, response };
            let (waves, _) = waves(&[component], &p_base, crate::vessel::WaterDepth::Infinite);
            let w = &waves[0];
            let elevation = |x: f64, y: f64, t: f64| w.amplitude * (w.omega * t + w.phase - w.k[0] * x - w.k[1] * y).cos();
            let (along, across) = ([direction.cos(), direction.sin()], [-direction.sin(), direction.cos()]);
            let speed = 9.81 / 0.9; // deep water: ω/k = g/ω
            for (x, y, t) in [(0.0, 0.0, 0.0), (12.0, -7.0, 3.1), (-40.0, 25.0, 11.0)] {
                let now = elevation(x, y, t);
                for tau in [0.4, 1.7, 5.0] {
                    let later = elevation(x + speed * tau * along[0], y + speed * tau * along[1], t + tau);
                    assert!((later - now).abs() < 1e-9, "θ = {direction}: the crest does not move along (cos θ, sin θ): {later} against {now}");
                }
                for s in [3.0, -17.0] {
                    let beside = elevation(x + s * across[0], y + s * across[1], t);
                    assert!((beside - now).abs() < 1e-9, "θ = {direction}: the elevation changes along the crest");
                }
            }
        }
    }

    #[test]
    fn rounding_drops_negative_zero_and_trailing_digits() {
        assert_eq!(rounded(-0.00001, 4).to_string(), "0");
        assert_eq!(rounded(2.00001, 4).to_string(), "2");
        assert_eq!(rounded(1234.56, 0).to_string(), "1235");
        assert_eq!(rounded(0.123456, 4).to_string(), "0.1235");
    }
}
