//! Shared set-up of the contact tests: the reference data under tests/data (read only).
#![allow(dead_code)]

use railcore::contact::Profile;
use railcore::contact::profile::parse_simpack;

/// Text of a file under the project's tests/data.
pub fn data(path: &str) -> String {
    let full = format!("{}/../../tests/data/{path}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&full).unwrap_or_else(|e| panic!("{full}: {e}"))
}

/// Rows of a CSV file as (header → value) maps.
pub fn csv(path: &str) -> Vec<std::collections::HashMap<String, String>> {
    let text = data(path);
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    lines
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            header
                .iter()
                .cloned()
                .zip(l.split(',').map(String::from))
                .collect()
        })
        .collect()
}

pub fn num(row: &std::collections::HashMap<String, String>, key: &str) -> f64 {
    row[key]
        .parse()
        .unwrap_or_else(|_| panic!("{key} = {:?}", row[key]))
}

/// The Manchester benchmark S1002 wheel.
pub fn s1002() -> Profile {
    parse_simpack(
        &data("contact_mbench/profiles/MBench_S1002_v3.prw"),
        "S1002",
        0.0,
    )
    .unwrap()
}

/// The Manchester benchmark UIC60 rail, inclined 1:40 in the file.
pub fn uic60() -> Profile {
    parse_simpack(
        &data("contact_mbench/profiles/MBench_UIC60_v3.prr"),
        "UIC60",
        1.0 / 40.0,
    )
    .unwrap()
}
