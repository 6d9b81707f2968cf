//! Lamb's general solution against the rigid sphere, the squirmer (also rotated off the axis), band-limited
//! random surface velocities (met on the surface, Stokes by finite differences, force and torque by the
//! traction), the far field, the swimmer, and a Janus-like slip on a tilted rim.

use janus_exact::gauss::gauss_legendre;
use janus_exact::lamb::{
    LambError, LambFlow, ProjectionOptions, SurfaceExpansion, MAX_AXISYMMETRIC_DEGREE, MAX_DEGREE,
};
use janus_exact::rigid_sphere::{rotating_flow, translating_flow};
use janus_exact::spherical_harmonics::{full, full_len};
use janus_exact::Squirmer;
use nalgebra::{Complex, Matrix3, Rotation3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::PI;

fn normal(theta: f64, phi: f64) -> Vector3<f64> {
    let (st, ct) = theta.sin_cos();
    Vector3::new(st * phi.cos(), st * phi.sin(), ct)
}

fn random_unit(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let n = v.norm();
        if n > 0.1 && n <= 1.0 {
            return v / n;
        }
    }
}

fn random_vector(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    Vector3::new(
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
        rng.random_range(-1.0..1.0),
    )
}

fn project(
    u_s: impl Fn(&Vector3<f64>) -> Vector3<f64>,
    options: &ProjectionOptions,
) -> SurfaceExpansion {
    SurfaceExpansion::project(
        |theta, phi| Ok::<_, LambError>(u_s(&normal(theta, phi))),
        options,
    )
    .unwrap()
}

/// A random vector field whose Cartesian components are polynomials of degree <= `deg` in x, y, z
/// (normal and tangential parts on the sphere), independent of the harmonics code.
fn random_polynomial_field(
    rng: &mut ChaCha8Rng,
    deg: usize,
) -> Vec<(usize, usize, usize, Vector3<f64>)> {
    let mut terms = Vec::new();
    for i in 0..=deg {
        for j in 0..=deg - i {
            for k in 0..=deg - i - j {
                terms.push((i, j, k, random_vector(rng)));
            }
        }
    }
    terms
}

fn poly_value(terms: &[(usize, usize, usize, Vector3<f64>)], x: &Vector3<f64>) -> Vector3<f64> {
    terms.iter().fold(Vector3::zeros(), |acc, (i, j, k, c)| {
        acc + c * (x.x.powi(*i as i32) * x.y.powi(*j as i32) * x.z.powi(*k as i32))
    })
}

/// Random coefficients a_lm, b_lm, c_lm to degree `deg` (full tables, m >= 0 drawn).
fn random_coefficients(rng: &mut ChaCha8Rng, deg: usize) -> [Vec<Complex<f64>>; 3] {
    let mut out = [(); 3].map(|_| vec![Complex::new(0.0, 0.0); full_len(deg)]);
    for t in out.iter_mut() {
        for l in 0..=deg {
            t[full(l, 0)] = Complex::new(rng.random_range(-1.0..1.0), 0.0);
            for m in 1..=l as i64 {
                t[full(l, m)] =
                    Complex::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
            }
        }
    }
    out
}

/// The traction `sigma . n` on `r = 1` integrated: `(int f dS, int x x f dS)` by Gauss x trapezoid.
fn traction_integrals(flow: &LambFlow, nodes: usize) -> (Vector3<f64>, Vector3<f64>) {
    let (x, w) = gauss_legendre(nodes);
    let nphi = 2 * nodes;
    let (mut f, mut t) = (Vector3::zeros(), Vector3::zeros());
    for (&ct, &wj) in x.iter().zip(&w) {
        for k in 0..nphi {
            let phi = 2.0 * PI * k as f64 / nphi as f64;
            let n = normal(ct.acos(), phi);
            let e = flow.evaluate(&n).unwrap();
            let g = e.velocity_gradient;
            let sigma = -Matrix3::identity() * e.pressure + (g + g.transpose()) * flow.viscosity();
            let fn_ = sigma * n * (wj * 2.0 * PI / nphi as f64);
            f += fn_;
            t += n.cross(&fn_);
        }
    }
    (f, t)
}

