//! Analytic series (placeholder).
