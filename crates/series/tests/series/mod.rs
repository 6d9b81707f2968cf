//! The analytic series against exact answers and the independent reference quadrature.

mod concentration;
mod inputs;
mod truncation;
mod tolerance;
mod velocity;
