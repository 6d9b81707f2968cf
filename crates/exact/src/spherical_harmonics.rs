//! Spherical harmonics, irregular solid harmonics and their Cartesian derivatives by ladder relations
//!
//! The complex orthonormal harmonics with the Condon-Shortley phase,
//! `Y_l^m(theta, phi) = Pbar_l^m(cos theta) e^(i m phi)`, `int |Y_l^m|^2 dS = 1` on the unit sphere,
//! `Y_l^(-m) = (-1)^m conj(Y_l^m)`, with the normalized associated Legendre functions by the standard
//! stable recurrences (no factorials, no cancellation; Holmes and Featherstone 2002, J. Geodesy 76, 279,
//! Eqs. 11-13, here with the `1 / sqrt(4 pi)` normalization and the phase `(-1)^m`):
//!
//!   `Pbar_0^0 = 1 / sqrt(4 pi)`, `Pbar_m^m = -sqrt((2m+1) / (2m)) sin(theta) Pbar_(m-1)^(m-1)`,
//!   `Pbar_(m+1)^m = sqrt(2m+3) x Pbar_m^m`,
//!   `Pbar_l^m = a_lm (x Pbar_(l-1)^m - b_lm Pbar_(l-2)^m)`, `a_lm = sqrt((4l^2 - 1) / (l^2 - m^2))`,
//!   `b_lm = sqrt(((l-1)^2 - m^2) / (4 (l-1)^2 - 1))`.
//!
//! Off the sphere, the irregular solid harmonics `I_lm(x) = r^(-l-1) Y_l^m(x / r)` are harmonic in
//! `r > 0`. They are evaluated pole-safe from `Pbar_l^m / sin(theta)^m` (the same recurrences without the
//! factor `sin(theta)`) times `((x + i y) / r)^m`, so no azimuth is formed. Their derivatives are again
//! irregular solid harmonics, one degree higher (Hobson's theorem: `I_lm` is proportional to
//! `(d_x + i d_y)^m d_z^(l-m) (1/r)`), with `k_l = sqrt((2l+1) / (2l+3))`:
//!
//!   `d_z I_lm = -k_l sqrt((l+1)^2 - m^2) I_(l+1,m)`,
//!   `(d_x + i d_y) I_lm = k_l sqrt((l+m+1) (l+m+2)) I_(l+1,m+1)`,
//!   `(d_x - i d_y) I_lm = -k_l sqrt((l-m+1) (l-m+2)) I_(l+1,m-1)`,
//!
//! valid for every `m` in `-l..=l`. An exterior harmonic `F = sum f_lm I_lm` therefore has its gradient
//! and Hessian as coefficient arrays ([`ExteriorHarmonic::dx`] and its siblings), and any number of such
//! functions at one point cost one table of `I_lm` and one matrix-vector product ([`HarmonicSums`]).
//! A real `F` has `f_(l,-m) = (-1)^m conj(f_lm)`, so `F = Re sum_l (f_l0 I_l0 + 2 sum_(m>0) f_lm I_lm)`.
//!
//! The vector spherical harmonics on the unit sphere, `Y_lm n`, `Psi_lm = grad_s Y_lm` (the surface
//! gradient) and `Phi_lm = n x Psi_lm`, are orthogonal with `int |Psi_lm|^2 = int |Phi_lm|^2 = l (l+1)`.
//! On the sphere `Psi_lm = grad I_lm + (l+1) I_lm n` (at `r = 1`), which is how [`vector_harmonics`]
//! evaluates them anywhere, poles included; the projection in [`crate::lamb`] uses the independent
//! `theta`-derivative form [`normalized_legendre_with_derivatives`].
//!
//! Stable to degree several hundred (tested to 1e-13 in orthonormality at degree 100); `sin(theta)^m`
//! underflows to zero near the poles for large `m`, where the true value is below 1e-300.
//!
//! Tested by: `crates/exact/tests/exact/spherical_harmonics.rs` (`legendre_matches_closed_forms`,
//! `harmonics_are_orthonormal_to_degree_100`, `addition_theorem_to_degree_100`,
//! `ladder_gradients_match_finite_differences`, `solid_harmonics_are_harmonic`,
//! `vector_harmonics_by_both_routes_agree`).

use nalgebra::{Complex, DMatrix, DVector, Vector3};
use std::f64::consts::PI;

/// The position of `(l, m)`, `0 <= m <= l`, in a packed table of non-negative orders.
pub const fn packed(l: usize, m: usize) -> usize {
    l * (l + 1) / 2 + m
}

