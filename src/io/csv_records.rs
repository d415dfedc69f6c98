//! The records of a CSV text as the csv crate reads them with its defaults — fields between
//! commas, `"` quoting (`""` a quote inside), a record ended by `\r`, `\n` or `\r\n`, empty lines
//! skipped, a UTF-8 byte order mark at the start dropped — read a line at a time, and quickly
//! for the plain lines a table of numbers has.
//!
//! A line with no quote, and no carriage return but one before its line feed, is split at its
//! commas (found many bytes a step); any other line, with the lines a quoted field runs on to,
//! goes through csv_core's parser, whose state machine takes every byte in turn (about 13
//! instructions a byte: 4,500 of the 12,800 instructions `gangway solve` spent reading a row).
//! Each record knows the line it starts on: the csv crate's position is where the record
//! before it ended, a line early after `\r\n` and short of any empty lines between.

use std::io::{self, BufRead};

use csv_core::ReadRecordResult;

/// A UTF-8 byte order mark.
const BYTE_ORDER_MARK: &[u8] = b"\xEF\xBB\xBF";

/// Reads records one at a time from a buffered text ([`CsvRecords::read`]).
pub struct CsvRecords<R> {
    input: R,
    /// The line being read, its line feed kept, and how much of it the records before used.
    line: Vec<u8>,
    used: usize,
    /// The number of the line in `line` (1 first; 0 before the first is read).
    line_number: u64,
    /// The current record: its fields' text, where each field is in it, and its first line.
    text: Vec<u8>,
    fields: Vec<(usize, usize)>,
    record_line: u64,
    /// csv_core's parser for the lines that are not plain, and where it writes field ends.
    parser: csv_core::Reader,
    parser_ends: Vec<usize>,
}

impl<R: BufRead> CsvRecords<R> {
    pub fn new(input: R) -> CsvRecords<R> {
        let mut parser = csv_core::Reader::new();
        // A line feed first, which it skips as an empty line: a parser that has read something
        // drops no byte order mark later in the text, as the csv crate's single parser does not.
        let _ = parser.read_record(b"\n", &mut [0; 1], &mut [0; 1]);
        CsvRecords {
            input,
            line: Vec::new(),
            used: 0,
            line_number: 0,
            text: Vec::new(),
            fields: Vec::new(),
            record_line: 0,
            parser,
            parser_ends: vec![0; 64],
        }
    }

    /// Reads the next record: `false` at the end of the text, an input error as it came.
    pub fn read(&mut self) -> io::Result<bool> {
        loop {
            if self.used == self.line.len() && !self.next_line()? {
                return Ok(false);
            }
            // Line ends before a record are empty lines: skipped.
            let rest = &self.line[self.used..];
            let ends = rest.iter().take_while(|b| matches!(b, b'\n' | b'\r')).count();
            self.used += ends;
            if self.used == self.line.len() {
                continue;
            }
            self.record_line = self.line_number;
            let rest = &self.line[self.used..];
            let body = rest.strip_suffix(b"\n").map_or(rest, |body| body.strip_suffix(b"\r").unwrap_or(body));
            if memchr::memchr2(b'"', b'\r', body).is_some() {
                return self.read_by_parser();
            }
            self.text.clear();
            self.text.extend_from_slice(body);
            self.fields.clear();
            let mut start = 0;
            for comma in memchr::memchr_iter(b',', body) {
                self.fields.push((start, comma));
                start = comma + 1;
            }
            self.fields.push((start, body.len()));
            self.used = self.line.len();
            return Ok(true);
        }
    }

    /// The number of fields of the record read.
    pub fn len(&self) -> usize {
        self.fields.len()
    }

    /// Field `k` of the record read (from 0), or `None` beyond its last.
    pub fn get(&self, k: usize) -> Option<&[u8]> {
        self.fields.get(k).map(|&(start, end)| &self.text[start..end])
    }

    /// The fields of the record read, in order.
    pub fn iter(&self) -> impl Iterator<Item = &[u8]> {
        self.fields.iter().map(|&(start, end)| &self.text[start..end])
    }

    /// The line the record read starts on (1 first).
    pub fn line(&self) -> u64 {
        self.record_line
    }

    /// Reads the next line into `line` (a byte order mark dropped from the first): `false` at
    /// the end of the text.
    fn next_line(&mut self) -> io::Result<bool> {
        self.line.clear();
        self.used = 0;
        if self.input.read_until(b'\n', &mut self.line)? == 0 {
            return Ok(false);
        }
        self.line_number += 1;
        if self.line_number == 1 && self.line.starts_with(BYTE_ORDER_MARK) {
            self.used = BYTE_ORDER_MARK.len();
        }
        Ok(true)
    }

