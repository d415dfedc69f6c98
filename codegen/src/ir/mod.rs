//! The intermediate representation every layer shares: the hash-consed expression arena and the
//! 3×3 algebra of vectors and rotations over it. Depends on nothing else of the generator.

pub mod expression;
pub mod vector;
