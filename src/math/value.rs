//! Plain numbers, one or several at once: what the motion formulas and the sine and cosine are
//! written for when they need no derivatives.

use nalgebra::SimdRealField;

/// Plain numbers the motion formulas compute with: one `f64`, or one per lane of a SIMD vector
/// ([`Lanes`](super::Lanes)). nalgebra's vectors and matrices of either run the same generic
/// code, so a lane's result is the `f64` result of that lane's numbers.
pub trait Value: SimdRealField<Element = f64> + Copy {}

impl<T: SimdRealField<Element = f64> + Copy> Value for T {}

/// The constant `x` in every lane (itself for a plain number).
pub fn constant<V: Value>(x: f64) -> V {
    V::splat(x)
}
