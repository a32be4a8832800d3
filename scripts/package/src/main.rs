//! `package-fmu`: writes one FMU per model of the FMU crate's registry (`--all`), or
//! one model's (`--model`), from the crate's shared library (which serves them all).
//!
//! ```text
//! cargo run --release -p swingknee-package --bin package-fmu -- --all \
//!     --library target/release/libswingknee_fmu.so --dir target/fmu
//! cargo run --release -p swingknee-package --bin package-fmu -- --model SwingKnee \
//!     --library target/release/libswingknee_fmu.so --out target/fmu/SwingKnee.fmu
//! cargo run --release -p swingknee-package --bin package-fmu -- --all --fmi 3 \
//!     --library target/release/libswingknee_fmu.so --dir target/fmu/fmi3
//! ```
//!
//! Prints the paths written. `scripts/build-fmu` builds the library and runs this
//! with `--all`, so a model added to the registry is packaged with no other change.

use std::path::PathBuf;

use anyhow::Context as _;
use clap::Parser;
use fmi_description::ModelSpec;
use swingknee_fmu::registry::{self, MODELS};
use swingknee_package::Standard;

/// Packs an FMI 2.0 or 3.0 FMU (Model Exchange and Co-Simulation) of the SwingKnee project: modelDescription.xml
/// and documentation/index.html generated from the model's variable table, the shared
/// library, and the Winter data with its provenance.
#[derive(Debug, Parser)]
#[command(name = "package-fmu", version)]
struct Cli {
    /// Which model: SwingKnee or GaitSource (its modelIdentifier).
    #[arg(long, default_value = "SwingKnee", value_parser = model_identifier)]
    model: String,
    /// Every model of the registry, each as `<model>.fmu` in `--dir`.
    #[arg(long, conflicts_with_all = ["model", "out"], requires = "dir")]
    all: bool,
    /// The folder `--all` writes to.
    #[arg(long, value_name = "DIR", requires = "all")]
    dir: Option<PathBuf>,
    /// The FMU crate's cdylib (`cargo build --release -p swingknee-fmu` writes
    /// target/release/libswingknee_fmu.so); stored as binaries/linux64/<model>.so.
    #[arg(long, value_name = "PATH")]
    library: PathBuf,
    /// The FMI version to package for: 2 (binaries/linux64/) or 3
    /// (binaries/x86_64-linux/, an FMI 3.0 model description).
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u8).range(2..=3))]
    fmi: u8,
    /// The .fmu to write (folders are created; an existing file is replaced);
    /// `<model>.fmu` in the current folder by default.
    #[arg(long, value_name = "PATH")]
    out: Option<PathBuf>,
}

fn main() -> anyhow::Result<()> {
    let cli = Cli::parse();
    let jobs: Vec<(&ModelSpec, PathBuf)> = match &cli.dir {
        Some(dir) if cli.all => MODELS
            .iter()
            .map(|m| (m.spec, dir.join(format!("{}.fmu", m.spec.model_identifier))))
            .collect(),
        _ => {
            let model = registry::by_identifier(&cli.model).expect("checked by the parser");
            let out = cli
                .out
                .clone()
                .unwrap_or_else(|| PathBuf::from(format!("{}.fmu", model.spec.model_identifier)));
            vec![(model.spec, out)]
        }
    };
    let standard = if cli.fmi == 3 {
        Standard::Fmi3
    } else {
        Standard::Fmi2
    };
    for (spec, out) in jobs {
        swingknee_package::write_fmu(spec, standard, &cli.library, &out)
            .with_context(|| format!("packaging {}", out.display()))?;
        println!("{}", out.display());
    }
    Ok(())
}

/// Accepts the modelIdentifier of a model this library serves.
fn model_identifier(name: &str) -> Result<String, String> {
    match registry::by_identifier(name) {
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