#[test]
fn rigid_motions_are_the_translating_and_rotating_sphere() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for _ in 0..5 {
        let (u, w, mu) = (
            random_vector(&mut rng),
            random_vector(&mut rng),
            rng.random_range(0.2..3.0),
        );
        let e = project(|n| u + w.cross(n), &ProjectionOptions::new(4));
        let flow = LambFlow::new(&e, mu).unwrap();
        for _ in 0..20 {
            let x = random_unit(&mut rng) * rng.random_range(1.0..6.0);
            let want = translating_flow(1.0, &u, &x) + rotating_flow(1.0, &w, &x);
            let (got, p) = flow.velocity_and_pressure(&x).unwrap();
            assert!((got - want).norm() < 1e-13, "{got} {want}");
            // p = (3/2) mu U . x / r^3 (the rotation has none).
            let pw = 1.5 * mu * u.dot(&x) / x.norm().powi(3);
            assert!((p - pw).abs() < 1e-13 * mu);
        }
        assert!((flow.force() + u * (6.0 * PI * mu)).norm() < 1e-13 * mu);
        assert!((flow.torque() + w * (8.0 * PI * mu)).norm() < 1e-13 * mu);
        // The rigid body's "swimmer" is at rest with a rigid slip: U = -u, Omega = -w.
        let m = e.swimmer_motion();
        assert!((m.velocity + u).norm() < 1e-14 && (m.angular_velocity + w).norm() < 1e-14);
    }
}

fn random_squirmer(rng: &mut ChaCha8Rng, nmax: usize) -> Squirmer {
    let mut modes = vec![0.0];
    modes.extend((1..=nmax).map(|_| rng.random_range(-1.0..1.0)));
    Squirmer { modes }
}

#[test]
fn axisymmetric_slip_is_the_squirmer() {
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    for _ in 0..4 {
        let s = random_squirmer(&mut rng, 6);
        let e = project(|n| s.slip(n), &ProjectionOptions::new(8));
        let (flow, motion) = LambFlow::swimmer(&e, 1.0).unwrap();
        assert!((motion.velocity - Vector3::z() * s.speed()).norm() < 1e-14);
        assert!(motion.angular_velocity.norm() < 1e-14);
        for _ in 0..30 {
            let x = random_unit(&mut rng) * rng.random_range(1.0..5.0);
            let got = flow.velocity(&x).unwrap();
            assert!(
                (got - s.velocity(&x)).norm() < 1e-13,
                "{got} {}",
                s.velocity(&x)
            );
        }
    }
}

#[test]
fn rotated_squirmer_off_the_axis() {
    // The squirmer about a random axis: every azimuthal mode about z, exact answer R v(R^T x).
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for _ in 0..4 {
        let s = random_squirmer(&mut rng, 7);
        let rot = Rotation3::from_scaled_axis(random_vector(&mut rng) * 2.0);
        let e = project(
            |n| rot * s.slip(&(rot.inverse() * n)),
            &ProjectionOptions::new(9),
        );
        let (flow, motion) = LambFlow::swimmer(&e, 1.0).unwrap();
        assert!((motion.velocity - rot * Vector3::z() * s.speed()).norm() < 1e-14);
        for _ in 0..30 {
            let x = random_unit(&mut rng) * rng.random_range(1.0..5.0);
            let want = rot * s.velocity(&(rot.inverse() * x));
            assert!((flow.velocity(&x).unwrap() - want).norm() < 1e-13);
        }
    }
}

