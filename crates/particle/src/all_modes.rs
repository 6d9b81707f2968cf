//! The surface concentration of a Janus sphere or spheroid with the point singularity anywhere (any
//! Theta), every azimuthal mode about the particle axis on the meridian.
//!
//! Mesh frame of [`crate::frame`] (`d-hat = +z`, particle centre at the origin): the singularity sits at
//! `x_s = -R (|sin Theta|, 0, cos Theta)`, so in the meridian half-plane at `(rho_s, z_s) = (R |sin
//! Theta|, -R cos Theta)` and azimuth `pi`. The concentration is
//!
//!   `C(t, phi) = alpha C_src(t, phi) + C'_flux(t)`,
//!
//! - `C_src = 1/|x - x_s| + C'_src`, impermeable (`dC_src/dn = 0`), every mode:
//!   `C_src = sum_(m=0)^M u_m(t) cos(m (phi - pi))` from [`AllModesNeumann::point_source`] on panels
//!   graded toward the singularity's foot (the nearest surface point: smallest panel half the gap);
//!   no rim breakpoint (the source part is smooth there);
//! - `C'_flux`: mode 0 only, data `dC'/dn = -1` on the emitting cap (`t < t_rim`, `t_rim = acos(-chi)`)
//!   and the zero-net-flux constant on the absorbing one (`(1 + chi)/(1 - chi)` on the sphere), on
//!   panels graded toward the rim (ratio 0.25, 16 layers: the interpolant's derivative to ~1e-9 at 0.01
//!   from the rim, against ~1e-6 with the default 0.15) ([`AxisymmetricNeumann`] with the graded near rule
//!   [`NearRule::Graded`], the `s ln s` there resolved); its value at
//!   any `t` by the integral equation ([`AxisymmetricNeumann::surface_nystrom`]), its `t`-derivative
//!   from the panel interpolant.
//!
//! `t` is the meridian parameter of [`Meridian`] (the polar angle `theta_s` on the sphere; the point
//! `(b sin t cos phi, b sin t sin phi, c cos t)` on the spheroid), `phi` the azimuth `phi_s` about d-hat
//! from the half-plane of R-hat (the series' convention). The surface gradient is
//! `grad_s C = e_t (dC/dt) / |x_t| + e_phi (dC/dphi) / rho`, returned in the global frame. Within
//! `1e-9` of a pole the sums are taken `1e-9` off the axis (where `1 / rho` is finite) and the value
//! carried back to the pole by its `t`-derivative (else an error of `1e-9 |grad_s C|`).
//!
//! Mode count: on the surface the source's modes decay like `e^(-m eta)`, `cosh eta = 1 + d^2 / (2 rho
//! rho_s)` (`d` the meridian distance to the singularity), slowest at `eta_min` near the foot (about the
//! gap over `rho_s`). `M` is the first order whose incident term at that point, times the geometric tail
//! `q / (1 - q)`, `q = e^(-eta_min)`, is below `tolerance` of the incident field there. The truncation
//! reported at a point is `|alpha| (|u_M(t)| + |u_(M-1)(t)|) q / (1 - q)`.
//!
//! Discretization error: every part is solved on a second, coarser cut (order 12 instead of 16, one
//! grading layer fewer toward the foot, three fewer toward the rim, panels 1.5x longer); three times
//! their difference is the estimate of the fine one's error (the coarse error dominates the
//! difference by 10-100x away from the rim; within 0.1 of it the two cuts' errors are comparable, the
//! fine one measured at up to 1.7 times the difference).
//!
//! Exterior points ([`AllModesField::exterior`]): the representation formula, the source's total field
//! `1/|x - x_s| + sum_m D_m[u_m](x) cos(m psi)` ([`AllModesNeumann::exterior`], the double layer of every
//! mode, its panels bisected toward the point) plus the cap flux's `K u' - V g` on its cuts; the error
//! three times the cuts' difference plus the truncation of the last two modes' terms and the floor.
//!
//! The source part depends on the body's shape and the singularity's position only: one
//! [`AllModesJanus::source`] serves the fields of every `chi` and `alpha` at that position
//! ([`AllModesJanus::field`], the same numbers as [`AllModesJanus::solve`]); `janus bem concentration`
//! (its default `--method axisymmetric`, [`crate::batch`]) keeps the last one.
//!
//! Accuracy and cost: docs/fields.md, "Every azimuthal mode".
//!
//! Tested by: `crates/particle/tests/all_modes/mod.rs` (`surface_concentration_matches_the_series_
//! over_a_random_box`: against SI Eq. A9, with too few modes failing; `spheroid_point_source_matches_
//! the_separable_image`; `bad_inputs_are_typed_errors`; `a_shared_source_gives_the_solved_field`;
//! `exterior_concentration_matches_the_series`: r_p from 1.01 to 5 to 1e-10), `crates/bem/tests/bem/axisymmetric_modes.rs`
//! (the solver against the sphere's closed forms).

