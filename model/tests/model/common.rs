//! Helpers shared by the integration tests: reading the reference CSVs,
//! Winter's swing.

use std::collections::HashMap;

/// A CSV of numbers from `model/tests/data/`, by column name.
pub fn table(name: &str) -> HashMap<String, Vec<f64>> {
    let path = format!("{}/tests/data/{name}", env!("CARGO_MANIFEST_DIR"));
    let mut reader = csv::Reader::from_path(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let headers: Vec<String> = reader.headers().unwrap().iter().map(String::from).collect();
    let mut columns: HashMap<String, Vec<f64>> =
        headers.iter().map(|h| (h.clone(), Vec::new())).collect();
    for record in reader.records() {
        for (h, v) in headers.iter().zip(record.unwrap().iter()) {
            columns.get_mut(h).unwrap().push(v.parse().unwrap());
        }
    }
    columns
}

/// Winter's swing under `config`, from toe-off to the table's last frame,
/// an output point every 1 ms.
pub fn winter_swing(config: &swingknee_model::SwingConfig) -> swingknee_model::Trajectory {
    let gait = swingknee_model::GaitTable::winter();
    swingknee_model::simulate(
        config,
        &gait.thigh().unwrap(),
        gait.toe_off_state(),
        gait.end_time(),
        1e-3,
    )
    .unwrap()
}
