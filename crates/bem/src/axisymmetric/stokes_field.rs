//! The Stokes flow off the surface of a body of revolution: the representation formula of one azimuthal
//! mode from the surface velocity and the traction of [`super::stokes`].
//!
//! Conventions of [`super::stokes`] (viscosity `mu`, normal out of the body, `f = sigma . n` the
//! traction the fluid exerts on the body, Stokeslet `G = I / r + r r / r^3`, `r = x - y`). For the
//! exterior flow `u` (at rest at infinity) with surface velocity `u_S` and traction `f`,
//!
//!   `u(x) = -(V f)(x) - (D u_S)(x)`,  `(V f)(x) = (1/8 pi mu) int G(x - y) f(y) dS_y`,
//!   `(D u)(x) = (1/8 pi) int u_i(y) T_ijk(x - y) n_k(y) dS_y`,  `T_ijk n_k = -6 r_i r_j (r . n) / r^5`,
//!
//! whose limit on the surface (`D -> D_pv - 1/2` from outside) is the solver's first-kind equation
//! `(1/2) u + D_pv u = -V f`; at a point inside the body the same integrals give zero (the exterior
//! formula's null field, one of the tests), and a rigid motion `u_S = U + Omega x x` has `D u_S = 0`
//! outside. For a mode-`m` field (amplitudes `(u_rho cos(m phi), u_phi sin(m phi), u_z cos(m phi))`,
//! [`super::stokes_ring`]) both integrals reduce to the meridian with the ring kernels `S^m`, `T^m`:
//!
//!   `u_a(x) = -int (S^m_ab f_b / mu + T^m_ab u_b) rho' s dt'`
//!
//! at the target's azimuth 0 (the amplitudes; times `cos`/`sin(m phi)` elsewhere).
//!
//! ## Quadrature
//! As in [`super::neumann`]'s exterior values: a panel whose midpoint is at least its chord length from
//! the target uses its Gauss nodes (the Nystrom densities); nearer panels are bisected until every
//! piece is that far (down to `2^-44` of a panel), with 16-point Gauss on the pieces and the panel's
//! Lagrange interpolant of the nodal densities there (product integration). The near-singular kernels
//! (`T ~ 1/d^2` at distance `d`) are then integrated to about rounding at any distance from the
//! surface: the error is the Nystrom densities' own (the solver's 1e-11 of the largest traction) times
//! a factor growing like `ln(1/d)`. Measured (the tests): the translating and rotating sphere's and
//! Blake's squirmer's flow to 4e-11 from `d = 1e-6` to `d = 100` off the surface; on spheroids of
//! aspect 2 and 1/2 with a slip that jumps at a rim the flow at `y + d n` extrapolated linearly from
//! `d` and `2d` meets the surface velocity to `54 d^2` (1e-10 of its largest value at `d = 1e-7`), the
//! formula gives zero inside the body to 3e-14, and the translating spheroid's flow at `r = 100, 1000`
//! is the Stokeslet of its drag to `0.93 / r^2` relative. Cost: one row of `3 x 3` blocks per target (about the node count
//! in kernel evaluations far from the body, 2 to 5 times that within a panel length), reusable for any
//! densities of the same operator ([`StokesExteriorRow`]).
//!
//! Tested by: `crates/bem/tests/bem/axisymmetric_stokes_field.rs`
//! (`translating_sphere_flow_along_and_across_the_axis_matches_stokes`,
//! `squirmer_flow_matches_blake`, `spheroid_flow_meets_the_surface_velocity_and_the_stokeslet`,
//! `representation_vanishes_inside_and_errors_are_typed`).

use super::ring::RingPair;
use super::stokes::{AxisymmetricStokes, ModeVelocity};
use super::stokes_ring::{stokes_ring_kernels, StokesRingKernels};
use crate::error::BemError;
use crate::quadrature::gauss_legendre_unit;

/// Bisection depth limit of the near-field integration (pieces of `2^-44` of a panel).
const MAX_DEPTH: u32 = 44;

