//! `swingknee explore`: starts the explorer's server (`explore`) on the
//! shared context and tells where it listens.

use crate::context::Context;
use crate::explore::{serve, Explorer};
use crate::request::{ExploreRequest, Setting};
use crate::DriverError;

/// Serves until the process is stopped.
pub fn run(context: &Context, setting: &Setting, args: &ExploreRequest) -> Result<(), DriverError> {
    let explorer = Explorer::new(context, &setting.out);
    serve(&explorer, args.port, |url| {
        println!("swingknee explore: serving {url} (Ctrl-C to stop)");
        let _ = std::io::Write::flush(&mut std::io::stdout());
    })
}
