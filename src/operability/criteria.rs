//! The operability criteria (docs/operability.md): what limits the machine in a sea state, each
//! with its utilisation, the largest |value| over a cell's realisations divided by its limit.

/// One criterion of an operability study.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Criterion {
    /// How far into its stroke a leg goes from mid-stroke: 1 at `leg_min` or `leg_max`; its
    /// limit is the share of the half stroke allowed (1 = all of it).
    LegStroke,
    /// |F_i| (N).
    LegForce,
    /// |l̇_i| (m/s).
    LegSpeed,
    /// |T1| (N·m).
    SlewTorque,
    /// |F4| (N).
    LuffForce,
    /// |F5| (N).
    TelescopeForce,
    /// How far into its stroke the telescope goes from mid-stroke: 1 at `l5_min` or `l5_max`.
    TelescopeStroke,
    /// |tip − landing point| (m).
    TipError,
}

impl Criterion {
    pub const ALL: [Criterion; 8] = [
        Criterion::LegStroke,
        Criterion::LegForce,
        Criterion::LegSpeed,
        Criterion::SlewTorque,
        Criterion::LuffForce,
        Criterion::TelescopeForce,
        Criterion::TelescopeStroke,
        Criterion::TipError,
    ];

    /// The criterion's name in study files, `operability.csv` and `summary.json`.
    pub fn name(self) -> &'static str {
        match self {
            Criterion::LegStroke => "leg_stroke",
            Criterion::LegForce => "leg_force",
            Criterion::LegSpeed => "leg_speed",
            Criterion::SlewTorque => "slew_torque",
            Criterion::LuffForce => "luff_force",
            Criterion::TelescopeForce => "telescope_force",
            Criterion::TelescopeStroke => "telescope_stroke",
            Criterion::TipError => "tip_error",
        }
    }

    /// The unit of the criterion's limit.
    pub fn unit(self) -> &'static str {
        match self {
            Criterion::LegStroke | Criterion::TelescopeStroke => "share of the half stroke",
            Criterion::LegForce | Criterion::LuffForce | Criterion::TelescopeForce => "N",
            Criterion::LegSpeed => "m/s",
            Criterion::SlewTorque => "N·m",
            Criterion::TipError => "m",
        }
    }

    /// A short label for heat maps.
    pub fn label(self) -> &'static str {
        match self {
            Criterion::LegStroke => "LS",
            Criterion::LegForce => "LF",
            Criterion::LegSpeed => "LV",
            Criterion::SlewTorque => "ST",
            Criterion::LuffForce => "LU",
            Criterion::TelescopeForce => "TF",
            Criterion::TelescopeStroke => "TS",
            Criterion::TipError => "TE",
        }
    }
}

impl std::str::FromStr for Criterion {
    type Err = String;

    fn from_str(name: &str) -> Result<Criterion, String> {
        Criterion::ALL.into_iter().find(|c| c.name() == name).ok_or_else(|| {
            let names: Vec<&str> = Criterion::ALL.iter().map(|c| c.name()).collect();
            format!("unknown criterion `{name}`: the criteria are {}", names.join(", "))
        })
    }
}

/// The largest |value| of every criterion over a cell's samples, in [`Criterion::ALL`]'s order.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Maxima(pub [f64; 8]);

impl Maxima {
    /// Takes `value` for `criterion` if it is larger than the largest so far.
    pub fn add(&mut self, criterion: Criterion, value: f64) {
        let slot = &mut self.0[criterion as usize];
        *slot = slot.max(value.abs());
    }

    pub fn get(&self, criterion: Criterion) -> f64 {
        self.0[criterion as usize]
    }

    /// Each criterion's larger value of the two.
    pub fn merge(&mut self, other: &Maxima) {
        for (a, b) in self.0.iter_mut().zip(other.0) {
            *a = a.max(b);
        }
    }
}
