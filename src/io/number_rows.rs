//! Rows of numbers written as CSV text: the shortest decimal that reads back to the same `f64`
//! (zmij, which finds it about twice as fast as ryu; exponents are written `1e-7`, `1e+21`),
//! −0 written as `0.0`, and a column whose value repeats from the row before reusing its text
//! (constant parameters and held states cost a copy, not a conversion). Each row reaches the
//! writer in one call.

use std::io::Write;

/// Formats rows of a fixed number of columns.
pub struct NumberRows {
    buffer: zmij::Buffer,
    row: Vec<u8>,
    /// The row written before, whose text a repeated value copies.
    previous: Vec<u8>,
    /// Per column: the bits of the value last written and where its text is in `previous`.
    last: Vec<Option<(u64, usize, usize)>>,
}

impl NumberRows {
    pub fn new(columns: usize) -> NumberRows {
        NumberRows {
            buffer: zmij::Buffer::new(),
            row: Vec::with_capacity(columns * 24),
            previous: Vec::with_capacity(columns * 24),
            last: vec![None; columns],
        }
    }

    /// Writes `values` as one line (comma-separated, newline-terminated).
    pub fn write(&mut self, out: &mut impl Write, values: &[f64]) -> std::io::Result<()> {
        assert_eq!(values.len(), self.last.len(), "a row has one value per column");
        self.row.clear();
        for (k, (value, last)) in values.iter().zip(self.last.iter_mut()).enumerate() {
            if k > 0 {
                self.row.push(b',');
            }
            let value = value + 0.0;
            let start = self.row.len();
            match *last {
                Some((bits, from, length)) if bits == value.to_bits() => {
                    self.row.extend_from_slice(&self.previous[from..from + length]);
                }
                _ => self.row.extend_from_slice(self.buffer.format(value).as_bytes()),
            }
            *last = Some((value.to_bits(), start, self.row.len() - start));
        }
        self.row.push(b'\n');
        // The row just formatted is the one the next row copies from, written or not.
        std::mem::swap(&mut self.row, &mut self.previous);
        out.write_all(&self.previous)
    }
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
}
