//! Lamb's general solution: the exterior Stokes flow of the unit sphere with any surface velocity
//!
//! Given a velocity `u_s(theta, phi)` on the unit sphere (any direction: normal and tangential parts),
//! the flow in `r >= 1` with `u = u_s` on `r = 1` and `u -> 0` at infinity (lab frame), its pressure,
//! their gradients, the force and torque on the sphere, and the flow of the force- and torque-free
//! swimmer whose slip is `u_s`.
//!
//! **Expansion.** `u_s = sum_(l, m) a_lm Y_lm n + b_lm Psi_lm + c_lm Phi_lm` in the vector spherical
//! harmonics of [`crate::spherical_harmonics`] (`n` the outward normal, `Psi_lm = grad_s Y_lm`,
//! `Phi_lm = n x Psi_lm`), with
//! `a_lm = int u_s . n conj(Y_lm) dS`, `b_lm = int u_s . conj(Psi_lm) dS / (l (l+1))`,
//! `c_lm = int u_s . conj(Phi_lm) dS / (l (l+1))`, by Gauss-Legendre in `cos(theta)` times the trapezoid
//! in `phi` ([`SurfaceExpansion::project`]); the `phi` sums are done first, one Fourier sum per Gauss node.
//! `N_theta` Gauss nodes and `N_phi` azimuths integrate a spherical polynomial of degree
//! `min(2 N_theta - 1, N_phi - 1)` exactly, so the defaults `N_theta = L + 2`, `N_phi = 2L + 4` recover
//! every coefficient of a slip of degree `<= L + 1` exactly (up to rounding). A slip that is not smooth on
//! a circle (a Janus rim, `log |x - x_rim|` in the slip) is projected on a grid whose pole is the circle's
//! axis, cut at the circle and graded toward it ([`ProjectionOptions::with_breaks`]); the expansion then
//! lives in that rotated frame ([`SurfaceExpansion::frame`]) and the flow rotates back to the lab.
//!
//! **Lamb's solution.** With `I_lm = r^(-l-1) Y_lm` (irregular solid harmonics),
//! `u = grad(chi) x x + grad(Phi) + sum_l [alpha_l r^2 grad(p_l) + beta_l x p_l]`, `p = mu sum_l p_l`,
//! `alpha_l = -(l-2) / (2l (2l-1))`, `beta_l = (l+1) / (l (2l-1))` (Lamb 1932, Art. 335, the exterior
//! harmonics of degree `-l-1`; Happel and Brenner 1965, Sec. 3.2, Eq. 3-2.3; Kim and Karrila 1991,
//! Sec. 4.2). Each term is a Stokes flow; on `r = 1` the three families give, per `(l, m)`:
//! `grad I_lm = r^(-l-2) (-(l+1) Y n + Psi)`; `grad I_lm x x = -r^(-l-1) Phi`; the pressure term
//! `r^(-l) ((l+1) / (2 (2l-1)) Y n - (l-2) / (2l (2l-1)) Psi)`. Matching `u_s`:
//!
//!   `chi_lm = -c_lm`, `p_lm = B_lm = l (2l-1) (a_lm / (l+1) + b_lm)`,
//!   `Phi_lm = A_lm = b_lm + (l-2) B_lm / (2l (2l-1))` (`l >= 1`); `Phi_00 = -a_00` (a source),
//!
//! the same solution as Happel and Brenner's Eqs. 3-2.44 to 3-2.46, written in the vector harmonics'
//! coefficients. The gradients follow from the Cartesian ladder relations of the solid harmonics
//! ([`crate::spherical_harmonics::ExteriorHarmonic::dx`]), so `u`, `grad u`, `p`, `grad p` are exact
//! sums (no differencing).
//!
//! **Force and torque** (on the sphere, by the fluid; Kim and Karrila Eq. 4.13):
//! `F = -4 pi mu grad(r^3 p_1 / mu)`, `T = -8 pi mu grad(r^3 chi_1)`, i.e. `F = -4 pi mu g`, `T = -8 pi mu h`
//! with `p_1 / mu = g . x / r^3`, `chi_1 = h . x / r^3`. Equivalently `F = -(3 mu / 2) int u_s dS` and
//! `T = -3 mu int n x u_s dS`.
//!
//! **Swimmer.** A force- and torque-free sphere with the slip `u_s` moves with
//! `U = -(1 / 4 pi) int u_s dS`, `Omega = -(3 / 8 pi) int n x u_s dS` (the reciprocal theorem with the
//! translating and rotating sphere; Stone and Samuel 1996, PRL 77, 4102), and its lab-frame flow is Lamb's
//! solution with the surface velocity `U + Omega x n + u_s` ([`LambFlow::swimmer`]).
//!
//! **Truncation.** The flow is that of the slip's degree-`L` part; the error of a term of degree `l` decays
//! like `r^(-l)`, so the surface (`r = 1`) is the worst place. [`SurfaceExpansion`] reports the spectrum
//! `E_l = (int |u_l|^2 dS)^(1/2)` (the degree-`l` part's surface norm), the discarded energy measured by
//! Parseval (`(int |u_s|^2 - sum E_l^2)^(1/2)` on the quadrature; reads as a floor of about
//! `1e-8 |u_s|` from rounding) and a tail bound from an algebraic fit `E_l ~ C l^q` to the upper half of the
//! spectrum (conservative for geometric decay).
//!
//! **Axisymmetric part.** A Janus rim's log singularity is axisymmetric about the particle axis; its
//! slowly decaying coefficients are all `m = 0` about that axis. With the grid's pole on the axis,
//! [`ProjectionOptions::axisymmetric_degree`] `L0 > L` keeps `m = 0` to degree `L0` (projected with
//! `Y_l0 = sqrt((2l+1) / 4 pi) P_l`, `d_theta Y_l0 = -sqrt((2l+1) / 4 pi) sin(theta) P_l'` on a finer
//! graded rule) and every other order to `L`; the `m = 0` terms above `L` are summed in spherical
//! components, `u_r = sum (-(l+1) A_l r^(-l-2) + (l+1) B_l r^(-l) / (2 (2l-1))) Y_l0`,
//! `u_theta = sum (A_l r^(-l-2) - (l-2) B_l r^(-l) / (2l (2l-1))) d_theta Y_l0`,
//! `u_phi = sum c_l0 r^(-l-1) d_theta Y_l0`, `p = mu sum B_l r^(-l-1) Y_l0`, at `O(L0)` per point (the
//! same formulas as above, restricted to `m = 0`; velocity and pressure only).
//!
//! Conventions (the crate's): the unit sphere at the origin, `n` outward into the fluid,
//! `e_theta = (cos(theta) cos(phi), cos(theta) sin(phi), -sin(theta))`, `e_phi = (-sin(phi), cos(phi), 0)`,
//! the fluid at rest at infinity, viscosity `mu`; `grad u` as the matrix `(i, j) = d u_i / d x_j`.
//!
//! **Accuracy** (measured in the tests below). Band-limited surface velocities (degree `<= L + 1`): the
//! flow meets `u_s` on the surface to 1e-12 of its scale, the rigid sphere and the squirmer (also rotated
//! to any axis) to 1e-13, force and torque equal the traction integrals to 1e-12. A log-singular slip on a
//! tilted circle (`u_theta' = sin(theta') ln |cos(theta') - 0.2|` about a tilted axis), on the aligned
//! graded grid: `U` to 3e-10 at `L = 20` and 2e-11 from `L = 40`; the flow's error is about
//! `E_L r^(-L)`: at `L = 20, 40, 80`, 1.5e-4, 4.3e-8, 2.1e-11 at `r = 1.5`; 9.5e-2, 1.7e-2, 4.1e-4
//! at `r = 1.1`; 1.0e-10, 3.0e-12, 4.5e-12 at `r = 3`; on the surface itself the truncation does not
//! converge pointwise near the rim (the slip is unbounded there). On the plain grid (pole not on the rim's axis) the quadrature of the
//! singular slip stops everything near 1e-3. With the axisymmetric part (`L = 24`, `L0 = 2500`), the
//! tilted rim plus a non-axisymmetric polynomial part: within 2.0e-10, 1.7e-10, 4.5e-10, 2.6e-10,
//! 5.6e-11 of the exact flow at `r = 1.02, 1.05, 1.1, 1.2, 2` (the near band as accurate as the far
//! field; the swimming velocity's 1e-10 from the degree-24 grid included).
//!
//! **Cost** (`cargo run --release -p janus-exact --example lamb_cost`, 2 cores shared, loaded): the
//! projection at degree `L` calls `u_s` `N_theta N_phi` times (`(L + 2)(2L + 4)`; aligned and graded,
//! `4 (L + 2)(2L + 4)`): 0.02 s at `L = 40`, 0.1 s at 80, 0.8 s at 160 for a cheap `u_s`. One point is
//! one table of `I_lm` to degree `L + 2` and a dot product of length `(L + 3)(L + 4)` per function
//! (11 for the velocity and the pressure, 24 more for the gradients): velocity and pressure 26, 91,
//! 431 us per point at `L = 40, 80, 160`; with the gradients 49, 227, 1159 us. The axisymmetric part to
//! `L0 = 2500` adds `4 (L0 + 2)(2L + 4)` slip calls (2.5 s for a cheap slip at `L = 40`) and about
//! 250 us per point. Memory: the tables of degree 400 ([`MAX_DEGREE`]) take about 45 MB and three times
//! that while they are built; the axisymmetric part `O(L0)`.
//!
//! ```
//! use janus_exact::lamb::{LambError, LambFlow, ProjectionOptions, SurfaceExpansion};
//! use nalgebra::Vector3;
//! // The sphere translating along x: u_s = x-hat on the surface.
//! let e = SurfaceExpansion::project(
//!     |_theta, _phi| Ok::<_, LambError>(Vector3::x()),
//!     &ProjectionOptions::new(4),
//! )?;
//! let flow = LambFlow::new(&e, 1.0)?;
//! let drag = flow.force();
//! assert!((drag.x + 6.0 * std::f64::consts::PI).abs() < 1e-12);
//! let u = flow.velocity(&Vector3::new(0.0, 2.0, 0.0))?;
//! assert!((u.x - (3.0 / 8.0 + 1.0 / 32.0)).abs() < 1e-14);
//! # Ok::<(), LambError>(())
//! ```
//!
//! Tested by: `crates/exact/tests/exact/lamb.rs` (`rigid_motions_are_the_translating_and_rotating_sphere`,
//! `axisymmetric_slip_is_the_squirmer`, `rotated_squirmer_off_the_axis`,
//! `band_limited_coefficients_are_recovered`,
//! `random_surface_velocity_is_met_on_the_surface`, `flow_solves_stokes_by_finite_differences`,
//! `force_and_torque_equal_the_traction_integrals`, `high_degree_expansion_is_stable`,
//! `axisymmetric_part_reaches_the_near_band`, `far_field_is_the_stokeslet_and_the_swimmers_decays_faster`,
//! `swimmer_is_force_and_torque_free`, `tilted_janus_rim_converges_with_degree`, `bad_input_is_an_error`).

