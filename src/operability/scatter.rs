//! Wave scatter tables: how often each sea state (Hs × period) occurs at a site, read from a CSV
//! file whose `#` lines cite its source.

use std::path::Path;

use crate::machine::read_text_file;
use crate::machine::readable_number;
use crate::sea::{dnv_gamma, MAX_HS, MIN_HS};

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

/// Tz/Tp of a JONSWAP spectrum of peak enhancement γ (DNV-RP-C205 §3.5.5.4), for γ from 1 to 7
/// (the range a study and a spectrum take, [`crate::sea::MAX_PEAK_ENHANCEMENT`]): there it is the
/// spectrum's own 2π·√(m₀/m₂)/Tp to 0.2 %; beyond it departs fast (3 % at 10, 30 % at 15).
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

/// The longest period a scatter table's column may give (s): longer than any wind sea or swell
/// (the longest ocean swells run about 25–30 s).
pub const MAX_PERIOD: f64 = 60.0;

/// The most bins a scatter table may hold (Hs rows × period columns). Published tables hold a
/// few hundred (IACS's North Atlantic 15 × 17); a larger one is a mistake that would run for
/// hours, so it is refused with its size rather than started.
pub const MAX_BINS: usize = 10_000;

impl Scatter {
    /// Reads the table at `path`: `#` lines (the citation), a header `hs,<period>,<period>,…`,
    /// one row per Hs bin. Errors name the file, the line and the value.
    pub fn load(path: &Path, kind: ScatterPeriods) -> Result<Scatter, (usize, String)> {
        let text = read_text_file(path, 16 << 20).map_err(|e| (0, e))?;
        Scatter::from_text(&text, kind)
    }

    /// The table in `text`, as [`Scatter::load`] reads a file's: errors give the line (0 for
    /// the whole table) and the message.
    pub fn from_text(text: &str, kind: ScatterPeriods) -> Result<Scatter, (usize, String)> {
        // A byte order mark, as spreadsheet programs write one, is not part of the header.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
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
        match fields.next() {
            Some("hs") => {}
            first => {
                let found = first.unwrap_or("").chars().take(40).collect::<String>();
                return Err((*header_line, format!("the header starts with `hs`, then one period (s) per column; found `{}`", found.escape_debug())));
            }
        }
        let number = |line: usize, text: &str, what: &str| -> Result<f64, (usize, String)> {
            let shown: String = text.chars().take(40).collect();
            text.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or((line, format!("{what} `{}` is not a finite number", shown.escape_debug())))
        };
        let periods = fields.map(|f| number(*header_line, f, "period")).collect::<Result<Vec<f64>, _>>()?;
        if periods.is_empty() || periods.iter().any(|p| *p <= 0.0) || periods.windows(2).any(|w| w[1] <= w[0]) {
            let shown: Vec<String> = periods.iter().map(|p| readable_number(*p)).collect();
            return Err((*header_line, format!("the periods [{}] s must be positive and increasing", shown.join(", "))));
        }
        if let Some(long) = periods.iter().find(|p| **p > MAX_PERIOD) {
            return Err((*header_line, format!("period {} s is longer than {MAX_PERIOD} s, longer than any sea or swell", readable_number(*long))));
        }
        if body.len().saturating_mul(periods.len()) > MAX_BINS {
            return Err((
                0,
                format!("{} Hs rows × {} periods make {} bins, more than the {MAX_BINS} a table may hold (published tables hold a few hundred)", body.len(), periods.len(), body.len() * periods.len()),
            ));
        }
        let (mut hs, mut occurrence) = (Vec::new(), Vec::new());
        for (line, row) in body {
            let values: Vec<&str> = row.split(',').map(str::trim).collect();
            if values.len() != periods.len() + 1 {
                return Err((*line, format!("{} values where the header has {} (hs and {} periods)", values.len(), periods.len() + 1, periods.len())));
            }
            let h = number(*line, values[0], "hs")?;
            if h <= 0.0 || hs.last().is_some_and(|last| h <= *last) {
                return Err((*line, format!("hs = {} m: the Hs column must be positive and increasing", readable_number(h))));
            }
            if !(MIN_HS..=MAX_HS).contains(&h) {
                return Err((*line, format!("hs = {} m: a sea's Hs is from {MIN_HS} m to {MAX_HS} m", readable_number(h))));
            }
            let cells = values[1..].iter().map(|v| number(*line, v, "occurrence")).collect::<Result<Vec<f64>, _>>()?;
            if let Some((j, negative)) = cells.iter().enumerate().find(|(_, c)| **c < 0.0) {
                return Err((*line, format!("occurrence {} at period {} s is negative", readable_number(*negative), readable_number(periods[j]))));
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
        // Against the spectrum's own moments (a trapezoid sum of its density, m₂'s ω⁻³ tail in
        // closed form) over the whole γ range taken.
        for gamma in [1.0, 2.0, 3.3, 5.0, 7.0] {
            let s = crate::sea::Spectrum::new(crate::sea::SpectrumKind::Jonswap, 1.0, 10.0, Some(gamma)).unwrap();
            let wp = s.peak_frequency();
            let (low, high, n) = (0.2 * wp, 60.0 * wp, 600_000);
            let h = (high - low) / n as f64;
            let (mut m0, mut m2) = (0.0, 0.0);
            for i in 0..=n {
                let w = low + i as f64 * h;
                let weight = if i == 0 || i == n { 0.5 } else { 1.0 } * h;
                m0 += weight * s.density(w);
                m2 += weight * s.density(w) * w * w;
            }
            m2 += s.density(high) * high.powi(5) / (2.0 * high * high);
            let moments = std::f64::consts::TAU * (m0 / m2).sqrt() / s.tp;
            assert!((zero_crossing_over_peak(gamma) / moments - 1.0).abs() < 2.5e-3, "γ = {gamma}: {} against {moments}", zero_crossing_over_peak(gamma));
        }
        assert!((tp * zero_crossing_over_peak(dnv_gamma(2.0, tp)) - 6.0).abs() < 1e-9);
    }
}
