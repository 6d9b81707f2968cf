//! Inside, outside or on a closed surface: the winding number and the distance to the triangles.
//!
//! The winding number of a closed, outward-oriented triangulated surface `S` about a point `p` is
//! `w(p) = (1 / 4 pi) sum_t Omega_t(p)`, `Omega_t` the signed solid angle the triangle `t` subtends at
//! `p` (Van Oosterom and Strackee 1983: `tan(Omega / 2) = a . (b x c) / (1 + a . b + b . c + c . a)`
//! for the unit vectors `a`, `b`, `c` from `p` to the corners). Off the surface `w` is an integer: 1
//! inside a closed outward surface, 0 outside (up to rounding); on it, any value in between (1/2 on a
//! face). The unit vectors make `w` independent of the mesh's scale (a body of size 1e30 is no harder
//! than one of size 1). A point closer than a tolerance to a triangle (the exact point-triangle
//! distance, Ericson 2005, section 5.1.5) is [`Containment::OnSurface`]; the relative tolerance
//! [`SURFACE_TOLERANCE`] times the bounding-box diagonal is the default of [`check_in_fluid`].
//!
//! Tested by: `crates/mesh/src/winding.rs` (`winding_number_of_a_sphere_is_one_inside_and_zero_outside`:
//! the closed form at inside and outside points, a reversed mesh giving -1, scale independence;
//! `distance_to_a_triangle_is_the_closed_form`; `points_on_the_surface_are_on_it`;
//! `a_singularity_inside_a_spheroid_or_a_huge_sphere_is_refused`).

use crate::{MeshError, TriMesh};
use nalgebra::{Point3, Vector3};

/// The relative tolerance (times the bounding-box diagonal) within which [`check_in_fluid`] takes a
/// point to lie on the surface.
pub const SURFACE_TOLERANCE: f64 = 1e-9;

/// Where a point lies with respect to a closed surface.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Containment {
    /// Winding number below 1/2: outside an outward-oriented surface.
    Outside,
    /// Winding number above 1/2.
    Inside,
    /// Within the tolerance of a triangle.
    OnSurface,
}

/// The winding number of the closed `mesh` about `p` (module doc): 1 inside, 0 outside an
/// outward-oriented surface; NaN when `p` is a vertex or not finite.
pub fn winding_number(mesh: &TriMesh, p: &Point3<f64>) -> f64 {
    let v = mesh.vertices();
    let mut omega = 0.0;
    for t in mesh.triangles() {
        let [a, b, c] = t.map(|i| (v[i] - p).normalize());
        omega += solid_angle(&a, &b, &c);
    }
    omega / (4.0 * std::f64::consts::PI)
}

/// Signed solid angle of the triangle with unit corner directions `a`, `b`, `c`.
fn solid_angle(a: &Vector3<f64>, b: &Vector3<f64>, c: &Vector3<f64>) -> f64 {
    let num = a.dot(&b.cross(c));
    let den = 1.0 + a.dot(b) + b.dot(c) + c.dot(a);
    2.0 * num.atan2(den)
}

/// The distance from `p` to the nearest point of the triangle `(a, b, c)` (Ericson's closest-point
/// regions).
pub fn distance_to_triangle(
    p: &Point3<f64>,
    a: &Point3<f64>,
    b: &Point3<f64>,
    c: &Point3<f64>,
) -> f64 {
    (p - closest_point(p, a, b, c)).norm()
}