use crate::gauss::gauss_legendre;
use crate::legendre::legendre_p_and_sin_dp;
use crate::spherical_harmonics::{
    full, normalized_legendre_with_derivatives, packed, ExteriorHarmonic, HarmonicSums,
    LegendreRecurrence,
};
use nalgebra::{Complex, Matrix3, Rotation3, Vector3};
use std::f64::consts::PI;
use std::sync::OnceLock;

/// The largest degree accepted (the evaluation tables of degree 400 take about 45 MB, three times that
/// while they are built).
pub const MAX_DEGREE: usize = 400;

/// The largest degree of the axisymmetric part accepted.
pub const MAX_AXISYMMETRIC_DEGREE: usize = 20_000;

/// The largest quadrature grid accepted (`N_theta N_phi`).
pub const MAX_NODES: usize = 4_000_000;

/// What can be wrong with the input.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LambError {
    /// The expansion degree is outside `1..=MAX_DEGREE`.
    #[error("expansion degree {degree} outside 1..={max}")]
    Degree {
        /// The degree asked for.
        degree: usize,
        /// [`MAX_DEGREE`].
        max: usize,
    },
    /// Too few quadrature nodes for the degree, or too many for the memory.
    #[error(
        "quadrature of {theta} x {phi} nodes unfit for degree {degree}: need theta >= {} and \
         phi >= {}, theta x phi <= {MAX_NODES}",
        degree + 1,
        2 * degree + 2
    )]
    Nodes {
        /// Gauss nodes in `cos(theta)`.
        theta: usize,
        /// Trapezoid nodes in `phi`.
        phi: usize,
        /// The degree.
        degree: usize,
    },
    /// The axisymmetric degree is below the degree or too large.
    #[error("axisymmetric degree {degree} outside {min}..={max}")]
    AxisymmetricDegree {
        /// The degree asked for.
        degree: usize,
        /// The expansion degree.
        min: usize,
        /// [`MAX_AXISYMMETRIC_DEGREE`].
        max: usize,
    },
    /// Gradients asked of a flow with an axisymmetric part above the degree.
    #[error("gradients are summed to degree {degree} only; the flow has an axisymmetric part to {axisymmetric}")]
    GradientsOfAxisymmetricPart {
        /// The expansion degree.
        degree: usize,
        /// The axisymmetric degree.
        axisymmetric: usize,
    },
    /// The grid's axis is zero or not finite, or the breaks are not increasing inside `(-1, 1)`.
    #[error("quadrature grid: axis {axis:?}, breaks {breaks:?} (need a non-zero axis, breaks increasing in (-1, 1))")]
    Grid {
        /// The axis.
        axis: [f64; 3],
        /// The breaks.
        breaks: Vec<f64>,
    },
    /// The surface velocity is not finite at a node.
    #[error("surface velocity not finite at theta = {theta}, phi = {phi}: {value:?}")]
    NonFiniteVelocity {
        /// Polar angle.
        theta: f64,
        /// Azimuth.
        phi: f64,
        /// The value returned.
        value: [f64; 3],
    },
    /// A coefficient table of the wrong length or with a non-finite entry.
    #[error("coefficient table {name}: length {len}, degree {degree} needs {want}, or not finite")]
    Coefficients {
        /// Which table.
        name: &'static str,
        /// Its length.
        len: usize,
        /// The degree.
        degree: usize,
        /// The length needed.
        want: usize,
    },
    /// The viscosity is not finite and positive.
    #[error("viscosity {0} must be finite and positive")]
    Viscosity(f64),
    /// The point is inside the sphere (or not finite).
    #[error("point {point:?} (|x| = {r}) not in the fluid r >= 1")]
    NotInFluid {
        /// The point.
        point: [f64; 3],
        /// Its distance from the centre.
        r: f64,
    },
}

