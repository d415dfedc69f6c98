//! The intermediate representation every layer shares: the hash-consed expression arena and the
//! 3×3 algebra of vectors and rotations over it, and the words the emitted Rust cannot use as
//! names. Depends on nothing else of the generator.

pub mod expression;
pub mod keywords;
pub mod vector;
