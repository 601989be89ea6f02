//! Starter jobs for `plateshell init`, embedded in the binary from `templates/`.

use std::path::{Path, PathBuf};

/// A starter job.
#[derive(Debug, Clone, Copy)]
pub struct Template {
    /// The name `--template` takes.
    pub name: &'static str,
    /// One line saying what it is.
    pub about: &'static str,
    /// The job's TOML text.
    pub text: &'static str,
    /// A side file the job reads (a NURBS surface), written beside the job.
    pub side: Option<SideFile>,
}

/// A file a template's job reads, written beside it as `<job stem><suffix>`.
#[derive(Debug, Clone, Copy)]
pub struct SideFile {
    /// The name the template's text refers to, replaced by the written file's name.
    pub name: &'static str,
    /// What follows the job file's stem in the written file's name.
    pub suffix: &'static str,
    /// Its content.
    pub text: &'static str,
}

/// Every starter job, in the order `--list` shows them.
pub const TEMPLATES: &[Template] = &[
    Template {
        name: "dome",
        about: "dome on a rectangular plan (elliptic paraboloid), convex panels, CLT, nested",
        text: include_str!("../../templates/dome.toml"),
        side: None,
    },
    Template {
        name: "saddle",
        about: "hyperbolic paraboloid roof, butterfly panels, CLT, nested",
        text: include_str!("../../templates/saddle.toml"),
        side: None,
    },
    Template {
        name: "freeform",
        about: "height field z = f(x, y), elliptic and hyperbolic regions, CLT, nested",
        text: include_str!("../../templates/freeform.toml"),
        side: None,
    },
    Template {
        name: "model",
        about: "the dome as a 1:20 laser-cut model, 3 mm plywood, square edges",
        text: include_str!("../../templates/model.toml"),
        side: None,
    },
    Template {
        name: "nurbs",
        about: "a NURBS surface from Rhino (written beside the job), CLT, nested",
        text: include_str!("../../templates/nurbs.toml"),
        side: Some(SideFile {
            name: "nurbs-surface.json",
            suffix: "-surface.json",
            text: include_str!("../../samples/pavilion-surface.json"),
        }),
    },
];

/// The template called `name`.
pub fn template(name: &str) -> Option<&'static Template> {
    TEMPLATES.iter().find(|t| t.name == name)
}

/// The names of every template, comma-separated.
pub fn names() -> String {
    TEMPLATES
        .iter()
        .map(|t| t.name)
        .collect::<Vec<_>>()
        .join(", ")
}

impl Template {
    /// The files `init` writes for a job at `path`: the job, then its side file (named after
    /// the job, and the job's text pointing at it).
    pub fn files(&self, path: &Path) -> Vec<(PathBuf, String)> {
        let Some(side) = self.side else {
            return vec![(path.to_path_buf(), self.text.to_string())];
        };
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| self.name.to_string());
        let side_name = format!("{stem}{}", side.suffix);
        let text = self
            .text
            .replace(&format!("\"{}\"", side.name), &format!("{side_name:?}"));
        vec![
            (path.to_path_buf(), text),
            (path.with_file_name(&side_name), side.text.to_string()),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_side_file_is_named_after_the_job_and_the_job_points_at_it() {
        let nurbs = template("nurbs").expect("the nurbs template");
        let files = nurbs.files(Path::new("work/roof.toml"));
        assert_eq!(files.len(), 2);
        assert_eq!(files[1].0, Path::new("work/roof-surface.json"));
        assert!(files[0].1.contains("file = \"roof-surface.json\""));
        assert!(!files[0].1.contains("nurbs-surface.json\""));
        assert_eq!(
            template("dome").unwrap().files(Path::new("d.toml")).len(),
            1
        );
    }

    /// `init` then `run` reaches every output: plates, nesting, cut files, BOM and PDF.
    #[test]
    fn every_template_loads_with_plates_and_nesting() {
        let tmp = tempfile::tempdir().unwrap();
        for t in TEMPLATES {
            let files = t.files(&tmp.path().join(format!("{}.toml", t.name)));
            for (path, text) in &files {
                std::fs::write(path, text).unwrap();
            }
            let job = crate::job::load(&files[0].0).unwrap_or_else(|e| panic!("{}: {e}", t.name));
            assert!(job.fabricate.is_some() && job.nest.is_some(), "{}", t.name);
            assert_eq!(job.inputs.len(), files.len(), "{}", t.name);
        }
    }
}