/// The representation formula's weights at one target point: per slip node `j` the blocks `S_j`, `T_j`
/// with `u_a(x) = -sum_j (S_j f_j / mu + T_j u_j)_a` (module doc). Shared by every pair of densities of
/// the operator that built it.
#[derive(Debug, Clone, PartialEq)]
pub struct StokesExteriorRow {
    /// The target `(rho, z)` (azimuth 0).
    pub point: [f64; 2],
    single: Vec<[[f64; 3]; 3]>,
    double: Vec<[[f64; 3]; 3]>,
}

/// `true` if `(rho, z)` lies strictly outside the spheroid with semi-axes `b`, `c`.
fn outside(b: f64, c: f64, x: [f64; 2]) -> bool {
    (x[0] / b).powi(2) + (x[1] / c).powi(2) > 1.0
}

impl AxisymmetricStokes {
    /// The surface velocity amplitudes at the slip nodes of a body with slip `slip` moving with the
    /// mode's rigid motion `velocity` (`u_S = u_s + U e^(0) + Omega e^(1)`, [`super::stokes`]).
    pub fn surface_velocity(
        &self,
        slip: &[[f64; 3]],
        velocity: ModeVelocity,
    ) -> Result<Vec<[f64; 3]>, BemError> {
        self.check_density("axisymmetric surface velocity", slip)?;
        Ok(slip
            .iter()
            .enumerate()
            .map(|(j, s)| {
                let e0 = self.rigid_field(0, j);
                let e1 = self.rigid_field(1, j);
                [0, 1, 2].map(|c| s[c] + velocity.translation * e0[c] + velocity.rotation * e1[c])
            })
            .collect())
    }

    fn check_density(&self, what: &'static str, v: &[[f64; 3]]) -> Result<(), BemError> {
        let n = self.panels().len();
        if v.len() != n {
            return Err(BemError::Length {
                what,
                expected: n,
                actual: v.len(),
            });
        }
        for (index, value) in v.iter().flatten().copied().enumerate() {
            if !value.is_finite() {
                return Err(BemError::NonFinite { what, index, value });
            }
        }
        Ok(())
    }

    /// The representation formula's weights at a point `x = (rho, z)` of the fluid (strictly outside
    /// the body; `rho >= 0`). Points on or inside the surface are refused ([`BemError::NotExterior`],
    /// the point at azimuth 0 and its margin `(rho/b)^2 + (z/c)^2 - 1`).
    pub fn exterior_row(&self, x: [f64; 2]) -> Result<StokesExteriorRow, BemError> {
        let mer = self.meridian();
        if !(x[0].is_finite() && x[1].is_finite() && x[0] >= 0.0) {
            return Err(BemError::InvalidOption {
                name: "exterior point rho",
                value: if x[0].is_finite() { x[0] } else { x[0] + x[1] },
                reason: "the target (rho, z) must be finite with rho >= 0",
            });
        }
        if !outside(mer.b(), mer.c(), x) {
            return Err(BemError::NotExterior {
                point: [x[0], 0.0, x[1]],
                distance: (x[0] / mer.b()).powi(2) + (x[1] / mer.c()).powi(2) - 1.0,
            });
        }
        Ok(self.representation_row(x))
    }

    /// [`Self::exterior_row`] without the exterior check: at a point inside the body the formula gives
    /// the null field (zero, up to discretization error), a check of the densities. The point must not
    /// lie on the surface.
    pub fn representation_row(&self, x: [f64; 2]) -> StokesExteriorRow {
        let n = self.panels().len();
        let mut row = StokesExteriorRow {
            point: x,
            single: vec![[[0.0; 3]; 3]; n],
            double: vec![[[0.0; 3]; 3]; n],
        };
        let quad = FieldQuadrature {
            op: self,
            leaf: gauss_legendre_unit(16),
        };
        quad.row(x, &mut row);
        row
    }

