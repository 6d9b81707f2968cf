//! The analytic series against exact answers and the independent reference quadrature.

mod concentration;
mod inputs;
mod tolerance;
mod truncation;
mod velocity;