/// Quadrature and truncation of the projection.
///
/// The quadrature grid has its pole on `axis` (the expansion's own `z`; the lab's by default). Without
/// `breaks` it is `theta_nodes` Gauss-Legendre nodes in `cos(theta)` times `phi_nodes` azimuths, exact
/// for spherical polynomials of degree `min(2 theta_nodes - 1, phi_nodes - 1)`. With `breaks` (values of
/// `cos(theta)` about `axis` where the velocity is not smooth, such as a Janus rim), `[-1, 1]` is cut there
/// and every piece gets `theta_nodes` Gauss nodes graded cubically toward its break ends
/// (`x = x_b +- len t^3`), which integrates a log or jump singularity on that circle to full accuracy;
/// a piece with a break at both ends is halved; nodes within 1e-14 of a break are left out (the
/// velocity is never asked for on the break itself).
#[derive(Debug, Clone, PartialEq)]
pub struct ProjectionOptions {
    /// The expansion degree `L`.
    pub degree: usize,
    /// Gauss-Legendre nodes in `cos(theta)` (default `L + 2`), per piece with `breaks` (default
    /// `2 (L + 2)`).
    pub theta_nodes: usize,
    /// Trapezoid nodes in `phi` (default `2L + 4`).
    pub phi_nodes: usize,
    /// The pole of the quadrature grid and of the expansion (any non-zero vector; default `+z`).
    pub axis: Vector3<f64>,
    /// `cos(theta)` about `axis` of the circles where the velocity is not smooth, increasing, in `(-1, 1)`.
    pub breaks: Vec<f64>,
    /// The degree of the axisymmetric part (`m = 0` about `axis`), `degree..=MAX_AXISYMMETRIC_DEGREE`
    /// (default `degree`). Above `degree` only `m = 0` is kept: projected on a finer `theta` rule
    /// (`axisymmetric_degree + 2` nodes, per piece `2 (axisymmetric_degree + 2)` with breaks, the same
    /// azimuths) and summed at `O(axisymmetric_degree)` per point, for a slip whose singular part is
    /// axisymmetric about `axis` (a Janus rim). Velocity and pressure only ([`LambFlow::evaluate`] refuses).
    pub axisymmetric_degree: usize,
}

impl ProjectionOptions {
    /// Degree `degree` with the default nodes (exact for slips of degree `<= degree + 1`).
    pub fn new(degree: usize) -> Self {
        Self {
            degree,
            theta_nodes: degree + 2,
            phi_nodes: 2 * degree + 4,
            axis: Vector3::z(),
            breaks: Vec::new(),
            axisymmetric_degree: degree,
        }
    }

    /// The same degree with `factor` times the default nodes in both directions (for a slip that is not
    /// band-limited: less aliasing into the kept coefficients).
    pub fn oversampled(degree: usize, factor: usize) -> Self {
        let f = factor.max(1);
        Self {
            theta_nodes: f * (degree + 2),
            phi_nodes: f * (2 * degree + 4),
            ..Self::new(degree)
        }
    }

    /// Degree `degree` on a grid with its pole on `axis` and graded toward the circles `breaks`
    /// (`cos(theta)` about `axis`), `2 (degree + 2)` Gauss nodes per piece.
    pub fn with_breaks(degree: usize, axis: Vector3<f64>, breaks: &[f64]) -> Self {
        Self {
            theta_nodes: 2 * (degree + 2),
            axis,
            breaks: breaks.to_vec(),
            ..Self::new(degree)
        }
    }

    fn check(&self) -> Result<(), LambError> {
        if self.degree == 0 || self.degree > MAX_DEGREE {
            return Err(LambError::Degree {
                degree: self.degree,
                max: MAX_DEGREE,
            });
        }
        let pieces = 2 * self.breaks.len() + 1;
        let too_many = [self.theta_nodes, self.fine_nodes()].iter().any(|t| {
            t.checked_mul(self.phi_nodes)
                .and_then(|n| n.checked_mul(pieces))
                .is_none_or(|n| n > MAX_NODES)
        });
        if self.axisymmetric_degree < self.degree
            || self.axisymmetric_degree > MAX_AXISYMMETRIC_DEGREE
        {
            return Err(LambError::AxisymmetricDegree {
                degree: self.axisymmetric_degree,
                min: self.degree,
                max: MAX_AXISYMMETRIC_DEGREE,
            });
        }
        if self.theta_nodes < self.degree + 1 || self.phi_nodes < 2 * self.degree + 2 || too_many {
            return Err(LambError::Nodes {
                theta: self.theta_nodes,
                phi: self.phi_nodes,
                degree: self.degree,
            });
        }
        let n = self.axis.norm();
        let increasing = self.breaks.windows(2).all(|w| w[0] < w[1]);
        let inside = self.breaks.iter().all(|b| b.abs() < 1.0);
        if !(n.is_finite() && n > 0.0 && increasing && inside) {
            return Err(LambError::Grid {
                axis: [self.axis.x, self.axis.y, self.axis.z],
                breaks: self.breaks.clone(),
            });
        }
        Ok(())
    }

    /// The `theta` nodes of the axisymmetric part above `degree` (0 without one).
    fn fine_nodes(&self) -> usize {
        match (
            self.axisymmetric_degree > self.degree,
            self.breaks.is_empty(),
        ) {
            (false, _) => 0,
            (true, true) => self.axisymmetric_degree + 2,
            (true, false) => 2 * (self.axisymmetric_degree + 2),
        }
    }