#[test]
fn band_limited_coefficients_are_recovered() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    let [a, b, c] = random_coefficients(&mut rng, 8);
    let given = SurfaceExpansion::from_coefficients(8, &a, &b, &c).unwrap();
    // u_s from the solid-harmonic gradient route, projected by the theta-derivative route.
    let e = project(|n| given.surface_velocity(n), &ProjectionOptions::new(11));
    for l in 0..=11usize {
        for m in -(l as i64)..=l as i64 {
            let got = e.coefficient(l, m);
            let want = given.coefficient(l, m);
            for k in 0..3 {
                if l == 0 && k > 0 {
                    continue;
                }
                assert!(
                    (got[k] - want[k]).norm() < 1e-13,
                    "l {l} m {m} k {k}: {} {}",
                    got[k],
                    want[k]
                );
            }
        }
    }
    let t = e.truncation();
    assert!(
        t.spectrum[9..].iter().all(|&v| v < 1e-13),
        "{:?}",
        &t.spectrum[9..]
    );
    assert!(
        t.discarded_l2 < 1e-6 * t.norm && t.tail_l2 < 1e-12 * t.norm,
        "{t:?}"
    );
    // The moments from the quadrature equal those from the coefficients.
    assert!((e.integral() - given.integral()).norm() < 1e-13);
    assert!((e.moment() - given.moment()).norm() < 1e-13);
}

#[test]
fn high_degree_expansion_is_stable() {
    // Random coefficients to degree 100 (amplitude (l+1)^-1): recovered by the projection at degree
    // 102 and met on the surface by the flow.
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    let deg = 100;
    let mut t = random_coefficients(&mut rng, deg);
    for table in t.iter_mut() {
        for l in 0..=deg {
            for m in -(l as i64)..=l as i64 {
                table[full(l, m)] /= (l + 1) as f64;
            }
        }
    }
    let given = SurfaceExpansion::from_coefficients(deg, &t[0], &t[1], &t[2]).unwrap();
    let e = project(
        |n| given.surface_velocity(n),
        &ProjectionOptions::new(deg + 2),
    );
    let mut worst: f64 = 0.0;
    for l in 1..=deg {
        for m in -(l as i64)..=l as i64 {
            let (got, want) = (e.coefficient(l, m), given.coefficient(l, m));
            for k in 0..3 {
                worst = worst.max((got[k] - want[k]).norm());
            }
        }
    }
    assert!(worst < 1e-12, "{worst}");
    let flow = LambFlow::new(&given, 1.0).unwrap();
    for _ in 0..20 {
        let n = random_unit(&mut rng);
        let want = given.surface_velocity(&n);
        assert!((flow.velocity(&n).unwrap() - want).norm() < 1e-11 * (1.0 + want.norm()));
    }
}

#[test]
fn random_surface_velocity_is_met_on_the_surface() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..3 {
        let terms = random_polynomial_field(&mut rng, 8);
        let e = project(|n| poly_value(&terms, n), &ProjectionOptions::new(10));
        let flow = LambFlow::new(&e, 1.0).unwrap();
        let scale = e.truncation().norm / (4.0 * PI).sqrt();
        let mut worst: f64 = 0.0;
        for _ in 0..200 {
            let n = random_unit(&mut rng);
            let want = poly_value(&terms, &n);
            worst = worst.max((flow.velocity(&n).unwrap() - want).norm());
            assert!((e.surface_velocity(&n) - want).norm() < 1e-12 * scale);
        }
        assert!(worst < 1e-12 * scale, "{worst} of {scale}");
        // Degree 8 polynomials are vector harmonics of degree <= 9.
        assert!(e.truncation().spectrum[10] < 1e-13 * scale);
        // The same on a grid with a random pole and a break, enough nodes to stay exact (the cubic
        // grading triples the degree in cos(theta)).
        let mut options = ProjectionOptions::with_breaks(10, random_vector(&mut rng), &[0.3]);
        options.theta_nodes = 3 * 12 + 2;
        let er = project(|n| poly_value(&terms, n), &options);
        let fr = LambFlow::new(&er, 1.0).unwrap();
        for _ in 0..50 {
            let x = random_unit(&mut rng) * rng.random_range(1.0..3.0);
            let d = (fr.velocity(&x).unwrap() - flow.velocity(&x).unwrap()).norm();
            assert!(d < 1e-12 * scale, "{d} of {scale}");
            let (a, b) = (fr.evaluate(&x).unwrap(), flow.evaluate(&x).unwrap());
            let g = (a.velocity_gradient - b.velocity_gradient).norm()
                + (a.pressure_gradient - b.pressure_gradient).norm()
                + (a.pressure - b.pressure).abs();
            assert!(g < 1e-11 * scale, "{g} of {scale}");
        }
        assert!((fr.force() - flow.force()).norm() < 1e-12 * scale * 4.0 * PI);
        assert!((fr.torque() - flow.torque()).norm() < 1e-12 * scale * 4.0 * PI);
        assert!((er.integral() - e.integral()).norm() < 1e-12 * scale * 4.0 * PI);
    }
}

