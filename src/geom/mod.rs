//! Shared geometric vocabulary: planes, three-plane intersections, polygon measures, convex
//! hulls and minimum-area rectangles, the exact predicates, and the named tolerances every
//! stage uses. Every stage takes its geometric helpers from here.
//!
//! Tolerances are relative: to the seed spacing `h`, to a panel's size, or to an angle. A bare
//! absolute epsilon would change meaning between a 1:20 card model and a 10 m CLT shell.

mod deepest;
mod min_rect;
mod plane;
mod polygon;
mod predicates;

pub use deepest::deepest_point;
pub use min_rect::{convex_hull, min_area_rect, MinRect};
pub use plane::{intersect_three_planes, Plane, ThreePlanes};
pub use polygon::{
    bbox, boundary_distance, bounds, ccw, contains_even_odd, contains_nonzero, is_simple,
    perimeter, point_segment_distance, rectangle, side_lengths, signed_area, vertex_centroid,
};
pub(crate) use predicates::{incircle, orient};

/// Relative tolerance for "the same length", as a fraction of the length scale in play (seed
/// spacing, panel size). f64 carries ~16 digits; geometry passes through a few dozen flops, so
/// 1e-9 leaves six orders of margin while still catching real modelling errors (a micron on a
/// kilometre).
pub const REL_LENGTH_TOL: f64 = 1e-9;
