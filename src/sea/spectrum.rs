//! Wave spectra: JONSWAP as DNV-RP-C205 (2021) §3.5.5 gives it, and Pierson–Moskowitz (JONSWAP
//! with γ = 1). Densities in m²·s/rad over the angular frequency ω (rad/s).

use std::f64::consts::TAU;

use thiserror::Error;

/// A spectrum's family, as a scenario names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpectrumKind {
    Jonswap,
    PiersonMoskowitz,
}

impl SpectrumKind {
    pub fn name(self) -> &'static str {
        match self {
            SpectrumKind::Jonswap => "jonswap",
            SpectrumKind::PiersonMoskowitz => "pierson-moskowitz",
        }
    }
}

impl std::str::FromStr for SpectrumKind {
    type Err = String;

    fn from_str(name: &str) -> Result<SpectrumKind, String> {
        match name {
            "jonswap" => Ok(SpectrumKind::Jonswap),
            "pierson-moskowitz" => Ok(SpectrumKind::PiersonMoskowitz),
            _ => Err(format!("unknown spectrum `{name}`: use `jonswap` or `pierson-moskowitz`")),
        }
    }
}

/// A sea state that no spectrum describes.
#[derive(Debug, Error, PartialEq)]
pub enum SpectrumError {
    /// Hs outside [[`MIN_HS`], [`MAX_HS`]].
    #[error("`hs` must be from 0.001 m to 30 m, found {}", crate::machine::readable_number(*.0))]
    Height(f64),
    #[error("`tp` must be positive and finite, found {}", crate::machine::readable_number(*.0))]
    Period(f64),
    /// γ outside [1, [`MAX_PEAK_ENHANCEMENT`]].
    #[error("`gamma` must be from 1 (Pierson–Moskowitz) to 7, found {}: DNV-RP-C205's JONSWAP holds there (beyond 7 its normalisation 1 − 0.287·ln γ no longer gives the spectrum its Hs, and its Tz/Tp no longer holds)", crate::machine::readable_number(*.0))]
    PeakEnhancement(f64),
    #[error("`gamma` is JONSWAP's: a Pierson–Moskowitz spectrum has γ = 1")]
    GammaForPiersonMoskowitz,
    /// Steeper than a wave can be: Hs above a seventh of the peak's deep-water wavelength.
    #[error("hs = {} m at tp = {} s is steeper than waves break (hs / wavelength = {} at the peak, above 1/7): tp must be at least {} s", readable(*hs), readable(*tp), rounded(*steepness, 3), rounded(*min_tp, 2))]
    Breaking { hs: f64, tp: f64, steepness: f64, min_tp: f64 },
}

/// The largest JONSWAP peak enhancement γ taken: DNV-RP-C205 §3.5.5 gives JONSWAP for
/// 1 ≤ γ ≤ 7. Its normalisation A_γ = 1 − 0.287·ln γ keeps m₀ within 1.8 % of Hs²/16 up to 7 and
/// collapses beyond (at γ = 30 the spectrum's own Hs is 0.37 of the one asked), and its Tz/Tp
/// polynomial ([`crate::operability::zero_crossing_over_peak`]) holds to 0.2 % up to 7 and is 30 %
/// off at 15: beyond 7 a sea state is refused rather than given the wrong energy.
pub const MAX_PEAK_ENHANCEMENT: f64 = 7.0;

/// Checks a JONSWAP peak enhancement γ: finite, from 1 to [`MAX_PEAK_ENHANCEMENT`].
pub fn check_peak_enhancement(gamma: f64) -> Result<f64, SpectrumError> {
    if gamma.is_finite() && (1.0..=MAX_PEAK_ENHANCEMENT).contains(&gamma) {
        Ok(gamma)
    } else {
        Err(SpectrumError::PeakEnhancement(gamma))
    }
}

/// The smallest significant wave height taken (m): a millimetre, far below any sea a gangway
/// feels, and far above the heights whose energy Hs²/16 underflows.
pub const MIN_HS: f64 = 1e-3;

/// The largest significant wave height taken (m): above the largest seas on record (an Hs of
/// about 19 m), so a larger one is a typing error, not a sea.
pub const MAX_HS: f64 = 30.0;

/// `x` as [`crate::machine::readable_number`] writes it.
fn readable(x: f64) -> String {
    crate::machine::readable_number(x)
}

/// `x` to `decimals` decimals while that is short, else as [`readable`] writes it (1e160, not
/// 160 digits).
fn rounded(x: f64, decimals: usize) -> String {
    if x.is_finite() && x.abs() < 1e15 {
        format!("{x:.decimals$}")
    } else {
        readable(x)
    }
}