#[test]
fn flow_solves_stokes_by_finite_differences() {
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let [a, b, c] = random_coefficients(&mut rng, 8);
    let e = SurfaceExpansion::from_coefficients(8, &a, &b, &c).unwrap();
    let mu = 1.7;
    let flow = LambFlow::new(&e, mu).unwrap();
    let fd = |h: f64, x: &Vector3<f64>| {
        // Central differences of u and p, and of the analytic grad u (for the Laplacian).
        let (mut gu, mut gp, mut lap) = (Matrix3::zeros(), Vector3::zeros(), Vector3::zeros());
        for j in 0..3 {
            let mut d = Vector3::zeros();
            d[j] = h;
            let (p1, p0) = (
                flow.evaluate(&(x + d)).unwrap(),
                flow.evaluate(&(x - d)).unwrap(),
            );
            let du = (p1.velocity - p0.velocity) / (2.0 * h);
            gu.set_column(j, &du);
            gp[j] = (p1.pressure - p0.pressure) / (2.0 * h);
            lap += (p1.velocity_gradient.column(j) - p0.velocity_gradient.column(j)) / (2.0 * h);
        }
        (gu, gp, lap)
    };
    for _ in 0..40 {
        let x = random_unit(&mut rng) * rng.random_range(1.05..3.0);
        let at = flow.evaluate(&x).unwrap();
        let scale = at.velocity_gradient.norm() + at.pressure_gradient.norm() / mu;
        // Divergence-free exactly (the sums, not differences).
        assert!(at.velocity_gradient.trace().abs() < 1e-12 * scale);
        assert!((at.velocity - flow.velocity(&x).unwrap()).norm() < 1e-13 * scale);
        // Tolerance from the FD error itself: 10x the change between steps h and h/2, plus rounding.
        let (g1, p1, l1) = fd(1e-4, &x);
        let (g2, p2, l2) = fd(5e-5, &x);
        let tol = |a: f64| 10.0 * a + 1e-9 * scale;
        assert!((at.velocity_gradient - g2).norm() < tol((g1 - g2).norm()));
        assert!((at.pressure_gradient - p2).norm() < tol((p1 - p2).norm()) * mu);
        // grad p = mu Laplacian u.
        assert!(
            (at.pressure_gradient - l2 * mu).norm() < tol((l1 - l2).norm()) * mu,
            "{} {}",
            at.pressure_gradient,
            l2 * mu
        );
    }
}

#[test]
fn force_and_torque_equal_the_traction_integrals() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let [a, b, c] = random_coefficients(&mut rng, 8);
    let e = SurfaceExpansion::from_coefficients(8, &a, &b, &c).unwrap();
    let flow = LambFlow::new(&e, 0.6).unwrap();
    let (f, t) = traction_integrals(&flow, 16);
    let scale = flow.force().norm() + flow.torque().norm();
    assert!(
        (f - flow.force()).norm() < 1e-12 * scale,
        "{f} {}",
        flow.force()
    );
    assert!(
        (t - flow.torque()).norm() < 1e-12 * scale,
        "{t} {}",
        flow.torque()
    );
    // F = -(3 mu / 2) int u_s dS, T = -3 mu int n x u_s dS.
    assert!((flow.force() + e.integral() * 0.9).norm() < 1e-13 * scale);
    assert!((flow.torque() + e.moment() * 1.8).norm() < 1e-13 * scale);
}

