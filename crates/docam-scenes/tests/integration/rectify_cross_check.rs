//! An independent check of the ground truth: the paper's Sec. 6 method (`docam::rectify`) recovers
//! the saved aspect ratio and page normal from the saved corners and K alone.

use docam::rectify::{PageCorners, estimate_pose};
use docam_scenes::{Category, GenerateOptions, SceneSpec, matrix_from_rows};
use nalgebra::{Vector2, Vector3};

#[test]
fn sec6_recovers_the_saved_aspect_and_normal_from_the_saved_corners_and_k() {
    let options = GenerateOptions::default();
    for category in Category::ALL {
        for seed in 0..20 {
            let truth = SceneSpec::generate(category, seed, &options)
                .unwrap()
                .ground_truth()
                .unwrap();
            let corners = PageCorners::from_report_order(truth.corners.map(Vector2::from)).unwrap();
            let pose = estimate_pose(&corners, &matrix_from_rows(&truth.camera.k))
                .unwrap()
                .pose;
            let aspect_err = pose.aspect / truth.page.aspect - 1.0;
            assert!(
                aspect_err.abs() < 1e-9,
                "{category:?} seed {seed}: {aspect_err:e}"
            );
            let q = matrix_from_rows(&truth.pose.plane_rotation);
            let normal: Vector3<f64> = q.column(2).into();
            assert!(
                (pose.normal - normal).norm() < 1e-9,
                "{category:?} seed {seed}"
            );
        }
    }
}
