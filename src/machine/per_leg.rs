//! One number per actuated leg of the platform: three on the 3UPU/UP, six on the hexapod. Reads
//! as a slice (`values[0]`, `values.iter()`, `values.len()`), leg 1 first.

/// One number per leg (a force in N, a length in m, a rate in m/s), leg 1 first; as many as the
/// platform has legs.
#[derive(Clone, Copy, PartialEq)]
pub struct PerLeg {
    values: [f64; 6],
    count: usize,
}

impl PerLeg {
    /// The three legs of the 3UPU/UP.
    pub fn three(values: [f64; 3]) -> PerLeg {
        PerLeg { values: [values[0], values[1], values[2], 0.0, 0.0, 0.0], count: 3 }
    }

    /// The six legs of the hexapod.
    pub fn six(values: [f64; 6]) -> PerLeg {
        PerLeg { values, count: 6 }
    }

    /// All of its numbers, the unused places (zeros) of a three-legged platform included.
    pub fn padded(&self) -> &[f64; 6] {
        &self.values
    }

    /// `f` applied to every leg's number.
    pub fn map(&self, f: impl Fn(f64) -> f64) -> PerLeg {
        let mut values = self.values;
        for v in &mut values[..self.count] {
            *v = f(*v);
        }
        PerLeg { values, count: self.count }
    }
}

impl std::ops::Deref for PerLeg {
    type Target = [f64];

    fn deref(&self) -> &[f64] {
        &self.values[..self.count]
    }
}

impl std::fmt::Debug for PerLeg {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.iter()).finish()
    }
}

impl PartialEq<PerLeg> for [f64] {
    fn eq(&self, other: &PerLeg) -> bool {
        self == &other[..]
    }
}

impl<const N: usize> PartialEq<[f64; N]> for PerLeg {
    fn eq(&self, other: &[f64; N]) -> bool {
        &self[..] == other.as_slice()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_platforms_numbers_read_as_a_slice_of_its_legs() {
        let three = PerLeg::three([1.0, -2.0, 3.0]);
        assert_eq!((three.len(), three[1]), (3, -2.0));
        assert_eq!(three.map(f64::abs), [1.0, 2.0, 3.0]);
        assert_eq!(format!("{three:?}"), "[1.0, -2.0, 3.0]");
        let six = PerLeg::six([1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        assert_eq!(six.iter().sum::<f64>(), 21.0);
        assert!([1.0, 2.0, 3.0, 4.0, 5.0, 6.0][..] == six);
    }
}