#[test]
fn far_field_is_the_stokeslet_and_the_swimmers_decays_faster() {
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let terms = random_polynomial_field(&mut rng, 6);
    let e = project(|n| poly_value(&terms, n), &ProjectionOptions::new(8));
    let mu = 1.3;
    let flow = LambFlow::new(&e, mu).unwrap();
    let (swimmer, _) = LambFlow::swimmer(&e, mu).unwrap();
    for _ in 0..10 {
        let d = random_unit(&mut rng);
        for r in [1e3, 1e4] {
            let x = d * r;
            // The Stokeslet of the force on the fluid, -F: u = -F (I + d d) / (8 pi mu r).
            let st = -(flow.force() + d * d.dot(&flow.force())) / (8.0 * PI * mu * r);
            let u = flow.velocity(&x).unwrap();
            assert!((u - st).norm() < 20.0 / r * st.norm().max(1e-3 * flow.force().norm() / r));
        }
        // The swimmer: no Stokeslet, so r^2 u converges like 1/r (the source and the stresslet, both
        // radial at leading order; no rotlet): its differences halve as r doubles.
        let r2u = |r: f64| swimmer.velocity(&(d * r)).unwrap() * (r * r);
        let (a, b, c) = (r2u(1e3), r2u(2e3), r2u(4e3));
        let (d1, d2) = ((a - b).norm(), (b - c).norm());
        assert!(d2 < 0.6 * d1 && d2 > 0.4 * d1, "{d1} {d2}");
        let far = r2u(1e6);
        assert!((far - d * d.dot(&far)).norm() < 1e-4 * far.norm(), "{far}");
    }
}

#[test]
fn swimmer_is_force_and_torque_free() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    let [a, b, c] = random_coefficients(&mut rng, 8);
    let e = SurfaceExpansion::from_coefficients(8, &a, &b, &c).unwrap();
    let (flow, motion) = LambFlow::swimmer(&e, 2.0).unwrap();
    let fixed = LambFlow::new(&e, 2.0).unwrap();
    let scale = fixed.force().norm() + fixed.torque().norm();
    assert!(flow.force().norm() < 1e-14 * scale && flow.torque().norm() < 1e-14 * scale);
    let (f, t) = traction_integrals(&flow, 16);
    assert!(
        f.norm() < 1e-12 * scale && t.norm() < 1e-12 * scale,
        "{f} {t}"
    );
    // On the surface: U + Omega x n + u_s.
    for _ in 0..50 {
        let n = random_unit(&mut rng);
        let want = motion.velocity + motion.angular_velocity.cross(&n) + e.surface_velocity(&n);
        assert!((flow.velocity(&n).unwrap() - want).norm() < 1e-12);
    }
}

/// The slip `u_theta' = sin(theta') ln|cos(theta') - x_rim|` about the tilted axis `rot z`: a
/// log-singular Janus-like rim on a tilted circle.
fn tilted_rim_slip(theta: f64, x_rim: f64) -> f64 {
    theta.sin() * (theta.cos() - x_rim).abs().ln()
}

