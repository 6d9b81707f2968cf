//! Triangle shape quality: angles and aspect ratio.
//!
//! The aspect ratio of a triangle is `R / (2 r)` (circumradius over twice the inradius): 1 for an
//! equilateral triangle, growing without bound as it degenerates. Angles in degrees.
//!
//! Tested by: `crates/mesh/src/quality.rs` (`equilateral_triangle_has_unit_aspect_and_sixty_degrees`).

use crate::TriMesh;
use nalgebra::Point3;

/// Summary of the shape quality of a mesh.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QualityStats {
    /// Smallest interior angle, degrees.
    pub min_angle_deg: f64,
    /// Largest interior angle, degrees.
    pub max_angle_deg: f64,
    /// Largest aspect ratio `R / (2 r)`.
    pub max_aspect_ratio: f64,
    /// Shortest edge.
    pub min_edge: f64,
    /// Longest edge.
    pub max_edge: f64,
}

/// The three interior angles of a triangle, degrees (at `a`, `b`, `c`).
pub fn triangle_angles_deg(a: &Point3<f64>, b: &Point3<f64>, c: &Point3<f64>) -> [f64; 3] {
    let ang = |p: &Point3<f64>, q: &Point3<f64>, r: &Point3<f64>| {
        let u = q - p;
        let v = r - p;
        u.cross(&v).norm().atan2(u.dot(&v)).to_degrees()
    };
    [ang(a, b, c), ang(b, c, a), ang(c, a, b)]
}

/// Aspect ratio `R / (2 r)` of a triangle (infinite for a degenerate one).
pub fn aspect_ratio(a: &Point3<f64>, b: &Point3<f64>, c: &Point3<f64>) -> f64 {
    let la = (b - c).norm();
    let lb = (c - a).norm();
    let lc = (a - b).norm();
    let s = 0.5 * (la + lb + lc);
    let area2 = (b - a).cross(&(c - a)).norm(); // twice the area
    if area2 <= 0.0 {
        return f64::INFINITY;
    }
    // R = la lb lc / (4 A), r = A / s  =>  R / (2r) = la lb lc s / (8 A^2).
    let area = 0.5 * area2;
    la * lb * lc * s / (8.0 * area * area)
}

impl TriMesh {
    /// Shape quality over all triangles.
    pub fn quality(&self) -> QualityStats {
        let mut q = QualityStats {
            min_angle_deg: f64::INFINITY,
            max_angle_deg: 0.0,
            max_aspect_ratio: 0.0,
            min_edge: f64::INFINITY,
            max_edge: 0.0,
        };
        for t in 0..self.num_triangles() {
            let Some([a, b, c]) = self.triangle_points(t) else {
                continue;
            };
            for ang in triangle_angles_deg(&a, &b, &c) {
                q.min_angle_deg = q.min_angle_deg.min(ang);
                q.max_angle_deg = q.max_angle_deg.max(ang);
            }
            q.max_aspect_ratio = q.max_aspect_ratio.max(aspect_ratio(&a, &b, &c));
            for l in [(b - a).norm(), (c - b).norm(), (a - c).norm()] {
                q.min_edge = q.min_edge.min(l);
                q.max_edge = q.max_edge.max(l);
            }
        }
        q
    }

    /// Smallest interior angle over all triangles, degrees.
    pub fn min_angle_deg(&self) -> f64 {
        self.quality().min_angle_deg
    }

    /// Largest aspect ratio `R / (2 r)` over all triangles.
    pub fn max_aspect_ratio(&self) -> f64 {
        self.quality().max_aspect_ratio
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equilateral_triangle_has_unit_aspect_and_sixty_degrees() {
        let a = Point3::new(0.0, 0.0, 0.0);
        let b = Point3::new(1.0, 0.0, 0.0);
        let c = Point3::new(0.5, 3f64.sqrt() / 2.0, 0.0);
        assert!((aspect_ratio(&a, &b, &c) - 1.0).abs() < 1e-14);
        for ang in triangle_angles_deg(&a, &b, &c) {
            assert!((ang - 60.0).abs() < 1e-12);
        }
    }
}
