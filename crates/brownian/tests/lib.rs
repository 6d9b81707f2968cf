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

    /// `int_a^b f` by composite Gauss-Legendre (8 panels of 24 points).
    pub fn integrate(a: f64, b: f64, f: impl Fn(f64) -> f64) -> f64 {
        let (x, w) = janus_core::quadrature::gauss_legendre(24);
        let panels = 8;
        let h = (b - a) / panels as f64;
        let mut s = 0.0;
        for p in 0..panels {
            let lo = a + h * p as f64;
            for (xi, wi) in x.iter().zip(&w) {
                s += 0.5 * h * wi * f(lo + 0.5 * h * (xi + 1.0));
            }
        }
        s
    }
}