/// The length of a packed table to degree `lmax`.
pub const fn packed_len(lmax: usize) -> usize {
    (lmax + 1) * (lmax + 2) / 2
}

/// The position of `(l, m)`, `-l <= m <= l`, in a full table.
pub const fn full(l: usize, m: i64) -> usize {
    ((l * l + l) as i64 + m) as usize
}

/// The length of a full table to degree `lmax`.
pub const fn full_len(lmax: usize) -> usize {
    (lmax + 1) * (lmax + 1)
}

/// `f_(l,m)` of a real function from `f_(l,|m|)`: `f_(l,-m) = (-1)^m conj(f_lm)`.
pub fn with_order_sign(f: Complex<f64>, m: i64) -> Complex<f64> {
    if m >= 0 {
        f
    } else if m.unsigned_abs().is_multiple_of(2) {
        f.conj()
    } else {
        -f.conj()
    }
}

/// The recurrence coefficients of `Pbar_l^m / sin(theta)^m` to degree `lmax` (packed): the sectoral
/// values and `a_lm`, `b_lm`.
#[derive(Debug, Clone)]
pub struct LegendreRecurrence {
    lmax: usize,
    sectoral: Vec<f64>,
    a: Vec<f64>,
    b: Vec<f64>,
}

impl LegendreRecurrence {
    /// The coefficients to degree `lmax`.
    pub fn new(lmax: usize) -> Self {
        let mut sectoral = vec![0.0; lmax + 1];
        sectoral[0] = 1.0 / (4.0 * PI).sqrt();
        for m in 1..=lmax {
            sectoral[m] = -((2 * m + 1) as f64 / (2 * m) as f64).sqrt() * sectoral[m - 1];
        }
        let mut a = vec![0.0; packed_len(lmax)];
        let mut b = vec![0.0; packed_len(lmax)];
        for m in 0..=lmax {
            for l in m + 2..=lmax {
                let (lf, mf) = (l as f64, m as f64);
                a[packed(l, m)] = ((4.0 * lf * lf - 1.0) / (lf * lf - mf * mf)).sqrt();
                b[packed(l, m)] =
                    (((lf - 1.0).powi(2) - mf * mf) / (4.0 * (lf - 1.0).powi(2) - 1.0)).sqrt();
            }
        }
        Self {
            lmax,
            sectoral,
            a,
            b,
        }
    }

    /// The degree of the table.
    pub fn lmax(&self) -> usize {
        self.lmax
    }

    /// `Pbar_l^m(x) / sin(theta)^m` for `0 <= m <= l <= lmax` (packed) into `out`.
    pub fn reduced(&self, x: f64, out: &mut Vec<f64>) {
        out.clear();
        out.resize(packed_len(self.lmax), 0.0);
        for m in 0..=self.lmax {
            let mut p2 = self.sectoral[m];
            out[packed(m, m)] = p2;
            if m == self.lmax {
                break;
            }
            let mut p1 = ((2 * m + 3) as f64).sqrt() * x * p2;
            out[packed(m + 1, m)] = p1;
            for l in m + 2..=self.lmax {
                let i = packed(l, m);
                let p = self.a[i] * (x * p1 - self.b[i] * p2);
                out[i] = p;
                p2 = p1;
                p1 = p;
            }
        }
    }

    /// The irregular solid harmonics `I_lm(x) = r^(-l-1) Y_l^m(x / r)`, `0 <= m <= l <= lmax` (packed),
    /// into `out` (real parts) and `out_im` (imaginary parts); `x != 0`.
    pub fn irregular_solid(
        &self,
        x: &Vector3<f64>,
        scratch: &mut Vec<f64>,
        out_re: &mut [f64],
        out_im: &mut [f64],
    ) {
        let r = x.norm();
        let inv = 1.0 / r;
        self.reduced(x.z * inv, scratch);
        let w = Complex::new(x.x * inv, x.y * inv);
        let mut wm = Complex::new(1.0, 0.0);
        for m in 0..=self.lmax {
            // r^(-m-1) w^m, then one more factor 1/r per degree.
            let mut rp = inv.powi(m as i32 + 1);
            for l in m..=self.lmax {
                let i = packed(l, m);
                let v = wm * (scratch[i] * rp);
                out_re[i] = v.re;
                out_im[i] = v.im;
                rp *= inv;
            }
            wm *= w;
        }
    }
}

/// `Pbar_l^m(cos theta)` for `0 <= m <= l <= lmax` (packed), `theta` in `[0, pi]`.
pub fn normalized_legendre(lmax: usize, theta: f64) -> Vec<f64> {
    let rec = LegendreRecurrence::new(lmax);
    let mut out = Vec::new();
    rec.reduced(theta.cos(), &mut out);
    let s = theta.sin();
    for m in 1..=lmax {
        let sm = s.powi(m as i32);
        for l in m..=lmax {
            out[packed(l, m)] *= sm;
        }
    }
    out
}

