//! Irregular seas and the deck motion they cause (docs/vessels.md's conventions): spectra
//! ([`Spectrum`]), directional spreading ([`Spreading`]), a sea state drawn into components
//! reproducibly from a seed ([`Components`]), their record over a run at the vessel's reference
//! point ([`SeaRecord`]), and the exact rigid-body transfer to the deck ([`deck_motion`]).

mod components;
mod random;
mod record;
mod spectrum;
mod spreading;
mod transfer;

pub use components::{smooth_length, Amplitudes, Components, ComponentsError, FrequencyComponent, SeaState, SynthesisSettings};
pub use random::SplitMix64;
pub use record::{evaluate, Method, SeaRecord, VesselSample};
pub use spectrum::{check_peak_enhancement, dnv_gamma, CumulativeEnergy, Spectrum, SpectrumError, SpectrumKind, MAX_HS, MAX_PEAK_ENHANCEMENT, MIN_HS};
pub use spreading::{density as spreading_density, normalisation as spreading_normalisation, Spreading, SpreadingError, MAX_DIRECTIONS};
pub use transfer::{deck_motion, deck_motion_and_rotation};
