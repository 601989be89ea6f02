//! jagua-rs shapes as point lists: the outer ring and the holes of an `ExtShape`, in f64, for
//! the search's bins and the instance's checks.

use crate::geom::rectangle;
use glam::DVec2;
use jagua_rs::io::ext_repr::ExtShape;

/// The outer ring of a shape (a rectangle's four corners), f64.
pub(super) fn shape_outline(shape: &ExtShape) -> Vec<DVec2> {
    let ring = |p: &jagua_rs::io::ext_repr::ExtSPolygon| -> Vec<DVec2> {
        let mut v: Vec<DVec2> =
            p.0.iter()
                .map(|&(x, y)| DVec2::new(f64::from(x), f64::from(y)))
                .collect();
        if v.len() > 1 && v.first() == v.last() {
            v.pop();
        }
        v
    };
    match shape {
        ExtShape::Rectangle {
            x_min,
            y_min,
            width,
            height,
        } => {
            let (x, y, w, h) = (
                f64::from(*x_min),
                f64::from(*y_min),
                f64::from(*width),
                f64::from(*height),
            );
            rectangle(DVec2::new(x, y), DVec2::new(x + w, y + h))
        }
        ExtShape::SimplePolygon(p) => ring(p),
        ExtShape::Polygon(p) => ring(&p.outer),
        ExtShape::MultiPolygon(ps) => ps.first().map(|p| ring(&p.outer)).unwrap_or_default(),
    }
}

/// The holes of a shape (only `polygon` has them), f64.
pub(super) fn shape_holes(shape: &ExtShape) -> Vec<Vec<DVec2>> {
    match shape {
        ExtShape::Polygon(p) => p
            .inner
            .iter()
            .map(|h| {
                h.0.iter()
                    .map(|&(x, y)| DVec2::new(f64::from(x), f64::from(y)))
                    .collect()
            })
            .collect(),
        _ => Vec::new(),
    }
}
