//! `swingknee explore`: a local web page (served by the binary itself, on
//! 127.0.0.1) to move a damper's parameters, the force convention and the
//! thigh motion, and see the swing the FMU gives, its Table 3 metrics, the
//! objective of Eq. (6) and the acceptability verdict.
//!
//! Four parts, each with one job: `limits` (how far each input may go),
//! `request` (decoding and checking a query), `api` (the answers, through
//! the driver's own evaluator) and `server` (HTTP on 127.0.0.1). The page
//! (HTML, CSS, JavaScript; hand-drawn canvas plots) is compiled into the
//! binary, so the explorer works offline.
//!
//! Endpoints (all `GET`):
//! - `/`, `/explore.js`, `/plot.js`, `/explore.css`: the page;
//! - `/api/config`: dampers (names, units, Table 1 bounds, Table 2 values,
//!   the limits the server accepts), the normal metrics, the acceptance rule;
//! - `/api/fits`: the driver's last fit (`--out`/fit.json), re-read each time;
//! - `/api/simulate?damper=mr&c_o=..&f_c=..&f_o=..&convention=physical&source=winter&amplitude=1&frequency=1`:
//!   the swing's samples, metrics (`report::tables::metrics_json`) and verdict;
//!   4xx with `{"error": "..."}` for a bad request.

mod api;
mod limits;
mod request;
mod server;

pub use api::{Explorer, Reply};
pub use limits::{limits, widen, SCALE_LIMITS, WIDEN_LIMIT};
pub use request::{parse_query, ApiError, SimulateRequest, Source};
pub use server::serve;
