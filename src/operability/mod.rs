//! Operability studies (docs/operability.md): in which sea states, from which headings, the
//! gangway can transfer people, and what limits it in the others. A [`Study`] names a vessel,
//! the machine, limits and a scatter table; each cell (heading, Hs, Tp) is simulated in the time
//! domain ([`evaluate`]) into every criterion's utilisation, and the cells add up to workability
//! per heading ([`run_operability`]).

mod cell_cache;
mod cells;
mod criteria;
mod hashing;
mod linearisation;
mod report;
mod scatter;
mod spectral;
mod study;

pub use cell_cache::{cache_directory, checked_outcome, outcome_from_record, outcome_record, CachedCell, CellCache, RecordError};
pub use cells::{cells, evaluate, Cell, CellDuty, Outcome};
pub use criteria::{Criterion, Maxima};
pub use hashing::content_hash;
pub use linearisation::{Channel, Linearisation};
pub use report::{run_operability, run_study, run_study_file, summary, write_operability, write_results, CacheUse, OperabilityError, StudyOptions, StudyResult, StudyRun};
pub use spectral::{Moments, SpectralModel};
pub use scatter::{peak_period, zero_crossing_over_peak, Scatter, ScatterPeriods, MAX_BINS, MAX_PERIOD};
pub use study::{Method, Study, StudyError, StudyMachine};
