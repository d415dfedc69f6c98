//! Errors of the generator, each naming the file, the place in it and the expression.

use std::fmt;

/// A 1-based line and column in a model file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Location {
    pub line: usize,
    pub column: usize,
}

impl Location {
    /// The line and column of byte `offset` in `source`.
    pub fn from_offset(source: &str, offset: usize) -> Location {
        let mut end = offset.min(source.len());
        while !source.is_char_boundary(end) {
            end -= 1;
        }
        let before = &source[..end];
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        Location { line, column }
    }
}

/// The expression an error points into, with the part it blames.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Blamed {
    pub text: String,
    /// Character range of the offending part within `text`.
    pub columns: std::ops::Range<usize>,
}

/// A model that cannot be turned into equations.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ModelError {
    /// The model file, as given to the generator.
    pub file: String,
    pub location: Option<Location>,
    /// What the error is in: `body `main_arm`, position[0]`.
    pub context: String,
    pub expression: Option<Blamed>,
    pub message: String,
}

impl ModelError {
    pub fn io(file: &str, error: &std::io::Error) -> ModelError {
        ModelError {
            file: file.to_owned(),
            location: None,
            context: "reading the model".to_owned(),
            expression: None,
            message: error.to_string(),
        }
    }

    pub fn schema(file: &str, location: Option<Location>, message: impl Into<String>) -> ModelError {
        ModelError { file: file.to_owned(), location, context: "model".to_owned(), expression: None, message: message.into() }
    }
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some(l) = self.location {
            write!(f, ":{}:{}", l.line, l.column)?;
        }
        write!(f, ": {}: {}", self.context, self.message)?;
        if let Some(blamed) = &self.expression {
            let width = blamed.columns.end.saturating_sub(blamed.columns.start).max(1);
            write!(f, "\n    {}\n    {}{}", blamed.text, " ".repeat(blamed.columns.start), "^".repeat(width))?;
        }
        Ok(())
    }
}

impl std::error::Error for ModelError {}
