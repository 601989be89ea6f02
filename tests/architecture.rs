//! The dependency rule of docs/architecture.md, checked on the source: a module of `src/` may
//! name (`crate::…`) only modules of its own layer or a lower one, so the stages stay a pipeline
//! of plain data and a stage never reaches up into the job file or the orchestrator.

use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

/// The layers, lowest first. Modules of one layer may use each other.
const LAYERS: &[&[&str]] = &[
    &["diagnostics", "geom", "labels"],
    &["surface"],
    &["ornament"],
    &["planarize"],
    &["fabricate"],
    &["nest"],
    &["export"],
    &["job"],
    &["pipeline"],
];

fn layer_of(module: &str) -> Option<usize> {
    LAYERS.iter().position(|l| l.contains(&module))
}

/// Every `.rs` file under `dir`, sorted.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut entries: Vec<PathBuf> = fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("a directory entry").path())
        .collect();
    entries.sort();
    for path in entries {
        if path.is_dir() {
            out.extend(rust_files(&path));
        } else if path.extension().is_some_and(|x| x == "rs") {
            out.push(path);
        }
    }
    out
}

/// The top-level module a file of `src/` belongs to (`src/nest/shape.rs` → `nest`).
fn owner(src: &Path, file: &Path) -> String {
    let rel = file.strip_prefix(src).expect("under src");
    let first = rel.components().next().expect("a path component");
    let name = first.as_os_str().to_string_lossy();
    name.trim_end_matches(".rs").to_string()
}

/// The top-level modules named by `crate::` paths in one line of code, including each name of
/// a `crate::{a, b::c}` group.
fn crate_modules(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = line;
    while let Some(i) = rest.find("crate::") {
        rest = &rest[i + "crate::".len()..];
        if let Some(group) = rest.strip_prefix('{') {
            let mut depth = 1;
            let mut name = String::new();
            let mut at_start = true;
            for c in group.chars() {
                match c {
                    '{' => depth += 1,
                    '}' => depth -= 1,
                    _ => {}
                }
                if depth == 0 {
                    break;
                }
                if depth == 1 && (c.is_alphanumeric() || c == '_') && at_start {
                    name.push(c);
                } else if !name.is_empty() {
                    out.push(std::mem::take(&mut name));
                    at_start = false;
                }
                if depth == 1 && c == ',' {
                    at_start = true;
                }
            }
            if !name.is_empty() {
                out.push(name);
            }
        } else {
            let name: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            out.push(name);
        }
    }
    out
}

/// Every `(file:line, from, to)` where a module names a module of a higher layer.
fn upward_uses(src: &Path) -> Vec<(String, String, String)> {
    let mut bad = Vec::new();
    for file in rust_files(src) {
        let from = owner(src, &file);
        let Some(from_layer) = layer_of(&from) else {
            continue; // lib.rs and main.rs sit above every layer
        };
        let text = fs::read_to_string(&file).expect("readable source");
        for (n, line) in text.lines().enumerate() {
            if line.trim_start().starts_with("//") {
                continue;
            }
            for to in crate_modules(line) {
                match layer_of(&to) {
                    Some(l) if l <= from_layer => {}
                    _ => bad.push((format!("{}:{}", file.display(), n + 1), from.clone(), to)),
                }
            }
        }
    }
    bad
}

#[test]
fn group_and_single_paths_are_both_read() {
    assert_eq!(crate_modules("use crate::geom::Plane;"), ["geom"]);
    assert_eq!(
        crate_modules("use crate::{geom::{Plane, is_simple}, surface, labels::x};"),
        ["geom", "surface", "labels"]
    );
    assert_eq!(crate_modules("let x = 1;"), Vec::<String>::new());
}

#[test]
fn every_top_level_module_has_a_layer() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut unknown = BTreeSet::new();
    for file in rust_files(&src) {
        let m = owner(&src, &file);
        if m != "lib" && m != "main" && layer_of(&m).is_none() {
            unknown.insert(m);
        }
    }
    assert!(
        unknown.is_empty(),
        "give these modules a layer: {unknown:?}"
    );
}

#[test]
fn no_module_uses_a_higher_layer() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let bad = upward_uses(&src);
    assert!(
        bad.is_empty(),
        "modules reach up the layers (docs/architecture.md):\n{}",
        bad.iter()
            .map(|(at, from, to)| format!("  {at}: {from} uses {to}"))
            .collect::<Vec<_>>()
            .join("\n")
    );
}
