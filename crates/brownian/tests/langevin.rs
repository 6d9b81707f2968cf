//! The Langevin side of janus-brownian: the model, the drifts, the integrator and the ensembles,
//! against closed forms (one test binary).

#![allow(clippy::unwrap_used, clippy::expect_used)] // test helpers outside #[test] functions

mod langevin {
    pub mod agreement;
    pub mod drift;
    pub mod ensemble;
    pub mod integrator;
    pub mod model;
    pub mod trajectory;
}
