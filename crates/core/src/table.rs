//! Markdown tables: the one writer every report, study and CLI table uses.
//!
//! Output shape: a header row, a `|---|` separator row, then one row per call of
//! [`MarkdownTable::row`], each line `| a | b | c |` and ending in a newline.
//!
//! Tested by: `crates/core/src/table.rs` (`renders_header_separator_and_padded_rows`).

use std::fmt;

/// A Markdown table built row by row.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MarkdownTable {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl MarkdownTable {
    /// A table with these column headings.
    pub fn new<I, S>(header: I) -> Self
    where
        I: IntoIterator<Item = S>,
        S: Into<String>,
    {
        Self {
            header: header.into_iter().map(Into::into).collect(),
            rows: Vec::new(),
        }
    }

    /// Append one row; a row shorter than the header is padded with empty cells.
    pub fn row<I, S>(&mut self, cells: I) -> &mut Self
    where
        I: IntoIterator<Item = S>,
        S: Into<String>,
    {
        let mut row: Vec<String> = cells.into_iter().map(Into::into).collect();
        if row.len() < self.header.len() {
            row.resize(self.header.len(), String::new());
        }
        self.rows.push(row);
        self
    }

    /// The number of rows below the header.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether the table has no rows.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }
}

fn line(f: &mut fmt::Formatter<'_>, cells: &[String]) -> fmt::Result {
    write!(f, "|")?;
    for c in cells {
        write!(f, " {c} |")?;
    }
    writeln!(f)
}

impl fmt::Display for MarkdownTable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        line(f, &self.header)?;
        writeln!(f, "|{}", "---|".repeat(self.header.len()))?;
        for r in &self.rows {
            line(f, r)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::MarkdownTable;

    #[test]
    fn renders_header_separator_and_padded_rows() {
        let mut t = MarkdownTable::new(["a", "b"]);
        t.row(["1", "2"]).row(["3"]);
        assert_eq!(t.to_string(), "| a | b |\n|---|---|\n| 1 | 2 |\n| 3 |  |\n");
        assert_eq!(t.len(), 2);
    }
}
