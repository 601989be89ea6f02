//! `plateshell nest`: any parts given as a jagua-rs `ExtBPInstance` (items with shape, demand
//! and orientation; bins with shape, stock and cost; `min_item_separation`), nested by our
//! search and returned as a jagua-rs `ExtBPSolution` plus one drawing per used bin.

use super::search::{self, BinType, Budget, Orientation, PartType, Problem, Progress};
use super::shape::{shape_holes, shape_outline};
use super::{DrawnPart, SheetDrawing, Stock, FREE_ROTATION_STEPS};
use crate::fabricate::gate::outline_defect;
use crate::geom::{bbox, ccw, signed_area};
use jagua_rs::io::ext_repr::{ExtLayout, ExtPlacedItem, ExtRotation, ExtShape, ExtTransformation};
use jagua_rs::probs::bpp::io::ext_repr::{ExtBPInstance, ExtBPSolution};
use std::sync::atomic::AtomicBool;

/// Why an instance cannot be nested.
#[derive(Debug, thiserror::Error)]
pub enum NestError {
    /// The JSON is not an `ExtBPInstance`.
    #[error("not a jagua-rs ExtBPInstance: {}", crate::diagnostics::one_line(&.0.to_string()))]
    Json(#[from] serde_json::Error),
    /// A value that parses but cannot be used.
    #[error("{what}: {why}")]
    Invalid {
        /// The item, bin or field, e.g. `items[3] (id 7).shape`.
        what: String,
        /// What is wrong.
        why: String,
    },
    /// jagua-rs rejected a shape.
    #[error("{0}")]
    Setup(#[from] search::SetupError),
}

/// The nested instance.
#[derive(Clone)]
pub struct InstanceResult {
    /// The solution in jagua-rs's external form (`solution.json`).
    pub solution: ExtBPSolution,
    /// One drawing per used bin, in the solution's order.
    pub sheets: Vec<SheetDrawing>,
    /// Items (external id, copies) that were not placed: they fit no bin, or stock ran out.
    pub unplaced: Vec<(u64, usize)>,
    /// Improvement iterations done.
    pub iterations: usize,
    /// The time limit stopped the search before its iteration budget, so the solution
    /// depends on the machine's speed.
    pub time_limit_reached: bool,
    /// An interruption (Ctrl-C) stopped the search: the solution is the best found so far.
    pub interrupted: bool,
    /// The time limit ran out while the first solution was built: `unplaced` are the copies
    /// it had not reached.
    pub construction_cut: bool,
}

/// Iterations of the improvement phase for `plateshell nest` (the time limit caps it).
pub const INSTANCE_MAX_ITERATIONS: usize = 100_000;

/// A coordinate as written in an error: plain while small, else in exponent notation.
fn coordinate(x: f64) -> String {
    if x.abs() < MAX_COORDINATE {
        x.to_string()
    } else {
        format!("{:e}", x as f32)
    }
}

/// The points of a shape's outline and holes.
fn shape_points(shape: &ExtShape) -> usize {
    shape_outline(shape).len() + shape_holes(shape).iter().map(Vec::len).sum::<usize>()
}

fn angles(rotation: &ExtRotation, what: &str) -> Result<Vec<f64>, NestError> {
    let bad = |why: &str| NestError::Invalid {
        what: what.to_string(),
        why: why.to_string(),
    };
    let mut a: Vec<f64> = match rotation {
        ExtRotation::Discrete { angles } => {
            if angles.is_empty() || angles.iter().any(|a| !a.is_finite()) {
                return Err(bad("discrete angles must be a non-empty list of numbers"));
            }
            angles
                .iter()
                .map(|&a| f64::from(a).rem_euclid(360.0))
                .collect()
        }
        ExtRotation::Stepped { step } => {
            let step = f64::from(*step);
            let n = (360.0 / step).round();
            if !(step > 0.0 && step <= 360.0 && (n * step - 360.0).abs() <= 360.0 * 1e-6) {
                return Err(bad("the rotation step must divide 360"));
            }
            (0..n as usize).map(|i| i as f64 * 360.0 / n).collect()
        }
        ExtRotation::Continuous {} => (0..FREE_ROTATION_STEPS)
            .map(|i| i as f64 * 360.0 / FREE_ROTATION_STEPS as f64)
            .collect(),
    };
    a.sort_by(f64::total_cmp);
    a.dedup();
    Ok(a)
}

/// The largest |coordinate| of an instance: jagua-rs computes in f32, which still resolves
/// a unit (1 mm where the instance is in mm: a 10 km bin) at this magnitude.
pub const MAX_COORDINATE: f64 = 1e7;

/// The most points one item or bin shape may have: its setup grows with the square of its
/// points, so this keeps it to seconds, and a cut part's outline rarely needs more than a few
/// hundred.
pub const MAX_SHAPE_POINTS: usize = 5_000;

/// The most points all item shapes may have together (each type counted once).
pub const MAX_ITEM_POINTS: usize = 100_000;

/// Parses and checks an `ExtBPInstance`: a finite separation ≥ 0, finite coordinates, every
/// item and bin shape a simple outline of at least three points enclosing an area (no
/// crossing sides, no corner on a side it does not bound: the cut-file gate's test), usable
/// rotations, and at most a million copies in all.
pub fn parse_instance(json: &str) -> Result<ExtBPInstance, NestError> {
    let instance: ExtBPInstance = serde_json::from_str(json)?;
    let bad = |what: String, why: &str| NestError::Invalid {
        what,
        why: why.to_string(),
    };
    let sep = instance.min_item_separation;
    if !(sep.is_finite() && sep >= 0.0) {
        return Err(bad(
            "min_item_separation".into(),
            &format!("{sep} must be a finite distance ≥ 0"),
        ));
    }
    let check_shape = |what: String, shape: &ExtShape| -> Result<(), NestError> {
        let outline = shape_outline(shape);
        let holes = shape_holes(shape);
        let points = shape_points(shape);
        if points > MAX_SHAPE_POINTS {
            return Err(bad(
                what,
                &format!("has {points} points, more than the limit of {MAX_SHAPE_POINTS}"),
            ));
        }
        if let Some(p) = outline
            .iter()
            .chain(holes.iter().flatten())
            .find(|p| !(p.is_finite() && p.abs().max_element() <= MAX_COORDINATE))
        {
            return Err(bad(
                what,
                &format!(
                    "the point ({}, {}) is not a finite number within ±{MAX_COORDINATE:e}",
                    coordinate(p.x),
                    coordinate(p.y)
                ),
            ));
        }
        if outline.len() < 3 {
            return Err(bad(what, "needs at least three points enclosing an area"));
        }
        match outline_defect(&outline) {
            Some(why) => Err(bad(what, &why)),
            None => Ok(()),
        }
    };
    for (i, item) in instance.items.iter().enumerate() {
        let what = format!("items[{i}] (id {})", item.base.id);
        check_shape(format!("{what}.shape"), &item.base.shape)?;
        angles(
            &item.base.orientation.rotation,
            &format!("{what}.orientation"),
        )?;
        if item
            .base
            .orientation
            .reflection_axes
            .iter()
            .any(|a| !a.is_finite())
        {
            return Err(bad(
                format!("{what}.orientation.reflection_axes"),
                "must be finite angles",
            ));
        }
    }
    // Every copy is a part in memory: a demand of 10^12 is a typo, refused before allocating.
    const MAX_COPIES: u64 = 1_000_000;
    let copies = instance
        .items
        .iter()
        .fold(0u64, |a, i| a.saturating_add(i.demand));
    if copies > MAX_COPIES {
        return Err(bad(
            "items[].demand".into(),
            &format!("{copies} copies in all, more than the limit of {MAX_COPIES}"),
        ));
    }
    let mut largest_bin: f64 = 0.0;
    for (i, bin) in instance.bins.iter().enumerate() {
        check_shape(
            format!("bins[{i}] (id {}).shape", bin.base.id),
            &bin.base.shape,
        )?;
        let (lo, hi) = bbox(&shape_outline(&bin.base.shape));
        largest_bin = largest_bin.max((hi - lo).max_element());
    }
    let points: usize = instance
        .items
        .iter()
        .map(|i| shape_points(&i.base.shape))
        .sum();
    if points > MAX_ITEM_POINTS {
        return Err(bad(
            "items[].shape".into(),
            &format!("{points} points in all, more than the limit of {MAX_ITEM_POINTS}"),
        ));
    }
    if f64::from(sep) > largest_bin {
        return Err(bad(
            "min_item_separation".into(),
            &format!(
                "{sep} is more than the largest bin is wide ({largest_bin}): no two items could \
                 share a bin"
            ),
        ));
    }
    Ok(instance)
}

/// Reads an `ExtBPInstance` and nests it with `time_limit_s` as the cap and `seed`.
pub fn nest_instance(
    json: &str,
    time_limit_s: f64,
    seed: u64,
    interrupt: Option<&AtomicBool>,
    progress: &dyn Fn(Progress),
) -> Result<InstanceResult, NestError> {
    let budget = Budget {
        max_iterations: INSTANCE_MAX_ITERATIONS,
        time_limit_s,
        seed,
        interrupt,
    };
    nest_instance_within(json, budget, progress)
}

/// [`nest_instance`] within `budget`: with a time limit that is never reached and no
/// interruption, the result is the same on every machine.
pub fn nest_instance_within(
    json: &str,
    budget: Budget,
    progress: &dyn Fn(Progress),
) -> Result<InstanceResult, NestError> {
    let instance = parse_instance(json)?;
    let spacing = f64::from(instance.min_item_separation);
    let mut parts = Vec::with_capacity(instance.items.len());
    for (i, item) in instance.items.iter().enumerate() {
        let what = format!("items[{i}] (id {})", item.base.id);
        let shape = ccw(shape_outline(&item.base.shape));
        let rot = angles(
            &item.base.orientation.rotation,
            &format!("{what}.orientation"),
        )?;
        let mut orientations: Vec<Orientation> = rot
            .iter()
            .map(|&r| Orientation {
                rotation_deg: r,
                mirrored: false,
            })
            .collect();
        // Reflecting across the axis at angle a, then rotating by r, is the x-axis reflection
        // followed by the rotation r + 2a.
        if let Some(&axis) = item.base.orientation.reflection_axes.first() {
            let a = f64::from(axis);
            orientations.extend(rot.iter().map(|&r| Orientation {
                rotation_deg: (r + 2.0 * a).rem_euclid(360.0),
                mirrored: true,
            }));
        }
        parts.push(PartType {
            shape,
            orientations,
            demand: item.demand as usize,
        });
    }
    let extent = instance
        .bins
        .iter()
        .map(|b| {
            let (lo, hi) = bbox(&shape_outline(&b.base.shape));
            (hi - lo).max_element()
        })
        .fold(0.0, f64::max);
    let clearance = search::clearance(spacing, extent);
    let mut bins: Vec<BinType> = instance
        .bins
        .iter()
        .map(|b| {
            let outline = shape_outline(&b.base.shape);
            let hole_area: f64 = shape_holes(&b.base.shape)
                .iter()
                .map(|h| signed_area(h).abs())
                .sum();
            BinType {
                shape: b.base.shape.clone(),
                stock: b.stock,
                cost: b.cost,
                area: signed_area(&outline).abs() - hole_area,
            }
        })
        .collect();
    // Open new bins cheapest per area first, larger first on ties.
    let mut order: Vec<usize> = (0..bins.len()).collect();
    order.sort_by(|&a, &b| {
        let ca = bins[a].cost as f64 / bins[a].area;
        let cb = bins[b].cost as f64 / bins[b].area;
        ca.total_cmp(&cb)
            .then(bins[b].area.total_cmp(&bins[a].area))
            .then(a.cmp(&b))
    });
    bins = order.iter().map(|&i| bins[i].clone()).collect();
    let problem = Problem {
        parts,
        bins,
        separation: spacing + clearance,
        clearance,
        min_bins: 0,
    };
    let solved = search::solve(&problem, budget, progress)?;
    let mut layouts = Vec::new();
    let mut sheets = Vec::new();
    let mut cost: u64 = 0;
    let (mut placed_area, mut bin_area) = (0.0, 0.0);
    for b in &solved.bins {
        let ext_bin = &instance.bins[order[b.bin]];
        // Saturating: costs near u64::MAX must not wrap to a small total.
        cost = cost.saturating_add(ext_bin.cost);
        bin_area += problem.bins[b.bin].area;
        let mut placed_items = Vec::new();
        let mut drawn = Vec::new();
        for p in &b.placed {
            let item = &instance.items[p.part];
            placed_area += signed_area(&problem.parts[p.part].shape).abs();
            placed_items.push(ExtPlacedItem {
                item_id: item.base.id,
                transformation: ExtTransformation {
                    reflected: p.pose.mirrored,
                    rotation: p.pose.rotation_deg as f32,
                    translation: (p.pose.translation.x as f32, p.pose.translation.y as f32),
                },
            });
            drawn.push(DrawnPart {
                label: format!("{}", item.base.id),
                polygon: p.pose.apply_polygon(&problem.parts[p.part].shape),
                inner: None,
            });
        }
        layouts.push(ExtLayout {
            container_id: ext_bin.base.id,
            placed_items,
            density: b.utilization as f32,
        });
        sheets.push(SheetDrawing {
            name: format!("bin {}", ext_bin.base.id),
            stock: Stock {
                outline: shape_outline(&ext_bin.base.shape),
                holes: shape_holes(&ext_bin.base.shape),
                usable: None,
            },
            parts: drawn,
        });
    }
    let mut unplaced: Vec<(u64, usize)> = Vec::new();
    for &part in &solved.fits_nowhere {
        unplaced.push((instance.items[part].base.id, problem.parts[part].demand));
    }
    for &(part, _) in &solved.unplaced {
        let id = instance.items[part].base.id;
        match unplaced.iter_mut().find(|(i, _)| *i == id) {
            Some(u) => u.1 += 1,
            None => unplaced.push((id, 1)),
        }
    }
    unplaced.sort_unstable();
    Ok(InstanceResult {
        solution: ExtBPSolution {
            cost,
            layouts,
            density: if bin_area > 0.0 {
                (placed_area / bin_area) as f32
            } else {
                0.0
            },
            run_time_sec: solved.time_s as u64,
        },
        sheets,
        unplaced,
        iterations: solved.iterations,
        time_limit_reached: solved.time_capped,
        interrupted: solved.interrupted,
        construction_cut: solved.construction_cut,
    })
}