#[test]
fn tilted_janus_rim_converges_with_degree() {
    let x_rim: f64 = 0.2;
    let rot = Rotation3::from_scaled_axis(Vector3::new(0.4, -0.6, 0.3));
    // The exact flow: the squirmer of the same slip about its own axis, rotated; modes by graded Gauss.
    let reference = Squirmer::from_slip_graded_to_rim(
        |t| Ok::<f64, ()>(tilted_rim_slip(t, x_rim)),
        x_rim.acos(),
        1200,
        &{
            let (x, w) = gauss_legendre(1500);
            x.iter()
                .zip(&w)
                .map(|(x, w)| (0.5 * (1.0 + x), 0.5 * w))
                .collect::<Vec<_>>()
        },
    )
    .unwrap();
    let slip = |n: &Vector3<f64>| {
        let m = rot.inverse() * n;
        let ct = m.z.clamp(-1.0, 1.0);
        let st = (1.0 - ct * ct).sqrt();
        let phi = m.y.atan2(m.x);
        let et = Vector3::new(ct * phi.cos(), ct * phi.sin(), -st);
        rot * (et * tilted_rim_slip(ct.acos(), x_rim))
    };
    let mut rng = ChaCha8Rng::seed_from_u64(10);
    let points: Vec<Vector3<f64>> = (0..40).map(|_| random_unit(&mut rng)).collect();
    let axis = rot * Vector3::z();
    // Rows: [L, aligned?, |dU|, max |du| at r = 1.02, 1.1, 1.5, 3].
    let mut rows = Vec::new();
    for l in [10usize, 20, 40, 80] {
        for aligned in [false, true] {
            let options = if aligned {
                ProjectionOptions::with_breaks(l, axis, &[x_rim])
            } else {
                ProjectionOptions::new(l)
            };
            let e = project(slip, &options);
            let (flow, motion) = LambFlow::swimmer(&e, 1.0).unwrap();
            let mut row = vec![(motion.velocity - axis * reference.speed()).norm()];
            for r in [1.02, 1.1, 1.5, 3.0] {
                let worst = points
                    .iter()
                    .map(|n| {
                        let x = n * r;
                        let want = rot * reference.velocity(&(rot.inverse() * x));
                        (flow.velocity(&x).unwrap() - want).norm()
                    })
                    .fold(0.0, f64::max);
                row.push(worst);
            }
            let t = e.truncation();
            row.extend([t.tail_l2, t.discarded_l2]);
            eprintln!(
                "L {l} aligned {aligned}: |dU| {:.2e}, max |du| at r = 1.02, 1.1, 1.5, 3: {:.2e} {:.2e} {:.2e} {:.2e}; E_L {:.2e} q {:.2} tail {:.2e} discarded {:.2e}",
                row[0], row[1], row[2], row[3], row[4], t.spectrum[l], t.decay_exponent, t.tail_l2, t.discarded_l2
            );
            rows.push(row);
        }
    }
    // Aligned and graded to the rim: the swimming velocity to 1e-9 from L = 20, and the flow's error
    // falls like r^-L (measured: r = 1.5, L = 20 -> 40 by 3.5e3 = 1.5^20; r = 1.1, L = 40 -> 80 by 40,
    // 1.1^40 = 45) down to the reference's 1e-11.
    let at = |l: usize, aligned: bool| {
        let k = [10, 20, 40, 80].iter().position(|&v| v == l).unwrap_or(0);
        &rows[2 * k + usize::from(aligned)]
    };
    for l in [20, 40, 80] {
        assert!(at(l, true)[0] < 1e-9, "{:?}", at(l, true));
    }
    // The fitted tail matches the discarded norm Parseval measures (0.53 and 0.48 at L = 80).
    let r = at(80, true)[5] / at(80, true)[6];
    assert!(r > 0.5 && r < 2.0, "{:?}", at(80, true));
    assert!(at(40, true)[4] < 1e-10 && at(80, true)[4] < 1e-10);
    assert!(at(80, true)[3] < 1e-9 && at(40, true)[3] < 1e-6);
    assert!(at(20, true)[3] > 1e3 * at(40, true)[3]);
    assert!(at(40, true)[2] > 10.0 * at(80, true)[2] && at(80, true)[2] < 1e-3);
    // The plain grid (not aligned with the rim) stops near 1e-3 at every r: the log singularity's
    // quadrature error, not the truncation.
    assert!(at(80, false)[4] > 1e-4 && at(80, false)[4] < 1e-2);
    assert!(at(80, false)[0] > 1e-4 && at(80, false)[0] < 1e-2);
    // Oversampling the plain grid helps only slowly (measured at L = 40, |dU|: 1.5e-3 plain, 4.1e-4,
    // 9.4e-5, 6.2e-5 at 2, 4, 8 times the nodes): a log singularity on a grid that does not follow it.
    let mut last = at(40, false)[0];
    for (f, most) in [(2usize, 1e-3), (8, 1e-4)] {
        let e = project(slip, &ProjectionOptions::oversampled(40, f));
        let (_, motion) = LambFlow::swimmer(&e, 1.0).unwrap();
        let du = (motion.velocity - axis * reference.speed()).norm();
        assert!(du < most && du < last && du > 1e-6, "x{f}: {du}");
        last = du;
    }
}

