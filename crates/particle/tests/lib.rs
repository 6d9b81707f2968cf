//! janus-particle's tests, one binary: the solver seam ([`seam`]), its field solvers ([`field_seam`]) and
//! the BEM batch tables ([`batch_table`]).

mod all_modes;
mod batch_table;
mod field_seam;
mod rim;
mod seam;
