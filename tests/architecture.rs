//! The dependency rule of docs/architecture.md, checked on the source: a module of `src/` may
//! name (`crate::…`) only modules of its own layer or a lower one, so the stages stay a pipeline
//! of plain data and a stage never reaches up into the job file or the orchestrator; and no two
//! modules of one stage import each other, directly or round a circle.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// The layers, lowest first. Modules of one layer may use each other.
const LAYERS: &[&[&str]] = &[
    &["diagnostics", "geom", "labels"],
    &["surface"],
    &["ornament"],
    &["planarize"],
    &["fabricate"],
    &["repair"],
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
        for (n, line) in code_lines(&text) {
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

/// The code of a source file without its inline test module (`#[cfg(test)] mod tests { … }`,
/// which by convention ends the file) and without comment lines.
fn code_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    let end = text.find("#[cfg(test)]\nmod tests {").unwrap_or(text.len());
    text[..end]
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim_start().starts_with("//"))
}

/// The sibling modules of one stage (`src/STAGE/A.rs` or `src/STAGE/A/`) each sibling names,
/// by `crate::STAGE::B` or by `super::B` from its own depth; tests are left out.
fn sibling_uses(stage_dir: &Path, stage: &str) -> BTreeMap<String, BTreeSet<String>> {
    let units: BTreeSet<String> = fs::read_dir(stage_dir)
        .expect("a stage folder")
        .map(|e| e.expect("a directory entry").path())
        .filter_map(|p| {
            let name = p.file_name()?.to_string_lossy().to_string();
            if p.is_dir() {
                Some(name)
            } else {
                name.strip_suffix(".rs").map(str::to_string)
            }
        })
        .filter(|n| n != "mod" && n != "tests")
        .collect();
    let mut uses: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for file in rust_files(stage_dir) {
        let rel: Vec<String> = file
            .strip_prefix(stage_dir)
            .expect("under the stage")
            .components()
            .map(|c| c.as_os_str().to_string_lossy().to_string())
            .collect();
        let unit = rel[0].trim_end_matches(".rs").to_string();
        if !units.contains(&unit) || rel.iter().any(|c| c == "tests.rs" || c == "tests") {
            continue;
        }
        let up = "super::".repeat(rel.len());
        let absolute = format!("crate::{stage}::");
        let text = fs::read_to_string(&file).expect("readable source");
        for (_, line) in code_lines(&text) {
            for prefix in [absolute.as_str(), up.as_str()] {
                for (i, _) in line.match_indices(prefix) {
                    let before = line[..i].chars().last();
                    if prefix == up && before.is_some_and(|c| c == ':' || c.is_alphanumeric()) {
                        continue; // part of a longer super::super:: path
                    }
                    let name: String = line[i + prefix.len()..]
                        .chars()
                        .take_while(|c| c.is_alphanumeric() || *c == '_')
                        .collect();
                    if name != unit && units.contains(&name) {
                        uses.entry(unit.clone()).or_default().insert(name);
                    }
                }
            }
        }
    }
    uses
}

/// A cycle `a → … → a` in `uses`, if there is one.
fn a_cycle(uses: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        at: &str,
        uses: &BTreeMap<String, BTreeSet<String>>,
        path: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(i) = path.iter().position(|p| p == at) {
            let mut cycle = path[i..].to_vec();
            cycle.push(at.to_string());
            return Some(cycle);
        }
        if done.contains(at) {
            return None;
        }
        path.push(at.to_string());
        for next in uses.get(at).into_iter().flatten() {
            if let Some(c) = visit(next, uses, path, done) {
                return Some(c);
            }
        }
        path.pop();
        done.insert(at.to_string());
        None
    }
    let mut done = BTreeSet::new();
    uses.keys()
        .find_map(|start| visit(start, uses, &mut Vec::new(), &mut done))
}

#[test]
fn a_cycle_is_found_and_a_chain_is_not() {
    let graph = |edges: &[(&str, &str)]| {
        let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
        for (a, b) in edges {
            g.entry(a.to_string()).or_default().insert(b.to_string());
        }
        g
    };
    assert_eq!(a_cycle(&graph(&[("a", "b"), ("b", "c")])), None);
    assert_eq!(
        a_cycle(&graph(&[("a", "b"), ("b", "c"), ("c", "a")])),
        Some(vec!["a".into(), "b".into(), "c".into(), "a".into()])
    );
}

#[test]
fn no_two_modules_of_a_stage_use_each_other() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    for layer in LAYERS {
        for stage in *layer {
            let dir = src.join(stage);
            if !dir.is_dir() {
                continue;
            }
            let uses = sibling_uses(&dir, stage);
            if let Some(cycle) = a_cycle(&uses) {
                panic!("src/{stage}/: an import circle {}", cycle.join(" → "));
            }
        }
    }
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
