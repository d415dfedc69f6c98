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
        // The line breaks found by memchr (many bytes a step) rather than byte by byte: a third
        // of the reading thread's instructions went to this loop in `gangway solve`.
        let mut start = 0;
        for end in memchr::memchr_iter(b'\n', &buffer[..n]) {
            self.check(end - start)?;
            (self.length, self.line, start) = (0, self.line + 1, end + 1);
        }
        self.check(n - start)?;
        Ok(n)
    }
}

impl<R> LineCap<R> {
    /// `more` bytes of the current line read: refused once the line is longer than the cap.
    fn check(&mut self, more: usize) -> std::io::Result<()> {
        self.length += more;
        if self.length > MAX_LINE_BYTES {
            let message = format!("line {} is longer than {MAX_LINE_BYTES} bytes, the most a row may take", self.line);
            return Err(std::io::Error::new(std::io::ErrorKind::InvalidData, message));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Reads all of `input` through a cap, `chunk` bytes a read: the bytes, or the error's text.
    fn through_cap(input: &[u8], chunk: usize) -> Result<Vec<u8>, String> {
        struct Chunks<'a>(&'a [u8], usize);
        impl Read for Chunks<'_> {
            fn read(&mut self, buffer: &mut [u8]) -> std::io::Result<usize> {
                let n = self.0.len().min(self.1).min(buffer.len());
                buffer[..n].copy_from_slice(&self.0[..n]);
                self.0 = &self.0[n..];
                Ok(n)
            }
        }
        let mut out = Vec::new();
        LineCap::new(Chunks(input, chunk)).read_to_end(&mut out).map_err(|e| e.to_string())?;
        Ok(out)
    }

    #[test]
    fn a_line_of_the_cap_passes_and_one_byte_more_is_refused_with_its_line_whatever_the_reads() {
        // Lines of exactly MAX_LINE_BYTES bytes (the line break not counted) pass; a third line
        // one byte longer is refused as line 3, however the input is cut into reads.
        let line = vec![b'x'; MAX_LINE_BYTES];
        let mut input = [line.as_slice(), b"\n", line.as_slice(), b"\n"].concat();
        for chunk in [1, 7, 8192, 3 << 20] {
            assert_eq!(through_cap(&input, chunk).as_deref(), Ok(input.as_slice()), "{chunk} bytes a read");
        }
        input.extend_from_slice(&line);
        input.push(b'x');
        for chunk in [1, 7, 8192, 3 << 20] {
            let error = through_cap(&input, chunk).unwrap_err();
            assert_eq!(error, format!("line 3 is longer than {MAX_LINE_BYTES} bytes, the most a row may take"), "{chunk} bytes a read");
        }
    }
}