    /// The Gauss nodes in `cos(theta)` and their weights (summing to 2), `nodes` per piece.
    fn theta_rule(&self, nodes: usize) -> (Vec<f64>, Vec<f64>) {
        let (t, wt) = gauss_legendre(nodes);
        if self.breaks.is_empty() {
            return (t, wt);
        }
        // Nodes on [0, 1] graded toward 0: s = u^3, ds = 3 u^2 du.
        let graded: Vec<(f64, f64)> = t
            .iter()
            .zip(&wt)
            .map(|(t, w)| {
                let u = 0.5 * (t + 1.0);
                (u * u * u, 1.5 * u * u * w)
            })
            .collect();
        let mut ends = vec![-1.0];
        ends.extend(&self.breaks);
        ends.push(1.0);
        let (mut x, mut w) = (Vec::new(), Vec::new());
        let mut push_graded = |from: f64, to: f64| {
            // Graded toward `from`.
            let len = to - from;
            for &(s, ws) in &graded {
                // Nodes within 1e-14 of the break (weight below 1e-28) would round onto it.
                if s * len.abs() < 1e-14 {
                    continue;
                }
                x.push(from + len * s);
                w.push(len.abs() * ws);
            }
        };
        let k = ends.len() - 1;
        for i in 0..k {
            let (lo, hi) = (ends[i], ends[i + 1]);
            match (i > 0, i + 1 < k) {
                (true, true) => {
                    let mid = 0.5 * (lo + hi);
                    push_graded(lo, mid);
                    push_graded(hi, mid);
                }
                (true, false) => push_graded(lo, hi),
                (false, true) => push_graded(hi, lo),
                (false, false) => {}
            }
        }
        (x, w)
    }

    /// The rotation taking `+z` to `axis`.
    fn frame(&self) -> Rotation3<f64> {
        let a = self.axis.normalize();
        Rotation3::rotation_between(&Vector3::z(), &a)
            .unwrap_or_else(|| Rotation3::from_axis_angle(&Vector3::x_axis(), PI))
    }
}

/// How fast the spectrum decays and what the truncation leaves out.
#[derive(Debug, Clone, PartialEq)]
pub struct Truncation {
    /// `E_l`, `l = 0..=L`: the surface L2 norm of the degree-`l` part.
    pub spectrum: Vec<f64>,
    /// The same for the axisymmetric part above `L`, `l = L + 1..=axisymmetric_degree`.
    pub axisymmetric_spectrum: Vec<f64>,
    /// `(int |u_s|^2 dS)^(1/2)` by the quadrature.
    pub norm: f64,
    /// `(int |u_s|^2 dS - sum E_l^2)^(1/2)`: the discarded part's surface L2 norm as the quadrature sees
    /// it (rounding floor about `1e-8 norm`).
    pub discarded_l2: f64,
    /// `q` of the fit `E_l ~ C l^q` over `l` in `[L/2, L]`.
    pub decay_exponent: f64,
    /// `(sum_(l > L) C^2 l^(2q))^(1/2)` from that fit (infinite when `q >= -1/2`).
    pub tail_l2: f64,
}

/// A surface velocity expanded in vector spherical harmonics to degree `L`.
#[derive(Debug, Clone)]
pub struct SurfaceExpansion {
    degree: usize,
    /// `a_lm` (normal part), full table ([`full`]).
    normal: ExteriorHarmonic,
    /// `b_lm` (`Psi`, the gradient part).
    gradient: ExteriorHarmonic,
    /// `c_lm` (`Phi`, the toroidal part).
    toroidal: ExteriorHarmonic,
    /// `(a_l0, b_l0, c_l0)` for `l = L + 1..=axisymmetric_degree` (real).
    axisymmetric: Vec<[f64; 3]>,
    /// The rotation from the expansion's frame (its `+z` the grid's axis) to the lab.
    frame: Rotation3<f64>,
    /// `int u_s dS` and `int n x u_s dS` in the lab (by the quadrature, or from the coefficients).
    moments: (Vector3<f64>, Vector3<f64>),
    truncation: Truncation,
    /// The sums [`Self::surface_velocity`] evaluates, built at its first call.
    reconstruction: OnceLock<HarmonicSums>,
}

/// The rigid-body motion of the force- and torque-free swimmer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidMotion {
    /// `U = -(1 / 4 pi) int u_s dS`.
    pub velocity: Vector3<f64>,
    /// `Omega = -(3 / 8 pi) int n x u_s dS`.
    pub angular_velocity: Vector3<f64>,
}

fn fill_negative_orders(f: &mut ExteriorHarmonic) {
    for l in 1..=f.lmax {
        for m in 1..=l as i64 {
            let c = f.coef[full(l, m)].conj();
            f.coef[full(l, -m)] = if m % 2 == 0 { c } else { -c };
        }
    }
}

fn algebraic_fit(spectrum: &[f64]) -> (f64, f64) {
    let l_top = spectrum.len() - 1;
    let lo = (l_top / 2).max(1);
    let pts: Vec<(f64, f64)> = (lo..=l_top)
        .filter(|&l| spectrum[l] > 0.0)
        .map(|l| ((l as f64).ln(), spectrum[l].ln()))
        .collect();
    if pts.len() < 2 {
        let e = spectrum[l_top];
        return (f64::NEG_INFINITY, if e > 0.0 { f64::INFINITY } else { 0.0 });
    }
    let n = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / n, sy / n);
    let (sxy, sxx) = pts.iter().fold((0.0, 0.0), |(a, b), (x, y)| {
        (a + (x - mx) * (y - my), b + (x - mx) * (x - mx))
    });
    let q = sxy / sxx;
    // Anchor at the largest E_l of the fitted range's top quarter (conservative).
    let log_c = pts
        .iter()
        .rev()
        .take(pts.len().div_ceil(4))
        .map(|(x, y)| y - q * x)
        .fold(f64::NEG_INFINITY, f64::max);
    if q >= -0.5 {
        return (q, f64::INFINITY);
    }
    let l = l_top as f64 + 0.5;
    let tail2 = (2.0 * log_c).exp() * l.powf(2.0 * q + 1.0) / (-(2.0 * q + 1.0));
    (q, tail2.sqrt())
}

/// The axisymmetric part's sums at `x` (expansion frame) for `l = start..`, from `(k_r, k_t, k_p, k_q)`
/// per degree (given `l`, `r` and `r^-l`): `u_r = sum k_r(l, r) Y_l0`, `u_theta = sum k_t(l, r) d_theta Y_l0`,
/// `u_phi = sum k_p(l, r) d_theta Y_l0`, `q = sum k_q(l, r) Y_l0`.
fn axisymmetric_sums(
    x: &Vector3<f64>,
    start: usize,
    count: usize,
    mut radial: impl FnMut(usize, f64, f64) -> [f64; 4],
) -> (Vector3<f64>, f64) {
    if count == 0 {
        return (Vector3::zeros(), 0.0);
    }
    let lmax = start + count - 1;
    let r = x.norm();
    let rho = (x.x * x.x + x.y * x.y).sqrt();
    let (ct, st) = (x.z / r, rho / r);
    let (cp, sp) = if rho > 0.0 {
        (x.x / rho, x.y / rho)
    } else {
        (1.0, 0.0)
    };
    let (p, sdp) = legendre_p_and_sin_dp(ct, st.max(f64::MIN_POSITIVE), lmax);
    let (mut ur, mut ut, mut up, mut q) = (0.0, 0.0, 0.0, 0.0);
    let mut rl = r.powi(-(start as i32));
    for l in start..=lmax {
        let lf = l as f64;
        let norm = ((2.0 * lf + 1.0) / (4.0 * PI)).sqrt();
        let (y, dy) = (norm * p[l], -norm * sdp[l]);
        let [kr, kt, kp, kq] = radial(l, r, rl);
        rl /= r;
        ur += kr * y;
        ut += kt * dy;
        up += kp * dy;
        q += kq * y;
    }
    let er = x / r;
    let et = Vector3::new(ct * cp, ct * sp, -st);
    let ep = Vector3::new(-sp, cp, 0.0);
    (er * ur + et * ut + ep * up, q)
}