/// The normalized Legendre values at one `theta` with what the vector harmonics need: `Pbar_l^m`,
/// `d Pbar_l^m / d theta` and `m Pbar_l^m / sin(theta)` (packed, `0 <= m <= l <= lmax`).
#[derive(Debug, Clone)]
pub struct LegendreWithDerivatives {
    /// `Pbar_l^m(cos theta)`.
    pub value: Vec<f64>,
    /// `d Pbar_l^m / d theta = (sqrt((l-m)(l+m+1)) Pbar_l^(m+1) - sqrt((l+m)(l-m+1)) Pbar_l^(m-1)) / 2`,
    /// with `Pbar_l^(-1) = -Pbar_l^1`.
    pub dtheta: Vec<f64>,
    /// `m Pbar_l^m / sin(theta)` (`m sin(theta)^(m-1) Pbar_l^m / sin(theta)^m`, finite at the poles).
    pub m_over_sin: Vec<f64>,
}

/// `Pbar_l^m`, its `theta` derivative and `m Pbar_l^m / sin(theta)` at `theta` in `[0, pi]`, from the
/// recurrence `rec`.
pub fn normalized_legendre_with_derivatives(
    rec: &LegendreRecurrence,
    theta: f64,
) -> LegendreWithDerivatives {
    let lmax = rec.lmax();
    let mut reduced = Vec::new();
    let (s, c) = theta.sin_cos();
    rec.reduced(c, &mut reduced);
    let mut value = reduced.clone();
    let mut m_over_sin = vec![0.0; packed_len(lmax)];
    for m in 1..=lmax {
        let sm1 = s.powi(m as i32 - 1);
        for l in m..=lmax {
            let i = packed(l, m);
            m_over_sin[i] = m as f64 * sm1 * reduced[i];
            value[i] = reduced[i] * sm1 * s;
        }
    }
    let mut dtheta = vec![0.0; packed_len(lmax)];
    for l in 1..=lmax {
        for m in 0..=l {
            let (lf, mf) = (l as f64, m as f64);
            let up = if m < l {
                ((lf - mf) * (lf + mf + 1.0)).sqrt() * value[packed(l, m + 1)]
            } else {
                0.0
            };
            let down = if m == 0 {
                -value[packed(l, 1)]
            } else {
                value[packed(l, m - 1)]
            };
            dtheta[packed(l, m)] = 0.5 * (up - ((lf + mf) * (lf - mf + 1.0)).sqrt() * down);
        }
    }
    LegendreWithDerivatives {
        value,
        dtheta,
        m_over_sin,
    }
}

/// `Y_l^m(theta, phi)` for any `m` in `-l..=l` (`|m| > l` gives 0).
pub fn spherical_harmonic(l: usize, m: i64, theta: f64, phi: f64) -> Complex<f64> {
    let ma = m.unsigned_abs() as usize;
    if ma > l {
        return Complex::new(0.0, 0.0);
    }
    let p = normalized_legendre(l, theta)[packed(l, ma)];
    with_order_sign(Complex::from_polar(p, ma as f64 * phi), m)
}

/// An exterior harmonic `F(x) = sum_(l <= lmax, |m| <= l) f_lm I_lm(x)`, its coefficients in a full
/// table ([`full`]). Real functions have `f_(l,-m) = (-1)^m conj(f_lm)`.
#[derive(Debug, Clone, PartialEq)]
pub struct ExteriorHarmonic {
    /// The highest degree.
    pub lmax: usize,
    /// `f_lm` at [`full`]`(l, m)`.
    pub coef: Vec<Complex<f64>>,
}

impl ExteriorHarmonic {
    /// The zero function to degree `lmax`.
    pub fn zeros(lmax: usize) -> Self {
        Self {
            lmax,
            coef: vec![Complex::new(0.0, 0.0); full_len(lmax)],
        }
    }

    /// `f_lm` (zero beyond the table).
    pub fn get(&self, l: usize, m: i64) -> Complex<f64> {
        if l > self.lmax || m.unsigned_abs() as usize > l {
            Complex::new(0.0, 0.0)
        } else {
            self.coef[full(l, m)]
        }
    }

