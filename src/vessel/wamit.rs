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

/// Reads WAMIT `.4` text (`file` names it in errors) into a vessel.
pub fn import_wamit(file: &str, text: &str, settings: &WamitImport) -> Result<(Vessel, usize), VesselError> {
    let error = |line: usize, message: String| VesselError { file: file.to_owned(), line, message };
    if !(settings.ulen.is_finite() && settings.ulen > 0.0) {
        return Err(error(0, format!("ULEN must be a positive length in m, found {}", settings.ulen)));
    }
    // (heading in millidegrees, frequency bits) → the six RAOs, each set once.
    let mut nodes: BTreeMap<(i64, u64), [Option<Complex64>; 6]> = BTreeMap::new();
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
        let (re, im) = (value(5, "Re")?, value(6, "Im")?);
        if period <= 0.0 {
            limits_left_out += 1;
            continue;
        }
        let scale = if mode >= 4 { 1.0 / settings.ulen } else { 1.0 };
        let omega = std::f64::consts::TAU / period;
        let heading = heading.rem_euclid(360.0);
        let key = ((heading * 1000.0).round() as i64, omega.to_bits());
        let slot = &mut nodes.entry(key).or_insert([None; 6])[mode - 1];
        if slot.is_some() {
            return Err(error(number, format!("period {period} s, heading {heading}°, mode {mode} appears twice")));
        }
        *slot = Some(Complex64::new(re, im) * scale);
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
                *value = node.and_then(|n| n[mode]).ok_or_else(|| {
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