impl SurfaceExpansion {
    /// Expands the surface velocity `u_s(theta, phi)` (Cartesian components; any direction) to the
    /// options' degree. `u_s` may fail; its error (or a [`LambError`] converted into it) is returned.
    pub fn project<E: From<LambError>>(
        mut u_s: impl FnMut(f64, f64) -> Result<Vector3<f64>, E>,
        options: &ProjectionOptions,
    ) -> Result<Self, E> {
        options.check()?;
        let lmax = options.degree;
        let (x, w) = options.theta_rule(options.theta_nodes);
        let frame = options.frame();
        let rotated = frame != Rotation3::identity();
        let nphi = options.phi_nodes;
        let dphi = 2.0 * PI / nphi as f64;
        // e^(-i m phi_k), m = 0..=L.
        let twiddle: Vec<Vec<Complex<f64>>> = (0..nphi)
            .map(|k| {
                let phi = k as f64 * dphi;
                (0..=lmax)
                    .map(|m| Complex::from_polar(1.0, -(m as f64) * phi))
                    .collect()
            })
            .collect();
        let rec = LegendreRecurrence::new(lmax);
        let mut normal = ExteriorHarmonic::zeros(lmax);
        let mut gradient = ExteriorHarmonic::zeros(lmax);
        let mut toroidal = ExteriorHarmonic::zeros(lmax);
        let (mut sum_u, mut sum_nxu, mut sum_u2) = (Vector3::zeros(), Vector3::zeros(), 0.0);
        let zero = Complex::new(0.0, 0.0);
        let (mut fr, mut ft, mut fp) = (
            vec![zero; lmax + 1],
            vec![zero; lmax + 1],
            vec![zero; lmax + 1],
        );
        for (&ct, &wj) in x.iter().zip(&w) {
            let theta = ct.clamp(-1.0, 1.0).acos();
            let st = (1.0 - ct * ct).max(0.0).sqrt();
            fr.fill(zero);
            ft.fill(zero);
            fp.fill(zero);
            for (k, tw) in twiddle.iter().enumerate() {
                let phi = k as f64 * dphi;
                let (sp, cp) = phi.sin_cos();
                let n = Vector3::new(st * cp, st * sp, ct);
                let lab = (!rotated).then_some((theta, phi));
                let (u, [ur, ut, up]) = sample(&mut u_s, &frame, lab, n, ct, st, (sp, cp))?;
                sum_u += u * (wj * dphi);
                sum_nxu += n.cross(&u) * (wj * dphi);
                sum_u2 += u.norm_squared() * wj * dphi;
                for m in 0..=lmax {
                    let e = tw[m] * dphi;
                    fr[m] += e * ur;
                    ft[m] += e * ut;
                    fp[m] += e * up;
                }
            }
            let leg = normalized_legendre_with_derivatives(&rec, theta);
            for l in 0..=lmax {
                let ll1 = (l * (l + 1)) as f64;
                for m in 0..=l {
                    let i = packed(l, m);
                    let (p, dp, mos) = (leg.value[i], leg.dtheta[i], leg.m_over_sin[i]);
                    let im = Complex::new(0.0, mos);
                    normal.coef[full(l, m as i64)] += fr[m] * (wj * p);
                    if l > 0 {
                        gradient.coef[full(l, m as i64)] += (ft[m] * dp - im * fp[m]) * (wj / ll1);
                        toroidal.coef[full(l, m as i64)] += (fp[m] * dp + im * ft[m]) * (wj / ll1);
                    }
                }
            }
        }
        for f in [&mut normal, &mut gradient, &mut toroidal] {
            fill_negative_orders(f);
        }
        // The axisymmetric part above L on the finer theta rule: phi averages, then P_l and sin P_l'.
        let l0 = options.axisymmetric_degree;
        let mut axisymmetric = vec![[0.0; 3]; l0 - lmax];
        if l0 > lmax {
            let (xf, wf) = options.theta_rule(options.fine_nodes());
            for (&ct, &wj) in xf.iter().zip(&wf) {
                let st = (1.0 - ct * ct).max(0.0).sqrt();
                let mut f = Vector3::zeros();
                for k in 0..nphi {
                    let phi = k as f64 * dphi;
                    let (sp, cp) = phi.sin_cos();
                    let n = Vector3::new(st * cp, st * sp, ct);
                    let (_, c) = sample(&mut u_s, &frame, None, n, ct, st, (sp, cp))?;
                    f += Vector3::from(c) * dphi;
                }
                let (p, sdp) = legendre_p_and_sin_dp(ct, st.max(f64::MIN_POSITIVE), l0);
                for l in lmax + 1..=l0 {
                    let lf = l as f64;
                    let norm = ((2.0 * lf + 1.0) / (4.0 * PI)).sqrt();
                    let dy = -norm * sdp[l] * wj / (lf * (lf + 1.0));
                    let c = &mut axisymmetric[l - lmax - 1];
                    c[0] += wj * norm * p[l] * f.x;
                    c[1] += dy * f.y;
                    c[2] += dy * f.z;
                }
            }
        }
        let mut out = Self {
            degree: lmax,
            axisymmetric,
            normal,
            gradient,
            toroidal,
            frame,
            moments: (frame * sum_u, frame * sum_nxu),
            truncation: Truncation {
                spectrum: Vec::new(),
                axisymmetric_spectrum: Vec::new(),
                norm: sum_u2.sqrt(),
                discarded_l2: 0.0,
                decay_exponent: 0.0,
                tail_l2: 0.0,
            },
            reconstruction: OnceLock::new(),
        };
        out.set_truncation(sum_u2);
        Ok(out)
    }

