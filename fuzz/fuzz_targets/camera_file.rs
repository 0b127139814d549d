//! Camera files (docam JSON, OpenCV FileStorage YAML, ROS camera_info YAML): an error or a camera
//! that writes and reads back as the same camera in every layout.
#![no_main]

use docam::io::{CameraFileFormat, format_camera, parse_camera_file};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(file) = parse_camera_file(text) else {
        return;
    };
    for format in [
        CameraFileFormat::Json,
        CameraFileFormat::OpenCvYaml,
        CameraFileFormat::RosYaml,
    ] {
        let written = format_camera(&file.camera, format);
        let read = parse_camera_file(&written).expect("a camera docam wrote reads back");
        assert_eq!(read.camera, file.camera, "{format}:\n{written}");
    }
});