use crate::error::ParticleError;
use crate::frame::Frame;
use crate::seam::Estimate;
use janus_bem::axisymmetric::ring::RingPair;
use janus_bem::axisymmetric::ring_modes::ring_kernels_all;
use janus_bem::axisymmetric::{
    AllModesNeumann, AxisymmetricData, AxisymmetricNeumann, AxisymmetricSolution, Meridian,
    ModeSolutions, NearRule, PanelOptions, Panels,
};
use nalgebra::Vector3;
use std::f64::consts::PI;
use std::time::Instant;

/// How the modes are chosen and cut.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AllModesOptions {
    /// Relative truncation of the mode sum at the singularity's foot (default `1e-12`).
    pub tolerance: f64,
    /// Largest mode count accepted (default 1500); a singularity needing more is refused.
    pub max_modes: usize,
    /// Gauss points per panel of the fine cut (default 16; the coarse cut has 3/4 of them).
    pub order: usize,
}

impl Default for AllModesOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-12,
            max_modes: 1500,
            order: 16,
        }
    }
}

/// The cap-flux part on one cut.
#[derive(Debug)]
struct FluxCut {
    op: AxisymmetricNeumann,
    sol: AxisymmetricSolution,
}

/// A Janus sphere or spheroid of one balance, its cap-flux part solved (module doc).
#[derive(Debug)]
pub struct AllModesJanus {
    meridian: Meridian,
    chi: f64,
    t_rim: f64,
    /// Coarse, fine.
    flux: [FluxCut; 2],
    setup_s: f64,
}

fn check_chi(chi: f64) -> Result<f64, ParticleError> {
    if chi > -1.0 && chi < 1.0 {
        Ok(chi)
    } else {
        Err(ParticleError::InvalidParameter {
            name: "chi",
            value: chi,
            reason: "must lie in (-1, 1)",
        })
    }
}

impl AllModesJanus {
    /// The unit Janus sphere of balance `chi`.
    pub fn sphere(chi: f64) -> Result<Self, ParticleError> {
        Self::new(Meridian::sphere(), check_chi(chi)?)
    }

    /// The equal-volume Janus spheroid (`b^2 c = 1`) of aspect ratio `aspect = c / b` in `[1/4, 4]`.
    pub fn spheroid(aspect: f64, chi: f64) -> Result<Self, ParticleError> {
        if !(0.25..=4.0).contains(&aspect) {
            return Err(ParticleError::InvalidParameter {
                name: "aspect",
                value: aspect,
                reason: "the aspect ratio c / b must lie in [1/4, 4]",
            });
        }
        let b = aspect.powf(-1.0 / 3.0);
        Self::new(Meridian::spheroid(b, aspect * b)?, check_chi(chi)?)
    }

