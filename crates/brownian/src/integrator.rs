//! One time step of the overdamped active Brownian particle in 3D next to the source.
//!
//! State: the centre `x` (the source at the origin) and the unit axis `d-hat`. Per step of length
//! `dt`, with `(U, Omega)` from the [`Drift`] at `(R, Theta)` of the state (frame in
//! [`crate::drift`]):
//!
//! - translation: `dx = U dt + sqrt(2 D_t dt) xi`, `xi` three standard normals (additive noise);
//! - rotational diffusion: `d-hat` turned about the axis `e x d-hat` by the angle
//!   `psi = s |eta|`, where `eta` is a standard normal vector in the tangent plane of `d-hat`,
//!   `e = eta / |eta|` and `s^2 = 2 D_r dt (1 - D_r dt / 3)`: `d <- cos(psi) d + sin(psi) e`, a
//!   rotation (norm-preserving; the rounding of the norm is reset once per step). This is the
//!   geodesic random walk with its variance corrected so that `E[P_l(d' . d)] =
//!   exp(-l (l + 1) D_r dt) + O(dt^3)` for every degree l: `E[psi^2] = 4 tau - 4 tau^2 / 3`,
//!   `E[psi^4] = 32 tau^2` with `tau = D_r dt`, which matches the heat kernel's Taylor series
//!   `P_l(cos psi) = 1 - lambda psi^2 / 4 + (lambda^2 / 64 - lambda / 96) psi^4 + ...`,
//!   `lambda = l (l + 1)`. Alone it is weak order 2 (the plain geodesic walk, `s^2 = 2 D_r dt`, is
//!   weak order 1);
//! - deterministic rotation: `d-hat` turned by `Omega dt` about `z-hat` (Rodrigues' formula);
//! - the deterministic part by Heun's predictor-corrector ([`Scheme::Heun`], two drift
//!   evaluations per step; the noise drawn once and used in the predictor and the corrector, the
//!   weak-order-2 scheme for additive noise of Kloeden & Platen, Sec. 15.1) or by Euler
//!   ([`Scheme::Euler`], one evaluation, weak order 1). The rotation noise is applied first and the
//!   averaged deterministic rotation after it. With a drift that depends on `d-hat` the composed
//!   step is weak order 1 in general; the observed order is measured in the tests and in
//!   `docs/brownian.md`.
//!
//! Boundaries ([`Domain`]):
//! - contact `R = 1` (the particle touching the source) reflects: a step that ends at `R < 1` is
//!   mirrored to `R' = 2 - R` along the same `R-hat`, `d-hat` kept (Theta is unchanged). This
//!   symmetrized step is weak order 1 for the reflected diffusion (Bossy, Gobet & Talay,
//!   J. Appl. Prob. 41, 2004), against 1/2 for a projection onto the wall. The Heun predictor is
//!   mirrored the same way before the drift is evaluated there;
//! - an absorbing sphere `R = R_out`: a walker ends when a step lands at `R >= R_out`, or, when both
//!   ends lie inside, with the Brownian-bridge probability `exp(-(R_out - R_n)(R_out - R_{n+1}) /
//!   (D_t dt))` that the path crossed between them (one uniform drawn from the walker's stream,
//!   only where that probability exceeds e^-40). Without the bridge, monitoring at the grid times
//!   overestimates exit times by O(sqrt(dt)); with it the error is O(dt) (Gobet, Stoch. Proc.
//!   Appl. 87, 2000);
//! - or a reflecting outer sphere `R = R_wall` ([`Domain::shell`], the domain of the stationary
//!   density): a step that ends at `R > R_wall` is mirrored to `2 R_wall - R` (then at contact, if
//!   below 1), the Heun predictor too.
//!
//! Tested by: `crates/brownian/tests/langevin/integrator.rs` (`rotation_alone_decorrelates_as_exp_minus_2_dr_t`,
//! `the_free_active_particle_has_the_exact_msd`, `a_step_preserves_the_norm_and_reflects_at_contact`,
//! `the_integrator_checks_its_arguments`), `crates/brownian/tests/langevin/ensemble.rs`
//! (`pure_diffusion_mfpt_is_the_closed_form`) and `crates/brownian/tests/langevin/agreement.rs`
//! (`the_occupancy_is_the_stationary_density`: the outer wall).

