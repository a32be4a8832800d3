//! `package-ssp`: packs an SSP 1.0 system structure with the FMUs it uses.
//!
//! ```text
//! cargo run --release -p swingknee-package --bin package-ssp -- \
//!     --ssd systems/SystemStructure.ssd \
//!     --fmu target/fmu/GaitSource.fmu --fmu target/fmu/SwingKnee.fmu \
//!     --out target/fmu/GaitCoupling.ssp
//! ```
//!
//! Prints the path written. `scripts/build-fmu` runs it after packaging the FMUs.

use std::path::PathBuf;

use anyhow::Context as _;
use clap::Parser;

/// Packs an SSP 1.0 package: SystemStructure.ssd and, under resources/, the FMUs its
/// components name.
#[derive(Debug, Parser)]
#[command(name = "package-ssp", version)]
struct Cli {
    /// The system structure description (stored as SystemStructure.ssd).
    #[arg(long, value_name = "PATH")]
    ssd: PathBuf,
    /// An FMU the system uses (stored as resources/<file name>); repeat for each.
    #[arg(long = "fmu", value_name = "PATH", required = true)]
    fmus: Vec<PathBuf>,
    /// The .ssp to write (folders are created; an existing file is replaced).
    #[arg(long, value_name = "PATH")]
    out: PathBuf,
}

fn main() -> anyhow::Result<()> {
    let cli = Cli::parse();
    swingknee_package::ssp::write_ssp(&cli.ssd, &cli.fmus, &cli.out)
        .with_context(|| format!("packaging {}", cli.out.display()))?;
    println!("{}", cli.out.display());
    Ok(())
}
