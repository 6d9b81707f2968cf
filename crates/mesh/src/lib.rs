//! Closed triangulated surfaces (placeholder: issue 3 fills this crate).