    /// The expansion with the given coefficients (full tables to degree `degree`, [`full`] order; for a
    /// real velocity the `m < 0` entries are set from `m > 0` and the `m = 0` entries' imaginary parts are
    /// dropped); `b_00` and `c_00` are ignored.
    pub fn from_coefficients(
        degree: usize,
        normal: &[Complex<f64>],
        gradient: &[Complex<f64>],
        toroidal: &[Complex<f64>],
    ) -> Result<Self, LambError> {
        if degree == 0 || degree > MAX_DEGREE {
            return Err(LambError::Degree {
                degree,
                max: MAX_DEGREE,
            });
        }
        let want = crate::spherical_harmonics::full_len(degree);
        let table = |name: &'static str, t: &[Complex<f64>], from: usize| {
            if t.len() != want || !t.iter().all(|c| c.re.is_finite() && c.im.is_finite()) {
                return Err(LambError::Coefficients {
                    name,
                    len: t.len(),
                    degree,
                    want,
                });
            }
            let mut f = ExteriorHarmonic {
                lmax: degree,
                coef: t.to_vec(),
            };
            for l in 0..=degree {
                let i = full(l, 0);
                f.coef[i] = if l < from {
                    Complex::new(0.0, 0.0)
                } else {
                    Complex::new(f.coef[i].re, 0.0)
                };
            }
            fill_negative_orders(&mut f);
            Ok(f)
        };
        let normal = table("normal", normal, 0)?;
        let gradient = table("gradient", gradient, 1)?;
        let toroidal = table("toroidal", toroidal, 1)?;
        let mut out = Self {
            degree,
            normal,
            gradient,
            toroidal,
            axisymmetric: Vec::new(),
            frame: Rotation3::identity(),
            moments: (Vector3::zeros(), Vector3::zeros()),
            truncation: Truncation {
                spectrum: Vec::new(),
                axisymmetric_spectrum: Vec::new(),
                norm: 0.0,
                discarded_l2: 0.0,
                decay_exponent: 0.0,
                tail_l2: 0.0,
            },
            reconstruction: OnceLock::new(),
        };
        out.moments = out.moments_from_coefficients();
        let total: f64 = out.spectrum().iter().map(|e| e * e).sum();
        out.set_truncation(total);
        Ok(out)
    }

    fn spectrum(&self) -> Vec<f64> {
        (0..=self.degree)
            .map(|l| {
                let ll1 = (l * (l + 1)) as f64;
                let li = l as i64;
                (-li..=li)
                    .map(|m| {
                        self.normal.get(l, m).norm_sqr()
                            + ll1
                                * (self.gradient.get(l, m).norm_sqr()
                                    + self.toroidal.get(l, m).norm_sqr())
                    })
                    .sum::<f64>()
                    .sqrt()
            })
            .collect()
    }

    fn set_truncation(&mut self, norm2: f64) {
        let spectrum = self.spectrum();
        let axisymmetric_spectrum: Vec<f64> = self
            .axisymmetric
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let l = (self.degree + 1 + k) as f64;
                (c[0] * c[0] + l * (l + 1.0) * (c[1] * c[1] + c[2] * c[2])).sqrt()
            })
            .collect();
        let kept: f64 = spectrum
            .iter()
            .chain(&axisymmetric_spectrum)
            .map(|e| e * e)
            .sum();
        let (q, tail) = algebraic_fit(&spectrum);
        self.truncation = Truncation {
            axisymmetric_spectrum,
            spectrum,
            norm: norm2.sqrt(),
            discarded_l2: (norm2 - kept).max(0.0).sqrt(),
            decay_exponent: q,
            tail_l2: tail,
        };
    }

    /// `int u dS` and `int n x u dS` of the expansion itself (its `l = 1` coefficients:
    /// `int Y_1m n dS` and `int Psi_1m dS = 2 int Y_1m n dS`, `int n x Phi_1m dS = -2 int Y_1m n dS`).
    fn moments_from_coefficients(&self) -> (Vector3<f64>, Vector3<f64>) {
        // g_k = sum_m f_1m Y_1m(e_k) gives sum_m f_1m Y_1m(n) = g . n; int (g . n) n dS = 4 pi g / 3.
        let g = |f: &ExteriorHarmonic| -> Vector3<f64> {
            let mut f1 = ExteriorHarmonic::zeros(1);
            for m in -1..=1 {
                f1.coef[full(1, m)] = f.get(1, m);
            }
            Vector3::new(
                f1.value(&Vector3::x()).re,
                f1.value(&Vector3::y()).re,
                f1.value(&Vector3::z()).re,
            )
        };
        let (ga, gb, gc) = (g(&self.normal), g(&self.gradient), g(&self.toroidal));
        let k = 4.0 * PI / 3.0;
        // Psi of g . n is g - (g . n) n: int = 4 pi g - 4 pi g / 3 = 8 pi g / 3; n x Psi = Phi, and
        // int n x Phi = int n x (n x g) = -8 pi g / 3.
        (
            self.frame * (ga + gb * 2.0) * k,
            self.frame * gc * (-2.0 * k),
        )
    }

    /// The degree `L`.
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// `a_lm`, `b_lm`, `c_lm` in the expansion's frame ([`Self::frame`]; zero for `l > L` or `|m| > l`).
    pub fn coefficient(&self, l: usize, m: i64) -> [Complex<f64>; 3] {
        [
            self.normal.get(l, m),
            self.gradient.get(l, m),
            self.toroidal.get(l, m),
        ]
    }

    /// The spectrum, the measured discarded norm and the tail estimate.
    pub fn truncation(&self) -> &Truncation {
        &self.truncation
    }

    /// `int u_s dS` (quadrature of the projection, or from the coefficients).
    pub fn integral(&self) -> Vector3<f64> {
        self.moments.0
    }

    /// `int n x u_s dS`.
    pub fn moment(&self) -> Vector3<f64> {
        self.moments.1
    }

    /// The rigid motion of the force- and torque-free swimmer with this slip.
    pub fn swimmer_motion(&self) -> RigidMotion {
        RigidMotion {
            velocity: -self.moments.0 / (4.0 * PI),
            angular_velocity: -self.moments.1 * (3.0 / (8.0 * PI)),
        }
    }

    /// The expansion plus the rigid motion `U + Omega x n` (exact at `l = 1`).
    pub fn with_rigid_motion(&self, motion: &RigidMotion) -> Self {
        let (u, w) = (
            self.frame.inverse() * motion.velocity,
            self.frame.inverse() * motion.angular_velocity,
        );
        // U = sum_k U_k e_k and e_k = (Y n + Psi) of (n . e_k); Omega x n = -n x Omega = -Phi of
        // (n . Omega). The l = 1 coefficients of g . n: f_1m = int (g . n) conj(Y_1m) dS.
        let coeffs = |g: Vector3<f64>| -> [Complex<f64>; 3] {
            let mut out = [Complex::new(0.0, 0.0); 3];
            let (xg, wg) = gauss_legendre(3);
            for (&ct, &wj) in xg.iter().zip(&wg) {
                let theta = ct.acos();
                let st = (1.0 - ct * ct).sqrt();
                for k in 0..6 {
                    let phi = k as f64 * PI / 3.0;
                    let n = Vector3::new(st * phi.cos(), st * phi.sin(), ct);
                    for (mi, m) in (-1..=1).enumerate() {
                        let y = crate::spherical_harmonics::spherical_harmonic(1, m, theta, phi);
                        out[mi] += y.conj() * (g.dot(&n) * wj * PI / 3.0);
                    }
                }
            }
            out
        };
        let mut e = self.clone();
        e.reconstruction = OnceLock::new();
        let cu = coeffs(u);
        let cw = coeffs(w);
        for (mi, m) in (-1..=1).enumerate() {
            e.normal.coef[full(1, m)] += cu[mi];
            e.gradient.coef[full(1, m)] += cu[mi];
            e.toroidal.coef[full(1, m)] -= cw[mi];
        }
        e.moments = (
            self.moments.0 + motion.velocity * (4.0 * PI),
            self.moments.1 + motion.angular_velocity * (8.0 * PI / 3.0),
        );
        // The rigid motion is of degree 1: what the truncation discards is unchanged.
        let discarded = self.truncation.discarded_l2;
        let kept: f64 = e.spectrum().iter().map(|v| v * v).sum();
        e.set_truncation(kept + discarded * discarded);
        e
    }

    /// The expansion's surface velocity at the direction of `n` (`n != 0`), from the solid harmonics'
    /// gradients (independent of the projection's `theta` derivatives).
    pub fn surface_velocity(&self, n: &Vector3<f64>) -> Vector3<f64> {
        let n = self.frame.inverse() * n.normalize();
        let sums = self.reconstruction.get_or_init(|| {
            let mut shifted = ExteriorHarmonic::zeros(self.degree);
            for l in 0..=self.degree {
                let li = l as i64;
                for m in -li..=li {
                    shifted.coef[full(l, m)] = self.gradient.coef[full(l, m)] * (l as f64 + 1.0);
                }
            }
            let [bx, by, bz] = self.gradient.gradient();
            let [cx, cy, cz] = self.toroidal.gradient();
            HarmonicSums::new(&[&self.normal, &shifted, &bx, &by, &bz, &cx, &cy, &cz])
        });
        let v = sums.values(&n, 8);
        let grad_b = Vector3::new(v[2], v[3], v[4]);
        let grad_c = Vector3::new(v[5], v[6], v[7]);
        let (tail, _) =
            axisymmetric_sums(&n, self.degree + 1, self.axisymmetric.len(), |l, _, _| {
                let c = self.axisymmetric[l - self.degree - 1];
                [c[0], c[1], c[2], 0.0]
            });
        self.frame * (n * (v[0] + v[1]) + grad_b + n.cross(&grad_c) + tail)
    }

    /// The rotation from the expansion's frame (in which [`Self::coefficient`] is given; its `+z` is the
    /// projection grid's axis) to the lab.
    pub fn frame(&self) -> &Rotation3<f64> {
        &self.frame
    }
}

