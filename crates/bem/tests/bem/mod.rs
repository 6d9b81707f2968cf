//! The Laplace BEM against exact solutions on the unit sphere.

mod exact;
