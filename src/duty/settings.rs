//! What a duty analysis is asked for: Wöhler slopes, reference cycles, histogram bins, S–N
//! curves and hydraulic actuators, as a `[duty]` table of a scenario or a settings file of
//! `gangway duty`.
//!
//! ```toml
//! slopes = [3, 4, 5, 10]           # Wöhler slopes m (default)
//! reference_cycles = 3600          # N_ref (default: one cycle per second of the series)
//! bins = 20                        # equal range bins per actuator (default 20)
//! bin_edges = { F4 = [0, 5e3, 1e4, 2e4, 4e4] }      # given bins for some actuators (N or N·m)
//! sn_curves = { F4 = { k = 1e20, m = 3 } }           # N = k·S^(−m): Miner damage
//!
//! [hydraulics]
//! supply_pressure = 2.1e7          # Pa
//! cylinders = { legs = { piston_area = 0.0123, rod_side_area = 0.0080 }, F4 = { piston_area = 0.02, rod_side_area = 0.012 } }
//! motors = { T1 = { displacement = 2e-4 } }          # m³/rad
//! ```
//!
//! `legs` in `cylinders`, `bin_edges` or `sn_curves` stands for every leg of the platform.

use std::collections::BTreeMap;
use std::ops::Range;

use serde::Deserialize;
use toml::Spanned;

use super::fatigue::SnCurve;
use super::power::HydraulicActuator;

/// The Wöhler slopes a duty analysis uses when none are given.
pub const DEFAULT_SLOPES: [f64; 4] = [3.0, 4.0, 5.0, 10.0];

/// Range bins per actuator when none are given.
pub const DEFAULT_BINS: usize = 20;

/// Most bins a histogram may have.
const MAX_BINS: i64 = 10_000;

/// The settings as written.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct DutySpec {
    slopes: Option<Spanned<Vec<f64>>>,
    reference_cycles: Option<Spanned<f64>>,
    bins: Option<Spanned<i64>>,
    #[serde(default)]
    bin_edges: BTreeMap<Spanned<String>, Spanned<Vec<f64>>>,
    #[serde(default)]
    sn_curves: BTreeMap<Spanned<String>, Spanned<SnSpec>>,
    hydraulics: Option<HydraulicsSpec>,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
struct SnSpec {
    k: f64,
    m: f64,
}

#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
struct HydraulicsSpec {
    supply_pressure: Option<Spanned<f64>>,
    #[serde(default)]
    cylinders: BTreeMap<Spanned<String>, Spanned<CylinderSpec>>,
    #[serde(default)]
    motors: BTreeMap<Spanned<String>, Spanned<MotorSpec>>,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
struct CylinderSpec {
    piston_area: f64,
    rod_side_area: f64,
}

#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
struct MotorSpec {
    displacement: f64,
}

/// Checked settings in SI units.
#[derive(Clone, Debug, PartialEq)]
pub struct DutySettings {
    /// Wöhler slopes m, each positive.
    pub slopes: Vec<f64>,
    /// N_ref, or `None` for one cycle per second of the series.
    pub reference_cycles: Option<f64>,
    /// Equal bins per actuator, unless `bin_edges` gives its own.
    pub bins: usize,
    pub bin_edges: BTreeMap<String, Vec<f64>>,
    pub sn_curves: BTreeMap<String, SnCurve>,
    /// Supply pressure (Pa).
    pub supply_pressure: Option<f64>,
    pub hydraulics: BTreeMap<String, HydraulicActuator>,
}

impl Default for DutySettings {
    fn default() -> DutySettings {
        DutySettings {
            slopes: DEFAULT_SLOPES.to_vec(),
            reference_cycles: None,
            bins: DEFAULT_BINS,
            bin_edges: BTreeMap::new(),
            sn_curves: BTreeMap::new(),
            supply_pressure: None,
            hydraulics: BTreeMap::new(),
        }
    }
}

/// An error at a place of the settings' text, in the caller's error type.
pub type Place<'p, E> = &'p dyn Fn(Range<usize>, String) -> E;

impl DutySettings {
    /// Checks `spec` (written under `prefix`, `duty.` in a scenario) for actuators named `actuators`
    /// (`legs` standing for those in `legs`); `place` turns a message at a span into an error.
    pub fn check<E>(spec: &DutySpec, prefix: &str, actuators: &[&str], legs: &[&str], place: Place<E>) -> Result<DutySettings, E> {
        let checker = Checker { prefix, actuators, legs, place };
        let mut settings = DutySettings::default();
        checker.counting(spec, &mut settings)?;
        checker.per_actuator(spec, &mut settings)?;
        if let Some(hydraulics) = &spec.hydraulics {
            checker.hydraulics(hydraulics, &mut settings)?;
        }
        Ok(settings)
    }
}

/// Checks the parts of a `[duty]` table, placing each error at its key.
struct Checker<'c, E> {
    prefix: &'c str,
    actuators: &'c [&'c str],
    legs: &'c [&'c str],
    place: Place<'c, E>,
}

