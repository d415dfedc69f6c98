//! Import of WAMIT's motion RAO file (`.4`) into a vessel in this project's conventions.
//!
//! WAMIT (User Manual, chapter 4 "Description of output", motions file `.4`) writes one line per
//! period, heading and mode: `PER BETA I |ξ| arg ξ Re ξ Im ξ`, with
//! - PER the wave period (s); PER = 0 is the infinite-frequency limit and PER < 0 the
//!   zero-frequency one (neither is a wave: both are left out and counted);
//! - BETA the direction of propagation (degrees) from the body's x axis towards y, as here;
//! - ξ non-dimensional: ξ_i / (A / L^n) with A the wave amplitude, L the length scale `ULEN` of
//!   the run and n = 0 for the translations (I = 1, 2, 3), n = 1 for the rotations (4, 5, 6), so
//!   a rotation in rad per metre of wave is ξ / ULEN (the file does not say its ULEN: the import
//!   requires it);
//! - time dependence Re(ξ·e^{iωt}) and the phase relative to the incident wave's elevation at the
//!   origin, so arg ξ is a lead, as here;
//! - axes: WAMIT's body system with z up and the origin in the calm waterline plane; with x
//!   towards the bow, y is to port, as here.
//!
//! So the conversion is ω = 2π/PER and a division of the rotations by ULEN; the long-wave checks
//! (heave → 1, pitch → k) are what catch a wrong scale.

use std::collections::BTreeMap;

use rustfft::num_complex::Complex64;

use super::file::{Vessel, VesselError, WaterDepth};
use super::rao_table::{HeadingSymmetry, RaoTable};

/// What the import needs besides the file.
#[derive(Clone, Debug, PartialEq)]
pub struct WamitImport {
    pub name: String,
    /// WAMIT's length scale ULEN (m) of the run that wrote the file.
    pub ulen: f64,
    /// Whether the hull is symmetric about its centre plane (the file then may give headings in
    /// [0°, 180°] only).
    pub port_starboard_symmetric: bool,
    /// The RAO reference point in the hull's coordinates (m), for the record.
    pub reference_point: [f64; 3],
    pub water_depth: WaterDepth,
}

/// One RAO as a line of the file gave it.
#[derive(Clone, Copy, Debug)]
struct RaoLine {
    /// In this project's units (rotations divided by ULEN).
    rao: Complex64,
    /// The heading as the line wrote it (degrees).
    heading: f64,
    /// The line's number in the file.
    line: usize,
}

/// The relative precision a `.4` file's numbers carry at the least (WAMIT writes seven
/// significant digits; a file rounded to four still passes).
const WRITTEN_PRECISION: f64 = 1e-3;

/// Checks a line's |ξ| and phase (degrees) against its Re and Im, which the import reads: a
/// file whose four numbers disagree (a column shifted, a phase in radians) is not read as if it
/// were right. The phase is checked where |ξ| is large enough for it to be written to a tenth
/// of a degree.
fn check_polar_against_cartesian(modulus: f64, phase_deg: f64, re: f64, im: f64) -> Result<(), String> {
    let norm = re.hypot(im);
    let scale = modulus.abs().max(norm);
    if (modulus - norm).abs() > WRITTEN_PRECISION * scale + 1e-12 {
        return Err(format!("|ξ| = {modulus} but Re and Im ({re}, {im}) give {norm}: the line's columns disagree"));
    }
    if norm > 1e-12 && scale > 0.0 {
        let phase = im.atan2(re).to_degrees();
        let difference = (phase_deg - phase + 180.0).rem_euclid(360.0) - 180.0;
        // The angle a rounding of Re and Im can turn, plus the phase's own rounding.
        let tolerance = (WRITTEN_PRECISION * scale / norm).min(1.0).asin().to_degrees() + 0.05;
        if difference.abs() > tolerance {
            return Err(format!(
                "phase {phase_deg}° but Re and Im ({re}, {im}) give {phase:.3}°: the line's columns disagree (WAMIT writes the phase in degrees)"
            ));
        }
    }
    Ok(())
}

