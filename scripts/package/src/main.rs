//! `package-fmu`: writes `SwingKnee.fmu` from the FMU crate's shared library.
//!
//! ```text
//! cargo run --release -p swingknee-package -- \
//!     --library target/release/libswingknee_fmu.so --out target/fmu/SwingKnee.fmu
//! ```
//!
//! Prints the path written. `scripts/build-fmu` builds the library and runs this.

use std::path::PathBuf;

use anyhow::Context as _;
use clap::Parser;
use swingknee_fmu::variables::MODEL;

/// Packs the SwingKnee FMI 2.0 Co-Simulation FMU: modelDescription.xml and
/// documentation/index.html generated from the FMU's variable table, the shared
/// library, and the Winter data with its provenance.
#[derive(Debug, Parser)]
#[command(name = "package-fmu", version)]
struct Cli {
    /// The FMU crate's cdylib (`cargo build --release -p swingknee-fmu` writes
    /// target/release/libswingknee_fmu.so); stored as binaries/linux64/SwingKnee.so.
    #[arg(long, value_name = "PATH")]
    library: PathBuf,
    /// The .fmu to write (folders are created; an existing file is replaced).
    #[arg(long, value_name = "PATH", default_value = "SwingKnee.fmu")]
    out: PathBuf,
}

fn main() -> anyhow::Result<()> {
    let cli = Cli::parse();
    swingknee_package::write_fmu(&MODEL, &cli.library, &cli.out)
        .with_context(|| format!("packaging {}", cli.out.display()))?;
    println!("{}", cli.out.display());
    Ok(())
}
