//! Rows of a CSV text as read and not yet parsed: their fields' bytes kept side by side, so the
//! thread that reads the text hands them on whole and the threads that solve them parse them.
//!
//! Reading a row (finding its line and its commas) is a small part of its cost; parsing its
//! numbers is the largest part of reading. Kept as text, a batch's rows are parsed where they
//! are solved, on as many threads as there are, and the reading thread does not bound the rate.

use std::io::BufRead;
use std::str::Utf8Error;

use crate::csv_records::CsvRecords;

/// Rows as read: each row's text one after another in `text` (a plain line's from its first
/// field to its last, commas and all, in one copy), where each field is in it (`fields`), and
/// each row's last field, line, row number and whether its text is ASCII.
#[derive(Debug, Default)]
pub(super) struct RowBatch {
    text: Vec<u8>,
    fields: Vec<(usize, usize)>,
    rows: Vec<RowPlace>,
}

/// Where a row's fields are in a [`RowBatch`] and where the row is in its file.
#[derive(Clone, Copy, Debug)]
struct RowPlace {
    /// One past its last field in `fields`.
    fields_end: usize,
    /// The line the row starts on (1 first) and the row's number (1 first).
    line: u64,
    row: u64,
    /// Every byte of the row is ASCII (as [`CsvRecords`] found it).
    ascii: bool,
}

/// One row of a [`RowBatch`]: its fields, its line and its number.
pub(super) struct RowFields<'b> {
    text: &'b [u8],
    /// Where each field is in `text`.
    fields: &'b [(usize, usize)],
    pub line: u64,
    pub row: u64,
    ascii: bool,
}

impl RowBatch {
    /// An empty batch with room for `rows` rows of `fields` fields of `bytes` bytes each.
    pub fn with_capacity(rows: usize, fields: usize, bytes: usize) -> RowBatch {
        RowBatch { text: Vec::with_capacity(rows * fields * bytes), fields: Vec::with_capacity(rows * fields), rows: Vec::with_capacity(rows) }
    }

    /// The bytes of the rows' text.
    pub fn text_len(&self) -> usize {
        self.text.len()
    }

    /// The number of rows.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// No rows, the room kept.
    pub fn clear(&mut self) {
        self.text.clear();
        self.fields.clear();
        self.rows.clear();
    }

    /// Adds the record `records` has read as row number `row`.
    pub fn push(&mut self, records: &CsvRecords<impl BufRead>, row: u64) {
        let (text, fields) = records.fields_in();
        if let (Some(&(first, _)), Some(&(_, last))) = (fields.first(), fields.last()) {
            // From the record's place in `text` (its fields in order from `first`) to its place
            // in the batch's.
            let base = self.text.len();
            self.text.extend_from_slice(&text[first..last]);
            self.fields.extend(fields.iter().map(|&(start, end)| (base + (start - first), base + (end - first))));
        }
        self.rows.push(RowPlace { fields_end: self.fields.len(), line: records.line(), row, ascii: records.is_ascii() });
    }

    /// The rows, in order.
    pub fn rows(&self) -> impl Iterator<Item = RowFields<'_>> {
        let mut first_field = 0;
        self.rows.iter().map(move |place| {
            let fields = &self.fields[first_field..place.fields_end];
            first_field = place.fields_end;
            RowFields { text: &self.text, fields, line: place.line, row: place.row, ascii: place.ascii }
        })
    }
}

impl RowFields<'_> {
    /// The number of fields.
    pub fn len(&self) -> usize {
        self.fields.len()
    }

    /// Field `k` as text, or `None` beyond the last: an error when it is not UTF-8. The fields
    /// of an ASCII row are text without a check of each.
    pub fn get_text(&self, k: usize) -> Option<Result<&str, Utf8Error>> {
        let &(start, end) = self.fields.get(k)?;
        let bytes = &self.text[start..end];
        if self.ascii {
            // SAFETY: the bytes are a copy of a record that CsvRecords's scan found to be below
            // 0x80 throughout, and ASCII is UTF-8.
            return Some(Ok(unsafe { std::str::from_utf8_unchecked(bytes) }));
        }
        Some(std::str::from_utf8(bytes))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_give_back_the_fields_lines_and_numbers_they_were_read_with() {
        // An empty line (skipped), an empty field, a quoted field over two lines (parsed, so
        // its text is checked), bytes that are not UTF-8, and UTF-8 beyond ASCII.
        let text = b"a,b\n\n1,\n\"x\ny\",\xc3\xa9\n\xff,2\n";
        let mut records = CsvRecords::new(std::io::BufReader::new(&text[..]));
        let mut batch = RowBatch::with_capacity(1, 2, 8);
        let mut row = 0;
        while records.read().unwrap() {
            row += 1;
            batch.push(&records, row);
        }
        assert_eq!(batch.len(), 4);
        let read: Vec<(u64, u64, Vec<Option<String>>)> = batch
            .rows()
            .map(|r| {
                assert!(r.get_text(r.len()).is_none(), "nothing beyond the last field");
                (r.line, r.row, (0..r.len()).map(|k| r.get_text(k).unwrap().ok().map(str::to_owned)).collect())
            })
            .collect();
        let text = |t: &str| Some(t.to_owned());
        assert_eq!(
            read,
            [
                (1, 1, vec![text("a"), text("b")]),
                (3, 2, vec![text("1"), text("")]),
                (4, 3, vec![text("x\ny"), text("é")]),
                (6, 4, vec![None, text("2")]),
            ]
        );
    }
}
