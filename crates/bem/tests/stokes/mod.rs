//! The Stokes BEM against exact answers (squirmer, prolate spheroid) and the two routes to
//! (U, Omega). Meshes are moderate; the convergence tables are in `docs/bem-stokes.md`.

mod rigid;
