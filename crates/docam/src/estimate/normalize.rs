//! Hartley's normalization of a point set: the similarity T that moves the centroid to the origin
//! and scales the mean distance from it to √2 (R. Hartley, "In defense of the eight-point
//! algorithm", IEEE TPAMI 19(6), 1997; Hartley & Zisserman, Multiple View Geometry, Alg. 4.2).

use nalgebra::{Matrix3, Vector2};

/// The similarity `p ↦ scale · (p − centroid)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Similarity {
    /// The centroid of the point set, in its units.
    pub centroid: Vector2<f64>,
    /// √2 / (mean distance from the centroid), in 1 / (the set's units).
    pub scale: f64,
}

impl Similarity {
    /// Hartley's normalization of `points`; `None` when they all coincide (or there are none).
    pub fn of(points: &[Vector2<f64>]) -> Option<Self> {
        if points.is_empty() {
            return None;
        }
        let n = points.len() as f64;
        let centroid = points.iter().sum::<Vector2<f64>>() / n;
        let mean_distance = points.iter().map(|p| (p - centroid).norm()).sum::<f64>() / n;
        let scale = std::f64::consts::SQRT_2 / mean_distance;
        (mean_distance > 0.0 && scale.is_finite()).then_some(Similarity { centroid, scale })
    }

    /// T p.
    pub fn apply(&self, p: &Vector2<f64>) -> Vector2<f64> {
        (p - self.centroid) * self.scale
    }

    /// T applied to every point.
    pub fn apply_all(&self, points: &[Vector2<f64>]) -> Vec<Vector2<f64>> {
        points.iter().map(|p| self.apply(p)).collect()
    }

    /// The 3×3 matrix of T acting on H\[p].
    pub fn matrix(&self) -> Matrix3<f64> {
        let (s, c) = (self.scale, self.centroid);
        Matrix3::new(s, 0.0, -s * c.x, 0.0, s, -s * c.y, 0.0, 0.0, 1.0)
    }

    /// The 3×3 matrix of T⁻¹ acting on H\[p].
    pub fn inverse_matrix(&self) -> Matrix3<f64> {
        let (r, c) = (1.0 / self.scale, self.centroid);
        Matrix3::new(r, 0.0, c.x, 0.0, r, c.y, 0.0, 0.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalized_points_have_zero_centroid_and_mean_distance_root_two() {
        let pts = [
            Vector2::new(100.0, 20.0),
            Vector2::new(640.0, 0.0),
            Vector2::new(300.0, 480.0),
        ];
        let t = Similarity::of(&pts).expect("distinct points");
        let q = t.apply_all(&pts);
        let centroid = q.iter().sum::<Vector2<f64>>() / 3.0;
        let mean = q.iter().map(|p| p.norm()).sum::<f64>() / 3.0;
        assert!(centroid.norm() < 1e-14);
        assert!((mean - std::f64::consts::SQRT_2).abs() < 1e-14);
        assert!((t.matrix() * t.inverse_matrix() - Matrix3::identity()).norm() < 1e-14);
    }

    #[test]
    fn coincident_points_have_no_normalization() {
        assert_eq!(Similarity::of(&[Vector2::new(1.0, 2.0); 3]), None);
        assert_eq!(Similarity::of(&[]), None);
    }
}
