//! Fitting a damper's parameters to normal gait: differential evolution
//! (`de`), the bounded fit and its polish (`fit`), bounds widened until
//! none binds (`widen`), multi-seed agreement (`agreement`) and the typed
//! records of `fit.json` shared by its writer and its readers (`record`).
//!
//! Imports `simulation` (to score candidates), nothing above it.

pub mod agreement;
pub mod de;
pub mod fit;
pub mod record;
pub mod widen;