    fn new(meridian: Meridian, chi: f64) -> Result<Self, ParticleError> {
        let t0 = Instant::now();
        let t_rim = meridian.parameter_at_height(-chi * meridian.c());
        let absorbing = meridian.zone_area(0.0, t_rim) / meridian.zone_area(t_rim, PI);
        // Rim grading 0.25 (not the default 0.15): the derivative of the panel interpolant next to the
        // rim's `s ln s` converges with the panels' relative distance from it.
        let fine = PanelOptions {
            ratio: 0.25,
            layers: 16,
            ..PanelOptions::default()
        };
        let coarse = PanelOptions {
            order: 12,
            layers: fine.layers - 3,
            max_length: 1.5 * fine.max_length,
            ..fine
        };
        let cut = |opts: &PanelOptions| -> Result<FluxCut, ParticleError> {
            let panels = Panels::new(&[t_rim], opts)?;
            let op = AxisymmetricNeumann::with_rule(meridian, 0, panels, NearRule::Graded)?;
            let nodal = op
                .panels()
                .nodes()
                .iter()
                .map(|&t| if t < t_rim { -1.0 } else { absorbing })
                .collect();
            let sol = op.solve(&AxisymmetricData {
                nodal,
                rings: vec![],
            })?;
            Ok(FluxCut { op, sol })
        };
        let flux = [cut(&coarse)?, cut(&fine)?];
        Ok(Self {
            meridian,
            chi,
            t_rim,
            flux,
            setup_s: t0.elapsed().as_secs_f64(),
        })
    }

    /// The balance.
    pub fn chi(&self) -> f64 {
        self.chi
    }
    /// The generating curve.
    pub fn meridian(&self) -> &Meridian {
        &self.meridian
    }
    /// The rim's meridian parameter.
    pub fn rim(&self) -> f64 {
        self.t_rim
    }
    /// Seconds to solve the cap-flux part on both cuts.
    pub fn setup_s(&self) -> f64 {
        self.setup_s
    }
    /// Unknowns of the cap-flux part's fine cut (mode 0).
    pub fn flux_unknowns(&self) -> usize {
        self.flux[1].op.panels().len()
    }

    /// `C'_flux` and `dC'_flux/dt` at `t` on both cuts (coarse, fine); `emitting` picks the side at
    /// the rim.
    fn flux_at(&self, t: f64, emitting: bool) -> [(f64, f64); 2] {
        let t = if emitting {
            t.clamp(0.0, self.t_rim)
        } else {
            t.clamp(self.t_rim, PI)
        };
        [0, 1].map(|k| {
            let cut = &self.flux[k];
            let (_, d) = cut.op.surface(&cut.sol, t, !emitting);
            (cut.op.surface_nystrom(&cut.sol, t), d)
        })
    }

    /// The distance from `(rho_s, z_s)` to the surface (negative inside) and the foot's parameter.
    fn foot(&self, s: [f64; 2]) -> (f64, f64) {
        let dist2 = |t: f64| {
            let p = self.meridian.point(t);
            (p[0] - s[0]).powi(2) + (p[1] - s[1]).powi(2)
        };
        let n = 512;
        let mut best = (0, f64::INFINITY);
        for i in 0..=n {
            let d = dist2(PI * i as f64 / n as f64);
            if d < best.1 {
                best = (i, d);
            }
        }
        let h = PI / n as f64;
        let (mut lo, mut hi) = (
            (best.0 as f64 * h - h).max(0.0),
            (best.0 as f64 * h + h).min(PI),
        );
        let g = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..100 {
            let a = hi - g * (hi - lo);
            let b = lo + g * (hi - lo);
            if dist2(a) < dist2(b) {
                hi = b;
            } else {
                lo = a;
            }
        }
        let t = 0.5 * (lo + hi);
        let (b, c) = (self.meridian.b(), self.meridian.c());
        let inside = (s[0] / b).powi(2) + (s[1] / c).powi(2) <= 1.0;
        let d = dist2(t).sqrt();
        (if inside { -d } else { d }, t)
    }

