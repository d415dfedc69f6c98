//! Solves N states of a slowly varying sea state one way, for instruction counts under
//! callgrind (repeatable whatever else the machine runs, unlike timings):
//!
//! ```text
//! cargo build --release --example solve_instructions
//! valgrind --tool=callgrind target/release/examples/solve_instructions MODE N
//! ```
//!
//! MODE is `solve` (Machine::solve state by state), `solve-batch` (Machine::solve_batch_into in
//! batches of 1024, one buffer of results reused), `dynamics` (GangwayDynamics::forces state by
//! state), `dynamics-lanes` (GangwayDynamics::forces_on_lanes, `LANES` states a call), `inverse-dynamics` (the generated
//! moving-base `inverse_dynamics_with_sin_cos` with `sine_cosine`, state by state) or
//! `inverse-dynamics-lanes` (the same on `LANES` lanes a call); `hexapod-` before `solve` or
//! `solve-batch` solves on the hexapod holding its top platform still. The counts of N = 0
//! subtracted from those of N, divided by N, are the instructions per state. It prints a sum of
//! the results so that nothing is optimised away.

use gangway::generated::gangway as generated;
use gangway::machine::{GangwayDynamics, PlatformKind, LANES};
use gangway::math::{sine_cosine, FrameMotion, Lanes};
use gangway::{DeckMotion, GangwayState, LoadModel, Machine, Parameters, PlatformCommand, State};
use nalgebra::{SVector, SimdValue, Vector3};

/// State `k` of a sea state sampled every 0.05 s, its deck's pose scaled by `sea`: the deck and
/// the gangway moving slowly, every leg within its stroke.
fn state(k: usize, platform: PlatformCommand, sea: f64) -> State {
    let t = k as f64 * 0.05;
    State {
        t,
        deck: DeckMotion {
            pose: [0.3 * t.sin(), 0.1 * t.cos(), 0.8 * (0.5 * t).sin(), 0.05 * (0.7 * t).sin(), 0.03 * (0.9 * t).cos(), 0.2].map(|x| sea * x),
            rate: [0.2, 0.1, 0.5, 0.05, 0.04, 0.01],
            acceleration: [0.1, -0.2, 0.9, -0.1, 0.05, 0.0],
        },
        platform,
        gangway: GangwayState {
            gamma: [0.3 + 0.1 * t.sin(), 0.05, -0.02].into(),
            alpha: [0.1, -0.03, 0.04].into(),
            l5: [2.2, 0.1, -0.05].into(),
            l_pp: [1.0 + 0.5 * (0.3 * t).sin(), 0.8, 0.0].into(),
            m_pp: 80.0,
        },
    }
}

