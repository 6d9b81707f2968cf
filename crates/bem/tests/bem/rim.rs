//! The rim's singular part ([`janus_bem::rim`]) on Janus spheres: its graded support rule against an
//! independent one-dimensional quadrature of the same function.

use janus_bem::rim::{RimCurve, RimSingular, RimSubtraction};
use janus_bem::{BoundarySpace, QuadratureOptions};
use janus_mesh::{janus_sphere, Cap, JanusOptions, QuadMesh, Shape};
use nalgebra::{Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

/// The curved-P2 Janus sphere of balance `chi` (exact sphere geometry), groups 0 emitting, 1 absorbing.
fn janus_space(chi: f64, level: u32) -> Result<BoundarySpace, Box<dyn std::error::Error>> {
    let flat = janus_sphere(&JanusOptions::new(chi, level).with_grading(2.0))?;
    let q = QuadMesh::from_flat(&flat, &Shape::JanusSphere { chi })?;
    let groups = q
        .caps()
        .ok_or("no caps")?
        .iter()
        .map(|c| usize::from(*c == Cap::Absorbing))
        .collect();
    Ok(BoundarySpace::quadratic_on_sphere(
        &q,
        Point3::origin(),
        1.0,
        &QuadratureOptions::default(),
    )?
    .with_groups(groups)?)
}

/// `int_cap S n_z dS` on a rim `z = -chi` by the midpoint rule in the polar angle (the function is
/// axisymmetric to the rim edges' deviation from the circle): emitting, absorbing.
fn polar_moments(space: &BoundarySpace, s: &RimSingular, chi: f64) -> [f64; 2] {
    let theta_r = (-chi).acos();
    let mut out = [0.0; 2];
    // Split at the rim so each side's log is integrated on its own (midpoint: O(n^-2 ln n)).
    for (side, (a, b)) in [(0.0, theta_r), (theta_r, PI)].into_iter().enumerate() {
        let n = 40_000;
        let h = (b - a) / n as f64;
        for i in 0..n {
            let th = a + h * (i as f64 + 0.5);
            let x = Vector3::new(th.sin() * 0.37f64.cos(), th.sin() * 0.37f64.sin(), th.cos());
            out[side] += s.value(space, &x) * 2.0 * PI * th.sin() * th.cos() * h;
        }
    }
    out
}

#[test]
fn graded_rule_integrates_the_log_singular_part_like_a_polar_quadrature() {
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    for _ in 0..3 {
        let chi: f64 = rng.random_range(-0.85..0.85);
        let space = janus_space(chi, 2).unwrap();
        let curve = RimCurve::between_groups(&space, 1).unwrap();
        let theta_r = (-chi).acos();
        let radius = [
            1.6 * (0.5 * theta_r).sin(),
            1.6 * (0.5 * (PI - theta_r)).sin(),
        ];
        let singular = RimSingular::new(curve, 2.0 / (1.0 - chi), radius).unwrap();
        let want = polar_moments(&space, &singular, chi);
        let known = RimSubtraction::new(&space, singular).unwrap();
        for (g, w) in want.iter().enumerate() {
            let m = known.normal_moment(Some(g));
            assert!(m.x.abs() < 1e-7 && m.y.abs() < 1e-7, "{m:?}");
            let err = (m.z - w).abs();
            // Level 2: measured within 4e-6 (one Gauss strip instead of the graded ones: 1e-5).
            assert!(
                err < 6e-6 * w.abs().max(1e-2),
                "chi {chi}, cap {g}: {} vs {w}",
                m.z
            );
        }
        // The remainder vanishes at the nodes' own interpolation and is finite.
        assert!(known.remainder().iter().all(|r| r.is_finite()));
        assert!(known.nodal().iter().all(|r| r.is_finite()));
    }
}

#[test]
fn bad_rim_options_are_typed_errors() {
    let space = janus_space(0.2, 1).unwrap();
    let curve = RimCurve::between_groups(&space, 1).unwrap();
    assert!(RimSingular::new(curve.clone(), f64::NAN, [0.5, 0.5]).is_err());
    assert!(RimSingular::new(curve.clone(), 1.0, [0.0, 0.5]).is_err());
    assert!(RimSingular::new(curve, 1.0, [0.5, f64::INFINITY]).is_err());
    // A group with no boundary: no rim.
    assert!(RimCurve::between_groups(&space, 7).is_err());
}
