//! Which stabilising platform stands on the deck: the seed paper's 3UPU/UP (three legs and a
//! centre chain) or the six-legged Stewart platform (6-UPS hexapod). Parameter `platform_kind`.

use std::str::FromStr;

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The stabilising platform between the deck and the gangway (docs/model.md).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum PlatformKind {
    /// Three actuated UPU legs and a passive UP chain on the centre line: the top platform has
    /// three degrees of freedom (h, a, b). Named `3upu-up`.
    #[default]
    #[serde(rename = "3upu-up")]
    ThreeUpuUp,
    /// Six actuated UPS legs (universal joint on the deck, spherical joint on the top platform)
    /// and no centre chain: the top platform has six degrees of freedom (tx, ty, h, a, b, c).
    /// Named `6ups`.
    #[serde(rename = "6ups")]
    Hexapod,
}

/// A platform kind's name that is none of docs/model.md's.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("unknown platform kind `{name}`: use \"3upu-up\" or \"6ups\"")]
pub struct UnknownPlatformKind {
    pub name: String,
}

impl PlatformKind {
    /// docs/model.md's name, as parameter files take it.
    pub fn name(self) -> &'static str {
        match self {
            PlatformKind::ThreeUpuUp => "3upu-up",
            PlatformKind::Hexapod => "6ups",
        }
    }

    /// How many actuated legs the platform has.
    pub fn leg_count(self) -> usize {
        match self {
            PlatformKind::ThreeUpuUp => 3,
            PlatformKind::Hexapod => 6,
        }
    }

    /// The output columns of the legs' forces (N), leg 1 first: `F1 F2 F3` or `F_leg1 … F_leg6`.
    pub fn leg_force_columns(self) -> &'static [&'static str] {
        match self {
            PlatformKind::ThreeUpuUp => &["F1", "F2", "F3"],
            PlatformKind::Hexapod => &["F_leg1", "F_leg2", "F_leg3", "F_leg4", "F_leg5", "F_leg6"],
        }
    }

    /// The output columns of the legs' lengths (m), joint to joint: `l1 l2 l3` or `l_leg1 … l_leg6`.
    pub fn leg_length_columns(self) -> &'static [&'static str] {
        match self {
            PlatformKind::ThreeUpuUp => &["l1", "l2", "l3"],
            PlatformKind::Hexapod => &["l_leg1", "l_leg2", "l_leg3", "l_leg4", "l_leg5", "l_leg6"],
        }
    }

    /// The columns of the legs' extension rates (m/s), their actuators' speeds: `l1_d l2_d l3_d`
    /// or `l_leg1_d … l_leg6_d`.
    pub fn leg_rate_columns(self) -> &'static [&'static str] {
        match self {
            PlatformKind::ThreeUpuUp => &["l1_d", "l2_d", "l3_d"],
            PlatformKind::Hexapod => &["l_leg1_d", "l_leg2_d", "l_leg3_d", "l_leg4_d", "l_leg5_d", "l_leg6_d"],
        }
    }

    /// The kind whose legs are `count` in number (3 or 6; anything else is the 3UPU/UP's).
    pub fn with_legs(count: usize) -> PlatformKind {
        if count == 6 {
            PlatformKind::Hexapod
        } else {
            PlatformKind::ThreeUpuUp
        }
    }
}

impl FromStr for PlatformKind {
    type Err = UnknownPlatformKind;

    fn from_str(s: &str) -> Result<PlatformKind, UnknownPlatformKind> {
        match s {
            "3upu-up" => Ok(PlatformKind::ThreeUpuUp),
            "6ups" => Ok(PlatformKind::Hexapod),
            other => Err(UnknownPlatformKind { name: other.to_owned() }),
        }
    }
}

impl std::fmt::Display for PlatformKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_read_back_to_their_kind() {
        for kind in [PlatformKind::ThreeUpuUp, PlatformKind::Hexapod] {
            assert_eq!(kind.name().parse::<PlatformKind>(), Ok(kind));
        }
        assert_eq!("stewart".parse::<PlatformKind>().unwrap_err().to_string(), "unknown platform kind `stewart`: use \"3upu-up\" or \"6ups\"");
    }
}
