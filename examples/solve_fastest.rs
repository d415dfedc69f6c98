//! The fastest of many runs of the solve's batch benchmark (`benches/solve.rs`, "per state"):
//! the same 1024 states of each platform, solved as one batch (`Machine::solve_batch_into`, its
//! buffer of results reused), as the same batch side by side (`Machine::solve_batch_columns_into`)
//! and one by one (`Machine::solve`), in turn, N times each
//! (1000 unless given), printing the fastest run of each per state, and the median run.
//!
//! ```text
//! cargo run --release --example solve_fastest [N]
//! RUSTFLAGS="-C target-cpu=native" cargo run --release --example solve_fastest [N]
//! ```
//!
//! On a machine shared with other work criterion's estimates carry the neighbours' load (on
//! the development machine they moved by 20 % from round to round); the fastest of many runs is
//! what the code itself costs, within a few percent from run to run. Both are reported for
//! each of the three.

use std::hint::black_box;
use std::time::{Duration, Instant};

use gangway::{LoadModel, Machine, Parameters};

#[path = "../benches/batch_states/mod.rs"]
mod batch_states;

fn main() {
    let runs: usize = match std::env::args().nth(1) {
        None => 1000,
        Some(n) => match n.parse() {
            Ok(n) if n > 0 => n,
            _ => {
                eprintln!("solve_fastest: N must be a whole number of runs above zero, not {n:?}");
                std::process::exit(2);
            }
        },
    };
    let states = batch_states::sea_states();
    let held = batch_states::held(&states);
    let (three, hexapod) = (Machine::new(Parameters::default()), batch_states::hexapod());
    for (name, machine, states) in [("3UPU/UP levelled", &three, &states), ("hexapod held", &hexapod, &held)] {
        let mut results = Vec::new();
        let values = batch_states::side_by_side(states);
        let columns = values.columns();
        let (mut batched, mut by_columns, mut one_by_one) = (Vec::with_capacity(runs), Vec::with_capacity(runs), Vec::with_capacity(runs));
        for _ in 0..runs {
            let start = Instant::now();
            machine.solve_batch_into(black_box(states), LoadModel::Full, &mut results);
            black_box(&results);
            batched.push(start.elapsed());
            let start = Instant::now();
            machine.solve_batch_columns_into(black_box(&columns), LoadModel::Full, &mut results).expect("columns of one length");
            black_box(&results);
            by_columns.push(start.elapsed());
            let start = Instant::now();
            for s in black_box(states) {
                black_box(machine.solve(s, LoadModel::Full).expect("solvable"));
            }
            one_by_one.push(start.elapsed());
        }
        assert!(results.iter().all(Result::is_ok), "every state solvable");
        let per_state = |d: Duration| d.as_secs_f64() / states.len() as f64 * 1e9;
        // The fastest run and the median one, per state (ns).
        let fastest_and_median = |runs: &mut Vec<Duration>| {
            runs.sort_unstable();
            (per_state(runs[0]), per_state(runs[runs.len() / 2]))
        };
        let (batched, batched_median) = fastest_and_median(&mut batched);
        let (by_columns, by_columns_median) = fastest_and_median(&mut by_columns);
        let (one_by_one, one_by_one_median) = fastest_and_median(&mut one_by_one);
        println!(
            "{name}: batched {batched:.1} ns a state (median {batched_median:.1}), side by side {by_columns:.1} ns (median {by_columns_median:.1}), one by one {one_by_one:.1} ns (median {one_by_one_median:.1}); fastest of {runs} runs"
        );
    }
}