    /// Solve the configuration: singularity of strength `alpha` at distance `r` from the centre and
    /// orientation `theta` (module doc), the modes chosen by `opts`.
    pub fn solve(
        &self,
        alpha: f64,
        r: f64,
        theta: f64,
        opts: &AllModesOptions,
    ) -> Result<AllModesField<'_>, ParticleError> {
        check_finite("alpha", alpha)?;
        let source = self.source_at(r, theta, opts, alpha != 0.0)?;
        Ok(AllModesField {
            janus: self,
            frame: Frame::new(theta),
            alpha,
            source: SourceRef::Owned(source),
        })
    }

    /// The unit point source's part at distance `r` and orientation `theta`, every mode on both cuts
    /// (module doc): it depends on the body's shape and the singularity's position only, not on `chi`
    /// or `alpha`, so that one solve serves every field of that position ([`AllModesJanus::field`]).
    pub fn source(
        &self,
        r: f64,
        theta: f64,
        opts: &AllModesOptions,
    ) -> Result<AllModesSource, ParticleError> {
        self.source_at(r, theta, opts, true)
    }

    /// The field of strength `alpha` on `source` (solved by [`AllModesJanus::source`] on a body of
    /// the same shape, any balance).
    pub fn field<'a>(
        &'a self,
        alpha: f64,
        source: &'a AllModesSource,
    ) -> Result<AllModesField<'a>, ParticleError> {
        check_finite("alpha", alpha)?;
        if source.meridian != self.meridian {
            return Err(ParticleError::InvalidParameter {
                name: "source body's c",
                value: source.meridian.c(),
                reason: "the source was solved on a body of another shape",
            });
        }
        Ok(AllModesField {
            janus: self,
            frame: Frame::new(source.theta),
            alpha,
            source: SourceRef::Borrowed(source),
        })
    }

    /// The source part; its modes solved only if `solve_modes` (else the field of `alpha = 0`).
    fn source_at(
        &self,
        r: f64,
        theta: f64,
        opts: &AllModesOptions,
        solve_modes: bool,
    ) -> Result<AllModesSource, ParticleError> {
        for (name, value) in [("r", r), ("theta", theta)] {
            if !value.is_finite() {
                return Err(ParticleError::InvalidParameter {
                    name,
                    value,
                    reason: "must be finite",
                });
            }
        }
        if !(opts.tolerance.is_finite() && opts.tolerance >= 1e-15 && opts.tolerance < 1.0) {
            return Err(ParticleError::InvalidParameter {
                name: "tolerance",
                value: opts.tolerance,
                reason: "must lie in [1e-15, 1)",
            });
        }
        if !(8..=40).contains(&opts.order) {
            return Err(ParticleError::InvalidParameter {
                name: "order",
                value: opts.order as f64,
                reason: "Gauss points per panel must lie in 8..=40",
            });
        }
        let source = [r * theta.sin().abs(), -r * theta.cos()];
        let (gap, t_foot) = self.foot(source);
        if gap <= 1e-6 {
            return Err(ParticleError::InvalidParameter {
                name: "r",
                value: r,
                reason:
                    "the singularity must lie outside the particle, at least 1e-6 from its surface",
            });
        }
        let t0 = Instant::now();
        let (modes, eta_min) = if solve_modes {
            self.mode_count(source, opts)?
        } else {
            (0, f64::INFINITY)
        };
        // Grading toward the foot: the smallest panel about half the gap (in t).
        let gap_t = gap / self.meridian.speed(t_foot);
        let layers = ((0.6 / gap_t).log2().ceil().max(0.0) as usize).min(30);
        let t_break = t_foot.clamp(1e-3, PI - 1e-3);
        let fine = PanelOptions {
            order: opts.order,
            max_length: 0.25,
            layer_width: 0.3,
            ratio: 0.5,
            layers,
        };
        let coarse = PanelOptions {
            order: opts.order * 3 / 4,
            max_length: 0.375,
            layers: layers.saturating_sub(1),
            ..fine
        };
        let mut cuts = Vec::with_capacity(2);
        if solve_modes {
            for o in [coarse, fine] {
                let op = AllModesNeumann::new(self.meridian, Panels::new(&[t_break], &o)?, modes)?;
                let sol = op.point_source(source)?;
                cuts.push((op, sol));
            }
        }
        Ok(AllModesSource {
            meridian: self.meridian,
            theta,
            position: source,
            modes,
            eta_min,
            gap,
            cuts,
            solve_s: t0.elapsed().as_secs_f64(),
        })
    }

    /// The mode count of the module doc and `eta_min`.
    fn mode_count(
        &self,
        source: [f64; 2],
        opts: &AllModesOptions,
    ) -> Result<(usize, f64), ParticleError> {
        if source[0] == 0.0 {
            return Ok((0, f64::INFINITY));
        }
        // eta(t) on a grid, refined about its minimum.
        let eta = |t: f64| {
            let p = self.meridian.point(t);
            let d2 = (p[0] - source[0]).powi(2) + (p[1] - source[1]).powi(2);
            let x = d2 / (2.0 * p[0] * source[0]);
            (x + (x * (2.0 + x)).sqrt()).ln_1p()
        };
        let n = 2048;
        let (mut t_min, mut e_min) = (PI / 2.0, f64::INFINITY);
        for i in 1..n {
            let t = PI * i as f64 / n as f64;
            let e = eta(t);
            if e < e_min {
                (t_min, e_min) = (t, e);
            }
        }
        let h = PI / n as f64;
        for k in 1..=60 {
            let step = h * 0.5f64.powi(k / 2);
            for t in [t_min - step, t_min + step] {
                if t > 0.0 && t < PI && eta(t) < e_min {
                    (t_min, e_min) = (t, eta(t));
                }
            }
        }
        let q = (-e_min).exp();
        let tail = q / (1.0 - q);
        let trial = ((40.0 / e_min).ceil() as usize + 2).min(opts.max_modes + 1);
        let mut g = vec![0.0; trial + 1];
        let mut k = vec![0.0; trial + 1];
        let pair = RingPair::new(self.meridian.point(t_min), source, [1.0, 0.0]);
        ring_kernels_all(trial, &pair, &mut g, &mut k);
        let mut sum = 0.0;
        for (m, gm) in g.iter().enumerate() {
            let a = if m == 0 { 2.0 } else { 4.0 } * gm.abs();
            sum += a;
            if m >= 2 && a * tail <= opts.tolerance * sum {
                if m > opts.max_modes {
                    break;
                }
                return Ok((m, e_min));
            }
        }
        Err(ParticleError::InvalidParameter {
            name: "max_modes",
            value: opts.max_modes as f64,
            reason: "the singularity is too near the surface for this many azimuthal modes at the requested tolerance",
        })
    }
}