/// Reads WAMIT `.4` text (`file` names it in errors) into a vessel.
pub fn import_wamit(file: &str, text: &str, settings: &WamitImport) -> Result<(Vessel, usize), VesselError> {
    let error = |line: usize, message: String| VesselError { file: file.to_owned(), line, message };
    if !(settings.ulen.is_finite() && settings.ulen > 0.0) {
        return Err(error(0, format!("ULEN must be a positive length in m, found {}", crate::machine::readable_number(settings.ulen))));
    }
    // (heading in millidegrees folded into [0, 360 000), frequency bits) → the six RAOs, each
    // set once (or twice, agreeing, by two names of one heading).
    let mut nodes: BTreeMap<(i64, u64), [Option<RaoLine>; 6]> = BTreeMap::new();
    let mut limits_left_out = 0;
    for (index, line) in text.lines().enumerate() {
        let number = index + 1;
        let fields: Vec<&str> = line.split_whitespace().collect();
        if fields.is_empty() {
            continue;
        }
        if fields.len() != 7 {
            return Err(error(number, format!("{} fields where a motion line has 7 (PER BETA I |ξ| phase Re Im)", fields.len())));
        }
        let value = |k: usize, name: &str| -> Result<f64, VesselError> {
            match fields[k].parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                _ => Err(error(number, format!("{name} `{}` is not a finite number", fields[k]))),
            }
        };
        let period = value(0, "PER")?;
        let heading = value(1, "BETA")?;
        let mode = fields[2].parse::<usize>().map_err(|_| error(number, format!("mode I `{}` is not 1 to 6", fields[2])))?;
        if !(1..=6).contains(&mode) {
            return Err(error(number, format!("mode I = {mode}: one body's six modes (1 to 6) are imported; a multi-body or generalised-mode file is not")));
        }
        let (modulus, phase_deg, re, im) = (value(3, "|ξ|")?, value(4, "phase")?, value(5, "Re")?, value(6, "Im")?);
        check_polar_against_cartesian(modulus, phase_deg, re, im).map_err(|message| error(number, message))?;
        if period <= 0.0 {
            limits_left_out += 1;
            continue;
        }
        let scale = if mode >= 4 { 1.0 / settings.ulen } else { 1.0 };
        let omega = std::f64::consts::TAU / period;
        // Headings folded into [0°, 360°): −180° and 180°, −90° and 270° are one heading each.
        let folded = heading.rem_euclid(360.0);
        let key = (((folded * 1000.0).round() as i64).rem_euclid(360_000), omega.to_bits());
        let slot = &mut nodes.entry(key).or_insert([None; 6])[mode - 1];
        let rao = Complex64::new(re, im) * scale;
        match slot {
            None => *slot = Some(RaoLine { rao, heading, line: number }),
            // The same heading written twice (−180° and 180°, a common WAMIT setup): the same
            // wave, so the two lines must agree to the file's precision.
            Some(first) if first.heading != heading => {
                let tolerance = 1e-4 * first.rao.norm().max(rao.norm()) + 1e-9;
                if (first.rao - rao).norm() > tolerance {
                    return Err(error(
                        number,
                        format!(
                            "period {period} s, mode {mode}: heading {heading}° is heading {}° of line {} (the same heading), and their RAOs differ ({} against {})",
                            first.heading, first.line, rao, first.rao
                        ),
                    ));
                }
            }
            Some(first) => {
                return Err(error(number, format!("period {period} s, heading {heading}°, mode {mode} appears twice (first on line {})", first.line)));
            }
        }
    }
    let mut headings: Vec<i64> = nodes.keys().map(|(h, _)| *h).collect();
    headings.dedup();
    let mut frequencies: Vec<f64> = nodes.keys().map(|(_, w)| f64::from_bits(*w)).collect();
    frequencies.sort_by(f64::total_cmp);
    frequencies.dedup();
    if headings.is_empty() {
        return Err(error(0, "no motion lines at a finite, positive period".to_owned()));
    }
    let only_half = headings.iter().all(|&h| h <= 180_000);
    let symmetry = match (settings.port_starboard_symmetric, only_half) {
        (true, true) => HeadingSymmetry::PortStarboard,
        (true, false) => return Err(error(0, "headings beyond 180° with port–starboard symmetry declared: give the file's headings in [0°, 180°], or import without the symmetry".to_owned())),
        (false, true) if headings.len() > 1 && *headings.last().unwrap() <= 180_000 => {
            return Err(error(0, "the headings cover only 0° to 180°: declare the hull port–starboard symmetric (--port-starboard-symmetric), or give the full circle".to_owned()));
        }
        (false, _) => HeadingSymmetry::None,
    };
    let mut values = Vec::with_capacity(headings.len() * frequencies.len());
    for &heading in &headings {
        for &omega in &frequencies {
            let node = nodes.get(&(heading, omega.to_bits()));
            let mut h = [Complex64::new(0.0, 0.0); 6];
            for (mode, value) in h.iter_mut().enumerate() {
                *value = node.and_then(|n| n[mode]).map(|line| line.rao).ok_or_else(|| {
                    error(0, format!("no line for period {} s, heading {}°, mode {}: the table must be complete", std::f64::consts::TAU / omega, heading as f64 / 1000.0, mode + 1))
                })?;
            }
            values.push(h);
        }
    }
    let degrees: Vec<f64> = headings.iter().map(|h| *h as f64 / 1000.0).collect();
    let table = RaoTable::new(frequencies, &degrees, values, symmetry).map_err(|e| error(0, e.0))?;
    let vessel = Vessel {
        name: settings.name.clone(),
        description: String::new(),
        source: format!("WAMIT .4 file {file}, imported with ULEN = {} m (rotations divided by it)", settings.ulen),
        reference_point: settings.reference_point,
        water_depth: settings.water_depth,
        symmetry,
        table,
    };
    Ok((vessel, limits_left_out))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_phase_off_by_more_than_its_rounding_is_refused_and_within_it_taken() {
        // |ξ| = 1 at 40°: Re and Im rounded to 1e-3 of |ξ| turn it by at most 0.057°, and the
        // phase's own rounding adds 0.05°. A phase 0.08° off is taken; 0.2° off, or one given
        // in radians, is refused.
        let theta: f64 = 40.0;
        let (re, im) = (theta.to_radians().cos(), theta.to_radians().sin());
        assert!(check_polar_against_cartesian(1.0, theta, re, im).is_ok());
        assert!(check_polar_against_cartesian(1.0, theta + 0.08, re, im).is_ok());
        assert!(check_polar_against_cartesian(1.0, theta - 0.08, re, im).is_ok());
        assert!(check_polar_against_cartesian(1.0, theta + 0.2, re, im).unwrap_err().contains("phase"));
        assert!(check_polar_against_cartesian(1.0, theta - 0.2, re, im).unwrap_err().contains("phase"));
        assert!(check_polar_against_cartesian(1.0, theta.to_radians(), re, im).is_err());
        // The same phase a turn away is the same phase.
        assert!(check_polar_against_cartesian(1.0, theta - 360.0, re, im).is_ok());
        // |ξ| within 1e-3 of √(Re² + Im²) is taken, beyond refused.
        assert!(check_polar_against_cartesian(1.0009, theta, re, im).is_ok());
        assert!(check_polar_against_cartesian(1.0011, theta, re, im).unwrap_err().contains("|ξ|"));
        // A small RAO's numbers carry the same relative precision (WAMIT's E format): the same
        // tolerance in degrees.
        let (small_re, small_im) = (1e-4 * re, 1e-4 * im);
        assert!(check_polar_against_cartesian(1e-4, theta + 0.08, small_re, small_im).is_ok());
        assert!(check_polar_against_cartesian(1e-4, theta + 0.2, small_re, small_im).is_err());
    }

    #[test]
    fn a_line_given_twice_under_one_heading_is_refused_and_under_its_other_name_must_agree() {
        let settings = WamitImport { name: "hull".to_owned(), ulen: 1.0, port_starboard_symmetric: false, reference_point: [0.0; 3], water_depth: WaterDepth::Infinite };
        let line = |heading: f64, re: f64| format!("10.0 {heading} 3 {re} 0.0 {re} 0.0\n");
        let twice = line(90.0, 1.0) + &line(90.0, 1.0);
        let error = import_wamit("h.4", &twice, &settings).unwrap_err().to_string();
        assert!(error.contains("h.4:2") && error.contains("appears twice (first on line 1)"), "{error}");
        // −180° and 180° agreeing are one heading (the rest of the table is missing here, which
        // is refused for that reason, not for the repeat); disagreeing, refused for the repeat.
        let agreeing = line(-180.0, 1.0) + &line(180.0, 1.0);
        let error = import_wamit("h.4", &agreeing, &settings).unwrap_err().to_string();
        assert!(!error.contains("twice") && !error.contains("differ"), "{error}");
        let differing = line(-180.0, 1.0) + &line(180.0, 2.0);
        let error = import_wamit("h.4", &differing, &settings).unwrap_err().to_string();
        assert!(error.contains("h.4:2") && error.contains("their RAOs differ"), "{error}");
    }

    #[test]
    fn a_length_scale_that_is_not_a_positive_length_is_refused() {
        let settings = |ulen: f64| WamitImport { name: "hull".to_owned(), ulen, port_starboard_symmetric: false, reference_point: [0.0; 3], water_depth: WaterDepth::Infinite };
        for ulen in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let error = import_wamit("h.4", "", &settings(ulen)).unwrap_err().to_string();
            assert!(error.contains("ULEN must be a positive length"), "{ulen}: {error}");
        }
        // A positive ULEN goes on to the file (which, empty, has no motion lines).
        assert!(import_wamit("h.4", "", &settings(1.0)).unwrap_err().to_string().contains("no motion lines"));
    }
}
