//! `package-fmu`: writes `SwingKnee.fmu` or `GaitSource.fmu` from the FMU crate's
//! shared library (which serves both models).
//!
//! ```text
//! cargo run --release -p swingknee-package --bin package-fmu -- --model SwingKnee \
//!     --library target/release/libswingknee_fmu.so --out target/fmu/SwingKnee.fmu
//! ```
//!
//! Prints the path written. `scripts/build-fmu` builds the library and runs this.

use std::path::PathBuf;

use anyhow::Context as _;
use clap::Parser;
use swingknee_fmu::models::{self, MODELS};

/// Packs an FMI 2.0 Co-Simulation FMU of the SwingKnee project: modelDescription.xml
/// and documentation/index.html generated from the model's variable table, the shared
/// library, and the Winter data with its provenance.
#[derive(Debug, Parser)]
#[command(name = "package-fmu", version)]
struct Cli {
    /// Which model: SwingKnee or GaitSource (its modelIdentifier).
    #[arg(long, default_value = "SwingKnee", value_parser = model_identifier)]
    model: String,
    /// The FMU crate's cdylib (`cargo build --release -p swingknee-fmu` writes
    /// target/release/libswingknee_fmu.so); stored as binaries/linux64/<model>.so.
    #[arg(long, value_name = "PATH")]
    library: PathBuf,
    /// The .fmu to write (folders are created; an existing file is replaced);
    /// `<model>.fmu` in the current folder by default.
    #[arg(long, value_name = "PATH")]
    out: Option<PathBuf>,
}

fn main() -> anyhow::Result<()> {
    let cli = Cli::parse();
    let model = models::by_identifier(&cli.model).expect("checked by the parser");
    let out = cli
        .out
        .unwrap_or_else(|| PathBuf::from(format!("{}.fmu", model.spec.model_identifier)));
    swingknee_package::write_fmu(model.spec, &cli.library, &out)
        .with_context(|| format!("packaging {}", out.display()))?;
    println!("{}", out.display());
    Ok(())
}

/// Accepts the modelIdentifier of a model this library serves.
fn model_identifier(name: &str) -> Result<String, String> {
    match models::by_identifier(name) {
        Some(_) => Ok(name.to_owned()),
        None => {
            let known: Vec<&str> = MODELS.iter().map(|m| m.spec.model_identifier).collect();
            Err(format!(
                "unknown model {name:?}: use one of {}",
                known.join(", ")
            ))
        }
    }
}
