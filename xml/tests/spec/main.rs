//! Integration tests of fmi-description, in one test binary so that the test table in
//! `support` is shared without duplication.

mod fmi3;
mod fmpy_check;
mod guid;
mod me_generate;
mod me_validate;
mod reference_fmu;
mod round_trip;
mod support;
mod table;
mod text;
mod units;
mod validate;
