//! The Laplace BEM against exact solutions on the unit sphere.

mod axisymmetric;
mod axisymmetric_modes;
mod axisymmetric_stokes;
mod axisymmetric_stokes_field;
mod exact;
mod hmatrix;
mod rim;
