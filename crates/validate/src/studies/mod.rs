//! The studies of `docs/validation.md`: each one function that measures, returning data that the CLI
//! writes as CSV, a markdown summary and a PNG plot.

pub mod flow_rim;
pub mod hard_cases;
pub mod mesh;
pub mod speed;
pub mod truncation;
