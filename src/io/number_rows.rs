//! Rows of numbers written as CSV text: the shortest decimal that reads back to the same `f64`
//! (zmij, which finds it about twice as fast as ryu; exponents are written `1e-7`, `1e+21`),
//! −0 written as `0.0`, and a column whose value repeats from the row before reusing its text
//! (constant parameters and held states cost a copy, not a conversion). Each row reaches the
//! writer in one call.

use std::io::Write;

/// Formats rows of a fixed number of columns.
pub struct NumberRows {
    /// One buffer for each number of a run of [`RUN`] formatted one after another.
    buffers: [zmij::Buffer; RUN],
    /// Room for a row: [`ROOM`] bytes a column (its number and its comma or line feed).
    row: Vec<u8>,
    /// The row written before, whose text a repeated value copies.
    previous: Vec<u8>,
    /// Per column: the bits of the value last written and where its text is in `previous`.
    last: Vec<Option<(u64, usize, usize)>>,
}

/// The most bytes a number's text takes (`-1.7976931348623157e+308`, 24) and its comma.
const ROOM: usize = 25;

/// The numbers formatted before their texts are copied into the row. A text read right after
/// it was written waits until its bytes, stored a few at a time, have left the store buffer
/// (measured: over half the time of copying it); read after the next numbers' formatting,
/// it does not.
const RUN: usize = 8;

impl NumberRows {
    pub fn new(columns: usize) -> NumberRows {
        NumberRows {
            buffers: std::array::from_fn(|_| zmij::Buffer::new()),
            row: vec![0; columns * ROOM],
            previous: vec![0; columns * ROOM],
            last: vec![None; columns],
        }
    }

    /// Writes `values` as one line (comma-separated, newline-terminated).
    pub fn write(&mut self, out: &mut impl Write, values: &[f64]) -> std::io::Result<()> {
        assert_eq!(values.len(), self.last.len(), "a row has one value per column");
        let NumberRows { buffers, row, previous, last } = self;
        let mut at = 0;
        for (run, (values, last)) in values.chunks(RUN).zip(last.chunks_mut(RUN)).enumerate() {
            // The run's texts: a repeated value's from the row before, any other formatted.
            let mut texts: [&[u8]; RUN] = [&[]; RUN];
            for ((text, buffer), (value, last)) in texts.iter_mut().zip(buffers.iter_mut()).zip(values.iter().zip(last.iter())) {
                let value = value + 0.0;
                *text = match *last {
                    Some((bits, from, length)) if bits == value.to_bits() => &previous[from..from + length],
                    _ => buffer.format(value).as_bytes(),
                };
            }
            for (k, ((text, value), last)) in texts.iter().zip(values).zip(last.iter_mut()).enumerate() {
                if run > 0 || k > 0 {
                    if row.len() == at {
                        row.push(0);
                    }
                    row[at] = b',';
                    at += 1;
                }
                *last = Some(((value + 0.0).to_bits(), at, text.len()));
                at = put(row, at, text);
            }
        }
        if row.len() == at {
            row.push(0);
        }
        row[at] = b'\n';
        at += 1;
        // The row just formatted is the one the next row copies from, written or not.
        std::mem::swap(&mut self.row, &mut self.previous);
        out.write_all(&self.previous[..at])
    }
}