impl<E> Checker<'_, E> {
    fn error(&self, span: Range<usize>, message: String) -> E {
        (self.place)(span, message)
    }

    /// `value` when it is positive and finite.
    fn positive(&self, value: f64, span: Range<usize>, key: &str) -> Result<f64, E> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(self.error(span, format!("`{}{key}` must be positive and finite, found {}", self.prefix, crate::machine::readable_number(value))))
        }
    }

    /// The actuators a name as written stands for: one of `actuators`, or `legs` for every leg.
    fn names(&self, name: &Spanned<String>, key: &str) -> Result<Vec<String>, E> {
        let n = name.get_ref();
        if n == "legs" && !self.legs.is_empty() {
            Ok(self.legs.iter().map(|l| (*l).to_owned()).collect())
        } else if self.actuators.contains(&n.as_str()) {
            Ok(vec![n.clone()])
        } else {
            let legs: &[&str] = if self.legs.is_empty() { &[] } else { &["legs"] };
            let known: Vec<&str> = self.actuators.iter().chain(legs).copied().collect();
            Err(self.error(name.span(), format!("`{}{key}`: unknown actuator `{n}`: use {}", self.prefix, known.join(", "))))
        }
    }

    /// The Wöhler slopes (positive, distinct), N_ref and the number of bins.
    fn counting(&self, spec: &DutySpec, settings: &mut DutySettings) -> Result<(), E> {
        let prefix = self.prefix;
        if let Some(slopes) = &spec.slopes {
            if slopes.get_ref().is_empty() {
                return Err(self.error(slopes.span(), format!("`{prefix}slopes` needs at least one Wöhler slope")));
            }
            settings.slopes = slopes.get_ref().iter().map(|m| self.positive(*m, slopes.span(), "slopes")).collect::<Result<_, _>>()?;
            let mut sorted = settings.slopes.clone();
            sorted.sort_by(f64::total_cmp);
            if sorted.windows(2).any(|w| w[0] == w[1]) {
                return Err(self.error(slopes.span(), format!("`{prefix}slopes` repeats a slope")));
            }
        }
        if let Some(n) = &spec.reference_cycles {
            settings.reference_cycles = Some(self.positive(*n.get_ref(), n.span(), "reference_cycles")?);
        }
        if let Some(bins) = &spec.bins {
            let b = *bins.get_ref();
            if !(1..=MAX_BINS).contains(&b) {
                return Err(self.error(bins.span(), format!("`{prefix}bins` must be from 1 to {MAX_BINS}, found {b}")));
            }
            settings.bins = b as usize;
        }
        Ok(())
    }

    /// Given bin edges and S–N curves, by actuator.
    fn per_actuator(&self, spec: &DutySpec, settings: &mut DutySettings) -> Result<(), E> {
        for (name, edges) in &spec.bin_edges {
            let e = edges.get_ref();
            let increasing = e.windows(2).all(|w| w[0] < w[1]);
            if e.len() < 2 || !increasing || !e.iter().all(|x| x.is_finite() && *x >= 0.0) {
                let message = format!("`{}bin_edges.{}` must be two or more increasing, finite ranges ≥ 0", self.prefix, name.get_ref());
                return Err(self.error(edges.span(), message));
            }
            for actuator in self.names(name, "bin_edges")? {
                settings.bin_edges.insert(actuator, e.clone());
            }
        }
        for (name, curve) in &spec.sn_curves {
            let key = format!("sn_curves.{}", name.get_ref());
            let (k, m) = (curve.get_ref().k, curve.get_ref().m);
            let checked = SnCurve { k: self.positive(k, curve.span(), &format!("{key}.k"))?, m: self.positive(m, curve.span(), &format!("{key}.m"))? };
            for actuator in self.names(name, "sn_curves")? {
                settings.sn_curves.insert(actuator, checked);
            }
        }
        Ok(())
    }

    /// The supply pressure, cylinders (on forces, the annulus smaller than the piston) and motors
    /// (on torques), each actuator one of them.
    fn hydraulics(&self, hydraulics: &HydraulicsSpec, settings: &mut DutySettings) -> Result<(), E> {
        let prefix = self.prefix;
        if let Some(p) = &hydraulics.supply_pressure {
            settings.supply_pressure = Some(self.positive(*p.get_ref(), p.span(), "hydraulics.supply_pressure")?);
        }
        for (name, cylinder) in &hydraulics.cylinders {
            let key = format!("hydraulics.cylinders.{}", name.get_ref());
            let c = cylinder.get_ref();
            let actuator = HydraulicActuator::Cylinder {
                piston_area: self.positive(c.piston_area, cylinder.span(), &format!("{key}.piston_area"))?,
                rod_side_area: self.positive(c.rod_side_area, cylinder.span(), &format!("{key}.rod_side_area"))?,
            };
            if c.rod_side_area >= c.piston_area {
                return Err(self.error(cylinder.span(), format!("`{prefix}{key}`: the rod side's annulus must be smaller than the piston")));
            }
            for n in self.names(name, "hydraulics.cylinders")? {
                if n.starts_with('T') {
                    return Err(self.error(cylinder.span(), format!("`{prefix}{key}`: `{n}` is a torque: a rotary actuator is a motor")));
                }
                settings.hydraulics.insert(n, actuator);
            }
        }
        for (name, motor) in &hydraulics.motors {
            let key = format!("hydraulics.motors.{}.displacement", name.get_ref());
            let actuator = HydraulicActuator::Motor { displacement: self.positive(motor.get_ref().displacement, motor.span(), &key)? };
            for n in self.names(name, "hydraulics.motors")? {
                if n.starts_with('F') {
                    return Err(self.error(motor.span(), format!("`{prefix}{key}`: `{n}` is a force: a linear actuator is a cylinder")));
                }
                if settings.hydraulics.insert(n.clone(), actuator).is_some() {
                    return Err(self.error(motor.span(), format!("`{prefix}{key}`: `{n}` is a cylinder already")));
                }
            }
        }
        Ok(())
    }
}