use crate::drift::Drift;
use crate::error::{positive, BrownianError};
use crate::model::Diffusion;
use rand::Rng;
use rand_distr::StandardNormal;

/// A vector of the lab frame (the source at the origin).
pub type Vec3 = [f64; 3];

/// Position and axis of one particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParticleState {
    /// The centre, the source at the origin, in units of a.
    pub x: Vec3,
    /// The unit axis d-hat.
    pub d: Vec3,
}

impl ParticleState {
    /// The particle at `x = (r, 0, 0)` with `d-hat = (cos theta, sin theta, 0)`: distance `r`
    /// (finite, > 0) and orientation `theta` (finite) from `R-hat`.
    pub fn from_polar(r: f64, theta: f64) -> Result<Self, BrownianError> {
        let r = positive("r0", r)?;
        let theta = crate::error::finite("theta0", theta)?;
        let (s, c) = theta.sin_cos();
        Ok(Self {
            x: [r, 0.0, 0.0],
            d: [c, s, 0.0],
        })
    }

    /// The centre distance R.
    pub fn r(&self) -> f64 {
        norm(self.x)
    }

    /// The angle Theta in [0, pi] between R-hat and d-hat.
    pub fn theta(&self) -> f64 {
        Frame::new(self.x, self.d).theta
    }
}

/// The integration scheme of the deterministic part.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Scheme {
    /// Euler-Maruyama: one drift evaluation per step, weak order 1.
    Euler,
    /// Heun's predictor-corrector: two drift evaluations per step.
    #[default]
    Heun,
}

/// Where a walker lives: a reflecting contact sphere `R = 1` (or none) and an absorbing sphere
/// `R = R_out` or a reflecting one `R = R_wall` (or neither).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Domain {
    contact: bool,
    r_out: Option<f64>,
    r_wall: Option<f64>,
}

impl Domain {
    /// Free space: no wall, no absorption (the isolated particle).
    pub fn free() -> Self {
        Self {
            contact: false,
            r_out: None,
            r_wall: None,
        }
    }

    /// Next to the source: reflecting at contact `R = 1`, absorbing at `r_out` (finite, > 1) when
    /// given.
    pub fn source(r_out: Option<f64>) -> Result<Self, BrownianError> {
        if let Some(r) = r_out {
            if !(r.is_finite() && r > 1.0) {
                return Err(BrownianError::InvalidParameter {
                    name: "r_out",
                    value: r,
                    reason: "must be finite and > 1",
                });
            }
        }
        Ok(Self {
            contact: true,
            r_out,
            r_wall: None,
        })
    }

    /// Between two reflecting spheres: contact `R = 1` and `r_wall` (finite, > 1): a step ending
    /// at `R > r_wall` is mirrored to `2 r_wall - R` (the domain of the stationary density,
    /// `crate::stationary`).
    pub fn shell(r_wall: f64) -> Result<Self, BrownianError> {
        if !(r_wall.is_finite() && r_wall > 1.0) {
            return Err(BrownianError::InvalidParameter {
                name: "r_wall",
                value: r_wall,
                reason: "must be finite and > 1",
            });
        }
        Ok(Self {
            contact: true,
            r_out: None,
            r_wall: Some(r_wall),
        })
    }

    /// The reflecting outer radius, if any.
    pub fn r_wall(&self) -> Option<f64> {
        self.r_wall
    }

    /// Whether contact `R = 1` reflects.
    pub fn contact(&self) -> bool {
        self.contact
    }

    /// The absorbing radius, if any.
    pub fn r_out(&self) -> Option<f64> {
        self.r_out
    }
}

/// What a step did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepOutcome {
    /// The walker is inside the domain.
    Inside,
    /// The walker reached `R_out` during the step.
    Absorbed,
}

/// The largest `D_r dt` a step accepts: a rotational step of RMS angle up to 1 rad.
pub const MAX_ROTATIONAL_STEP: f64 = 0.25;

