//! One full state solved (levelling, platform motion, gangway dynamics, load, leg forces) on the
//! 3UPU/UP and on the hexapod (levelling, and holding its top platform still in the world), and
//! the streaming CSV solve per row.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use gangway::{LoadModel, Machine, Parameters, PlatformCommand, State};

mod batch_states;
use batch_states::{held, hexapod, sea_states, side_by_side, state};

fn solve(c: &mut Criterion) {
    let machine = Machine::new(Parameters::default());
    let s = state();
    for load in [LoadModel::Full, LoadModel::EquivalentCog, LoadModel::Static] {
        c.bench_function(&format!("solve one state ({})", load.name()), |b| {
            b.iter(|| machine.solve(black_box(&s), load).expect("solvable"))
        });
    }
    // The hexapod of models/scenarios/transfer-hexapod.toml on the same deck motion.
    let hexapod = hexapod();
    for (mode, platform) in [("level", PlatformCommand::Level { h: [1.2, 0.0, 0.0].into() }), ("hold", PlatformCommand::Hold)] {
        let state = State { platform, ..s };
        for load in [LoadModel::Full, LoadModel::EquivalentCog, LoadModel::Static] {
            c.bench_function(&format!("solve one hexapod state ({mode}, {})", load.name()), |b| {
                b.iter(|| hexapod.solve(black_box(&state), load).expect("solvable"))
            });
        }
    }
    // The CSV path in memory: parsing, solving and formatting per row.
    let mut input = String::from("t,surge,sway,heave,roll,pitch,yaw,roll_d,pitch_d,heave_d,heave_dd,gamma,gamma_d,alpha,alpha_d,l5,l_pp,l_pp_d,m_pp\n");
    let rows = 10_000;
    for k in 0..rows {
        let t = k as f64 * 0.01;
        input.push_str(&format!(
            "{t},{},{},{},{},{},{},{},{},{},{},{},{},{},{},2.2,{},0.8,80\n",
            0.3 * t.sin(), 0.1 * t.cos(), 0.8 * (0.5 * t).sin(), 0.05 * (0.7 * t).sin(), 0.03 * (0.9 * t).cos(), 0.2,
            0.035 * (0.7 * t).cos(), -0.027 * (0.9 * t).sin(), 0.4 * (0.5 * t).cos(), -0.2 * (0.5 * t).sin(),
            0.3 + 0.1 * t.sin(), 0.1 * t.cos(), 0.1, 0.0, 1.0 + 0.5 * (0.3 * t).sin()
        ));
    }
    let mut group = c.benchmark_group("csv");
    group.throughput(Throughput::Elements(rows));
    group.sample_size(20);
    group.bench_function("solve 10k rows in memory", |b| {
        b.iter(|| {
            let mut out = Vec::with_capacity(2 << 20);
            gangway::io::solve_stream(&machine, LoadModel::Full, "bench", input.as_bytes(), &mut out).expect("solvable")
        })
    });
    // The two conversions a row pays for each of its numbers, one number at a time: reading a
    // field (`str::parse`, as `gangway solve` reads them) and writing a force (`NumberRows`, as
    // it writes them): criterion's `elem/s` is numbers per second.
    let fields: Vec<&str> = input.lines().skip(1).flat_map(|line| line.split(',')).collect();
    group.throughput(Throughput::Elements(fields.len() as u64));
    group.bench_function("parse one number", |b| b.iter(|| fields.iter().map(|f| black_box(f).parse::<f64>().expect("a number")).sum::<f64>()));
    let forces: Vec<Vec<f64>> = machine
        .solve_batch(&sea_states(), LoadModel::Full)
        .into_iter()
        .map(|f| {
            let f = f.expect("solvable");
            let load = [f.load.force.x, f.load.force.y, f.load.force.z, f.load.moment.x, f.load.moment.y, f.load.moment.z];
            [f.t, f.T1, f.T2, f.F4, f.F5, f.F_pp].iter().chain(f.legs.iter()).chain(f.leg_lengths.iter()).chain(&load).copied().collect()
        })
        .collect();
    group.throughput(Throughput::Elements((forces.len() * forces[0].len()) as u64));
    group.bench_function("format one number", |b| {
        let mut rows = gangway::io::NumberRows::new(forces[0].len());
        let mut out = Vec::with_capacity(forces.len() * forces[0].len() * 24);
        b.iter(|| {
            out.clear();
            for row in &forces {
                rows.write(&mut out, black_box(row)).expect("writing to memory");
            }
            black_box(out.len())
        })
    });
    group.finish();
}

/// 1024 different states (a sea state's slow sinusoids, the legs within their strokes) solved
/// one by one and as one batch, in the same run: criterion's `elem/s` is states per second.
fn batch(c: &mut Criterion) {
    let states = sea_states();
    let three = Machine::new(Parameters::default());
    let hexapod = hexapod();
    let held = held(&states);
    for (name, machine, states) in [("3UPU/UP levelled", &three, &states), ("hexapod held", &hexapod, &held)] {
        assert!(machine.solve_batch(states, LoadModel::Full).iter().all(Result::is_ok), "every state solvable");
        let mut group = c.benchmark_group(format!("solve per state, {name}"));
        group.throughput(Throughput::Elements(states.len() as u64));
        group.bench_function("scalar, one by one", |b| {
            b.iter(|| {
                for s in black_box(states) {
                    black_box(machine.solve(s, LoadModel::Full).expect("solvable"));
                }
            })
        });
        group.bench_function("solve_batch of 1024", |b| b.iter(|| machine.solve_batch(black_box(states), LoadModel::Full)));
        // As `gangway solve` calls it: one buffer of results for batch after batch.
        let mut results = Vec::new();
        group.bench_function("solve_batch_into of 1024, the results' buffer reused", |b| {
            b.iter(|| {
                machine.solve_batch_into(black_box(states), LoadModel::Full, &mut results);
                black_box(&results);
            })
        });
        // The same states side by side, as a table or arrays hold them.
        let values = side_by_side(states);
        let columns = values.columns();
        group.bench_function("solve_batch_columns_into of 1024, the results' buffer reused", |b| {
            b.iter(|| {
                machine.solve_batch_columns_into(black_box(&columns), LoadModel::Full, &mut results).expect("columns of one length");
                black_box(&results);
            })
        });
        group.finish();
    }
}

criterion_group!(benches, solve, batch);
criterion_main!(benches);
