//! A state diagram read back from its `diagram.csv` ([`crate::diagram_csv`]'s columns
//! `alpha,beta,theta_0,theta_pi,theta_between,...`, read with the `csv` crate) and its picture drawn
//! again from the CSV and the settings a shard recorded ([`crate::DiagramGrid::settings`]): only the
//! cells' alpha, beta and classes are drawn, and the CSV holds them exactly (Rust's round-trip float
//! form, the classes' names), so the picture of a merged diagram equals the unsharded one byte for
//! byte.
//!
//! Tested by: `crates/dynamics/tests/commands/mod.rs`
//! (`a_diagram_csv_reads_back_to_its_classes_and_draws_the_same_picture`,
//! `a_malformed_diagram_csv_or_record_is_refused_naming_the_row_or_setting`).

use crate::diagram::{DiagramCell, StabilityFlags};
use crate::diagram_grid::diagram_png;
use janus_plot::PlotError;
use std::collections::BTreeMap;
use std::num::ParseFloatError;
use thiserror::Error;

/// What can be wrong with a diagram's CSV or record.
#[derive(Debug, Error)]
pub enum DiagramReadError {
    /// A setting the picture needs is missing.
    #[error("the diagram record lacks the setting {0}")]
    MissingSetting(&'static str),
    /// A setting is not a number.
    #[error("the diagram setting {key} is not a number: {value}")]
    SettingNotANumber {
        /// The setting.
        key: &'static str,
        /// Its text.
        value: String,
        /// The parse error.
        #[source]
        source: ParseFloatError,
    },
    /// The grid size `n` is missing or not a whole number.
    #[error("the diagram record lacks the grid size n")]
    MissingGridSize,
    /// A row with fewer than five cells.
    #[error("diagram.csv row {row}: expected at least 5 cells: `{line}`")]
    ShortRow {
        /// The row (1 is the first after the header).
        row: usize,
        /// The row's cells joined by commas.
        line: String,
    },
    /// A row whose alpha or beta is not a number.
    #[error("diagram.csv row {row}: {column}")]
    BadNumber {
        /// The row (1 is the first after the header).
        row: usize,
        /// `alpha` or `beta`.
        column: &'static str,
        /// The parse error.
        #[source]
        source: ParseFloatError,
    },
    /// A stability class that is none of `stable`, `unstable`, `saddle`, `degenerate` (or `none`).
    #[error("diagram.csv row {row}: unknown stability class `{name}`")]
    UnknownClass {
        /// The row (1 is the first after the header).
        row: usize,
        /// The class as written.
        name: String,
    },
    /// The CSV itself could not be read.
    #[error("diagram.csv: {0}")]
    Csv(#[from] csv::Error),
    /// The picture could not be drawn.
    #[error(transparent)]
    Plot(#[from] PlotError),
}

/// The classes of one orientation written as [`StabilityFlags`] displays them (`none`, or names
/// joined by `+`).
fn flags(text: &str, row: usize) -> Result<StabilityFlags, DiagramReadError> {
    if text == "none" {
        return Ok(StabilityFlags::NONE);
    }
    text.split('+').try_fold(StabilityFlags::NONE, |acc, name| {
        let f = match name {
            "stable" => StabilityFlags::STABLE,
            "unstable" => StabilityFlags::UNSTABLE,
            "saddle" => StabilityFlags::SADDLE,
            "degenerate" => StabilityFlags::OTHER,
            _ => {
                return Err(DiagramReadError::UnknownClass {
                    row,
                    name: name.to_string(),
                })
            }
        };
        Ok(acc | f)
    })
}

/// The cells of a `diagram.csv` (after its header), without their fixed points (the picture does
/// not use them).
pub fn read_diagram_csv(text: &str) -> Result<Vec<DiagramCell>, DiagramReadError> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .from_reader(text.as_bytes());
    let mut cells = Vec::new();
    for (i, record) in reader.records().enumerate() {
        let (record, row) = (record?, i + 1);
        let (Some(alpha), Some(beta), Some(c0), Some(c1), Some(c2)) = (
            record.get(0),
            record.get(1),
            record.get(2),
            record.get(3),
            record.get(4),
        ) else {
            let line = record.iter().collect::<Vec<_>>().join(",");
            return Err(DiagramReadError::ShortRow { row, line });
        };
        let number = |column, text: &str| {
            text.parse().map_err(|source| DiagramReadError::BadNumber {
                row,
                column,
                source,
            })
        };
        cells.push(DiagramCell {
            alpha: number("alpha", alpha)?,
            beta: number("beta", beta)?,
            classes: [flags(c0, row)?, flags(c1, row)?, flags(c2, row)?],
            points: Vec::new(),
        });
    }
    Ok(cells)
}

/// The picture (PNG and SVG) of a merged diagram from its `diagram.csv` and the shards' settings
/// ([`crate::DiagramGrid::settings`]: `n`, `chi`, `u0`, `alpha_min`, `alpha_max`, `beta_min`,
/// `beta_max` are used).
pub fn diagram_png_from_csv(
    csv: &str,
    settings: &BTreeMap<String, String>,
) -> Result<janus_plot::Picture, DiagramReadError> {
    let get = |key: &'static str| -> Result<f64, DiagramReadError> {
        let value = settings
            .get(key)
            .ok_or(DiagramReadError::MissingSetting(key))?;
        value
            .parse()
            .map_err(|source| DiagramReadError::SettingNotANumber {
                key,
                value: value.clone(),
                source,
            })
    };
    let n: usize = settings
        .get("n")
        .and_then(|v| v.parse().ok())
        .ok_or(DiagramReadError::MissingGridSize)?;
    let cells = read_diagram_csv(csv)?;
    let (chi, u0) = (get("chi")?, get("u0")?);
    let alpha = (get("alpha_min")?, get("alpha_max")?);
    let beta = (get("beta_min")?, get("beta_max")?);
    Ok(diagram_png(&cells, n, chi, u0, alpha, beta)?)
}