/// The flow at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlowPoint {
    /// `u`.
    pub velocity: Vector3<f64>,
    /// `(i, j) = d u_i / d x_j`.
    pub velocity_gradient: Matrix3<f64>,
    /// `p`.
    pub pressure: f64,
    /// `grad p`.
    pub pressure_gradient: Vector3<f64>,
}

/// Lamb's solution for one surface velocity: the flow, pressure and gradients anywhere in `r >= 1`.
#[derive(Debug, Clone)]
pub struct LambFlow {
    mu: f64,
    frame: Rotation3<f64>,
    /// `(A_l, B_l, C_l)` of the axisymmetric part for `l = degree + 1..`.
    axisymmetric: Vec<[f64; 3]>,
    degree: usize,
    sums: HarmonicSums,
    force: Vector3<f64>,
    torque: Vector3<f64>,
}

/// Rows of [`LambFlow::sums`]: the velocity block, grad chi (0..3), grad Phi (3..6), grad P_alpha (6..9),
/// P_beta (9), P (10); the gradient block, grad P_beta (0..3), grad P (3..6), Hessians of chi (6..12),
/// Phi (12..18), P_alpha (18..24).
const VELOCITY_ROWS: usize = 11;
const GRADIENT_ROWS: usize = 24;

fn l1_vector(f: &ExteriorHarmonic) -> Vector3<f64> {
    let mut f1 = ExteriorHarmonic::zeros(1);
    for m in -1..=1 {
        f1.coef[full(1, m)] = f.get(1, m);
    }
    Vector3::new(
        f1.value(&Vector3::x()).re,
        f1.value(&Vector3::y()).re,
        f1.value(&Vector3::z()).re,
    )
}

impl LambFlow {
    /// The flow with the surface velocity `expansion`, viscosity `mu`.
    pub fn new(expansion: &SurfaceExpansion, mu: f64) -> Result<Self, LambError> {
        if !(mu.is_finite() && mu > 0.0) {
            return Err(LambError::Viscosity(mu));
        }
        let lmax = expansion.degree;
        let mut chi = ExteriorHarmonic::zeros(lmax);
        let mut phi = ExteriorHarmonic::zeros(lmax);
        let mut p = ExteriorHarmonic::zeros(lmax);
        let mut pa = ExteriorHarmonic::zeros(lmax);
        let mut pb = ExteriorHarmonic::zeros(lmax);
        phi.coef[0] = -expansion.normal.coef[0];
        for l in 1..=lmax {
            let lf = l as f64;
            let d = lf * (2.0 * lf - 1.0);
            let alpha = -(lf - 2.0) / (2.0 * d);
            let beta = (lf + 1.0) / d;
            for m in -(l as i64)..=l as i64 {
                let i = full(l, m);
                let (a, b, c) = (
                    expansion.normal.coef[i],
                    expansion.gradient.coef[i],
                    expansion.toroidal.coef[i],
                );
                let bb = (a / (lf + 1.0) + b) * d;
                chi.coef[i] = -c;
                p.coef[i] = bb;
                phi.coef[i] = b - bb * alpha;
                pa.coef[i] = bb * alpha;
                pb.coef[i] = bb * beta;
            }
        }
        let gchi = chi.gradient();
        let gphi = phi.gradient();
        let gpa = pa.gradient();
        let gpb = pb.gradient();
        let gp = p.gradient();
        let hchi = chi.hessian();
        let hphi = phi.hessian();
        let hpa = pa.hessian();
        let mut rows: Vec<&ExteriorHarmonic> = Vec::with_capacity(VELOCITY_ROWS);
        rows.extend(gchi.iter());
        rows.extend(gphi.iter());
        rows.extend(gpa.iter());
        rows.push(&pb);
        rows.push(&p);
        let mut more: Vec<&ExteriorHarmonic> = Vec::with_capacity(GRADIENT_ROWS);
        more.extend(gpb.iter());
        more.extend(gp.iter());
        more.extend(hchi.iter());
        more.extend(hphi.iter());
        more.extend(hpa.iter());
        let sums = HarmonicSums::with_blocks(&[&rows, &more]);
        let axisymmetric = expansion
            .axisymmetric
            .iter()
            .enumerate()
            .map(|(k, &[a, b, c])| {
                let lf = (lmax + 1 + k) as f64;
                let d = lf * (2.0 * lf - 1.0);
                let alpha = -(lf - 2.0) / (2.0 * d);
                let bb = d * (a / (lf + 1.0) + b);
                [b - alpha * bb, bb, c]
            })
            .collect();
        let frame = expansion.frame;
        let force = frame * -l1_vector(&p) * (4.0 * PI * mu);
        let torque = frame * -l1_vector(&chi) * (8.0 * PI * mu);
        Ok(Self {
            mu,
            frame,
            axisymmetric,
            degree: lmax,
            sums,
            force,
            torque,
        })
    }