    /// The coefficients of `(d_x + i d_y) F` (`plus = true`) or `(d_x - i d_y) F`, degree `lmax + 1`.
    fn ladder(&self, plus: bool) -> Self {
        let mut out = Self::zeros(self.lmax + 1);
        for l in 0..=self.lmax {
            let k = ((2 * l + 1) as f64 / (2 * l + 3) as f64).sqrt();
            let li = l as i64;
            for m in -li..=li {
                let f = self.coef[full(l, m)];
                let (lf, mf) = (l as f64, m as f64);
                if plus {
                    let c = k * ((lf + mf + 1.0) * (lf + mf + 2.0)).sqrt();
                    out.coef[full(l + 1, m + 1)] += f * c;
                } else {
                    let c = -k * ((lf - mf + 1.0) * (lf - mf + 2.0)).sqrt();
                    out.coef[full(l + 1, m - 1)] += f * c;
                }
            }
        }
        out
    }

    /// The coefficients of `d F / d x` (degree `lmax + 1`).
    pub fn dx(&self) -> Self {
        let (p, q) = (self.ladder(true), self.ladder(false));
        let coef = p
            .coef
            .iter()
            .zip(&q.coef)
            .map(|(a, b)| (a + b) * 0.5)
            .collect();
        Self { lmax: p.lmax, coef }
    }

    /// The coefficients of `d F / d y` (degree `lmax + 1`): `(D+ - D-) / (2i)`.
    pub fn dy(&self) -> Self {
        let (p, q) = (self.ladder(true), self.ladder(false));
        let coef = p
            .coef
            .iter()
            .zip(&q.coef)
            .map(|(a, b)| (a - b) * Complex::new(0.0, -0.5))
            .collect();
        Self { lmax: p.lmax, coef }
    }

    /// The coefficients of `d F / d z` (degree `lmax + 1`).
    pub fn dz(&self) -> Self {
        let mut out = Self::zeros(self.lmax + 1);
        for l in 0..=self.lmax {
            let k = ((2 * l + 1) as f64 / (2 * l + 3) as f64).sqrt();
            let li = l as i64;
            for m in -li..=li {
                let c = -k * (((l + 1) * (l + 1)) as f64 - (m * m) as f64).sqrt();
                out.coef[full(l + 1, m)] += self.coef[full(l, m)] * c;
            }
        }
        out
    }

    /// The gradient's three coefficient arrays.
    pub fn gradient(&self) -> [Self; 3] {
        [self.dx(), self.dy(), self.dz()]
    }

    /// The Hessian's six coefficient arrays, `xx, xy, xz, yy, yz, zz`.
    pub fn hessian(&self) -> [Self; 6] {
        let [gx, gy, gz] = self.gradient();
        [gx.dx(), gx.dy(), gx.dz(), gy.dy(), gy.dz(), gz.dz()]
    }

    /// `F(x)` directly (one table per call: the slow reference path; [`HarmonicSums`] is the fast one).
    /// The real part for a real `F`.
    pub fn value(&self, x: &Vector3<f64>) -> Complex<f64> {
        let rec = LegendreRecurrence::new(self.lmax);
        let n = packed_len(self.lmax);
        let (mut re, mut im, mut s) = (vec![0.0; n], vec![0.0; n], Vec::new());
        rec.irregular_solid(x, &mut s, &mut re, &mut im);
        let mut sum = Complex::new(0.0, 0.0);
        for l in 0..=self.lmax {
            let li = l as i64;
            for m in -li..=li {
                let ma = m.unsigned_abs() as usize;
                let i = Complex::new(re[packed(l, ma)], im[packed(l, ma)]);
                sum += self.coef[full(l, m)] * with_order_sign(i, m);
            }
        }
        sum
    }
}

/// Several real exterior harmonics evaluated together at a point: one table of `I_lm` to the largest
/// degree and one matrix-vector product per block of functions (`2 packed_len(lmax) x rows`; cost per
/// point `O(rows lmax^2 / 2)` for the blocks asked for).
#[derive(Debug, Clone)]
pub struct HarmonicSums {
    rec: LegendreRecurrence,
    blocks: Vec<DMatrix<f64>>,
}

impl HarmonicSums {
    /// The sums of the real functions `fs` (each with `f_(l,-m) = (-1)^m conj(f_lm)`; only `m >= 0` is
    /// read), one block.
    pub fn new(fs: &[&ExteriorHarmonic]) -> Self {
        Self::with_blocks(&[fs])
    }

