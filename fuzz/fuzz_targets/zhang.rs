//! Zhang's calibration files (Model.txt, data1.txt ...): the model and the data parsed, then the
//! views made of them (the text split at the first NUL byte: model, then data).
#![no_main]

use docam::calib::zhang::{read_data, read_model, read_views};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let (model, points) = text.split_once('\0').unwrap_or((text, text));
    let _ = read_model(model);
    let _ = read_data(points);
    let _ = read_views(model, &[points]);
});