fn main() {
    let arguments: Vec<String> = std::env::args().collect();
    let (mode, n) = match arguments.as_slice() {
        [_, mode, n] => (mode.as_str(), n.parse::<usize>().unwrap_or_else(|_| usage())),
        _ => usage(),
    };
    // The hexapod holding T still follows half the sea's motion within its strokes.
    let (machine, platform, sea) = if mode.starts_with("hexapod-") {
        let p = Parameters { platform_kind: PlatformKind::Hexapod, h0: 1.2, leg_min: 0.40, leg_max: 2.05, ..Parameters::default() };
        (Machine::new(p), PlatformCommand::Hold, 0.5)
    } else {
        (Machine::new(Parameters::default()), PlatformCommand::Level { h: [0.65, 0.0, 0.0].into() }, 1.0)
    };
    // 1024 different states, formed whatever N is (so that N = 0 counts their forming), cycled.
    let distinct: Vec<State> = (0..1024).map(|k| state(k, platform, sea)).collect();
    let states: Vec<State> = (0..n).map(|k| distinct[k % 1024]).collect();
    let mut sum = 0.0;
    match mode.trim_start_matches("hexapod-") {
        "solve" => {
            for s in &states {
                sum += machine.solve(s, LoadModel::Full).expect("solvable").legs[0];
            }
        }
        "solve-batch" => {
            let mut results = Vec::new();
            for batch in states.chunks(1024) {
                machine.solve_batch_into(batch, LoadModel::Full, &mut results);
                sum += results.iter().map(|r| r.as_ref().expect("solvable").legs[0]).sum::<f64>();
            }
        }
        "dynamics" | "dynamics-lanes" => {
            let dynamics = GangwayDynamics::new(machine.parameters().gangway);
            let base = FrameMotion {
                velocity: Vector3::new(0.2, 0.1, 0.5),
                angular_velocity: Vector3::new(0.05, 0.04, 0.01),
                acceleration: Vector3::new(0.1, -0.2, 0.9),
                angular_acceleration: Vector3::new(-0.1, 0.05, 0.0),
            };
            let gravity = Vector3::new(0.3, -0.2, -9.8);
            if mode == "dynamics" {
                for s in &states {
                    sum += dynamics.forces(&s.gangway, &base, &gravity).expect("finite").luffing_torque;
                }
            } else {
                for group in states.chunks_exact(LANES) {
                    let lanes = std::array::from_fn(|j| (&group[j].gangway, &base, &gravity));
                    sum += dynamics.forces_on_lanes(lanes).iter().map(|r| r.as_ref().expect("finite").luffing_torque).sum::<f64>();
                }
            }
        }
        "inverse-dynamics" | "inverse-dynamics-lanes" => {
            // The gangway's coordinates and their rates and accelerations of each state, with
            // the base's six motions of the dynamics modes above.
            let coordinates = |s: &State| {
                let g = &s.gangway;
                let q = [g.gamma.value, g.alpha.value, g.l5.value, g.l_pp.value, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
                let qd = [g.gamma.rate, g.alpha.rate, g.l5.rate, g.l_pp.rate, 0.2, 0.1, 0.5, 0.05, 0.04, 0.01];
                let qdd = [g.gamma.acceleration, g.alpha.acceleration, g.l5.acceleration, g.l_pp.acceleration, 0.1, -0.2, 0.9, -0.1, 0.05, 0.0];
                (SVector::from(q), SVector::from(qd), SVector::from(qdd))
            };
            let parameters = generated::Parameters::default();
            // The distinct states' coordinates, formed whatever N is, then cycled: the count is
            // of the generated function alone, not of gathering its arguments. The parameters
            // pass through `black_box`, as they come from a machine at run time in the solve:
            // the compiler folds none of them into the code.
            if mode == "inverse-dynamics" {
                let d = std::hint::black_box(generated::DerivedParameters::new(&parameters));
                let inputs = std::hint::black_box(generated::Inputs { gravity_x: 0.3, gravity_y: -0.2, gravity_z: -9.8, m_pp: 80.0 });
                let arguments: Vec<_> = distinct.iter().map(coordinates).collect();
                for (q, qd, qdd) in arguments.iter().cycle().take(n) {
                    sum += generated::inverse_dynamics_with_sin_cos(&d, &inputs, q, qd, qdd, sine_cosine)[1];
                }
            } else {
                let d = std::hint::black_box(generated::DerivedParameters::new(&parameters.map(Lanes::splat)));
                let inputs = generated::Inputs { gravity_x: Lanes::splat(0.3), gravity_y: Lanes::splat(-0.2), gravity_z: Lanes::splat(-9.8), m_pp: Lanes::splat(80.0) };
                let inputs = std::hint::black_box(inputs);
                let arguments: Vec<[SVector<Lanes, 10>; 3]> = distinct
                    .chunks_exact(LANES)
                    .map(|group| {
                        let lanes: [_; LANES] = std::array::from_fn(|k| coordinates(&group[k]));
                        let side_by_side = |part: fn(&(SVector<f64, 10>, SVector<f64, 10>, SVector<f64, 10>)) -> SVector<f64, 10>| {
                            SVector::<Lanes, 10>::from_fn(|i, _| Lanes::from(std::array::from_fn::<f64, LANES, _>(|k| part(&lanes[k])[i])))
                        };
                        [side_by_side(|c| c.0), side_by_side(|c| c.1), side_by_side(|c| c.2)]
                    })
                    .collect();
                for [q, qd, qdd] in arguments.iter().cycle().take(n / LANES) {
                    let tau = generated::inverse_dynamics_with_sin_cos(&d, &inputs, q, qd, qdd, sine_cosine);
                    sum += (0..LANES).map(|k| tau[1].extract(k)).sum::<f64>();
                }
            }
        }
        _ => usage(),
    }
    println!("{sum}");
}

fn usage() -> ! {
    eprintln!("usage: solve_instructions solve|solve-batch|hexapod-solve|hexapod-solve-batch|dynamics|dynamics-lanes|inverse-dynamics|inverse-dynamics-lanes N");
    std::process::exit(2)
}
