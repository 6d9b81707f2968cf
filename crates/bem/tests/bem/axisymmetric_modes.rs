//! The every-mode axisymmetric solver against exact solutions on the unit sphere.

use janus_bem::axisymmetric::{AllModesNeumann, Meridian, PanelOptions, Panels};
use janus_exact::point_source::neumann_image;
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

/// The associated Legendre function `P_l^m(cos t)` without the Condon-Shortley phase (upward in `l`
/// from `P_m^m = (2m - 1)!! sin^m t`).
fn assoc_legendre(l: usize, m: usize, t: f64) -> f64 {
    let (s, x) = t.sin_cos();
    let mut pmm = 1.0;
    for k in 1..=m {
        pmm *= (2 * k - 1) as f64 * s;
    }
    if l == m {
        return pmm;
    }
    let mut p0 = pmm;
    let mut p1 = x * (2 * m + 1) as f64 * pmm;
    for n in m + 2..=l {
        let p2 = ((2 * n - 1) as f64 * x * p1 - (n + m - 1) as f64 * p0) / (n - m) as f64;
        p0 = p1;
        p1 = p2;
    }
    p1
}

#[test]
fn sphere_harmonics_of_every_order() {
    // On the unit sphere (1/2 - K) Y_l^m = (l + 1) / (2l + 1) Y_l^m: the data (l + 1) / (2l + 1) P_l^m
    // give u_m = P_l^m, for m = 0..=12 on one operator (relative to the largest |P_l^m|).
    let max_mode = 12;
    let panels = Panels::new(&[], &PanelOptions::default()).unwrap();
    let op = AllModesNeumann::new(Meridian::sphere(), panels, max_mode).unwrap();
    let nodes = op.panels().nodes().to_vec();
    for l in 0..=max_mode + 3 {
        let rhs: Vec<Vec<f64>> = (0..=max_mode)
            .map(|m| {
                let c = if m <= l {
                    (l + 1) as f64 / (2 * l + 1) as f64
                } else {
                    0.0
                };
                nodes
                    .iter()
                    .map(|&t| c * assoc_legendre(l, m.min(l), t))
                    .collect()
            })
            .collect();
        let sol = op.solve(&rhs).unwrap();
        for m in 0..=max_mode.min(l) {
            let scale = nodes
                .iter()
                .map(|&t| assoc_legendre(l, m, t).abs())
                .fold(0.0, f64::max);
            let worst = nodes
                .iter()
                .zip(&sol.u[m])
                .map(|(&t, u)| (u - assoc_legendre(l, m, t)).abs())
                .fold(0.0, f64::max);
            assert!(
                worst <= 1e-12 * scale,
                "l = {l}, m = {m}: error {worst:e} of {scale:e}"
            );
        }
    }
}

#[test]
fn point_source_matches_the_neumann_image_off_the_axis() {
    // The impermeable unit sphere and a unit source at R = 1.3..3 off the axis: the mode sum at random
    // surface points against the closed-form Neumann image (Kelvin image plus line sink), panels graded
    // toward the source's foot, M from the decay rate at the foot (e^(-M eta) < 1e-15).
    let mut rng = ChaCha8Rng::seed_from_u64(2401);
    for _ in 0..3 {
        let r = 1.3 + 1.7 * rng.random::<f64>();
        let th = 0.3 + 2.5 * rng.random::<f64>();
        let source = [r * th.sin(), r * th.cos()];
        // The foot is at t = th; zeta - 1 there = (r - 1)^2 / (2 sin^2 th r).
        let x = (r - 1.0).powi(2) / (2.0 * th.sin().powi(2) * r);
        let eta = (x + (x * (2.0 + x)).sqrt()).ln_1p();
        let max_mode = (36.0 / eta).ceil() as usize;
        let opts = PanelOptions {
            ratio: 0.5,
            layers: 3,
            ..PanelOptions::default()
        };
        let panels = Panels::new(&[th], &opts).unwrap();
        let op = AllModesNeumann::new(Meridian::sphere(), panels, max_mode).unwrap();
        let sol = op.point_source(source).unwrap();
        let src = Vector3::new(source[0], 0.0, source[1]);
        let mut worst = 0.0f64;
        for _ in 0..40 {
            let t = PI * rng.random::<f64>();
            let psi = 2.0 * PI * rng.random::<f64>();
            let xs = Vector3::new(t.sin() * psi.cos(), t.sin() * psi.sin(), t.cos());
            let exact = neumann_image(&src, &xs);
            let got = op.sum(&sol, t, psi).value;
            worst = worst.max(((got - exact) / exact).abs());
        }
        println!("R = {r:.3}, Theta = {th:.3}: M = {max_mode}, worst relative {worst:.2e}");
        assert!(worst < 1e-12, "R = {r}, Theta = {th}: {worst:e}");
    }
}