/// The stepper: a drift, the diffusion coefficients, the time step, the scheme and the domain.
#[derive(Debug, Clone)]
pub struct Integrator<D> {
    drift: D,
    diffusion: Diffusion,
    dt: f64,
    scheme: Scheme,
    domain: Domain,
    sigma_x: f64,
    rotation_scale: f64,
}

impl<D: Drift> Integrator<D> {
    /// Check `dt` (finite, > 0, with `D_r dt <= `[`MAX_ROTATIONAL_STEP`]) and keep the parts.
    pub fn new(
        drift: D,
        diffusion: Diffusion,
        dt: f64,
        scheme: Scheme,
        domain: Domain,
    ) -> Result<Self, BrownianError> {
        let dt = positive("dt", dt)?;
        let tau = diffusion.d_r() * dt;
        if tau > MAX_ROTATIONAL_STEP {
            return Err(BrownianError::InvalidParameter {
                name: "dt",
                value: dt,
                reason: "must keep D_r dt <= 0.25 (a rotational step under 1 rad RMS)",
            });
        }
        Ok(Self {
            drift,
            diffusion,
            dt,
            scheme,
            domain,
            sigma_x: (2.0 * diffusion.d_t() * dt).sqrt(),
            rotation_scale: (2.0 * tau * (1.0 - tau / 3.0)).sqrt(),
        })
    }

    /// The time step.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The drift.
    pub fn drift(&self) -> &D {
        &self.drift
    }

    /// The domain.
    pub fn domain(&self) -> Domain {
        self.domain
    }

    /// The scheme.
    pub fn scheme(&self) -> Scheme {
        self.scheme
    }

    /// The diffusion coefficients.
    pub fn diffusion(&self) -> Diffusion {
        self.diffusion
    }

    /// Advance `state` by one step, drawing from `rng` (a fixed number of draws per step given
    /// the path: 3 normals if `D_t > 0`, 2 if `D_r > 0`, one uniform near `R_out`).
    pub fn step<R: Rng + ?Sized>(
        &self,
        state: &mut ParticleState,
        rng: &mut R,
    ) -> Result<StepOutcome, BrownianError> {
        let dt = self.dt;
        let r_before = norm(state.x);
        let (u0, w0) = self.rates(state.x, state.d)?;
        let xi = if self.sigma_x > 0.0 {
            let n: [f64; 3] = [
                rng.sample(StandardNormal),
                rng.sample(StandardNormal),
                rng.sample(StandardNormal),
            ];
            scale(n, self.sigma_x)
        } else {
            [0.0; 3]
        };
        let d_noisy = if self.rotation_scale > 0.0 {
            let eta: [f64; 2] = [rng.sample(StandardNormal), rng.sample(StandardNormal)];
            self.rotational_noise(state.d, eta)
        } else {
            state.d
        };
        let x_pred = add(add(state.x, scale(u0, dt)), xi);
        let d_pred = rotate(d_noisy, scale(w0, dt));
        let (x_new, d_new) = match self.scheme {
            Scheme::Euler => (x_pred, d_pred),
            Scheme::Heun => {
                let (u1, w1) = self.rates(self.reflected(x_pred), d_pred)?;
                let u = scale(add(u0, u1), 0.5 * dt);
                let w = scale(add(w0, w1), 0.5 * dt);
                (add(add(state.x, u), xi), rotate(d_noisy, w))
            }
        };
        state.x = self.reflected(x_new);
        state.d = normalized(d_new);
        let Some(r_out) = self.domain.r_out else {
            return Ok(StepOutcome::Inside);
        };
        let r_after = norm(state.x);
        if r_after >= r_out {
            return Ok(StepOutcome::Absorbed);
        }
        let d_t = self.diffusion.d_t();
        if d_t > 0.0 {
            let q = (r_out - r_before) * (r_out - r_after) / (d_t * dt);
            if q < 40.0 && rng.random::<f64>() < (-q).exp() {
                return Ok(StepOutcome::Absorbed);
            }
        }
        Ok(StepOutcome::Inside)
    }

    /// The velocity and angular velocity vectors at `(x, d)`.
    fn rates(&self, x: Vec3, d: Vec3) -> Result<(Vec3, Vec3), BrownianError> {
        let f = Frame::new(x, d);
        let v = self.drift.velocity(f.r, f.theta)?;
        let u = add(scale(f.r_hat, v.u_r), scale(f.phi_hat, v.u_phi));
        let w = scale(cross(f.r_hat, f.phi_hat), v.omega_z);
        Ok((u, w))
    }

