//! The `swingknee` command: see `swingknee --help`.

use clap::error::ErrorKind;
use clap::Parser;

fn main() {
    let cli = match swingknee_driver::cli::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) => {
            e.exit()
        }
        Err(e) => {
            // clap's message spans several lines (error, values, usage); the
            // driver's rule is one line that names the fix.
            let text = e.to_string();
            let lines: Vec<&str> = text
                .lines()
                .map(str::trim)
                .filter(|l| {
                    !l.is_empty()
                        && !l.starts_with("Usage:")
                        && !l.starts_with("For more information")
                })
                .collect();
            eprintln!(
                "swingknee: {} (see swingknee --help)",
                lines.join(" ").trim_start_matches("error: ")
            );
            std::process::exit(2);
        }
    };
    if let Err(e) = cli.into_request().and_then(swingknee_driver::commands::run) {
        eprintln!("swingknee: {e}");
        std::process::exit(1);
    }
}
