//! The text of a scenario file being checked: an error at a span of it names the file and the
//! line.

use std::ops::Range;

use thiserror::Error;

/// A scenario file that cannot be used.
#[derive(Debug, Error, PartialEq)]
#[error("{file}:{line}: {message}")]
pub struct ScenarioError {
    pub file: String,
    pub line: usize,
    pub message: String,
}

/// The text of a scenario file being checked: an error at a span names the file and the line.
pub(super) struct Source<'a> {
    pub(super) file: &'a str,
    pub(super) text: &'a str,
}

impl Source<'_> {
    pub(super) fn error(&self, span: Range<usize>, message: String) -> ScenarioError {
        let line = self.text[..span.start.min(self.text.len())].matches('\n').count() + 1;
        ScenarioError { file: self.file.to_owned(), line, message }
    }
}
