//! Helpers shared by the integration tests: reading an output folder back.

use std::fs;
use std::path::{Path, PathBuf};

/// Every entry under `dir` (full paths, `true` for a folder), in walk order. Entries that
/// vanish while it walks (a run still writing) are skipped.
pub fn entries(dir: &Path) -> Vec<(PathBuf, bool)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(list) = fs::read_dir(&d) else {
            continue;
        };
        for entry in list.flatten() {
            let p = entry.path();
            let is_dir = p.is_dir();
            if is_dir {
                stack.push(p.clone());
            }
            out.push((p, is_dir));
        }
    }
    out
}

/// Every file under `dir` with its bytes, and with `folders` every folder too (as the bytes
/// "/"), relative to `dir`, sorted.
pub fn tree(dir: &Path, folders: bool) -> Vec<(PathBuf, Vec<u8>)> {
    let mut out: Vec<(PathBuf, Vec<u8>)> = entries(dir)
        .into_iter()
        .filter(|(_, is_dir)| folders || !is_dir)
        .filter_map(|(p, is_dir)| {
            let bytes = if is_dir {
                b"/".to_vec()
            } else {
                fs::read(&p).ok()?
            };
            Some((p.strip_prefix(dir).ok()?.to_path_buf(), bytes))
        })
        .collect();
    out.sort();
    out
}
