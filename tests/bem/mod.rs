//! The Laplace BEM (janus-bem, janus-particle) against exact solutions and the analytic series.

mod cases;
mod exact;
