//! Diagnostics: what a stage found that the user should know, named by panel and seed ids.
//!
//! Stages never print; they return diagnostics with their results. `report.json` lists them
//! all (not just the first), and the CLI exits 1 when any has [`Level::Error`].

use serde::{Deserialize, Serialize};

/// How serious a diagnostic is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Level {
    /// Worth knowing; nothing is wrong.
    Info,
    /// The output is usable but something deserves a look.
    Warning,
    /// The output is not buildable as it stands; `run` exits 1.
    Error,
}

impl Level {
    /// The lowercase name, as in report.json.
    pub fn name(self) -> &'static str {
        match self {
            Level::Info => "info",
            Level::Warning => "warning",
            Level::Error => "error",
        }
    }
}

/// One finding, with the panels and seeds it concerns (ids, sorted).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Diagnostic {
    /// Severity.
    pub level: Level,
    /// Stable machine-readable code, e.g. `far-vertex`.
    pub code: String,
    /// One human-readable sentence naming ids and values.
    pub message: String,
    /// Panel ids concerned (sorted).
    #[serde(default)]
    pub panels: Vec<usize>,
    /// Seed ids concerned (sorted).
    #[serde(default)]
    pub seeds: Vec<usize>,
}

impl Diagnostic {
    /// A diagnostic with no ids attached yet.
    pub fn new(level: Level, code: &str, message: impl Into<String>) -> Self {
        Diagnostic {
            level,
            code: code.to_string(),
            message: message.into(),
            panels: Vec::new(),
            seeds: Vec::new(),
        }
    }

    /// Attaches panel ids (sorted, deduplicated).
    pub fn with_panels(mut self, mut panels: Vec<usize>) -> Self {
        panels.sort_unstable();
        panels.dedup();
        self.panels = panels;
        self
    }

    /// Attaches seed ids (sorted, deduplicated).
    pub fn with_seeds(mut self, mut seeds: Vec<usize>) -> Self {
        seeds.sort_unstable();
        seeds.dedup();
        self.seeds = seeds;
        self
    }
}

/// Whether any diagnostic is an error.
pub fn has_errors(diagnostics: &[Diagnostic]) -> bool {
    diagnostics.iter().any(|d| d.level == Level::Error)
}
/// `text` on one line: line breaks and other control characters written as escapes (`\n`,
/// `\u{7}`), so an error quoting a user's key or path never spans two lines.
pub fn one_line(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push(' '),
            c if c.is_control() => out.push_str(&format!("\\u{{{:x}}}", c as u32)),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_line_escapes_line_breaks_and_control_characters() {
        assert_eq!(one_line("a\nb\r\tc\u{7}é"), "a\\nb\\r c\\u{7}é");
    }
}
