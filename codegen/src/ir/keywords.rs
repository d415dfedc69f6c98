//! Words the emitted Rust cannot use as names: the language's keywords (strict, reserved and the
//! 2018+ editions'), shared by the front end, which refuses them in a model, and the back end,
//! which never makes a local of one.

/// Rust's keywords, strict and reserved.
pub const RUST_KEYWORDS: [&str; 53] = [
    "as", "async", "await", "break", "const", "continue", "crate", "dyn", "else", "enum", "extern", "false", "fn", "for", "if",
    "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref", "return", "self", "Self", "static", "struct",
    "super", "trait", "true", "type", "unsafe", "use", "where", "while", "abstract", "become", "box", "do", "final", "gen",
    "macro", "override", "priv", "try", "typeof", "unsized", "virtual", "yield", "union",
];

/// Whether `name` is one of [`RUST_KEYWORDS`] or a raw identifier.
pub fn is_rust_keyword(name: &str) -> bool {
    RUST_KEYWORDS.contains(&name) || name.starts_with("r#")
}