/// Gravity used for wavelengths (m/s²).
const GRAVITY: f64 = 9.81;

/// DNV-RP-C205's rule for JONSWAP's peak enhancement γ from Tp/√Hs (Tp in s, Hs in m): 5 up to
/// 3.6, exp(5.75 − 1.15·Tp/√Hs) up to 5, 1 beyond.
pub fn dnv_gamma(hs: f64, tp: f64) -> f64 {
    let ratio = tp / hs.sqrt();
    if ratio <= 3.6 {
        5.0
    } else if ratio < 5.0 {
        (5.75 - 1.15 * ratio).exp()
    } else {
        1.0
    }
}

/// The energy of a spectrum below each frequency ([`Spectrum::cumulative_energy`]).
#[derive(Clone, Debug)]
pub struct CumulativeEnergy {
    /// First frequency (rad/s) and step (rad/s) of the table.
    start: f64,
    step: f64,
    /// Energy (m²) below `start + i·step`.
    cumulative: Vec<f64>,
    /// m₀ (m²).
    pub total: f64,
}

impl CumulativeEnergy {
    /// Energy (m²) below `omega` (rad/s), linear between the table's points.
    pub fn below(&self, omega: f64) -> f64 {
        let position = (omega - self.start) / self.step;
        if position <= 0.0 {
            return 0.0;
        }
        let i = position.floor() as usize;
        if i + 1 >= self.cumulative.len() {
            // Beyond the table, the closed-form ω⁻⁵ tail: E(∞) − E(ω) ∝ ω⁻⁴.
            let end = self.start + (self.cumulative.len() - 1) as f64 * self.step;
            let tail = self.total - self.cumulative[self.cumulative.len() - 1];
            return self.total - tail * (end / omega).powi(4);
        }
        let u = position - i as f64;
        self.cumulative[i] * (1.0 - u) + self.cumulative[i + 1] * u
    }

    /// The frequency (rad/s) below which lies `fraction` (in (0, 1)) of m₀.
    pub fn quantile(&self, fraction: f64) -> f64 {
        let target = fraction * self.total;
        let last = self.cumulative.len() - 1;
        if target >= self.cumulative[last] {
            let end = self.start + last as f64 * self.step;
            let tail = self.total - self.cumulative[last];
            return end * (tail / (self.total - target)).powf(0.25);
        }
        let i = self.cumulative.partition_point(|&e| e < target).max(1);
        let (low, high) = (self.cumulative[i - 1], self.cumulative[i]);
        let u = if high > low { (target - low) / (high - low) } else { 0.0 };
        self.start + (i as f64 - 1.0 + u) * self.step
    }
}

/// A wave spectrum S(ω).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spectrum {
    pub kind: SpectrumKind,
    /// Significant wave height Hs (m), the spectrum's parameter.
    pub hs: f64,
    /// Peak period Tp (s).
    pub tp: f64,
    /// Peak enhancement γ (1 for Pierson–Moskowitz).
    pub gamma: f64,
}

impl Spectrum {
    /// The spectrum of `kind` for `hs` (m), `tp` (s) and, for JONSWAP, `gamma` (DNV's rule when
    /// absent).
    pub fn new(kind: SpectrumKind, hs: f64, tp: f64, gamma: Option<f64>) -> Result<Spectrum, SpectrumError> {
        if !(MIN_HS..=MAX_HS).contains(&hs) {
            return Err(SpectrumError::Height(hs));
        }
        if !(tp.is_finite() && tp > 0.0) {
            return Err(SpectrumError::Period(tp));
        }
        let wavelength = GRAVITY * tp * tp / TAU;
        if hs / wavelength > 1.0 / 7.0 {
            let min_tp = (7.0 * hs * TAU / GRAVITY).sqrt();
            return Err(SpectrumError::Breaking { hs, tp, steepness: hs / wavelength, min_tp });
        }
        let gamma = match (kind, gamma) {
            (SpectrumKind::PiersonMoskowitz, Some(_)) => return Err(SpectrumError::GammaForPiersonMoskowitz),
            (SpectrumKind::PiersonMoskowitz, None) => 1.0,
            (SpectrumKind::Jonswap, Some(g)) => check_peak_enhancement(g)?,
            (SpectrumKind::Jonswap, None) => dnv_gamma(hs, tp),
        };
        Ok(Spectrum { kind, hs, tp, gamma })
    }

    /// The peak frequency ωp = 2π/Tp (rad/s).
    pub fn peak_frequency(&self) -> f64 {
        TAU / self.tp
    }

