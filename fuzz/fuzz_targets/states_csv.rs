//! States CSV (`gangway solve`): any input is refused with an error or solved into rows whose
//! every number is finite; nothing panics.
#![no_main]

use gangway::io::solve_stream;
use gangway::{LoadModel, Machine, Parameters};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let machine = Machine::new(Parameters::default());
    let mut out = Vec::new();
    if solve_stream(&machine, LoadModel::Full, "fuzz.csv", data, &mut out).is_ok() {
        let text = String::from_utf8(out).expect("the output is text");
        for line in text.lines().skip(1) {
            for field in line.split(',') {
                let x: f64 = field.parse().expect("every output field is a number");
                assert!(x.is_finite(), "a non-finite output `{field}` in `{line}`");
            }
        }
    }
});
