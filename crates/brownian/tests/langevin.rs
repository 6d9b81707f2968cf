//! The Langevin side of janus-brownian: the model, the drifts, the integrator and the ensembles,
//! against closed forms (one test binary).

mod langevin {
    pub mod drift;
    pub mod model;
}