    /// The spectral density S(ω) (m²·s/rad) at `omega` (rad/s); zero at and below ω = 0.
    pub fn density(&self, omega: f64) -> f64 {
        if omega <= 0.0 {
            return 0.0;
        }
        let wp = self.peak_frequency();
        let r = wp / omega;
        let r4 = r * r * r * r;
        let pierson_moskowitz = 5.0 / 16.0 * self.hs * self.hs * wp.powi(4) * omega.powi(-5) * (-1.25 * r4).exp();
        if self.gamma == 1.0 {
            return pierson_moskowitz;
        }
        let sigma = if omega <= wp { 0.07 } else { 0.09 };
        let shape = (-0.5 * ((omega - wp) / (sigma * wp)).powi(2)).exp();
        (1.0 - 0.287 * self.gamma.ln()) * pierson_moskowitz * self.gamma.powf(shape)
    }

    /// The energy ∫ S dω (m²) over [0, ω] for `omega` (rad/s).
    pub fn energy_below(&self, omega: f64) -> f64 {
        self.cumulative_energy().below(omega)
    }

    /// The spectrum's zeroth moment m₀ = ∫₀^∞ S dω (m²).
    pub fn zeroth_moment(&self) -> f64 {
        self.cumulative_energy().total
    }

    /// The energy below each frequency, tabulated once: Simpson's rule on steps of ωp/2000 (the peak's
    /// width σ·ωp spans 140 of them) from ωp/5, under which the density is below 1e-300, to
    /// 40·ωp, and beyond in closed form (there S is A_γ·(5/16)·Hs²·ωp⁴·ω⁻⁵ to within 1e-6).
    pub fn cumulative_energy(&self) -> CumulativeEnergy {
        let wp = self.peak_frequency();
        let (start, step, steps) = (0.2 * wp, wp / 2000.0, 79_600);
        let mut cumulative = Vec::with_capacity(steps + 1);
        let (mut total, mut previous) = (0.0, self.density(start));
        cumulative.push(0.0);
        for i in 1..=steps {
            let density = self.density(start + i as f64 * step);
            // Simpson's rule on each step, with the density at its middle.
            total += step / 6.0 * (previous + 4.0 * self.density(start + (i as f64 - 0.5) * step) + density);
            cumulative.push(total);
            previous = density;
        }
        let end = start + steps as f64 * step;
        let a_gamma = if self.gamma == 1.0 { 1.0 } else { 1.0 - 0.287 * self.gamma.ln() };
        let tail = a_gamma * 5.0 / 64.0 * self.hs * self.hs * (wp / end).powi(4);
        CumulativeEnergy { start, step, cumulative, total: total + tail }
    }

