//! `docam calibrate --points FILE` (CSV or JSON corner files): an error or views that write as CSV
//! and read back the same.
#![no_main]

use docam::calib::points_file::{read_views, to_csv};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(views) = read_views(text) else {
        return;
    };
    let csv = to_csv(&views);
    let again = read_views(&csv).expect("the CSV docam wrote reads back");
    assert_eq!(again, views, "{csv}");
});