#[test]
fn axisymmetric_part_reaches_the_near_band() {
    // The tilted log-singular rim plus a non-axisymmetric polynomial part: degree 24 for every mode
    // and 2500 for the axisymmetric one about the rim's axis. Reference: the rim's squirmer (rotated)
    // plus the polynomial part's own swimmer (band-limited, exact).
    let x_rim: f64 = -0.3;
    let rot = Rotation3::from_scaled_axis(Vector3::new(-0.5, 0.2, 0.9));
    let axis = rot * Vector3::z();
    let rule: Vec<(f64, f64)> = {
        let (x, w) = gauss_legendre(4000);
        x.iter()
            .zip(&w)
            .map(|(x, w)| (0.5 * (1.0 + x), 0.5 * w))
            .collect()
    };
    let squirmer = Squirmer::from_slip_graded_to_rim(
        |t| Ok::<f64, ()>(tilted_rim_slip(t, x_rim)),
        x_rim.acos(),
        2500,
        &rule,
    )
    .unwrap();
    let rim = |n: &Vector3<f64>| {
        let m = rot.inverse() * n;
        let ct = m.z.clamp(-1.0, 1.0);
        let st = (1.0 - ct * ct).sqrt();
        let phi = m.y.atan2(m.x);
        let et = Vector3::new(ct * phi.cos(), ct * phi.sin(), -st);
        rot * (et * tilted_rim_slip(ct.acos(), x_rim))
    };
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    let terms: Vec<_> = random_polynomial_field(&mut rng, 4)
        .into_iter()
        .map(|(i, j, k, c)| (i, j, k, c * 0.2))
        .collect();
    let (poly_flow, poly_motion) = LambFlow::swimmer(
        &project(|n| poly_value(&terms, n), &ProjectionOptions::new(6)),
        1.0,
    )
    .unwrap();
    let mut options = ProjectionOptions::with_breaks(24, axis, &[x_rim]);
    options.axisymmetric_degree = 2500;
    let e = project(|n| rim(n) + poly_value(&terms, n), &options);
    let (flow, motion) = LambFlow::swimmer(&e, 1.0).unwrap();
    assert_eq!(flow.axisymmetric_degree(), 2500);
    let u_want = axis * squirmer.speed() + poly_motion.velocity;
    // U from the degree-24 grid (52 graded nodes per piece): 1.0e-10.
    assert!(
        (motion.velocity - u_want).norm() < 5e-10,
        "{}",
        (motion.velocity - u_want).norm()
    );
    for r in [1.02, 1.05, 1.1, 1.2, 2.0] {
        let mut worst: f64 = 0.0;
        for _ in 0..20 {
            let x = random_unit(&mut rng) * r;
            let want =
                rot * squirmer.velocity(&(rot.inverse() * x)) + poly_flow.velocity(&x).unwrap();
            worst = worst.max((flow.velocity(&x).unwrap() - want).norm());
        }
        // Measured 2.0e-10, 1.7e-10, 4.5e-10, 2.6e-10, 5.6e-11 at r = 1.02, 1.05, 1.1, 1.2, 2 (the
        // swimming velocity's 1e-10 included): the near band as accurate as the far field.
        assert!(worst < 1e-9, "r {r}: {worst}");
    }
    assert!(matches!(
        flow.evaluate(&Vector3::new(2.0, 0.0, 0.0)),
        Err(LambError::GradientsOfAxisymmetricPart {
            degree: 24,
            axisymmetric: 2500
        })
    ));
}

