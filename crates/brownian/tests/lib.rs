//! janus-brownian's integration tests, one binary: the Langevin side (the model, the drifts, the
//! integrator and the ensembles against closed forms and against the Fokker-Planck solvers) and the
//! Fokker-Planck side (the backward Kolmogorov and stationary solvers against exact solutions, the
//! certified velocity table against the series).

#![allow(clippy::unwrap_used, clippy::expect_used)] // test helpers outside #[test] functions

mod langevin {
    pub mod agreement;
    pub mod drift;
    pub mod ensemble;
    pub mod integrator;
    pub mod model;
    pub mod trajectory;
}

mod fokker_planck {
    pub mod kolmogorov;
    pub mod stationary;
    pub mod velocity_table;
}
