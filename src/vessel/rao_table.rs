//! A vessel's RAOs over a grid of frequencies and headings, interpolated bilinearly in their real
//! and imaginary parts (docs/vessels.md says why), wrapping round in heading.

use std::f64::consts::{PI, TAU};

use rustfft::num_complex::Complex64;

use crate::machine::readable_number;

/// The six degrees of freedom, in the order of every RAO array: translations of O (m per m of
/// wave amplitude), then rotations (rad per m).
pub const DEGREES_OF_FREEDOM: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];

/// The sign each RAO takes under the mirror y → −y (port and starboard exchanged): sway, roll and
/// yaw reverse.
const MIRROR_SIGNS: [f64; 6] = [1.0, -1.0, 1.0, -1.0, 1.0, -1.0];

/// The widest gap between neighbouring headings a table may leave round the circle (degrees),
/// its mirrored headings included: a table 90° apart still has head, beam and following seas.
pub const MAX_HEADING_GAP_DEG: f64 = 90.0;

/// How a table's headings cover the circle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HeadingSymmetry {
    /// Headings in [0°, 360°) given as they are.
    None,
    /// A hull symmetric about its centre plane: headings in [0°, 180°], the rest by mirror.
    PortStarboard,
}

/// Complex RAOs H_k(ω, β) of the six degrees of freedom at O, per unit wave amplitude.
#[derive(Clone, Debug, PartialEq)]
pub struct RaoTable {
    /// Frequencies ω (rad/s), increasing.
    frequencies: Vec<f64>,
    /// Headings β (rad) in [0, 2π), increasing, the mirrored ones included.
    headings: Vec<f64>,
    /// H at (heading i, frequency j) in `values[i * frequencies.len() + j]`.
    values: Vec<[Complex64; 6]>,
}

/// A table that is not a grid.
#[derive(Debug, PartialEq)]
pub struct TableError(pub String);