    /// What the summary should say when Tp/√Hs is outside the range DNV-RP-C205 recommends the
    /// family for (JONSWAP: 3.6 to 5; Pierson–Moskowitz, a fully developed sea: 5 and above).
    pub fn range_warning(&self) -> Option<String> {
        let ratio = self.tp / self.hs.sqrt();
        match self.kind {
            SpectrumKind::Jonswap if !(3.6..=5.0).contains(&ratio) => Some(format!(
                "Tp/√Hs = {ratio:.2} s/√m is outside 3.6 to 5, where DNV-RP-C205 recommends JONSWAP; the spectrum is used as given"
            )),
            SpectrumKind::PiersonMoskowitz if ratio < 5.0 => Some(format!(
                "Tp/√Hs = {ratio:.2} s/√m is below 5: DNV-RP-C205 describes such a sea by JONSWAP rather than Pierson–Moskowitz; the spectrum is used as given"
            )),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pierson_moskowitz_holds_hs_squared_over_sixteen_and_peaks_at_tp() {
        let s = Spectrum::new(SpectrumKind::PiersonMoskowitz, 2.5, 10.0, None).unwrap();
        // ∫ (5/16)·Hs²·ωp⁴·ω⁻⁵·exp(−1.25(ωp/ω)⁴) dω = Hs²/16 exactly.
        assert!((s.zeroth_moment() / (2.5 * 2.5 / 16.0) - 1.0).abs() < 1e-9, "{}", s.zeroth_moment());
        // Closed form of the energy below ω: Hs²/16·exp(−1.25(ωp/ω)⁴).
        let w = 0.9;
        let closed = 2.5 * 2.5 / 16.0 * (-1.25 * (s.peak_frequency() / w).powi(4)).exp();
        assert!((s.energy_below(w) / closed - 1.0).abs() < 1e-6);
        let energy = s.cumulative_energy();
        assert!((energy.below(energy.quantile(0.3)) / energy.total - 0.3).abs() < 1e-9);
        assert!((energy.below(energy.quantile(0.9999)) / energy.total - 0.9999).abs() < 1e-9);
        let wp = s.peak_frequency();
        assert!(s.density(wp) > s.density(wp * 1.001) && s.density(wp) > s.density(wp * 0.999));
    }

    #[test]
    fn jonswap_follows_dnv_with_its_approximate_normalisation() {
        for gamma in [1.0, 2.0, 3.3, 5.0, 7.0] {
            let s = Spectrum::new(SpectrumKind::Jonswap, 2.0, 8.0, Some(gamma)).unwrap();
            // A_γ is an approximation: m₀ is Hs²/16 to within 0.5 % up to γ = 5, 1.8 % at 7.
            let ratio = s.zeroth_moment() / (2.0 * 2.0 / 16.0);
            let tolerance = if gamma <= 5.0 { 0.005 } else { 0.018 };
            assert!((ratio - 1.0).abs() < tolerance, "γ = {gamma}: m0 ratio {ratio}");
            // The peak enhancement multiplies the density at the peak by γ·A_γ over PM's.
            let pm = Spectrum::new(SpectrumKind::PiersonMoskowitz, 2.0, 8.0, None).unwrap();
            let wp = s.peak_frequency();
            assert!((s.density(wp) / pm.density(wp) - gamma * (1.0 - 0.287 * gamma.ln())).abs() < 1e-12);
        }
    }

    #[test]
    fn the_spectrums_own_hs_is_the_one_asked_within_one_percent_over_the_whole_gamma_range() {
        // m₀ by a plain trapezoid sum of the density on a fine grid (not the cumulative table),
        // against Hs²/16, at γ up to the largest taken.
        for gamma in [1.0, 2.0, 3.3, 5.0, 6.0, 7.0] {
            let s = Spectrum::new(SpectrumKind::Jonswap, 2.5, 9.0, Some(gamma)).unwrap();
            let (low, high, n) = (0.1, 40.0, 400_000);
            let h = (high - low) / n as f64;
            let m0: f64 = (0..=n).map(|i| s.density(low + i as f64 * h) * if i == 0 || i == n { 0.5 } else { 1.0 }).sum::<f64>() * h;
            let hs = 4.0 * m0.sqrt();
            assert!((hs / 2.5 - 1.0).abs() < 0.01, "γ = {gamma}: the spectrum's Hs is {hs} m");
        }
    }

    #[test]
    fn gamma_follows_dnv_rule_when_absent() {
        assert_eq!(dnv_gamma(4.0, 7.0), 5.0); // Tp/√Hs = 3.5
        assert!((dnv_gamma(4.0, 8.0) - (5.75f64 - 1.15 * 4.0).exp()).abs() < 1e-15);
        assert_eq!(dnv_gamma(1.0, 12.0), 1.0);
        assert_eq!(Spectrum::new(SpectrumKind::Jonswap, 1.0, 12.0, None).unwrap().gamma, 1.0);
    }

    #[test]
    fn impossible_sea_states_are_refused() {
        assert_eq!(Spectrum::new(SpectrumKind::Jonswap, 0.0, 8.0, None), Err(SpectrumError::Height(0.0)));
        assert_eq!(Spectrum::new(SpectrumKind::Jonswap, 2.0, -1.0, None), Err(SpectrumError::Period(-1.0)));
        assert!(matches!(Spectrum::new(SpectrumKind::Jonswap, 2.0, f64::NAN, None), Err(SpectrumError::Period(_))));
        assert_eq!(Spectrum::new(SpectrumKind::Jonswap, 2.0, 8.0, Some(0.5)), Err(SpectrumError::PeakEnhancement(0.5)));
        // Beyond DNV's range the normalisation collapses: refused, not given the wrong Hs.
        assert!(Spectrum::new(SpectrumKind::Jonswap, 2.0, 8.0, Some(7.0)).is_ok());
        for gamma in [7.01, 15.0, 30.0, 1e308, f64::INFINITY] {
            let refused = Spectrum::new(SpectrumKind::Jonswap, 2.0, 8.0, Some(gamma)).unwrap_err().to_string();
            assert!(refused.contains("from 1 (Pierson–Moskowitz) to 7"), "{refused}");
        }
        assert!(matches!(Spectrum::new(SpectrumKind::Jonswap, 10.0, 3.0, None), Err(SpectrumError::Breaking { .. })));
        assert!(Spectrum::new(SpectrumKind::Jonswap, 2.5, 7.0, None).unwrap().range_warning().is_none());
        assert!(Spectrum::new(SpectrumKind::Jonswap, 1.0, 12.0, Some(3.3)).unwrap().range_warning().unwrap().contains("outside 3.6 to 5"));
    }
}