#[test]
fn graded_rule_matches_the_bisection_reference() {
    // The default near-field rule against bisection to 2^-44 of a panel: the point-source solutions of
    // every mode agree to 1e-13 of the largest value (a spheroid, panels graded toward a breakpoint).
    use janus_bem::axisymmetric::NearRule;
    let meridian = Meridian::spheroid(0.7, 1.6).unwrap();
    let opts = PanelOptions {
        ratio: 0.5,
        layers: 3,
        ..PanelOptions::default()
    };
    let source = [1.1, 0.9];
    let max_mode = 24;
    let solve = |rule| {
        let panels = Panels::new(&[0.9], &opts).unwrap();
        let op = AllModesNeumann::with_rule(meridian, panels, max_mode, rule).unwrap();
        println!("{rule:?}: {:?}", op.timings());
        op.point_source(source).unwrap()
    };
    let fast = solve(NearRule::Graded);
    let slow = solve(NearRule::Bisection);
    let scale = slow.u[0].iter().fold(0.0f64, |a, v| a.max(v.abs()));
    let worst = fast
        .u
        .iter()
        .flatten()
        .zip(slow.u.iter().flatten())
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    println!("graded vs bisection: {:.2e} of {scale:.3}", worst / scale);
    assert!(worst <= 1e-13 * scale, "{:e}", worst / scale);
}

#[test]
fn graded_rule_of_modes_zero_and_one_matches_the_bisection() {
    // AxisymmetricNeumann with the graded near rule against its default bisection to 2^-44: the system
    // matrices `(1/2) I - K_m` agree to 1e-14 (entrywise, on a spheroid with a rim breakpoint) and a
    // Janus flux jump's solution to 1e-13.
    use janus_bem::axisymmetric::{AxisymmetricData, AxisymmetricNeumann, NearRule};
    let meridian = Meridian::spheroid(0.8, 1.5).unwrap();
    for mode in 0..=1u32 {
        let build = |rule| {
            let panels = Panels::new(&[2.1], &PanelOptions::default()).unwrap();
            AxisymmetricNeumann::with_rule(meridian, mode, panels, rule).unwrap()
        };
        let fast = build(NearRule::Graded);
        let slow = build(NearRule::Bisection);
        println!(
            "mode {mode}: graded {:?}, bisection {:?}",
            fast.timings(),
            slow.timings()
        );
        let (a, b) = (fast.system_matrix(), slow.system_matrix());
        let mut worst = 0.0f64;
        for i in 0..a.nrows() {
            for j in 0..a.ncols() {
                worst = worst.max((a[(i, j)] - b[(i, j)]).abs());
            }
        }
        assert!(worst < 1e-14, "mode {mode}: matrices differ by {worst:e}");
        let data = AxisymmetricData {
            nodal: fast
                .panels()
                .nodes()
                .iter()
                .map(|&t| if t < 2.1 { -1.0 } else { 0.7 })
                .collect(),
            rings: vec![],
        };
        let (uf, us) = (fast.solve(&data).unwrap(), slow.solve(&data).unwrap());
        let du =
            uf.u.iter()
                .zip(&us.u)
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max);
        println!("mode {mode}: matrices {worst:.1e}, solutions {du:.1e}");
        assert!(du < 1e-13, "mode {mode}: solutions differ by {du:e}");
    }
}