fn check_finite(name: &'static str, value: f64) -> Result<f64, ParticleError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ParticleError::InvalidParameter {
            name,
            value,
            reason: "must be finite",
        })
    }
}

/// The unit point source's part at one position, every mode on both cuts ([`AllModesJanus::source`]).
#[derive(Debug)]
pub struct AllModesSource {
    meridian: Meridian,
    theta: f64,
    /// `(rho_s, z_s)`.
    position: [f64; 2],
    modes: usize,
    eta_min: f64,
    gap: f64,
    /// Coarse, fine (empty for the field of `alpha = 0` of [`AllModesJanus::solve`]).
    cuts: Vec<(AllModesNeumann, ModeSolutions)>,
    solve_s: f64,
}

/// A field's source part, its own or shared.
#[derive(Debug)]
enum SourceRef<'a> {
    Owned(AllModesSource),
    Borrowed(&'a AllModesSource),
}

impl std::ops::Deref for SourceRef<'_> {
    type Target = AllModesSource;
    fn deref(&self) -> &AllModesSource {
        match self {
            SourceRef::Owned(s) => s,
            SourceRef::Borrowed(s) => s,
        }
    }
}

/// One configuration solved for every mode (module doc).
#[derive(Debug)]
pub struct AllModesField<'a> {
    janus: &'a AllModesJanus,
    frame: Frame,
    alpha: f64,
    source: SourceRef<'a>,
}

