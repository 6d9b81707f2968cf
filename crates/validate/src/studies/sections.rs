//! The Markdown shape shared by the table-only studies (mesh tables, refinement sweep, series speed,
//! errata): a list of sections, each an optional `###` heading, optional lines of text and one
//! [`MarkdownTable`], rendered as a blank line, the heading, the text and the table.

use janus_core::MarkdownTable;

/// One table of a study with what precedes it.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    /// The `###` heading (without the hashes), if any.
    pub heading: Option<String>,
    /// Lines printed between the heading and the table (each followed by a newline), if any.
    pub text: Vec<String>,
    /// The table.
    pub table: MarkdownTable,
}

impl Section {
    /// A section with a heading and no text.
    pub fn headed(heading: impl Into<String>, table: MarkdownTable) -> Self {
        Self {
            heading: Some(heading.into()),
            text: Vec::new(),
            table,
        }
    }

    /// A section with neither heading nor text.
    pub fn bare(table: MarkdownTable) -> Self {
        Self {
            heading: None,
            text: Vec::new(),
            table,
        }
    }
}

/// All sections: each `"\n### heading\n\n"` (when headed), its text lines, then the table.
pub fn markdown(sections: &[Section]) -> String {
    let mut s = String::new();
    for sec in sections {
        s.push('\n');
        if let Some(h) = &sec.heading {
            s.push_str(&format!("### {h}\n\n"));
        }
        for l in &sec.text {
            s.push_str(l);
            s.push('\n');
        }
        s.push_str(&sec.table.to_string());
    }
    s
}
