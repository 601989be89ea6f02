//! The NURBS surface JSON file (DESIGN §9): reading and validating it.
//!
//! ```json
//! {"degree_u": 3, "degree_v": 3, "knots_u": [...], "knots_v": [...],
//!  "control_points": [[[x, y, z], ...], ...], "weights": [[...], ...]}
//! ```
//! `control_points[i][j]` has i along u; knot vectors are full (count + degree + 1 values);
//! `weights` is optional (all 1). Coordinates are in job units.

use super::{limits, JobError};
use crate::surface::Nurbs;
use glam::DVec3;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The file's contents as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NurbsFile {
    /// Degree along u (≥ 1).
    pub degree_u: usize,
    /// Degree along v (≥ 1).
    pub degree_v: usize,
    /// Full knot vector along u.
    pub knots_u: Vec<f64>,
    /// Full knot vector along v.
    pub knots_v: Vec<f64>,
    /// Control points, `[i][j]` with i along u, job units.
    pub control_points: Vec<Vec<[f64; 3]>>,
    /// Positive weights of the same shape; all 1 when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub weights: Option<Vec<Vec<f64>>>,
}

impl NurbsFile {
    /// Parses the JSON text; `path` names the file in errors (with line and column).
    pub fn parse(text: &str, path: &Path) -> Result<NurbsFile, JobError> {
        serde_json::from_str(text).map_err(|e| JobError::SideFile {
            path: path.to_path_buf(),
            line: Some(e.line()),
            detail: format!("column {}: {}", e.column(), one_line(&e)),
        })
    }

    /// Validates and builds the surface with control points scaled by `len_mm` (mm per job
    /// unit).
    pub fn to_surface(&self, len_mm: f64, path: &Path) -> Result<Nurbs, JobError> {
        let mut points = self.control_points.iter().flatten();
        if let Some(first) = points.next() {
            if points.all(|p| p == first) {
                return Err(JobError::SideFile {
                    path: path.to_path_buf(),
                    line: None,
                    detail: format!(
                        "control_points: every point is [{}, {}, {}]: the surface is a single \
                         point",
                        first[0], first[1], first[2]
                    ),
                });
            }
        }
        for (i, row) in self.control_points.iter().enumerate() {
            for (j, p) in row.iter().enumerate() {
                for x in p {
                    limits::at_most("", *x, x * len_mm, limits::MAX_EXTENT_MM).map_err(|e| {
                        JobError::SideFile {
                            path: path.to_path_buf(),
                            line: None,
                            detail: format!("control_points[{i}][{j}] = {x}: {}", e.why),
                        }
                    })?;
                }
            }
        }
        if let Some(line) = collinear(self.control_points.iter().flatten()) {
            return Err(JobError::SideFile {
                path: path.to_path_buf(),
                line: None,
                detail: format!(
                    "control_points: every point lies on one line, through {line}: the surface \
                     is a curve and has no normal anywhere"
                ),
            });
        }
        for (axis, knots) in [("u", &self.knots_u), ("v", &self.knots_v)] {
            if let Some((i, k)) = knots.iter().enumerate().find(|(_, k)| k.abs() > MAX_KNOT) {
                return Err(JobError::SideFile {
                    path: path.to_path_buf(),
                    line: None,
                    detail: format!(
                        "knots_{axis}[{i}] = {k}: knot values must lie within ±{MAX_KNOT:e}"
                    ),
                });
            }
        }
        let control = self
            .control_points
            .iter()
            .map(|row| row.iter().map(|p| DVec3::from_array(*p) * len_mm).collect())
            .collect();
        Nurbs::new(
            self.degree_u,
            self.degree_v,
            self.knots_u.clone(),
            self.knots_v.clone(),
            control,
            self.weights.clone(),
        )
        .map_err(|e| JobError::SideFile {
            path: path.to_path_buf(),
            line: None,
            detail: e.to_string(),
        })
    }
}

/// Relative to the net's extent, how far a control point may lie off one line and the net
/// still count as a curve: rounding of points written on a line, far below any real bulge.
const COLLINEAR_REL_TOL: f64 = 1e-12;

/// When every point lies on one line (and not all in one point), the line's two points
/// farthest apart as text.
fn collinear<'a>(points: impl Iterator<Item = &'a [f64; 3]> + Clone) -> Option<String> {
    let mut all = points.map(|p| DVec3::from_array(*p));
    let a = all.next()?;
    let b = all
        .clone()
        .max_by(|p, q| (*p - a).length().total_cmp(&(*q - a).length()))?;
    let extent = (b - a).length();
    if !(extent > 0.0 && extent.is_finite()) {
        return None;
    }
    let dir = (b - a) / extent;
    let off = |p: DVec3| (p - a).cross(dir).length();
    all.all(|p| off(p) <= COLLINEAR_REL_TOL * extent)
        .then(|| format!("{:?} and {:?}", a.to_array(), b.to_array()))
}

/// The largest |knot value|: knot differences and products of the basis recursion stay far
/// from overflow, and no modeller writes knots beyond a few thousand.
pub const MAX_KNOT: f64 = 1e9;

/// Reads, parses and validates the NURBS file at `path`.
pub fn read(path: &Path, len_mm: f64) -> Result<Nurbs, JobError> {
    let text = std::fs::read_to_string(path).map_err(|source| JobError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    NurbsFile::parse(&text, path)?.to_surface(len_mm, path)
}

fn one_line(e: &impl std::fmt::Display) -> String {
    let s = e.to_string();
    // serde_json appends " at line L column C"; the location is already in the error.
    let s = s.split(" at line ").next().unwrap_or(&s).to_string();
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::surface::{summary, Surface};

    #[test]
    fn pavilion_sample_is_an_elliptic_dome_of_ten_by_eight_metres() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("samples/pavilion-surface.json");
        let s = read(&path, 1000.0).unwrap();
        let d = s.natural_domain();
        let sum = summary(&s, &d, false, 61);
        assert_eq!(sum.elliptic, 1.0, "{sum:?}");
        assert_eq!(sum.degenerate, 0);
        let (lo, hi) = (sum.bbox_min, sum.bbox_max);
        // Control points are written to 1e-6 m: the span is exact to well under a millimetre.
        assert!((hi[0] - lo[0] - 10_000.0).abs() < 0.01 && (hi[1] - lo[1] - 8_000.0).abs() < 0.01);
        let rise = hi[2] - lo[2];
        assert!((2_500.0..3_500.0).contains(&rise), "rise {rise} mm");
        // Outward (upward) normal at the crown: a dome has κ1, κ2 < 0 in this convention.
        let crown = s.geometry(1.5, 1.5, false).unwrap();
        assert!(crown.normal.z > 0.9 && crown.k1 < 0.0);
    }
}