impl RaoTable {
    /// The table of `values` (heading-major: all frequencies of the first heading, then the next)
    /// over increasing `frequencies` (rad/s) and increasing `headings_deg` (degrees), completed by
    /// `symmetry`.
    pub fn new(frequencies: Vec<f64>, headings_deg: &[f64], values: Vec<[Complex64; 6]>, symmetry: HeadingSymmetry) -> Result<RaoTable, TableError> {
        let fail = |message: String| Err(TableError(message));
        if frequencies.len() < 2 {
            return fail(format!("an RAO table needs at least two frequencies, found {}", frequencies.len()));
        }
        if values.len() != frequencies.len() * headings_deg.len() {
            return fail(format!("{} values for {} frequencies × {} headings", values.len(), frequencies.len(), headings_deg.len()));
        }
        let (low, high) = match symmetry {
            HeadingSymmetry::None => (0.0, 360.0),
            HeadingSymmetry::PortStarboard => (0.0, 180.0),
        };
        let mut headings: Vec<(f64, Vec<[Complex64; 6]>)> = Vec::new();
        for (i, &heading) in headings_deg.iter().enumerate() {
            let inside = match symmetry {
                HeadingSymmetry::None => (low..high).contains(&heading),
                HeadingSymmetry::PortStarboard => (low..=high).contains(&heading),
            };
            if !inside {
                let bounds = if symmetry == HeadingSymmetry::None { "[0, 360)" } else { "[0, 180] (port–starboard symmetry)" };
                return fail(format!("heading {heading}° is outside {bounds}"));
            }
            let row = values[i * frequencies.len()..(i + 1) * frequencies.len()].to_vec();
            headings.push((heading.to_radians(), row));
        }
        if symmetry == HeadingSymmetry::PortStarboard {
            let mirrored: Vec<_> = headings
                .iter()
                .filter(|(h, _)| *h > 0.0 && *h < PI)
                .map(|(h, row)| (TAU - h, row.iter().map(|v| std::array::from_fn(|k| v[k] * MIRROR_SIGNS[k])).collect()))
                .collect();
            headings.extend(mirrored);
            headings.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
        if headings.len() < 2 {
            return fail("an RAO table needs at least two headings round the circle".to_owned());
        }
        // Round the circle (after the mirror), no two neighbouring headings may lie more than
        // MAX_HEADING_GAP_DEG apart: across a wider gap the interpolation would invent the
        // motion (a table of 0° to 180° without symmetry would make beam seas from starboard
        // a blend of head and following seas).
        let turn = std::f64::consts::TAU;
        let mut gaps = headings.windows(2).map(|w| (w[0].0, w[1].0)).chain([(headings[headings.len() - 1].0, headings[0].0 + turn)]);
        if let Some((from, to)) = gaps.find(|(from, to)| to - from > MAX_HEADING_GAP_DEG.to_radians() * (1.0 + 1e-12)) {
            let declared = match symmetry {
                HeadingSymmetry::None => "declare `heading_symmetry = \"port-starboard\"` if the hull is symmetric about its centre plane (then 0° to 180° suffice), or give headings round the whole circle",
                HeadingSymmetry::PortStarboard => "give headings from 0° to 180° no further apart",
            };
            return fail(format!(
                "no heading between {}° and {}°: headings must lie at most {MAX_HEADING_GAP_DEG}° apart round the circle ({declared})",
                readable_number(from.to_degrees()),
                readable_number((to % turn).to_degrees()),
            ));
        }
        let headings_rad = headings.iter().map(|(h, _)| *h).collect();
        let values = headings.into_iter().flat_map(|(_, row)| row).collect();
        Ok(RaoTable { frequencies, headings: headings_rad, values })
    }

    /// The lowest and highest frequency (rad/s).
    pub fn frequency_range(&self) -> (f64, f64) {
        (self.frequencies[0], *self.frequencies.last().unwrap())
    }

    /// The table's frequencies (rad/s).
    pub fn frequencies(&self) -> &[f64] {
        &self.frequencies
    }

    /// The table's headings (rad, in [0, 2π)), mirrored ones included.
    pub fn headings(&self) -> &[f64] {
        &self.headings
    }

    /// H at a node: heading index `i`, frequency index `j`.
    pub fn node(&self, i: usize, j: usize) -> [Complex64; 6] {
        self.values[i * self.frequencies.len() + j]
    }

    /// H at `omega` (rad/s) and heading `heading` (rad, any turn): bilinear in real and
    /// imaginary parts; `None` outside the frequency range.
    pub fn at(&self, omega: f64, heading: f64) -> Option<[Complex64; 6]> {
        let (low, high) = self.frequency_range();
        if !(low..=high).contains(&omega) {
            return None;
        }
        // The frequency interval [j, j + 1] and the weight u of its upper node.
        let j = self.frequencies.partition_point(|&w| w <= omega).saturating_sub(1).min(self.frequencies.len() - 2);
        let u = (omega - self.frequencies[j]) / (self.frequencies[j + 1] - self.frequencies[j]);
        // The heading interval [i, next], wrapping from the last heading to the first plus a turn.
        let beta = heading.rem_euclid(TAU);
        let n = self.headings.len();
        let i = match self.headings.partition_point(|&h| h <= beta) {
            0 => n - 1,
            p => p - 1,
        };
        let next = (i + 1) % n;
        let (from, mut to) = (self.headings[i], self.headings[next]);
        if next == 0 {
            to += TAU;
        }
        let position = if beta < from { beta + TAU } else { beta };
        let v = (position - from) / (to - from);
        let corner = |i: usize, j: usize, weight: f64| self.node(i, j).map(|h| h * weight);
        let terms = [corner(i, j, (1.0 - u) * (1.0 - v)), corner(i, j + 1, u * (1.0 - v)), corner(next, j, (1.0 - u) * v), corner(next, j + 1, u * v)];
        Some(std::array::from_fn(|k| terms.iter().map(|t| t[k]).sum()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A table whose value at (β, ω) is a known function, to read nodes and midpoints.
    fn table(symmetry: HeadingSymmetry, headings: &[f64]) -> RaoTable {
        let frequencies = vec![0.2, 0.5, 1.0, 2.0];
        let values = headings
            .iter()
            .flat_map(|h| frequencies.iter().map(move |w| std::array::from_fn(|k| Complex64::new(h + w * 10.0, k as f64 * w))))
            .collect();
        RaoTable::new(frequencies, headings, values, symmetry).unwrap()
    }

    #[test]
    fn nodes_are_exact_and_midpoints_are_averages() {
        let t = table(HeadingSymmetry::None, &[0.0, 90.0, 180.0, 270.0]);
        let at = t.at(0.5, 90f64.to_radians()).unwrap();
        assert_eq!(at[3], Complex64::new(90.0 + 5.0, 1.5));
        let middle = t.at(0.75, 135f64.to_radians()).unwrap();
        assert!((middle[0] - Complex64::new(135.0 + 7.5, 0.0)).norm() < 1e-12);
        // Wrapping from 270° to 360° = 0°: halfway at 315° (and at −45°).
        let wrapped = t.at(1.0, 315f64.to_radians()).unwrap();
        assert!((wrapped[0].re - (0.5 * (270.0 + 0.0) + 10.0)).abs() < 1e-12);
        assert!((t.at(1.0, (-45f64).to_radians()).unwrap()[0] - wrapped[0]).norm() < 1e-12);
        assert!(t.at(0.1, 0.0).is_none() && t.at(2.1, 0.0).is_none());
        assert!(t.at(2.0, 0.0).is_some());
    }

    #[test]
    fn a_heading_below_the_first_of_the_table_wraps_round_from_the_last() {
        // Headings 30°, 120°, 210°, 300°: at 10° (and at 370°, −350°) the table lies between
        // 300° and 30° + 360°, 70° of the 90° from 300°; at 345° halfway.
        let t = table(HeadingSymmetry::None, &[30.0, 120.0, 210.0, 300.0]);
        let value = |heading: f64| t.at(1.0, f64::to_radians(heading)).unwrap()[0].re;
        let (at_300, at_30) = (300.0 + 10.0, 30.0 + 10.0);
        for heading in [10.0, 370.0, -350.0] {
            let expected = at_300 * (20.0 / 90.0) + at_30 * (70.0 / 90.0);
            assert!((value(heading) - expected).abs() < 1e-9, "{heading}°: {} against {expected}", value(heading));
        }
        assert!((value(345.0) - 0.5 * (at_300 + at_30)).abs() < 1e-9);
        assert!((value(30.0) - at_30).abs() < 1e-12 && (value(300.0) - at_300).abs() < 1e-12);
    }

    #[test]
    fn port_starboard_symmetry_mirrors_with_signs() {
        let t = table(HeadingSymmetry::PortStarboard, &[0.0, 45.0, 90.0, 135.0, 180.0]);
        assert_eq!(t.headings().len(), 8);
        let (port, starboard) = (t.at(1.0, 60f64.to_radians()).unwrap(), t.at(1.0, 300f64.to_radians()).unwrap());
        // The mirror y → −y: surge, heave and pitch keep their sign; sway, roll and yaw reverse
        // (written out here, not read from the table's own constant).
        let reversed = [false, true, false, true, false, true];
        for k in 0..6 {
            let expected = if reversed[k] { -port[k] } else { port[k] };
            assert!(port[k].norm() > 0.0 && (starboard[k] - expected).norm() < 1e-12, "{k}");
        }
    }

    #[test]
    fn a_table_that_leaves_half_the_circle_without_headings_is_refused() {
        // Headings 0° to 180° without symmetry: at 270° the motion would be a blend of 180° and
        // 0°, not the beam sea's. Refused, as the WAMIT importer refuses it; declared
        // symmetric, the same headings are the whole circle.
        let half: Vec<f64> = (0..=12).map(|k| 15.0 * k as f64).collect();
        let values = |n: usize| vec![[Complex64::new(1.0, 0.0); 6]; 4 * n];
        let error = RaoTable::new(vec![0.2, 0.5, 1.0, 2.0], &half, values(half.len()), HeadingSymmetry::None).unwrap_err();
        assert!(error.0.contains("no heading between 180° and 0°") && error.0.contains("port-starboard"), "{}", error.0);
        assert!(RaoTable::new(vec![0.2, 0.5, 1.0, 2.0], &half, values(half.len()), HeadingSymmetry::PortStarboard).is_ok());
        // A gap of exactly 90° is taken, a wider one anywhere refused.
        assert!(RaoTable::new(vec![0.2, 0.5, 1.0, 2.0], &[0.0, 90.0, 180.0, 270.0], values(4), HeadingSymmetry::None).is_ok());
        let error = RaoTable::new(vec![0.2, 0.5, 1.0, 2.0], &[0.0, 90.0, 180.0, 200.0], values(4), HeadingSymmetry::None).unwrap_err();
        assert!(error.0.contains("no heading between 200° and 0°"), "{}", error.0);
        let error = RaoTable::new(vec![0.2, 0.5, 1.0, 2.0], &[0.0, 45.0, 180.0], values(3), HeadingSymmetry::PortStarboard).unwrap_err();
        assert!(error.0.contains("no heading between 45° and 180°"), "{}", error.0);
    }

    #[test]
    fn headings_outside_the_declared_range_are_refused() {
        let values = vec![[Complex64::new(0.0, 0.0); 6]; 4];
        let error = RaoTable::new(vec![0.2, 0.5], &[0.0, 200.0], values.clone(), HeadingSymmetry::PortStarboard).unwrap_err();
        assert!(error.0.contains("heading 200° is outside [0, 180]"), "{}", error.0);
        assert!(RaoTable::new(vec![0.2, 0.5], &[0.0, 360.0], values, HeadingSymmetry::None).unwrap_err().0.contains("outside [0, 360)"));
    }
}