    /// The flow amplitudes `(u_rho, u_phi, u_z)` at the row's point from the surface velocity
    /// `velocity` and the traction `traction` (both at the slip nodes; the traction of the same
    /// surface velocity, e.g. [`super::AxisymmetricStokesSolution::traction`] with
    /// [`Self::surface_velocity`] of its slip and velocity).
    pub fn exterior_velocity_from(
        &self,
        row: &StokesExteriorRow,
        velocity: &[[f64; 3]],
        traction: &[[f64; 3]],
    ) -> Result<[f64; 3], BemError> {
        self.check_density("axisymmetric surface velocity", velocity)?;
        self.check_density("axisymmetric traction", traction)?;
        if row.single.len() != velocity.len() {
            return Err(BemError::Length {
                what: "exterior row",
                expected: velocity.len(),
                actual: row.single.len(),
            });
        }
        let inv_mu = 1.0 / self.viscosity();
        let mut u = [0.0; 3];
        for j in 0..velocity.len() {
            let (s, d) = (&row.single[j], &row.double[j]);
            for (a, ua) in u.iter_mut().enumerate() {
                for b in 0..3 {
                    *ua -= s[a][b] * traction[j][b] * inv_mu + d[a][b] * velocity[j][b];
                }
            }
        }
        Ok(u)
    }

    /// [`Self::exterior_velocity_from`] at one exterior point (checked as in [`Self::exterior_row`]).
    pub fn exterior_velocity(
        &self,
        velocity: &[[f64; 3]],
        traction: &[[f64; 3]],
        x: [f64; 2],
    ) -> Result<[f64; 3], BemError> {
        let row = self.exterior_row(x)?;
        self.exterior_velocity_from(&row, velocity, traction)
    }
}

/// The product integration of one operator's slip panels at off-surface targets.
struct FieldQuadrature<'a> {
    op: &'a AxisymmetricStokes,
    leaf: Vec<(f64, f64)>,
}

/// `out += w * k` for both blocks of node `j`.
fn add(row: &mut StokesExteriorRow, j: usize, k: &StokesRingKernels, w: f64) {
    for r in 0..3 {
        for c in 0..3 {
            row.single[j][r][c] += w * k.single[r][c];
            row.double[j][r][c] += w * k.double[r][c];
        }
    }
}

impl FieldQuadrature<'_> {
    /// The kernels of the target `x` (off the surface) and the ring at `t`, `None` on the ring.
    fn kernels(&self, x: [f64; 2], t: f64) -> Option<StokesRingKernels> {
        let mer = self.op.meridian();
        let pair = RingPair::new(x, mer.point(t), mer.normal(t));
        if pair.diff == [0.0, 0.0] {
            return None;
        }
        stokes_ring_kernels(self.op.mode(), &pair)
    }

    fn row(&self, x: [f64; 2], row: &mut StokesExteriorRow) {
        let panels = self.op.panels();
        let mer = self.op.meridian();
        let np = panels.order();
        let mut val = vec![0.0; np];
        for (p, &[t0, t1]) in panels.bounds().iter().enumerate() {
            if self.op.meridian().piece_is_far(x, t0, t1) {
                for j in p * np..(p + 1) * np {
                    let t = panels.nodes()[j];
                    if let Some(k) = self.kernels(x, t) {
                        let w = panels.weights()[j] * mer.point(t)[0] * mer.speed(t);
                        add(row, j, &k, w);
                    }
                }
            } else {
                self.near(x, p, t0, t1, 0, row, &mut val);
            }
        }
    }

    /// Product integration over the piece `[t0, t1]` of panel `p` (bisection toward the target).
    #[allow(clippy::too_many_arguments)]
    fn near(
        &self,
        x: [f64; 2],
        p: usize,
        t0: f64,
        t1: f64,
        depth: u32,
        row: &mut StokesExteriorRow,
        val: &mut [f64],
    ) {
        if depth < MAX_DEPTH && !self.op.meridian().piece_is_far(x, t0, t1) {
            let tm = 0.5 * (t0 + t1);
            self.near(x, p, t0, tm, depth + 1, row, val);
            self.near(x, p, tm, t1, depth + 1, row, val);
            return;
        }
        let panels = self.op.panels();
        let mer = self.op.meridian();
        let np = panels.order();
        for &(s, w) in &self.leaf {
            let t = t0 + (t1 - t0) * s;
            let Some(k) = self.kernels(x, t) else {
                continue;
            };
            let jw = w * (t1 - t0) * mer.point(t)[0] * mer.speed(t);
            panels.basis_values(p, t, val);
            for (i, l) in val.iter().enumerate() {
                add(row, p * np + i, &k, jw * l);
            }
        }
    }
}
