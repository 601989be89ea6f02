//! `[ornament] region`: an ellipse or polygon in internal uv that keeps the seeds inside it.

use crate::geom::contains_even_odd;
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// A uv region (internal uv).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Region {
    /// An axis-aligned ellipse.
    Ellipse {
        /// Centre.
        center: DVec2,
        /// Semi-axes along u and v (both > 0).
        radii: DVec2,
    },
    /// A simple polygon, counter-clockwise (`job` orients it).
    Polygon(Vec<DVec2>),
}

impl Region {
    /// Whether `p` is inside (or on the border of) the region.
    pub fn contains(&self, p: DVec2) -> bool {
        match self {
            Region::Ellipse { center, radii } => ((p - *center) / *radii).length_squared() <= 1.0,
            Region::Polygon(pts) => {
                // Even-odd rule; the border itself counts as inside.
                let n = pts.len();
                (0..n).any(|i| on_segment(pts[i], pts[(i + 1) % n], p)) || contains_even_odd(pts, p)
            }
        }
    }

    /// The border as a closed polyline (first point not repeated), counter-clockwise: an
    /// ellipse sampled at `samples` (at least 8) equal parameter steps from angle 0, a polygon's
    /// own vertices.
    pub fn border(&self, samples: usize) -> Vec<DVec2> {
        match self {
            Region::Ellipse { center, radii } => {
                let n = samples.max(8);
                (0..n)
                    .map(|k| {
                        let t = std::f64::consts::TAU * k as f64 / n as f64;
                        *center + *radii * DVec2::new(t.cos(), t.sin())
                    })
                    .collect()
            }
            Region::Polygon(pts) => pts.clone(),
        }
    }
}

fn on_segment(a: DVec2, b: DVec2, p: DVec2) -> bool {
    let ab = b - a;
    let len2 = ab.length_squared();
    if len2 == 0.0 {
        return p == a;
    }
    // Relative tolerance: a point within 1e-12 of the edge length counts as on it.
    let cross = ab.perp_dot(p - a);
    let t = ab.dot(p - a) / len2;
    cross.abs() <= 1e-12 * len2 && (0.0..=1.0).contains(&t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ellipse_and_polygon_contain() {
        let e = Region::Ellipse {
            center: DVec2::new(1.0, 1.0),
            radii: DVec2::new(2.0, 1.0),
        };
        assert!(e.contains(DVec2::new(2.9, 1.0)));
        assert!(!e.contains(DVec2::new(1.0, 2.1)));
        assert_eq!(e.border(16).len(), 16);
        assert!(e
            .border(16)
            .iter()
            .all(|&p| e.contains(p + (DVec2::ONE - p) * 1e-9)));
        let l = Region::Polygon(vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(2.0, 0.0),
            DVec2::new(2.0, 1.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(1.0, 2.0),
            DVec2::new(0.0, 2.0),
        ]);
        assert!(l.contains(DVec2::new(0.5, 1.5)));
        assert!(!l.contains(DVec2::new(1.5, 1.5)));
        assert!(l.contains(DVec2::new(2.0, 0.5)));
    }
}