/// The surface concentration and its gradient at one point, with their errors.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AllModesSurface {
    /// `C` (in `C0`), its error three times the discretization below plus the truncation and a rounding
    /// floor `1e-14 |C|`.
    pub c: Estimate<f64>,
    /// `grad_s C` in the global frame (in `C0 / a`), its error alike.
    pub grad: Estimate<Vector3<f64>>,
    /// Estimated truncation of the mode sum (module doc).
    pub truncation: f64,
    /// `|fine - coarse|` of `C` (both parts).
    pub discretization: f64,
}

impl AllModesSource {
    /// The highest mode `M` solved.
    pub fn modes(&self) -> usize {
        self.modes
    }
    /// The slowest decay rate `eta_min` of the source's modes on the surface.
    pub fn decay_rate(&self) -> f64 {
        self.eta_min
    }
    /// The singularity's distance to the surface.
    pub fn gap(&self) -> f64 {
        self.gap
    }
    /// Seconds to assemble, factor and solve every mode on both cuts.
    pub fn solve_s(&self) -> f64 {
        self.solve_s
    }
    /// Unknowns per mode of the fine cut (0 without the modes).
    pub fn unknowns(&self) -> usize {
        self.cuts.last().map_or(0, |(op, _)| op.panels().len())
    }
}

