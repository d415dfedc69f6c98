//! States given as columns (`io::solve_columns`, what the Python package calls): the numbers of
//! a states file solved as a stream, to the bit, on both platform kinds; the file's rules and
//! the solver's refusals with the row.

use gangway::io::{output_columns, solve_columns, solve_stream_with, ColumnsError, PlatformSource};
use gangway::{LoadModel, Machine, Parameters};

/// A states table of `rows` rows: a moving deck, a slewing and luffing gangway, a person.
fn table(rows: usize) -> (Vec<String>, Vec<Vec<f64>>) {
    let names = ["t", "heave", "heave_dd", "roll", "pitch_d", "gamma", "alpha", "alpha_d", "l5", "l_pp", "m_pp"];
    let columns = (0..names.len())
        .map(|k| {
            (0..rows)
                .map(|i| {
                    let x = (i as f64 * 0.37 + k as f64 * 1.3).sin();
                    match names[k] {
                        "t" => i as f64 * 0.05,
                        "heave" | "heave_dd" => 0.4 * x,
                        "roll" | "pitch_d" => 0.03 * x,
                        "gamma" => 0.5 * x,
                        "alpha" | "alpha_d" => 0.1 * x,
                        "l5" => 2.2 + 0.3 * x,
                        "l_pp" => 0.8 + 0.7 * x,
                        _ => 80.0,
                    }
                })
                .collect()
        })
        .collect();
    (names.iter().map(|n| n.to_string()).collect(), columns)
}

fn csv_of(names: &[String], columns: &[Vec<f64>]) -> String {
    let mut text = names.join(",") + "\n";
    for i in 0..columns[0].len() {
        let row: Vec<String> = columns.iter().map(|c| format!("{:?}", c[i])).collect();
        text += &(row.join(",") + "\n");
    }
    text
}

fn parsed(output: &[u8]) -> Vec<Vec<f64>> {
    let text = std::str::from_utf8(output).unwrap();
    let mut lines = text.lines();
    let width = lines.next().unwrap().split(',').count();
    let mut columns = vec![Vec::new(); width];
    for line in lines {
        for (column, field) in columns.iter_mut().zip(line.split(',')) {
            column.push(field.parse::<f64>().unwrap());
        }
    }
    columns
}

#[test]
fn columns_solve_to_the_bits_of_the_same_states_as_a_file() {
    let hexapod = Parameters::load(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("models/studies/machines/six-legs.toml")).unwrap();
    for parameters in [Parameters::default(), hexapod] {
        let machine = Machine::new(parameters);
        // More rows than a batch solved together holds, and not a whole number of batches.
        let (names, columns) = table(2500);
        for load in [LoadModel::Full, LoadModel::Static] {
            let slices: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
            let solved = solve_columns(&machine, load, PlatformSource::Columns, &names, &slices).unwrap();
            assert_eq!(solved.len(), output_columns(machine.kind()).len());
            let mut out = Vec::new();
            solve_stream_with(&machine, load, PlatformSource::Columns, None, "states.csv", csv_of(&names, &columns).as_bytes(), &mut out).unwrap();
            let streamed = parsed(&out);
            for (k, (a, b)) in solved.iter().zip(&streamed).enumerate() {
                // The file writes a zero without its sign: −0 is compared as 0.
                let bits = |c: &[f64]| c.iter().map(|x| (x + 0.0).to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(a), bits(b), "column {}", output_columns(machine.kind())[k]);
            }
        }
    }
}

#[test]
fn columns_follow_the_files_rules_and_name_the_row() {
    let machine = Machine::new(Parameters::default());
    let (mut names, mut columns) = table(5);
    let solve = |names: &[String], columns: &[Vec<f64>]| {
        let slices: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
        solve_columns(&machine, LoadModel::Full, PlatformSource::Columns, names, &slices).map(|_| ()).unwrap_err().to_string()
    };
    columns[8][3] = 9.0; // l5 beyond the telescope's stroke in row 4
    let refused = solve(&names, &columns);
    assert!(refused.starts_with("states: row 4: l5 = 9 m is outside"), "{refused}");
    // A bad value after a row that cannot be solved: the earlier row is the one reported.
    columns[8][4] = f64::NAN;
    assert!(solve(&names, &columns).starts_with("states: row 4: l5 = 9 m"));
    columns[8][3] = f64::NAN;
    assert_eq!(solve(&names, &columns), "states: row 4: column `l5`: non-finite value `NaN`");
    columns[8][4] = 2.2;
    columns[8][3] = 2.2;
    columns[6].pop();
    assert_eq!(solve(&names, &columns), "states: column `alpha` has 4 values where `t` has 5");
    columns[6].push(0.0);
    names[5] = "gama".into();
    assert_eq!(solve(&names, &columns), "states: unknown column `gama` (column 6)");
    names[5] = "alpha".into();
    assert_eq!(solve(&names, &columns), "states: duplicate column `alpha`");
    names[5] = "gamma".into();
    names[0] = "b".into();
    assert_eq!(solve(&names, &columns), "states: column `b` without `a`: give `a` to command the platform, or drop `b` to level it");
    let slices: Vec<&[f64]> = columns.iter().map(Vec::as_slice).collect();
    let hold = solve_columns(&machine, LoadModel::Full, PlatformSource::Hold, &names, &slices).unwrap_err();
    assert!(matches!(hold, ColumnsError::HoldNotThisPlatform { .. }));
}
