//! Wave scatter tables: how often each sea state (Hs × period) occurs at a site, read from a CSV
//! file whose `#` lines cite its source.

use std::path::Path;

use crate::machine::read_text_file;
use crate::sea::dnv_gamma;

/// What the table's periods are.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ScatterPeriods {
    /// Peak periods Tp (s).
    Peak,
    /// Zero-crossing periods Tz (s), converted to Tp for the spectrum (DNV-RP-C205 §3.5.5.4).
    ZeroCrossing,
}

/// A scatter table: occurrences (counts or probabilities) of Hs bins × period bins.
#[derive(Clone, Debug, PartialEq)]
pub struct Scatter {
    /// Bin centres: Hs (m), increasing, and the periods (s) as the file gives them, increasing.
    pub hs: Vec<f64>,
    pub periods: Vec<f64>,
    pub kind: ScatterPeriods,
    /// Occurrence of (Hs i, period j) in `occurrence[i][j]`, not negative.
    pub occurrence: Vec<Vec<f64>>,
    /// The `#` lines at the top: the table's source.
    pub citation: String,
}

/// Tz/Tp of a JONSWAP spectrum of peak enhancement γ (DNV-RP-C205 §3.5.5.4).
pub fn zero_crossing_over_peak(gamma: f64) -> f64 {
    0.6673 + 0.05037 * gamma - 0.006230 * gamma * gamma + 0.0003341 * gamma * gamma * gamma
}

/// Tp (s) of a sea of `hs` (m) and zero-crossing period `tz` (s): with `gamma` when the study
/// gives it, else with DNV's γ of the Tp found (iterated to its fixed point).
pub fn peak_period(hs: f64, tz: f64, gamma: Option<f64>) -> f64 {
    match gamma {
        Some(g) => tz / zero_crossing_over_peak(g),
        None => {
            let mut tp = tz / zero_crossing_over_peak(1.0);
            for _ in 0..50 {
                tp = tz / zero_crossing_over_peak(dnv_gamma(hs, tp));
            }
            tp
        }
    }
}

impl Scatter {
    /// Reads the table at `path`: `#` lines (the citation), a header `hs,<period>,<period>,…`,
    /// one row per Hs bin. Errors name the file, the line and the value.
    pub fn load(path: &Path, kind: ScatterPeriods) -> Result<Scatter, (usize, String)> {
        let text = read_text_file(path, 16 << 20).map_err(|e| (0, e))?;
        let mut citation = Vec::new();
        let mut rows = Vec::new();
        for (index, line) in text.lines().enumerate() {
            let trimmed = line.trim();
            if let Some(comment) = trimmed.strip_prefix('#') {
                if rows.is_empty() {
                    citation.push(comment.trim().to_owned());
                }
                continue;
            }
            if !trimmed.is_empty() {
                rows.push((index + 1, trimmed));
            }
        }
        let Some(((header_line, header), body)) = rows.split_first() else { return Err((0, "no header `hs,<period>,…`".to_owned())) };
        let mut fields = header.split(',').map(str::trim);
        if fields.next() != Some("hs") {
            return Err((*header_line, "the header starts with `hs`, then one period (s) per column".to_owned()));
        }
        let number = |line: usize, text: &str, what: &str| -> Result<f64, (usize, String)> {
            text.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or((line, format!("{what} `{text}` is not a finite number")))
        };
        let periods = fields.map(|f| number(*header_line, f, "period")).collect::<Result<Vec<f64>, _>>()?;
        if periods.is_empty() || periods.iter().any(|p| *p <= 0.0) || periods.windows(2).any(|w| w[1] <= w[0]) {
            return Err((*header_line, format!("the periods {periods:?} s must be positive and increasing")));
        }
        let (mut hs, mut occurrence) = (Vec::new(), Vec::new());
        for (line, row) in body {
            let values: Vec<&str> = row.split(',').map(str::trim).collect();
            if values.len() != periods.len() + 1 {
                return Err((*line, format!("{} values where the header has {} (hs and {} periods)", values.len(), periods.len() + 1, periods.len())));
            }
            let h = number(*line, values[0], "hs")?;
            if h <= 0.0 || hs.last().is_some_and(|last| h <= *last) {
                return Err((*line, format!("hs = {h} m: the Hs column must be positive and increasing")));
            }
            let cells = values[1..].iter().map(|v| number(*line, v, "occurrence")).collect::<Result<Vec<f64>, _>>()?;
            if let Some((j, negative)) = cells.iter().enumerate().find(|(_, c)| **c < 0.0) {
                return Err((*line, format!("occurrence {negative} at period {} s is negative", periods[j])));
            }
            hs.push(h);
            occurrence.push(cells);
        }
        let total: f64 = occurrence.iter().flatten().sum();
        if !(total > 0.0 && total.is_finite()) {
            return Err((0, format!("the occurrences sum to {total}: a scatter table needs a positive total")));
        }
        Ok(Scatter { hs, periods, kind, occurrence, citation: citation.join("\n") })
    }

    /// The sum of every occurrence.
    pub fn total(&self) -> f64 {
        self.occurrence.iter().flatten().sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tp_over_tz_is_dnvs() {
        // Pierson–Moskowitz: Tp = 1.4049·Tz; JONSWAP γ = 3.3: Tp = 1.2859·Tz (DNV-RP-C205).
        assert!((1.0 / zero_crossing_over_peak(1.0) - 1.4049).abs() < 1e-4);
        assert!((1.0 / zero_crossing_over_peak(3.3) - 1.2859).abs() < 1e-4);
        let tp = peak_period(2.0, 6.0, None);
        assert!((tp * zero_crossing_over_peak(dnv_gamma(2.0, tp)) - 6.0).abs() < 1e-9);
    }
}