    /// Reads the record that starts at `used` through csv_core's parser, with as many lines as
    /// it takes (a quoted field may hold line ends), up to the end of the text.
    fn read_by_parser(&mut self) -> io::Result<bool> {
        self.text.resize(self.text.capacity().max(256), 0);
        let (mut written, mut ended) = (0, 0);
        loop {
            // An empty input is the end of the text to the parser: only given at the end.
            let input = &self.line[self.used..];
            let (result, read, more_written, more_ended) =
                self.parser.read_record(input, &mut self.text[written..], &mut self.parser_ends[ended..]);
            self.used += read;
            written += more_written;
            ended += more_ended;
            match result {
                ReadRecordResult::InputEmpty => {
                    self.next_line()?;
                }
                ReadRecordResult::OutputFull => {
                    let longer = 2 * self.text.len();
                    self.text.resize(longer, 0);
                }
                ReadRecordResult::OutputEndsFull => {
                    let longer = 2 * self.parser_ends.len();
                    self.parser_ends.resize(longer, 0);
                }
                ReadRecordResult::Record => {
                    self.fields.clear();
                    let mut start = 0;
                    for &end in &self.parser_ends[..ended] {
                        self.fields.push((start, end));
                        start = end;
                    }
                    return Ok(true);
                }
                ReadRecordResult::End => return Ok(false),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every record of `text` by [`CsvRecords`]: its fields and first line.
    fn records(text: &[u8]) -> Vec<(Vec<Vec<u8>>, u64)> {
        // A small buffer, so lines and quoted fields cross its refills.
        let mut records = CsvRecords::new(io::BufReader::with_capacity(7, text));
        let mut all = Vec::new();
        while records.read().unwrap() {
            assert_eq!(records.len(), records.iter().count());
            all.push((records.iter().map(<[u8]>::to_vec).collect(), records.line()));
        }
        all
    }

    /// Every record of `text` by the csv crate (no header, any number of fields).
    fn csv_crate_records(text: &[u8]) -> Vec<Vec<Vec<u8>>> {
        let mut reader = csv::ReaderBuilder::new().has_headers(false).flexible(true).from_reader(text);
        reader.byte_records().map(|record| record.unwrap().iter().map(<[u8]>::to_vec).collect()).collect()
    }

    #[test]
    fn random_texts_split_into_the_csv_crates_records() {
        // Texts of the bytes that matter (quotes, commas, both line ends, a byte order mark's
        // bytes, spaces) and a plain one: the same records, field for field, as the csv crate.
        let alphabet = b"1a,,\"\r\n \xEF\xBB\xBF";
        let mut state = 7u64;
        for case in 0..40_000 {
            state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
            let length = (state >> 33) as usize % 40;
            let mut text = Vec::with_capacity(length + 3);
            if case % 5 == 0 {
                text.extend_from_slice(BYTE_ORDER_MARK);
            }
            for _ in 0..length {
                state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
                text.push(alphabet[(state >> 33) as usize % alphabet.len()]);
            }
            let ours: Vec<_> = records(&text).into_iter().map(|(fields, _)| fields).collect();
            assert_eq!(ours, csv_crate_records(&text), "{:?}", String::from_utf8_lossy(&text));
        }
    }

    #[test]
    fn each_record_knows_the_line_it_starts_on() {
        let text = b"t,x\n1,2\n\n\n3,4\r\n5,6\r\n\"7\n8\",9\n10,\"11\"\r12,13\n14,15";
        let lines: Vec<u64> = records(text).into_iter().map(|(_, line)| line).collect();
        assert_eq!(lines, [1, 2, 5, 6, 7, 9, 9, 10]);
        let fields: Vec<Vec<Vec<u8>>> = records(text).into_iter().map(|(fields, _)| fields).collect();
        assert_eq!(fields, csv_crate_records(text));
        assert_eq!(records(b"\xEF\xBB\xBFt,x\n")[0].0, [b"t".to_vec(), b"x".to_vec()]);
        assert!(records(b"").is_empty() && records(b"\n\r\n\r").is_empty());
    }

    #[test]
    fn an_input_error_is_handed_on() {
        struct Failing;
        impl io::Read for Failing {
            fn read(&mut self, _: &mut [u8]) -> io::Result<usize> {
                Err(io::Error::other("the disk is gone"))
            }
        }
        let mut records = CsvRecords::new(io::BufReader::new(Failing));
        assert_eq!(records.read().unwrap_err().to_string(), "the disk is gone");
    }
}
