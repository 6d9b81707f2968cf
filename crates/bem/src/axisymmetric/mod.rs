//! Bodies of revolution: the exterior Neumann problem one azimuthal Fourier mode at a time.
//!
//! A spheroid (the sphere included) about the `z` axis, data `g(t) cos(m phi)`: [`meridian`] (the
//! generating curve), [`panels`] (graded Gauss panels on its parameter), [`ring`] (the Laplace kernels
//! integrated over a source circle, modes 0 and 1) and [`neumann`] (the Nystrom solve, surface and
//! exterior values); every mode `m = 0..=M` at once: [`ring_modes`] (the kernels of every order by the
//! toroidal functions `Q_(m-1/2)`) and [`modes`] (one panel set, an LU per mode, the impermeable body's
//! response to a point source off the axis). A rigid-body velocity of an axisymmetric body needs only
//! modes 0 and 1 of any surface field, so these two modes carry every reciprocal-theorem velocity; a rim
//! where the data jump is a panel breakpoint with geometric grading, so its `s ln s` singularity costs a
//! few dozen panels.
pub mod meridian;
pub mod modes;
pub mod neumann;
pub mod panels;
pub mod ring;
pub mod ring_modes;
pub mod stokes;
pub mod stokes_field;
pub mod stokes_ring;

pub use meridian::Meridian;
pub use modes::{AllModesNeumann, ModeSolutions, ModeSum, ModesTimings, NearRule};
pub use neumann::{
    AxisymmetricData, AxisymmetricNeumann, AxisymmetricSolution, AxisymmetricTimings, ExteriorRow,
    RingSource,
};
pub use panels::{PanelOptions, Panels};
pub use stokes::{
    AxisymmetricStokes, AxisymmetricStokesSolution, AxisymmetricStokesTimings, ModeVelocity,
};
pub use stokes_field::StokesExteriorRow;
pub use stokes_ring::{ring_moments, stokes_ring_kernels, RingMoments, StokesRingKernels};