    /// The sums in blocks that can be evaluated apart ([`Self::block_values`]).
    pub fn with_blocks(blocks: &[&[&ExteriorHarmonic]]) -> Self {
        let lmax = blocks
            .iter()
            .flat_map(|b| b.iter().map(|f| f.lmax))
            .max()
            .unwrap_or(0);
        let n = packed_len(lmax);
        let blocks = blocks
            .iter()
            .map(|fs| {
                // One column per function: each value is a contiguous dot product with the table.
                let mut rows = DMatrix::zeros(2 * n, fs.len());
                for (k, f) in fs.iter().enumerate() {
                    for l in 0..=f.lmax {
                        for m in 0..=l {
                            let w = if m == 0 { 1.0 } else { 2.0 };
                            let c = f.coef[full(l, m as i64)] * w;
                            rows[(packed(l, m), k)] = c.re;
                            rows[(n + packed(l, m), k)] = -c.im;
                        }
                    }
                }
                rows
            })
            .collect();
        Self {
            rec: LegendreRecurrence::new(lmax),
            blocks,
        }
    }

    /// The number of functions in the first block.
    pub fn len(&self) -> usize {
        self.blocks.first().map_or(0, |b| b.ncols())
    }

    /// Whether the first block is empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn table(&self, x: &Vector3<f64>) -> DVector<f64> {
        let n = packed_len(self.rec.lmax());
        let mut v = DVector::zeros(2 * n);
        let mut scratch = Vec::new();
        {
            let (re, im) = v.as_mut_slice().split_at_mut(n);
            self.rec.irregular_solid(x, &mut scratch, re, im);
        }
        v
    }

    /// The first `count` functions of the first block at `x` (`x != 0`).
    pub fn values(&self, x: &Vector3<f64>, count: usize) -> DVector<f64> {
        match self.blocks.first() {
            Some(b) => b.columns(0, count.min(b.ncols())).tr_mul(&self.table(x)),
            None => DVector::zeros(0),
        }
    }

    /// The functions of the first `blocks` blocks at `x` (`x != 0`), one table for all.
    pub fn block_values(&self, x: &Vector3<f64>, blocks: usize) -> Vec<DVector<f64>> {
        let t = self.table(x);
        self.blocks
            .iter()
            .take(blocks)
            .map(|b| b.tr_mul(&t))
            .collect()
    }
}

/// The three vector spherical harmonics of one `(l, m)` at one point: `Y_lm n`, `Psi_lm`, `Phi_lm`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VectorHarmonic {
    /// `Y_lm` (the radial harmonic is `Y_lm n`).
    pub y: Complex<f64>,
    /// `Psi_lm = grad_s Y_lm`.
    pub psi: Vector3<Complex<f64>>,
    /// `Phi_lm = n x Psi_lm`.
    pub phi: Vector3<Complex<f64>>,
}

/// The vector spherical harmonics at the unit vector `n`, for `0 <= m <= l <= lmax`:
/// `(Y_lm, Psi_lm, Phi_lm)` packed, from the solid harmonics' gradients (pole-safe).
pub fn vector_harmonics(lmax: usize, n: &Vector3<f64>) -> Vec<VectorHarmonic> {
    let n = n.normalize();
    let mut out = Vec::with_capacity(packed_len(lmax));
    let rec = LegendreRecurrence::new(lmax + 1);
    let len = packed_len(lmax + 1);
    let (mut re, mut im, mut s) = (vec![0.0; len], vec![0.0; len], Vec::new());
    rec.irregular_solid(&n, &mut s, &mut re, &mut im);
    let at = |l: usize, m: i64| -> Complex<f64> {
        let ma = m.unsigned_abs() as usize;
        if ma > l {
            return Complex::new(0.0, 0.0);
        }
        with_order_sign(Complex::new(re[packed(l, ma)], im[packed(l, ma)]), m)
    };
    let nc = n.map(|v| Complex::new(v, 0.0));
    for l in 0..=lmax {
        let k = ((2 * l + 1) as f64 / (2 * l + 3) as f64).sqrt();
        for m in 0..=l as i64 {
            let (lf, mf) = (l as f64, m as f64);
            let dp = at(l + 1, m + 1) * (k * ((lf + mf + 1.0) * (lf + mf + 2.0)).sqrt());
            let dm = at(l + 1, m - 1) * (-k * ((lf - mf + 1.0) * (lf - mf + 2.0)).sqrt());
            let dz = at(l + 1, m) * (-k * ((lf + 1.0).powi(2) - mf * mf).sqrt());
            let dx = (dp + dm) * 0.5;
            let dy = (dp - dm) * Complex::new(0.0, -0.5);
            let y = at(l, m);
            let psi = Vector3::new(dx, dy, dz) + nc * (y * (lf + 1.0));
            let phi = nc.cross(&psi);
            out.push(VectorHarmonic { y, psi, phi });
        }
    }
    out
}
