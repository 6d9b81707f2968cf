//! # janus-brownian: a noisy Janus particle next to a point source
//!
//! The overdamped active Brownian particle in 3D (position `x`, unit axis `d-hat`) driven by the
//! deterministic velocities `(U_R, U_phi, Omega_z)` of the solver seam, with translational diffusion
//! `D_t` and rotational diffusion `D_r`. Units: lengths in `a`, time in `a / |U0|`,
//! `Pe = |U0| a / D_t`, `D_r = 3 D_t / (4 a^2)` unless set apart. By the symmetry about the source the
//! pair `(R, Theta)` is itself a Markov process; its backward Kolmogorov and Fokker-Planck equations
//! give the mean first-passage time and the stationary density that the Langevin ensembles are
//! checked against. The model, its generator and its accuracy are stated in `docs/brownian.md`.

pub mod drift;
pub mod ensemble;
pub mod error;
pub mod integrator;
pub mod kolmogorov;
pub mod model;
pub mod stationary;
pub mod trajectory;
pub mod velocity_table;

pub use drift::{
    Drift, JanusDrift, Planar, SelfPropulsion, SolverDrift, ZeroDrift, CERTIFIED_MIN_R,
};
pub use ensemble::{
    EnsembleOptions, EnsembleRun, EnsembleStats, HistogramSpec, MeanEstimate, Start, TimeSample,
    WalkerRecord, WalkerSet,
};
pub use error::BrownianError;
pub use integrator::{Domain, Integrator, ParticleState, Scheme, StepOutcome};
pub use model::{BrownianModel, Diffusion};
pub use trajectory::{trajectory, Trajectory, TrajectoryPoint};
