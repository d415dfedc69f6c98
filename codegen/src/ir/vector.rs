//! Vectors and rotations of expressions: the 3×3 algebra every derivation shares.
//!
//! A [`Vector`] is three components in some frame, a [`Rotation`] a row-major 3×3 matrix
//! `parent ← child`; both hold arena expressions, and every operation simplifies as it builds.

use crate::ir::expression::{AlgebraError, Arena, Function, Id};

/// Three components of a vector of expressions, in a frame the caller names.
pub type Vector = [Id; 3];

/// A 3×3 rotation matrix of expressions, row-major.
pub type Rotation = [[Id; 3]; 3];

/// The identity rotation.
pub fn identity(arena: &mut Arena) -> Rotation {
    let (zero, one) = (arena.zero(), arena.one());
    [[one, zero, zero], [zero, one, zero], [zero, zero, one]]
}

/// The rotation by `angle` about axis `axis` (0 = x, 1 = y, 2 = z), right-handed.
pub fn elementary_rotation(arena: &mut Arena, axis: usize, angle: Id) -> Result<Rotation, AlgebraError> {
    let c = arena.call(Function::Cos, angle)?;
    let s = arena.call(Function::Sin, angle)?;
    let minus_s = arena.neg(s)?;
    let (zero, one) = (arena.zero(), arena.one());
    Ok(match axis {
        0 => [[one, zero, zero], [zero, c, minus_s], [zero, s, c]],
        1 => [[c, zero, s], [zero, one, zero], [minus_s, zero, c]],
        _ => [[c, minus_s, zero], [s, c, zero], [zero, zero, one]],
    })
}

/// `a·b`.
pub fn matrix_product(arena: &mut Arena, a: &Rotation, b: &Rotation) -> Result<Rotation, AlgebraError> {
    let zero = arena.zero();
    let mut out = [[zero; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let mut terms = Vec::with_capacity(3);
            for k in 0..3 {
                terms.push(arena.mul(a[i][k], b[k][j])?);
            }
            out[i][j] = arena.add_all(&terms)?;
        }
    }
    Ok(out)
}

/// `a·v`.
pub fn matrix_vector(arena: &mut Arena, a: &Rotation, v: &[Id; 3]) -> Result<[Id; 3], AlgebraError> {
    let zero = arena.zero();
    let mut out = [zero; 3];
    for i in 0..3 {
        let mut terms = Vec::with_capacity(3);
        for k in 0..3 {
            terms.push(arena.mul(a[i][k], v[k])?);
        }
        out[i] = arena.add_all(&terms)?;
    }
    Ok(out)
}

/// `a·b`.
pub fn dot(arena: &mut Arena, a: &Vector, b: &Vector) -> Result<Id, AlgebraError> {
    let mut terms = Vec::with_capacity(3);
    for k in 0..3 {
        terms.push(arena.mul(a[k], b[k])?);
    }
    arena.add_all(&terms)
}

/// `a × b`.
pub fn cross(arena: &mut Arena, a: &Vector, b: &Vector) -> Result<Vector, AlgebraError> {
    let mut out = [arena.zero(); 3];
    for k in 0..3 {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let first = arena.mul(a[i], b[j])?;
        let second = arena.mul(a[j], b[i])?;
        out[k] = arena.sub(first, second)?;
    }
    Ok(out)
}

/// Entry `(i, j)` of `[v]× = [[0, −v_z, v_y], [v_z, 0, −v_x], [−v_y, v_x, 0]]`.
pub fn skew(arena: &mut Arena, v: &Vector, i: usize, j: usize) -> Result<Id, AlgebraError> {
    Ok(match (i, j) {
        _ if i == j => arena.zero(),
        (0, 1) | (1, 2) | (2, 0) => arena.neg(v[3 - i - j])?,
        _ => v[3 - i - j],
    })
}

/// `mᵀ` (the inverse of a rotation).
pub fn transpose(m: &Rotation) -> Rotation {
    let mut t = *m;
    for i in 0..3 {
        for j in 0..3 {
            t[i][j] = m[j][i];
        }
    }
    t
}
