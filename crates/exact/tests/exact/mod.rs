//! The analytic references against closed forms, limits and identities they do not compute themselves.

mod janus_spheroid;
mod lamb;
mod point_source_spheroid;
mod spherical_harmonics;
mod spheroid_resistance;
mod spheroidal;
