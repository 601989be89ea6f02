//! The seeds CSV file (`[ornament] points`): one "u,v" per line, in job uv units.
//!
//! Blank lines and lines starting with `#` are skipped; a first data line that reads `u,v`
//! (any case, spaces allowed) is a header. Anything else must be two finite numbers separated
//! by a comma; errors name the 1-based line.

use super::JobError;
use glam::DVec2;
use std::path::Path;

/// Reads the seeds file at `path` (job uv units, not yet scaled); more than `max_seeds` rows
/// is an error.
pub fn read(path: &Path, max_seeds: usize) -> Result<Vec<(usize, DVec2)>, JobError> {
    let text = std::fs::read_to_string(path).map_err(|source| JobError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    parse(&text, path, max_seeds)
}

/// Parses seeds CSV text into (1-based line, point) pairs; `path` names the file in errors.
/// More than `max_seeds` rows is an error (at the first row over the limit).
pub fn parse(text: &str, path: &Path, max_seeds: usize) -> Result<Vec<(usize, DVec2)>, JobError> {
    let mut out = Vec::new();
    let mut seen_data = false;
    for (i, raw) in text.lines().enumerate() {
        let line = raw.trim().trim_start_matches('\u{feff}');
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let bad = |detail: String| JobError::SideFile {
            path: path.to_path_buf(),
            line: Some(i + 1),
            detail,
        };
        if !seen_data
            && fields.len() == 2
            && fields[0].eq_ignore_ascii_case("u")
            && fields[1].eq_ignore_ascii_case("v")
        {
            seen_data = true;
            continue;
        }
        seen_data = true;
        if fields.len() != 2 {
            return Err(bad(format!(
                "expected two numbers \"u,v\", found {} fields in {line:?}",
                fields.len()
            )));
        }
        let num = |s: &str, name: &str| -> Result<f64, JobError> {
            match s.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                _ => Err(bad(format!("{name} = {s:?} is not a finite number"))),
            }
        };
        if out.len() >= max_seeds {
            return Err(bad(format!(
                "more than {max_seeds} seeds (ornament.max_seeds); raise the limit or use \
                 fewer points"
            )));
        }
        out.push((
            i + 1,
            DVec2::new(num(fields[0], "u")?, num(fields[1], "v")?),
        ));
    }
    if out.is_empty() {
        return Err(JobError::SideFile {
            path: path.to_path_buf(),
            line: None,
            detail: "no seeds: the file has no \"u,v\" lines".to_string(),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_header_comments_and_rows() {
        let p = Path::new("s.csv");
        let pts = parse("# seeds\nu, v\n0.5,1\n\n 2 , 3.25 \n", p, 10).unwrap();
        assert_eq!(
            pts,
            vec![(3, DVec2::new(0.5, 1.0)), (5, DVec2::new(2.0, 3.25))]
        );
    }

    #[test]
    fn bad_row_names_its_line() {
        let e = parse("0,0\n1;2\n", Path::new("s.csv"), 10)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("s.csv:2: expected two numbers"), "{e}");
        let e = parse("0,0\n1,x\n", Path::new("s.csv"), 10)
            .unwrap_err()
            .to_string();
        assert_eq!(e, "s.csv:2: v = \"x\" is not a finite number");
        let e = parse("1,NaN\n", Path::new("s.csv"), 10)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("s.csv:1: v"), "{e}");
        assert!(parse("# only\n", Path::new("s.csv"), 10).is_err());
        let e = parse("0,0\n1,1\n2,2\n", Path::new("s.csv"), 2)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("s.csv:3: more than 2 seeds"), "{e}");
    }
}
