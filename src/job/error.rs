//! Job errors: each names the file, the key path or line:column, and the bad value.

use std::path::{Path, PathBuf};

/// A bad value at a key path: what `validate`/`resolve` of a section returns.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{key} = {value}: {why}")]
pub struct Invalid {
    /// Dotted key path, e.g. `surface.radius` or `ornament.adjust[2].id`.
    pub key: String,
    /// The offending value as written (TOML-ish).
    pub value: String,
    /// What is wrong and, where there is one, the fix.
    pub why: String,
}

impl Invalid {
    /// A bad value at `key`.
    pub fn new(
        key: impl Into<String>,
        value: impl std::fmt::Display,
        why: impl Into<String>,
    ) -> Self {
        let value = value.to_string();
        // A number with hundreds of digits (1e308 written out) is shown in exponent notation.
        let value = match value.parse::<f64>() {
            Ok(x) if value.len() > 12 => super::limits::readable(x),
            _ => value,
        };
        Invalid {
            key: key.into(),
            value,
            why: why.into(),
        }
    }
}

/// Why a job could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum JobError {
    /// The job file (or a file it names) cannot be read.
    #[error("{path}: cannot read: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// TOML syntax, an unknown key or a wrong type.
    #[error("{path}:{line}:{column}: {message}")]
    Syntax {
        /// The job file.
        path: PathBuf,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
        /// The parser's message, on one line.
        message: String,
    },
    /// A file the job names (NURBS JSON, seeds CSV) is malformed.
    #[error("{path}{}: {detail}", line.map(|l| format!(":{l}")).unwrap_or_default())]
    SideFile {
        /// The named file.
        path: PathBuf,
        /// 1-based line, where the format has lines.
        line: Option<usize>,
        /// What is wrong, naming the field and value.
        detail: String,
    },
    /// A value that parses but is not allowed.
    #[error("{path}: {detail}")]
    Invalid {
        /// The job file.
        path: PathBuf,
        /// Key, value and reason.
        detail: Invalid,
    },
}

impl JobError {
    /// A syntax error located from the parser's byte span.
    pub fn syntax(path: &Path, text: &str, err: &toml::de::Error) -> Self {
        let offset = err.span().map(|s| s.start).unwrap_or(0).min(text.len());
        let before = &text[..offset];
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        let message = err
            .message()
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ");
        JobError::Syntax {
            path: path.to_path_buf(),
            line,
            column,
            message,
        }
    }

    /// A bad value in the job file at `path`.
    pub fn invalid(path: &Path, detail: Invalid) -> Self {
        JobError::Invalid {
            path: path.to_path_buf(),
            detail,
        }
    }
}
