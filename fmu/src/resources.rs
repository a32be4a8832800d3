//! The FMU's resources folder, found through FMI 2.0's fmuResourceLocation (a
//! URI, parsed with the `url` crate: percent-encoding, hosts and platform paths
//! are its job, not a regex's) or FMI 3.0's resourcePath (a path).

use swingknee_model::GaitTable;

/// The gait file inside resources/.
pub const GAIT_FILE: &str = "winter_swing.csv";

/// Reads resources/winter_swing.csv below the `file:` URI `location`.
pub fn gait_table(location: &str) -> Result<GaitTable, String> {
    let url = url::Url::parse(location)
        .map_err(|e| format!("fmuResourceLocation {location:?} is not a URI: {e}"))?;
    if url.scheme() != "file" {
        return Err(format!(
            "fmuResourceLocation {location:?}: only file: URIs are supported"
        ));
    }
    let folder = url
        .to_file_path()
        .map_err(|_| format!("fmuResourceLocation {location:?} is not a local path"))?;
    read(&folder)
}

/// Reads resources/winter_swing.csv in the folder `resource_path` (FMI 3.0's
/// resourcePath: a path, not a URI).
pub fn gait_table_at(resource_path: &str) -> Result<GaitTable, String> {
    read(std::path::Path::new(resource_path))
}

/// The gait table in `folder`.
fn read(folder: &std::path::Path) -> Result<GaitTable, String> {
    let path = folder.join(GAIT_FILE);
    let text = std::fs::read_to_string(&path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    GaitTable::from_csv(&text).map_err(|e| format!("{}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_models_data_folder_through_a_file_uri() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../model/data/");
        let url = url::Url::from_directory_path(std::fs::canonicalize(dir).unwrap()).unwrap();
        assert_eq!(gait_table(url.as_str()).unwrap(), GaitTable::winter());
        assert!(gait_table("http://example.com/r/")
            .unwrap_err()
            .contains("only file:"));
        assert!(gait_table("file:///nonexistent/")
            .unwrap_err()
            .contains("cannot read"));
        assert!(gait_table("not a uri").is_err());
    }
}