/// `text` copied into `row` at `at` (the row grown if it lacks the room), and where it ends: a
/// number's few bytes by two fixed-size copies that overlap, not a call of the C library's
/// `memcpy` for each (which was about half of the time a number took to write).
#[inline(always)]
fn put(row: &mut Vec<u8>, at: usize, text: &[u8]) -> usize {
    let n = text.len();
    if row.len() < at + n {
        row.resize(at + n, 0);
    }
    let to = &mut row[at..at + n];
    match n {
        16..=32 => {
            to[..16].copy_from_slice(&text[..16]);
            to[n - 16..].copy_from_slice(&text[n - 16..]);
        }
        8..=15 => {
            to[..8].copy_from_slice(&text[..8]);
            to[n - 8..].copy_from_slice(&text[n - 8..]);
        }
        4..=7 => {
            to[..4].copy_from_slice(&text[..4]);
            to[n - 4..].copy_from_slice(&text[n - 4..]);
        }
        _ => {
            for (to, from) in to.iter_mut().zip(text) {
                *to = *from;
            }
        }
    }
    at + n
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A writer that fails every other call.
    struct Flaky(usize, Vec<u8>);

    impl Write for Flaky {
        fn write(&mut self, bytes: &[u8]) -> std::io::Result<usize> {
            self.0 += 1;
            if self.0 % 2 == 0 {
                return Err(std::io::Error::other("full"));
            }
            self.1.extend_from_slice(bytes);
            Ok(bytes.len())
        }

        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn a_failed_write_does_not_corrupt_the_next_row() {
        let mut rows = NumberRows::new(2);
        let mut out = Flaky(0, Vec::new());
        rows.write(&mut out, &[1.25, 2.0]).unwrap();
        assert!(rows.write(&mut out, &[1.25, 3.5]).is_err());
        rows.write(&mut out, &[1.25, 3.5]).unwrap();
        assert_eq!(String::from_utf8(out.1).unwrap(), "1.25,2.0\n1.25,3.5\n");
    }

    #[test]
    fn rows_read_back_to_the_same_numbers_and_repeats_reuse_their_text() {
        let mut rows = NumberRows::new(4);
        let mut out = Vec::new();
        let samples = [[0.1, -0.0, 1e-300, f64::MAX], [0.1, 2.5, -7.0, 1.0 / 3.0], [0.30000000000000004, 2.5, -7.0, 1.0 / 3.0]];
        for values in &samples {
            rows.write(&mut out, values).unwrap();
        }
        let text = String::from_utf8(out).unwrap();
        assert_eq!(text.lines().next(), Some("0.1,0.0,1e-300,1.7976931348623157e+308"));
        for (line, values) in text.lines().zip(&samples) {
            let read: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
            assert_eq!(read, values.map(|v| v + 0.0));
        }
    }

    #[test]
    fn rows_of_numbers_of_every_length_are_the_numbers_texts_joined() {
        // Numbers whose texts take 3 to 24 bytes (every branch of the copy), repeated or not,
        // in rows of 1 to 30 columns: each line is the texts of its numbers, comma-separated,
        // as `format` gives them one by one.
        let mut seed = 0x9e37_79b9_7f4a_7c15_u64;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            seed
        };
        let shapes = [0.0, 1.0, -3.0, 0.5, 12.25, -0.001, 1e-7, 1e21, -1.7976931348623157e308, 2.2250738585072014e-308, 5e-324, f64::NAN, f64::INFINITY];
        let mut lengths = std::collections::BTreeSet::new();
        for columns in 1..=30 {
            let mut rows = NumberRows::new(columns);
            let mut out = Vec::new();
            let mut expected = String::new();
            let mut row: Vec<f64> = vec![0.0; columns];
            for _ in 0..40 {
                for value in row.iter_mut() {
                    // Keep a column's value now and then (its text is then copied), else a
                    // shape or any number at all.
                    *value = match next() % 5 {
                        0 => *value,
                        1 => shapes[(next() % shapes.len() as u64) as usize],
                        // A number of 1 to 15 digits.
                        2 => {
                            let digits = (next() % 15 + 1) as i32;
                            (next() % 10u64.pow(digits as u32)) as f64 / 10f64.powi(digits / 2)
                        }
                        _ => f64::from_bits(next()),
                    };
                }
                rows.write(&mut out, &row).unwrap();
                let texts: Vec<String> = row.iter().map(|v| zmij::Buffer::new().format(v + 0.0).to_owned()).collect();
                lengths.extend(texts.iter().map(String::len));
                expected.push_str(&texts.join(","));
                expected.push('\n');
            }
            assert_eq!(String::from_utf8(out).unwrap(), expected, "rows of {columns} columns");
        }
        assert!((3..=24).all(|n| lengths.contains(&n)), "texts of every length from 3 (`0.0`, `NaN`) to 24 bytes written: {lengths:?}");
    }
}
