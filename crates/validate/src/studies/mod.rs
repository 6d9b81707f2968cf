//! The studies of `docs/validation.md`: each one function that measures, returning data that the CLI
//! writes as CSV, a markdown summary and a PNG plot. The table-only studies behind the tables of
//! `docs/mesh.md`, `docs/series.md`, `docs/errata.md`, `docs/bem-laplace.md` and `docs/bem-stokes.md` return [`sections::Section`]s.

pub mod catalog;
pub mod concentration_lines;
pub mod errata;
pub mod flow_rim;
pub mod free_rim_grading;
pub mod hard_cases;
pub mod janus_stokes_target;
pub mod laplace_convergence;
pub mod mesh;
pub mod mesh_box;
pub mod mesh_table;
pub mod refine_scan;
pub mod refine_spot_checks;
pub mod rim_convergence;
pub mod sections;
pub mod series_batch;
pub mod series_tables;
pub mod speed;
pub mod spheroid;
pub mod stokes_convergence;
pub mod truncation;