    /// `x` mirrored to `R = 2 - R` when the contact wall reflects and `R < 1`, and to
    /// `2 r_wall - R` when an outer wall reflects and `R > r_wall`.
    fn reflected(&self, x: Vec3) -> Vec3 {
        let x = match self.domain.r_wall {
            Some(w) => {
                let r = norm(x);
                if r > w {
                    scale(x, (2.0 * w - r) / r)
                } else {
                    x
                }
            }
            None => x,
        };
        if !self.domain.contact {
            return x;
        }
        let r = norm(x);
        if r >= 1.0 {
            x
        } else if r > 0.0 {
            scale(x, (2.0 - r) / r)
        } else {
            [2.0, 0.0, 0.0]
        }
    }

    /// `d` turned by the angle `s |eta|` towards the tangent direction `eta` (tangent basis built
    /// from `d`; the law does not depend on the basis).
    fn rotational_noise(&self, d: Vec3, eta: [f64; 2]) -> Vec3 {
        let (e1, e2) = tangent_basis(d);
        let len = eta[0].hypot(eta[1]);
        if len == 0.0 {
            return d;
        }
        let e = add(scale(e1, eta[0] / len), scale(e2, eta[1] / len));
        let (s, c) = (self.rotation_scale * len).sin_cos();
        add(scale(d, c), scale(e, s))
    }
}

/// The seam's frame at `(x, d)`: R, Theta in [0, pi], R-hat, phi-hat (towards d-hat; any normal
/// of R-hat when d-hat is along it, where U_phi and Omega_z vanish by symmetry).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame {
    pub(crate) r: f64,
    pub(crate) theta: f64,
    pub(crate) r_hat: Vec3,
    pub(crate) phi_hat: Vec3,
}

impl Frame {
    pub(crate) fn new(x: Vec3, d: Vec3) -> Self {
        let r = norm(x);
        let r_hat = if r > 0.0 {
            scale(x, 1.0 / r)
        } else {
            [1.0, 0.0, 0.0]
        };
        let c = dot(d, r_hat);
        let p = add(d, scale(r_hat, -c));
        let s = norm(p);
        let phi_hat = if s > 0.0 {
            scale(p, 1.0 / s)
        } else {
            tangent_basis(r_hat).0
        };
        Self {
            r,
            theta: s.atan2(c),
            r_hat,
            phi_hat,
        }
    }
}

/// Two unit vectors completing `v` (unit) to a right-handed orthonormal basis.
fn tangent_basis(v: Vec3) -> (Vec3, Vec3) {
    let a = if v[0].abs() <= v[1].abs() && v[0].abs() <= v[2].abs() {
        [1.0, 0.0, 0.0]
    } else if v[1].abs() <= v[2].abs() {
        [0.0, 1.0, 0.0]
    } else {
        [0.0, 0.0, 1.0]
    };
    let e1 = normalized(cross(v, a));
    (e1, cross(v, e1))
}

/// `v` turned about the axis of `w` by the angle `|w|` (Rodrigues).
fn rotate(v: Vec3, w: Vec3) -> Vec3 {
    let angle = norm(w);
    if angle == 0.0 {
        return v;
    }
    let k = scale(w, 1.0 / angle);
    let (s, c) = angle.sin_cos();
    add(
        add(scale(v, c), scale(cross(k, v), s)),
        scale(k, dot(k, v) * (1.0 - c)),
    )
}

pub(crate) fn dot(a: Vec3, b: Vec3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn norm(a: Vec3) -> f64 {
    dot(a, a).sqrt()
}

fn add(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

pub(crate) fn sub(a: Vec3, b: Vec3) -> Vec3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn scale(a: Vec3, s: f64) -> Vec3 {
    [a[0] * s, a[1] * s, a[2] * s]
}

fn cross(a: Vec3, b: Vec3) -> Vec3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn normalized(a: Vec3) -> Vec3 {
    scale(a, 1.0 / norm(a))
}
