//! `docam scan --corners-from FILE` (JSON or CSV) and `--corners "x,y ..."`: the CLI's own parsers,
//! included from its sources. An error or a table, never a panic.
#![no_main]

#[allow(dead_code)]
#[path = "../../crates/docam-cli/src/scan/inputs.rs"]
mod inputs;
#[allow(dead_code)]
#[path = "../../crates/docam-cli/src/points.rs"]
mod points;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(table) = inputs::CornerTable::parse(text) {
        let _ = table.get(text.lines().next().unwrap_or_default());
    }
    if let Ok(points) = points::parse_points(text) {
        assert!(points.iter().all(|p| p.x.is_finite() && p.y.is_finite()));
    }
});
