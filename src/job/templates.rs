//! Starter jobs for `plateshell init`, embedded in the binary.

/// (name, one-line description, TOML text) of every starter job.
pub const TEMPLATES: &[(&str, &str, &str)] = &[];

/// The template called `name`.
pub fn template(name: &str) -> Option<&'static str> {
    TEMPLATES
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|(_, _, t)| *t)
}
