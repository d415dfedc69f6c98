//! The three models of the gangway's load on the top platform (docs/model.md).

use std::str::FromStr;

use thiserror::Error;

/// How the gangway's load on the top platform is modelled (docs/model.md).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LoadModel {
    /// Gangway and person lumped into one point mass at the T origin: weight and inertial force
    /// with the platform, no moment.
    Static,
    /// Total weight at the combined centre of gravity in the current configuration, gravity
    /// only: the paper's equivalent-centre-of-gravity load.
    EquivalentCog,
    /// The exact wrench: gravity and every inertial force of the gangway and the person.
    #[default]
    Full,
}

/// A load model's name that is none of docs/model.md's.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("unknown load model `{name}`: use full, equivalent-cog or static")]
pub struct UnknownLoadModel {
    pub name: String,
}

impl FromStr for LoadModel {
    type Err = UnknownLoadModel;

    /// docs/model.md's names: `full`, `equivalent-cog`, `static`.
    fn from_str(s: &str) -> Result<LoadModel, UnknownLoadModel> {
        match s {
            "static" => Ok(LoadModel::Static),
            "equivalent-cog" => Ok(LoadModel::EquivalentCog),
            "full" => Ok(LoadModel::Full),
            other => Err(UnknownLoadModel { name: other.to_owned() }),
        }
    }
}

impl LoadModel {
    /// docs/model.md's name, as the command line and scenario files take it.
    pub fn name(self) -> &'static str {
        match self {
            LoadModel::Static => "static",
            LoadModel::EquivalentCog => "equivalent-cog",
            LoadModel::Full => "full",
        }
    }
}