#[test]
fn bad_input_is_an_error() {
    let ok = |_: f64, _: f64| Ok::<_, LambError>(Vector3::x());
    assert!(matches!(
        SurfaceExpansion::project(ok, &ProjectionOptions::new(0)),
        Err(LambError::Degree { degree: 0, .. })
    ));
    assert!(matches!(
        SurfaceExpansion::project(ok, &ProjectionOptions::new(MAX_DEGREE + 1)),
        Err(LambError::Degree { .. })
    ));
    let few = ProjectionOptions {
        degree: 10,
        theta_nodes: 5,
        phi_nodes: 40,
        ..ProjectionOptions::new(10)
    };
    assert!(matches!(
        SurfaceExpansion::project(ok, &few),
        Err(LambError::Nodes { theta: 5, .. })
    ));
    for (axis, breaks) in [
        (Vector3::zeros(), vec![]),
        (Vector3::z(), vec![0.5, 0.2]),
        (Vector3::z(), vec![1.0]),
        (Vector3::new(f64::NAN, 0.0, 1.0), vec![0.0]),
    ] {
        let bad = ProjectionOptions::with_breaks(4, axis, &breaks);
        assert!(matches!(
            SurfaceExpansion::project(ok, &bad),
            Err(LambError::Grid { .. })
        ));
    }
    for l0 in [3, MAX_AXISYMMETRIC_DEGREE + 1] {
        let mut bad = ProjectionOptions::new(4);
        bad.axisymmetric_degree = l0;
        assert!(matches!(
            SurfaceExpansion::project(ok, &bad),
            Err(LambError::AxisymmetricDegree { .. })
        ));
    }
    let nan = |theta: f64, _: f64| {
        Ok::<_, LambError>(if theta > 1.0 {
            Vector3::new(f64::NAN, 0.0, 0.0)
        } else {
            Vector3::x()
        })
    };
    assert!(matches!(
        SurfaceExpansion::project(nan, &ProjectionOptions::new(4)),
        Err(LambError::NonFiniteVelocity { .. })
    ));
    // The closure's own error passes through.
    #[derive(Debug, PartialEq)]
    enum Mine {
        Slip(u32),
        Lamb(LambError),
    }
    impl From<LambError> for Mine {
        fn from(e: LambError) -> Self {
            Mine::Lamb(e)
        }
    }
    let failing = |_: f64, _: f64| Err::<Vector3<f64>, _>(Mine::Slip(7));
    assert_eq!(
        SurfaceExpansion::project(failing, &ProjectionOptions::new(3)).unwrap_err(),
        Mine::Slip(7)
    );
    assert!(matches!(
        SurfaceExpansion::project(
            |_, _| Ok::<_, Mine>(Vector3::x()),
            &ProjectionOptions::new(0)
        ),
        Err(Mine::Lamb(LambError::Degree { .. }))
    ));
    let e = SurfaceExpansion::project(ok, &ProjectionOptions::new(3)).unwrap();
    for mu in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            LambFlow::new(&e, mu),
            Err(LambError::Viscosity(_))
        ));
    }
    let flow = LambFlow::new(&e, 1.0).unwrap();
    for x in [
        Vector3::new(0.5, 0.0, 0.0),
        Vector3::zeros(),
        Vector3::new(f64::NAN, 2.0, 0.0),
    ] {
        assert!(matches!(
            flow.velocity(&x),
            Err(LambError::NotInFluid { .. })
        ));
        assert!(matches!(
            flow.evaluate(&x),
            Err(LambError::NotInFluid { .. })
        ));
    }
    let short = vec![Complex::new(0.0, 0.0); 3];
    let good = vec![Complex::new(0.0, 0.0); full_len(2)];
    assert!(matches!(
        SurfaceExpansion::from_coefficients(2, &good, &short, &good),
        Err(LambError::Coefficients {
            name: "gradient",
            ..
        })
    ));
}
