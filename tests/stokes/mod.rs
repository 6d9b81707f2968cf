//! The Janus particle (Laplace BEM slip -> Stokes resistance route) against the series. Meshes are
//! moderate; the convergence tables are in `docs/bem-stokes.md`.

mod janus;
