//! Particle dynamics (placeholder: issue 8 fills this crate).