impl AllModesField<'_> {
    /// The highest mode `M` summed.
    pub fn modes(&self) -> usize {
        self.source.modes()
    }
    /// The slowest decay rate `eta_min` of the source's modes on the surface.
    pub fn decay_rate(&self) -> f64 {
        self.source.decay_rate()
    }
    /// The singularity's distance to the surface.
    pub fn gap(&self) -> f64 {
        self.source.gap()
    }
    /// Seconds to assemble, factor and solve every mode on both cuts.
    pub fn solve_s(&self) -> f64 {
        self.source.solve_s()
    }
    /// Unknowns per mode of the fine cut (0 without a singularity).
    pub fn unknowns(&self) -> usize {
        self.source.unknowns()
    }

    /// `C` at the exterior point of cylindrical coordinates `(rho, z)` about d-hat and azimuth `phi`
    /// (as for [`Self::surface`]), with its error (three times the cuts' difference plus the mode
    /// truncation and the `1e-14 |C|` floor): the representation formula of every mode
    /// ([`AllModesNeumann::exterior`]) and of the cap flux ([`AxisymmetricNeumann::exterior`]). A point
    /// on or inside the body is refused.
    pub fn exterior(&self, rho: f64, z: f64, phi: f64) -> Result<Estimate<f64>, ParticleError> {
        for (name, value) in [("rho", rho), ("z", z), ("phi", phi)] {
            check_finite(name, value)?;
        }
        let j = self.janus;
        let (b, c) = (j.meridian.b(), j.meridian.c());
        if (rho / b).powi(2) + (z / c).powi(2) <= 1.0 + 1e-12 {
            return Err(ParticleError::InvalidParameter {
                name: "exterior point's (rho/b)^2 + (z/c)^2",
                value: (rho / b).powi(2) + (z / c).powi(2),
                reason: "the point must lie outside the particle",
            });
        }
        let x = [rho.abs(), z];
        let src = &*self.source;
        let psi = phi - PI;
        let q = (-src.eta_min).exp();
        let tail = if src.eta_min.is_finite() {
            q / (1.0 - q)
        } else {
            0.0
        };
        let mut vals = [0.0; 2];
        let mut truncation = 0.0;
        for (k, v) in vals.iter_mut().enumerate() {
            let cut = &j.flux[k];
            *v = cut.op.exterior(&cut.sol, x);
            if let Some((op, sol)) = src.cuts.get(k) {
                if self.alpha != 0.0 {
                    let [rs, zs] = src.position;
                    let inc = 1.0
                        / (rho * rho + rs * rs - 2.0 * x[0] * rs * psi.cos() + (z - zs).powi(2))
                            .sqrt();
                    let d = op.exterior(sol, x);
                    let sum: f64 = d
                        .iter()
                        .enumerate()
                        .map(|(m, dm)| dm * (m as f64 * psi).cos())
                        .sum();
                    *v += self.alpha * (inc + sum);
                    let n = d.len();
                    truncation = self.alpha.abs()
                        * d[n.saturating_sub(2)..]
                            .iter()
                            .map(|v| v.abs())
                            .sum::<f64>()
                        * tail;
                }
            }
        }
        let value = vals[1];
        let discretization = (vals[1] - vals[0]).abs();
        Ok(Estimate::estimated(
            value,
            3.0 * discretization + truncation + 1e-14 * value.abs(),
        ))
    }

    /// `C` and `grad_s C` at the surface point `(t, phi)` (module doc: `t = theta_s` on the sphere)
    /// with their errors; exactly at the rim the emitting side.
    pub fn surface(&self, t: f64, phi: f64) -> Result<AllModesSurface, ParticleError> {
        for (name, value) in [("theta_s", t), ("phi_s", phi)] {
            if !value.is_finite() {
                return Err(ParticleError::InvalidParameter {
                    name,
                    value,
                    reason: "must be finite",
                });
            }
        }
        if !(0.0..=PI).contains(&t) {
            return Err(ParticleError::InvalidParameter {
                name: "theta_s",
                value: t,
                reason: "must lie in [0, pi]",
            });
        }
        let j = self.janus;
        let tc = t.clamp(1e-9, PI - 1e-9);
        let emitting = t <= j.t_rim;
        let flux = j.flux_at(tc, emitting);
        let psi = phi - PI;
        let src = &*self.source;
        let q = (-src.eta_min).exp();
        let tail = if src.eta_min.is_finite() {
            q / (1.0 - q)
        } else {
            0.0
        };
        let mut vals = [(0.0, 0.0, 0.0); 2];
        let mut truncation = 0.0;
        for (k, v) in vals.iter_mut().enumerate() {
            let (mut c, mut dt, mut dphi) = (flux[k].0, flux[k].1, 0.0);
            if let Some((op, sol)) = src.cuts.get(k) {
                let s = op.sum(sol, tc, psi);
                c += self.alpha * s.value;
                dt += self.alpha * s.d_t;
                dphi += self.alpha * s.d_psi;
                truncation = self.alpha.abs() * s.last_terms * tail;
            }
            *v = (c, dt, dphi);
        }
        let m = &j.meridian;
        let [tr, tz] = m.tangent(tc);
        let (sp, cp) = phi.sin_cos();
        let rho = m.point(tc)[0];
        let speed = m.speed(tc);
        let grad_of = |(_, dt, dphi): (f64, f64, f64)| {
            let e_t = Vector3::new(tr * cp, tr * sp, tz);
            let e_phi = Vector3::new(-sp, cp, 0.0);
            self.frame
                .to_global(&(e_t * (dt / speed) + e_phi * (dphi / rho)))
        };
        let (gc, gf) = (grad_of(vals[0]), grad_of(vals[1]));
        // At the poles (`t` within 1e-9 of 0 or pi) the sums are taken at `tc`, off the axis where
        // `1 / rho` is finite; the value is carried back to `t` to first order (else an error of
        // `|grad C| 1e-9`).
        let shift = t - tc;
        let [c0, c1] = [vals[0], vals[1]].map(|(c, dt, _)| c + shift * dt);
        let c = c1;
        let discretization = (c1 - c0).abs();
        let grad_disc = (gf - gc).amax();
        let floor = 1e-14;
        Ok(AllModesSurface {
            c: Estimate::estimated(c, 3.0 * discretization + truncation + floor * c.abs()),
            grad: Estimate::estimated(
                gf,
                3.0 * grad_disc
                    + truncation * (src.modes as f64 / rho.max(1e-3) + 1.0 / src.gap)
                    + floor * gf.amax(),
            ),
            truncation,
            discretization,
        })
    }
}