    /// The force- and torque-free swimmer with the slip `expansion`: its rigid motion and its lab-frame
    /// flow (the surface velocity `U + Omega x n + u_s`).
    pub fn swimmer(
        expansion: &SurfaceExpansion,
        mu: f64,
    ) -> Result<(Self, RigidMotion), LambError> {
        let motion = expansion.swimmer_motion();
        let flow = Self::new(&expansion.with_rigid_motion(&motion), mu)?;
        Ok((flow, motion))
    }

    /// The viscosity.
    pub fn viscosity(&self) -> f64 {
        self.mu
    }

    /// The expansion degree.
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// The degree of the axisymmetric part (the expansion degree without one).
    pub fn axisymmetric_degree(&self) -> usize {
        self.degree + self.axisymmetric.len()
    }

    /// The force the fluid exerts on the sphere, `-4 pi mu g`.
    pub fn force(&self) -> Vector3<f64> {
        self.force
    }

    /// The torque the fluid exerts on the sphere about its centre, `-8 pi mu h`.
    pub fn torque(&self) -> Vector3<f64> {
        self.torque
    }

    fn check(x: &Vector3<f64>) -> Result<f64, LambError> {
        let r = x.norm();
        if !(r.is_finite() && r >= 1.0 - 1e-12) {
            return Err(LambError::NotInFluid {
                point: [x.x, x.y, x.z],
                r,
            });
        }
        Ok(r)
    }

    /// The velocity and the pressure at `x` (`|x| >= 1`).
    pub fn velocity_and_pressure(
        &self,
        x: &Vector3<f64>,
    ) -> Result<(Vector3<f64>, f64), LambError> {
        let r = Self::check(x)?;
        let x = &(self.frame.inverse() * x);
        let v = self.sums.values(x, VELOCITY_ROWS);
        let gchi = Vector3::new(v[0], v[1], v[2]);
        let gphi = Vector3::new(v[3], v[4], v[5]);
        let gpa = Vector3::new(v[6], v[7], v[8]);
        let start = self.degree + 1;
        // Per degree: the potential (A), pressure (B) and toroidal (C) terms' radial factors.
        let (tail, q) = axisymmetric_sums(x, start, self.axisymmetric.len(), |l, r, rl| {
            let [ka, kb, kc] = self.axisymmetric[l - start];
            let lf = l as f64;
            let alpha = -(lf - 2.0) / (2.0 * lf * (2.0 * lf - 1.0));
            let (rl1, rl2) = (rl / r, rl / (r * r));
            [
                -(lf + 1.0) * ka * rl2 + kb * (lf + 1.0) / (2.0 * (2.0 * lf - 1.0)) * rl,
                ka * rl2 + kb * alpha * rl,
                kc * rl1,
                kb * rl1,
            ]
        });
        let u = gchi.cross(x) + gphi + gpa * (r * r) + x * v[9] + tail;
        Ok((self.frame * u, self.mu * (v[10] + q)))
    }

    /// The velocity at `x` (`|x| >= 1`).
    pub fn velocity(&self, x: &Vector3<f64>) -> Result<Vector3<f64>, LambError> {
        Ok(self.velocity_and_pressure(x)?.0)
    }

    /// The velocity, its gradient, the pressure and its gradient at `x` (`|x| >= 1`).
    pub fn evaluate(&self, x: &Vector3<f64>) -> Result<FlowPoint, LambError> {
        let r = Self::check(x)?;
        if !self.axisymmetric.is_empty() {
            return Err(LambError::GradientsOfAxisymmetricPart {
                degree: self.degree,
                axisymmetric: self.degree + self.axisymmetric.len(),
            });
        }
        let x = &(self.frame.inverse() * x);
        let blocks = self.sums.block_values(x, 2);
        let v: Vec<f64> = blocks.iter().flat_map(|b| b.iter().copied()).collect();
        let vec3 = |i: usize| Vector3::new(v[i], v[i + 1], v[i + 2]);
        let sym = |i: usize| {
            Matrix3::new(
                v[i],
                v[i + 1],
                v[i + 2],
                v[i + 1],
                v[i + 3],
                v[i + 4],
                v[i + 2],
                v[i + 4],
                v[i + 5],
            )
        };
        let (gchi, gphi, gpa, pb, p) = (vec3(0), vec3(3), vec3(6), v[9], v[10]);
        let (gpb, gp) = (vec3(11), vec3(14));
        let (hchi, hphi, hpa) = (sym(17), sym(23), sym(29));
        let u = gchi.cross(x) + gphi + gpa * (r * r) + x * pb;
        // d_j (grad chi x x)_i = eps_ikl (H_kj x_l + d_k chi delta_lj).
        let mut g = Matrix3::zeros();
        for j in 0..3 {
            let col_h = hchi.column(j).into_owned();
            let mut e = Vector3::zeros();
            e[j] = 1.0;
            let d = col_h.cross(x) + gchi.cross(&e);
            for i in 0..3 {
                g[(i, j)] = d[i];
            }
        }
        g += hphi
            + hpa * (r * r)
            + gpa * x.transpose() * 2.0
            + Matrix3::identity() * pb
            + x * gpb.transpose();
        let rot = self.frame.matrix();
        Ok(FlowPoint {
            velocity: self.frame * u,
            velocity_gradient: rot * g * rot.transpose(),
            pressure: self.mu * p,
            pressure_gradient: self.frame * gp * self.mu,
        })
    }
}

/// The surface velocity at the unit normal `n = (st cp, st sp, ct)` of the projection frame: `u_s` at
/// the lab angles (`lab`, or those of `frame * n`), checked finite, turned back into the projection
/// frame, with its components along `(n, e_theta, e_phi)` there.
#[allow(clippy::too_many_arguments)]
fn sample<E: From<LambError>>(
    u_s: &mut impl FnMut(f64, f64) -> Result<Vector3<f64>, E>,
    frame: &Rotation3<f64>,
    lab: Option<(f64, f64)>,
    n: Vector3<f64>,
    ct: f64,
    st: f64,
    (sp, cp): (f64, f64),
) -> Result<(Vector3<f64>, [f64; 3]), E> {
    let (theta_lab, phi_lab) = lab.unwrap_or_else(|| {
        let nl = frame * n;
        let p = nl.y.atan2(nl.x);
        (
            nl.z.clamp(-1.0, 1.0).acos(),
            if p < 0.0 { p + 2.0 * PI } else { p },
        )
    });
    let u = u_s(theta_lab, phi_lab)?;
    if !u.iter().all(|v| v.is_finite()) {
        return Err(LambError::NonFiniteVelocity {
            theta: theta_lab,
            phi: phi_lab,
            value: [u.x, u.y, u.z],
        }
        .into());
    }
    let u = frame.inverse() * u;
    let et = Vector3::new(ct * cp, ct * sp, -st);
    let ep = Vector3::new(-sp, cp, 0.0);
    Ok((u, [u.dot(&n), u.dot(&et), u.dot(&ep)]))
}
