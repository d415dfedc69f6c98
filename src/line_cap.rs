//! Line-based input read with bounded memory: a reader that refuses a line longer than
//! [`MAX_LINE_BYTES`], for every CSV the command line reads (states, duty series). It depends on
//! nothing else in the crate, so every layer may use it.

use std::io::Read;

/// The longest line a CSV input may have (bytes). A row of states is under 2 KiB and a row of a
/// series file not much more, so a longer line is no row, and reading it whole would cost its
/// length in memory.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// A reader that fails on a line longer than [`MAX_LINE_BYTES`], naming the line.
pub struct LineCap<R> {
    inner: R,
    /// Bytes since the last line break, and the current line's number (1 first).
    length: usize,
    line: u64,
}

impl<R> LineCap<R> {
    pub fn new(inner: R) -> LineCap<R> {
        LineCap { inner, length: 0, line: 1 }
    }
}

impl<R: Read> Read for LineCap<R> {
    fn read(&mut self, buffer: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buffer)?;
        for &byte in &buffer[..n] {
            if byte == b'\n' {
                (self.length, self.line) = (0, self.line + 1);
            } else {
                self.length += 1;
                if self.length > MAX_LINE_BYTES {
                    let message = format!("line {} is longer than {MAX_LINE_BYTES} bytes, the most a row may take", self.line);
                    return Err(std::io::Error::new(std::io::ErrorKind::InvalidData, message));
                }
            }
        }
        Ok(n)
    }
}