fn closest_point(
    p: &Point3<f64>,
    a: &Point3<f64>,
    b: &Point3<f64>,
    c: &Point3<f64>,
) -> Point3<f64> {
    let (ab, ac, ap) = (b - a, c - a, p - a);
    let (d1, d2) = (ab.dot(&ap), ac.dot(&ap));
    if d1 <= 0.0 && d2 <= 0.0 {
        return *a;
    }
    let bp = p - b;
    let (d3, d4) = (ab.dot(&bp), ac.dot(&bp));
    if d3 >= 0.0 && d4 <= d3 {
        return *b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let (d5, d6) = (ab.dot(&cp), ac.dot(&cp));
    if d6 >= 0.0 && d5 <= d6 {
        return *c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

/// Whether `p` lies within `tol` of a triangle of `mesh` (only the triangles whose bounding box,
/// grown by `tol`, holds `p` are measured).
fn on_surface(mesh: &TriMesh, p: &Point3<f64>, tol: f64) -> bool {
    let v = mesh.vertices();
    mesh.triangles().iter().any(|t| {
        let [a, b, c] = t.map(|i| v[i]);
        let near = (0..3).all(|k| {
            let lo = a[k].min(b[k]).min(c[k]);
            let hi = a[k].max(b[k]).max(c[k]);
            p[k] >= lo - tol && p[k] <= hi + tol
        });
        near && distance_to_triangle(p, &a, &b, &c) <= tol
    })
}

/// Where `p` lies with respect to the closed, outward-oriented `mesh`: on the surface within the
/// absolute distance `tol`, else inside or outside by the winding number. A point that is not finite
/// is [`Containment::Outside`] only if it is infinite in a way that leaves it off every triangle's
/// box; callers that take input points check them for finiteness first ([`check_in_fluid`] does).
pub fn containment(mesh: &TriMesh, p: &Point3<f64>, tol: f64) -> Containment {
    if on_surface(mesh, p, tol) {
        return Containment::OnSurface;
    }
    let w = winding_number(mesh, p);
    if w.is_nan() {
        // A vertex (only reached with tol < 0).
        Containment::OnSurface
    } else if w.abs() > 0.5 {
        Containment::Inside
    } else {
        Containment::Outside
    }
}

/// `Ok` if the singularity at `p` (the mesh's frame) lies in the fluid outside the closed,
/// outward-oriented `mesh`, else [`MeshError::SingularityInside`] with the point, the winding number
/// and the distance to the surface; a point on the surface (within [`SURFACE_TOLERANCE`] times the
/// bounding-box diagonal) is refused too. A non-finite point is [`MeshError::InvalidOption`].
pub fn check_in_fluid(mesh: &TriMesh, p: &Point3<f64>) -> Result<(), MeshError> {
    if let Some(&value) = p.coords.iter().find(|x| !x.is_finite()) {
        return Err(MeshError::InvalidOption {
            name: "singularity coordinate",
            value,
            reason: "must be finite",
        });
    }
    let tol = SURFACE_TOLERANCE * mesh.bounding_box_diagonal();
    let place = containment(mesh, p, tol);
    if place == Containment::Outside {
        return Ok(());
    }
    let v = mesh.vertices();
    let distance = mesh
        .triangles()
        .iter()
        .map(|t| distance_to_triangle(p, &v[t[0]], &v[t[1]], &v[t[2]]))
        .fold(f64::INFINITY, f64::min);
    Err(MeshError::SingularityInside {
        point: [p.x, p.y, p.z],
        winding: winding_number(mesh, p),
        distance,
        on_surface: place == Containment::OnSurface,
    })
}

/// Solid angles the overlap check of [`crate::validate()`] may evaluate per pair of components (about
/// a second of work): past it only the vertices nearest the other component's centre are tested.
pub const OVERLAP_WORK: usize = 200_000_000;

/// A vertex of one component inside another ([`first_overlap`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Overlap {
    /// The component holding the vertex.
    pub inner: usize,
    /// The component it lies in.
    pub outer: usize,
    /// The vertex.
    pub vertex: usize,
    /// The outer component's winding number about it.
    pub winding: f64,
}

/// The first vertex of one closed component that lies inside another (winding number of the other
/// above 1/2 in magnitude), components numbered as `component` numbers the triangles. Only vertices
/// inside the other component's bounding box are candidates, nearest its vertex centroid first; at
/// most [`OVERLAP_WORK`] solid angles are evaluated per pair of components, so an overlap that holds
/// none of the candidates tested (a sliver between vertices, or one reached only past the work bound)
/// is not found.
pub(crate) fn first_overlap(
    mesh: &TriMesh,
    component: &[Option<usize>],
    ncomp: usize,
) -> Option<Overlap> {
    let v = mesh.vertices();
    let tris = mesh.triangles();
    let mut faces: Vec<Vec<usize>> = vec![Vec::new(); ncomp];
    let mut owner: Vec<Option<usize>> = vec![None; v.len()];
    for (t, c) in component.iter().enumerate() {
        let (Some(c), Some(tri)) = (*c, tris.get(t)) else {
            continue;
        };
        faces[c].push(t);
        for &i in tri {
            owner[i] = Some(c);
        }
    }
    let mut members: Vec<Vec<usize>> = vec![Vec::new(); ncomp];
    for (i, o) in owner.iter().enumerate() {
        if let Some(c) = o {
            members[*c].push(i);
        }
    }
    let boxes: Vec<([f64; 3], [f64; 3], Point3<f64>)> = members
        .iter()
        .map(|m| {
            let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
            let mut sum = Vector3::zeros();
            for &i in m {
                for k in 0..3 {
                    lo[k] = lo[k].min(v[i][k]);
                    hi[k] = hi[k].max(v[i][k]);
                }
                sum += v[i].coords;
            }
            (lo, hi, Point3::from(sum / m.len().max(1) as f64))
        })
        .collect();
    for outer in 0..ncomp {
        let (lo, hi, centre) = boxes[outer];
        let winding = |p: &Point3<f64>| {
            let omega: f64 = faces[outer]
                .iter()
                .map(|&t| {
                    let [a, b, c] = tris[t].map(|i| (v[i] - p).normalize());
                    solid_angle(&a, &b, &c)
                })
                .sum();
            omega / (4.0 * std::f64::consts::PI)
        };
        let budget = (OVERLAP_WORK / faces[outer].len().max(1)).max(1);
        for inner in (0..ncomp).filter(|&c| c != outer) {
            let mut candidates: Vec<(f64, usize)> = members[inner]
                .iter()
                .filter(|&&i| (0..3).all(|k| v[i][k] >= lo[k] && v[i][k] <= hi[k]))
                .map(|&i| ((v[i] - centre).norm(), i))
                .collect();
            candidates.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            for &(_, vertex) in candidates.iter().take(budget) {
                let w = winding(&v[vertex]);
                if w.abs() > 0.5 {
                    return Some(Overlap {
                        inner,
                        outer,
                        vertex,
                        winding: w,
                    });
                }
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::{sphere, spheroid, SphereKind, SphereOptions, SpheroidOptions};

    fn unit_sphere(level: u32) -> TriMesh {
        sphere(&SphereOptions {
            kind: SphereKind::Icosahedron,
            level,
        })
        .unwrap()
    }

    fn scaled(mesh: &TriMesh, s: f64) -> TriMesh {
        let v = mesh.vertices().iter().map(|p| p * s).collect();
        TriMesh::new(v, mesh.triangles().to_vec()).unwrap()
    }

    /// The closed form: the winding number of a closed outward surface is 1 at every interior point and
    /// 0 at every exterior point (the solid angles sum to 4 pi and to 0), -1 inside the same surface
    /// with its triangles reversed, at any scale of the mesh.
    #[test]
    fn winding_number_of_a_sphere_is_one_inside_and_zero_outside() {
        let mesh = unit_sphere(2);
        let inside = [
            Point3::origin(),
            Point3::new(0.1, 0.2, -0.3),
            Point3::new(0.0, 0.0, 0.95),
            Point3::new(-0.6, 0.5, 0.3),
        ];
        let outside = [
            Point3::new(1.2, 0.2, -0.3),
            Point3::new(0.0, 0.0, 1.05),
            Point3::new(-3.0, 0.0, 0.0),
            Point3::new(1e6, -1e6, 3e5),
        ];
        let reversed = TriMesh::new(
            mesh.vertices().to_vec(),
            mesh.triangles()
                .iter()
                .map(|t| [t[0], t[2], t[1]])
                .collect(),
        )
        .unwrap();
        for s in [1.0, 1e-20, 1e30] {
            let m = scaled(&mesh, s);
            let r = scaled(&reversed, s);
            for p in inside {
                let p = p * s;
                assert!((winding_number(&m, &p) - 1.0).abs() < 1e-12, "{s} {p}");
                assert!((winding_number(&r, &p) + 1.0).abs() < 1e-12, "{s} {p}");
                assert_eq!(containment(&m, &p, 1e-9 * s), Containment::Inside);
            }
            for p in outside {
                let p = p * s;
                assert!(winding_number(&m, &p).abs() < 1e-12, "{s} {p}");
                assert_eq!(containment(&m, &p, 1e-9 * s), Containment::Outside);
                assert!(check_in_fluid(&m, &p).is_ok());
            }
        }
    }

    /// The distance to a triangle against the closed forms of its seven regions: the face, the three
    /// edges and the three corners.
    #[test]
    fn distance_to_a_triangle_is_the_closed_form() {
        let (a, b, c) = (
            Point3::new(0.0, 0.0, 0.0),
            Point3::new(2.0, 0.0, 0.0),
            Point3::new(0.0, 2.0, 0.0),
        );
        for (p, want) in [
            (Point3::new(0.5, 0.5, 3.0), 3.0),          // above the face
            (Point3::new(1.0, -2.0, 0.0), 2.0),         // off edge ab
            (Point3::new(-1.5, 1.0, 2.0), 2.5),         // off edge ca
            (Point3::new(2.0, 2.0, 0.0), 2f64.sqrt()),  // off edge bc
            (Point3::new(-3.0, -4.0, 0.0), 5.0),        // beyond corner a
            (Point3::new(3.0, -1.0, 1.0), 3f64.sqrt()), // beyond corner b
            (Point3::new(-1.0, 3.0, 0.0), 2f64.sqrt()), // beyond corner c
            (Point3::new(0.3, 0.4, 0.0), 0.0),          // on the face
        ] {
            let d = distance_to_triangle(&p, &a, &b, &c);
            assert!((d - want).abs() < 1e-15, "{p}: {d} vs {want}");
        }
    }

    /// Vertices, edge midpoints and face centroids are on the surface; so are points within the
    /// tolerance of a face; points twice the tolerance off a face are not.
    #[test]
    fn points_on_the_surface_are_on_it() {
        let mesh = unit_sphere(1);
        let v = mesh.vertices();
        let t = mesh.triangles()[7];
        let centroid = Point3::from((v[t[0]].coords + v[t[1]].coords + v[t[2]].coords) / 3.0);
        let mid = Point3::from((v[t[0]].coords + v[t[1]].coords) / 2.0);
        let tol = 1e-9;
        for p in [v[3], v[t[0]], mid, centroid] {
            assert_eq!(containment(&mesh, &p, tol), Containment::OnSurface, "{p}");
            assert!(matches!(
                check_in_fluid(&mesh, &p),
                Err(MeshError::SingularityInside {
                    on_surface: true,
                    ..
                })
            ));
        }
        let n = (v[t[1]] - v[t[0]]).cross(&(v[t[2]] - v[t[0]])).normalize();
        assert_eq!(
            containment(&mesh, &(centroid + n * 0.5 * tol), tol),
            Containment::OnSurface
        );
        assert_eq!(
            containment(&mesh, &(centroid + n * 2.0 * tol), tol),
            Containment::Outside
        );
        assert_eq!(
            containment(&mesh, &(centroid - n * 2.0 * tol), tol),
            Containment::Inside
        );
    }

    /// The reproducers: the prolate spheroid a = 1, c = 2 with the singularity on its axis at 1.5
    /// (inside: it reaches z = 2), and the unit sphere scaled by 1e30 with the singularity at 3; the
    /// error carries the point and the winding number.
    #[test]
    fn a_singularity_inside_a_spheroid_or_a_huge_sphere_is_refused() {
        let prolate = spheroid(&SpheroidOptions {
            equatorial: 1.0,
            polar: 2.0,
            level: 2,
        })
        .unwrap();
        let p = Point3::new(0.0, 0.0, -1.5);
        match check_in_fluid(&prolate, &p) {
            Err(MeshError::SingularityInside {
                point,
                winding,
                distance,
                on_surface: false,
            }) => {
                assert_eq!(point, [0.0, 0.0, -1.5]);
                assert!((winding - 1.0).abs() < 1e-12);
                assert!(distance > 0.4 && distance <= 0.5 + 1e-12, "{distance}");
            }
            other => panic!("{other:?}"),
        }
        assert!(check_in_fluid(&prolate, &Point3::new(0.0, 0.0, -2.5)).is_ok());
        assert!(check_in_fluid(&prolate, &Point3::new(-1.5, 0.0, 0.0)).is_ok());
        let huge = scaled(&unit_sphere(2), 1e30);
        let e = check_in_fluid(&huge, &Point3::new(-3.0, 0.0, 0.0)).unwrap_err();
        assert!(
            matches!(e, MeshError::SingularityInside { point, .. } if point == [-3.0, 0.0, 0.0])
        );
        let msg = e.to_string();
        assert!(
            msg.contains("(-3, 0, 0)") && msg.contains("inside"),
            "{msg}"
        );
        assert!(check_in_fluid(&huge, &Point3::new(-3e30, 0.0, 0.0)).is_ok());
        assert!(matches!(
            check_in_fluid(&huge, &Point3::new(f64::NAN, 0.0, 0.0)),
            Err(MeshError::InvalidOption { .. })
        ));
    }
}
