//! The search: jagua-rs answers "does this placed polygon collide?"; everything else is ours.
//!
//! Construction fills one sheet at a time, greedily: at each step the free pose of highest
//! value over all part types left. Candidates dock a part (one of its edges along an
//! anti-parallel obstacle edge — a placed part's or the bin's border — at the docking distance,
//! one end at either end of it, slid along it when a third part is in the way), lock it (two
//! of its edges along two obstacle edges at once), or are its bottom-left pose (the sheet's
//! corner, the neighbours' corners and a few seeded samples, pushed down and left). Edges that
//! are only nearly anti-parallel *lean*: the nearer end of the part's edge docks, the wedge
//! stays open, and the touching value counts it less the wider the wedge.
//! Values (touching fraction, whole-edge touches, lock bonus, area, bottom-left) are computed
//! before the collision test and candidates are tested best first, lazily. Improvement then
//! repeats, for a fixed seeded number of iterations and at most until the time limit: take the
//! weakest sheet and one or two others, empty them and re-fill them with seeded random scaling
//! of the values; accept if the objective (cost, sheets, stock area, then Σ utilization² —
//! which rewards an emptier last sheet) is not worse. The best solution so far is always kept.
//!
//! Touching counts as a collision in jagua-rs. Parts are therefore inflated by half of
//! spacing + clearance, so two parts end up at least `spacing` apart in exact arithmetic even
//! where f32 rounding and jagua-rs's short-edge removal (and its round-join buffer, where it
//! grows a part) make its polygons a little smaller than ours; the pushes stop within one
//! clearance of contact.

use super::geometry::{bbox, Pose};
use glam::DVec2;
use jagua_rs::collision_detection::hazards::filter::NoFilter;
use jagua_rs::collision_detection::CDEConfig;
use jagua_rs::entities::{Container, Item, Layout as JLayout};
use jagua_rs::geometry::fail_fast::{SPSurrogate, SPSurrogateConfig};
use jagua_rs::geometry::geo_traits::Transformable;
use jagua_rs::geometry::DTransformation;
use jagua_rs::io::ext_repr::{ExtContainer, ExtItem, ExtOrientation, ExtRotation, ExtShape};
use jagua_rs::io::import::Importer;
use rayon::prelude::*;
use std::collections::{BinaryHeap, VecDeque};
use std::ops::RangeInclusive;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Clearance per unit of spacing: jagua-rs's buffer, which shrinks the bins and grows a part
/// whose own growth fails (see `geometry::inflated`), approximates rounded corners by chords
/// every 0.1 rad, which cut 1 − cos 0.05 ≈ 1.25e-3 of the offset.
const CLEARANCE_PER_SPACING: f64 = 1.5e-3;
/// Clearance per mm of sheet extent: jagua-rs works in f32 (relative rounding 6e-8) and drops
/// vertices closer than 1e-5 of a part's diameter, which may shave that much off a corner.
const CLEARANCE_PER_EXTENT: f64 = 2e-5;
/// Candidate positions sampled at random per orientation, besides the neighbours' corners.
const RANDOM_CANDIDATES: usize = 16;
/// Free candidates, best first before pushing, that are pushed per orientation.
const PUSHED_CANDIDATES: usize = 8;
/// Down-then-left push rounds per candidate.
const PUSH_ROUNDS: usize = 4;
/// Docking puts a part's edge this many clearances beyond the separation from the edge it docks
/// to: half a clearance of room for jagua-rs's f32 coordinates (1e-3 mm at 16 m, far less than
/// the 0.17 mm this gives there), and the rest of the clearance is what the spacing check keeps.
const DOCK_SLACK: f64 = 0.5;
/// Two edges count as anti-parallel when, over the shorter one, they drift apart by at most this
/// many clearances: a docked part then stays clear of the edge at its far end too (it keeps
/// DOCK_SLACK − DOCK_DRIFT of the clearance there).
const DOCK_DRIFT: f64 = 0.25;
/// An edge touches an obstacle edge when their gap is at most the separation plus this many
/// clearances (docked parts: 0.5; pushed parts stop within 1–2; a slide adds up to 1).
const TOUCH_BAND: f64 = 3.0;
/// ... or this fraction of the part's size if that is more: the jiggle that frees a docked part
/// between neighbours that are not quite where its exact fit wants them moves it that far.
const TOUCH_REL: f64 = 1e-3;
/// Directions of the jiggle around a colliding docked pose.
const JIGGLE_DIRECTIONS: usize = 8;
/// Angle buckets of the obstacle-edge index, rad: wide enough that a pair within DOCK_DRIFT
/// over a short edge (≥ 5 clearances long) lies in the same or an adjacent bucket.
const ANGLE_BUCKET: f64 = 0.05;
/// Slide steps along the docking edge when the docked pose collides (a third part closes the
/// corner): the slide doubles from one separation up to the edge's length.
const SLIDE_STEPS: usize = 14;
/// Bisection steps refining a successful slide.
const SLIDE_REFINE: usize = 6;
/// An edge is touched over its whole length when at most this fraction of it is free.
const FULL_TOUCH: f64 = 1e-3;
/// Two fully touched edges lock a pose when their directions differ by more than ~6°.
const LOCK_SINE: f64 = 0.1;
/// A part edge *leans* on an obstacle edge when their directions are anti-parallel within this
/// sine (≈ 11.5°). Real plate outlines are seldom exactly parallel to a neighbour's (grain
/// rotation allows only 0° and 180°), so a part docks against a leaning edge at the nearer
/// end's contact, the wedge between them left open; beyond ~12° the wedge of a 1 m edge is
/// wider than 200 mm and a bottom-left push does as well.
const LEAN_SINE: f64 = 0.2;
/// A leaning edge counts as touching with a weight falling linearly from 1 at the separation to
/// 0 at the separation plus this fraction of the part's size (100 mm for a 2 m panel): the
/// narrower the wedge it leaves, the better the pose.
const LEAN_GAP_REL: f64 = 0.05;
/// Weight of the part's area (relative to the largest part left) against its touching fraction
/// in the greedy choice of the next part and pose (tuned on the jigsaw test: 0.1–0.6 tried).
const AREA_WEIGHT: f64 = 0.6;
/// Weight of the bottom-left term (right + top edge over the bin's extent): it makes the
/// layout grow from the corner, so that parts dock against parts rather than far walls.
const BOTTOM_LEFT_WEIGHT: f64 = 0.1;
/// Extra weight of the length of edges touched over their whole length (exact fits).
const FULL_WEIGHT: f64 = 0.5;
/// Bonus of a locked pose (fully touched edges in two directions).
const LOCK_WEIGHT: f64 = 0.5;
/// Part types the greedy construction weighs at each step: half of them a spread over all sizes
/// left, the others the largest ones left, all that may still fit the sheet. It bounds a
/// step's work on large jobs (1,000 panels) and leaves the choice unchanged on small ones (the
/// jigsaw's 75 pieces: all of them).
const GREEDY_WINDOW: usize = 96;
/// Matches of a part edge up to which [`Slots`] scans them all: a scan of a few boxes is
/// cheaper than a search.
const SLOTS_SCANNED: usize = 128;
/// Cells of a sheet's [`Cover`] along its longer side: 15.6 mm on a 16 m master panel, small
/// beside the poles of panels half a metre across, and a bit map of 24 KB per sheet, cheap to
/// clone with the sheet.
const COVER_CELLS: usize = 1024;
/// The cells of a sheet's [`EdgeGrid`] are this many times the median part type's diagonal: a
/// part edge's box then meets a few cells of a few edges each.
const EDGE_CELL_PER_PART: f64 = 0.5;
/// At most this many cells in an [`EdgeGrid`], whatever the parts (a few per part of a large
/// job; 1.5 MB of empty lists per sheet at most).
const EDGE_CELLS_MAX: usize = 65536;
/// A search of the obstacle edges near a box meeting more cells of the grid than this goes
/// through the direction buckets instead (the locked docks of a type new to a sheet search
/// near all of it).
const EDGE_CELLS_VISITED: usize = 16;
/// Edges an [`EdgeGrid`] search keeps before sorting them: a part edge's box lies beside a few;
/// a search that keeps more goes through the direction buckets instead.
const EDGE_HITS: usize = 32;
/// Candidates valued per parallel task: a value takes a few microseconds, a task's hand-off
/// about as long.
const VALUE_CHUNK: usize = 16;
/// The queue keeps dead entries (candidates re-pushed or given up) until they outnumber the
/// live ones by this many plus the live count: dropping them costs a pass over the queue.
const COMPACT_MIN: usize = 4096;
/// The fail-fast surrogate jagua-rs builds for each part: poles (inscribed circles, the largest
/// first) until they cover half the part (the share tested before the polygon), or 4 once they
/// cover a quarter, 8 at most.
/// Most poses tested overlap a placed part deeply, and a pole shows it without the polygon
/// being transformed and its edges tested. Each further pole is a search of its own, so the
/// limits trade poles made (setup time, grows with the limit) against polygon tests saved;
/// none is made beyond what is tested.
const SURROGATE: SPSurrogateConfig = SPSurrogateConfig {
    n_pole_limits: [(8, 0.0), (4, 0.25), (1, 0.5)],
    ff_pole_area_ratio: 0.5,
};
/// Obstacle edges per bounding box in a direction bucket of a sheet's index (see [`Bucket`]):
/// edges are added part by part, so a run of 8 holds the edges of a few neighbouring parts
/// (two per part in the busiest buckets, of the edges along the sheet), and its box is near a
/// pose only where those parts are.
const BLOCK: usize = 8;
/// Bottom-left anchors checked per parallel task: a collision test takes about a microsecond.
const ANCHOR_CHUNK: usize = 8;
/// Candidates checked at once when the search pops one to check: it and those next in line,
/// in parallel. Most popped candidates collide, so most checks made ahead are used; fewer per
/// batch and waking the other thread costs more than the checks save, more and the checks
/// past the first free candidate are wasted.
const LOOK_AHEAD: usize = 32;
/// Random bias of the greedy values in the improvement phase: each part's value is scaled by a
/// factor in [1 − BIAS, 1 + BIAS] drawn per iteration.
const BIAS: f64 = 0.25;

/// The clearance kept beyond the spacing for a given spacing and largest sheet extent, mm.
pub fn clearance(spacing: f64, extent: f64) -> f64 {
    CLEARANCE_PER_SPACING * spacing + CLEARANCE_PER_EXTENT * extent
}

/// An allowed orientation of a part.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orientation {
    /// Degrees counter-clockwise.
    pub rotation_deg: f64,
    /// Mirror y first.
    pub mirrored: bool,
}

impl Orientation {
    /// The pose of a part in this orientation at `translation`.
    pub fn at(self, translation: DVec2) -> Pose {
        Pose {
            rotation_deg: self.rotation_deg,
            mirrored: self.mirrored,
            translation,
        }
    }
}

/// A part type of the problem.
#[derive(Debug, Clone)]
pub struct PartType {
    /// Counter-clockwise polygon in the part's own coordinates, mm.
    pub shape: Vec<DVec2>,
    /// Allowed orientations (non-empty).
    pub orientations: Vec<Orientation>,
    /// Copies to place.
    pub demand: usize,
}

/// A bin type: the jagua-rs container of the raw collision test and its stock.
#[derive(Clone)]
pub struct BinType {
    /// Container shape given to jagua-rs (before it deflates it by half the separation).
    pub shape: ExtShape,
    /// Copies available (`usize::MAX` = unlimited).
    pub stock: usize,
    /// Cost of using one.
    pub cost: u64,
    /// Area counted for utilization, mm².
    pub area: f64,
}

/// A problem: parts, bins and the separation.
#[derive(Clone)]
pub struct Problem {
    /// Part types.
    pub parts: Vec<PartType>,
    /// Bin types; a new sheet is opened from the first type, in this order, that holds the part.
    pub bins: Vec<BinType>,
    /// Separation given to jagua-rs: spacing + clearance, mm.
    pub separation: f64,
    /// Push resolution, mm.
    pub clearance: f64,
    /// A proven lower bound on the bins (0 if none is known): the improvement stops when it
    /// is reached.
    pub min_bins: usize,
}

/// The search budget.
#[derive(Debug, Clone, Copy)]
pub struct Budget<'a> {
    /// Improvement iterations.
    pub max_iterations: usize,
    /// Wall-clock cap, s.
    pub time_limit_s: f64,
    /// Seed.
    pub seed: u64,
    /// Set from outside (Ctrl-C) to stop the improvement and keep the best layout so far.
    pub interrupt: Option<&'a AtomicBool>,
}

/// One placed copy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placed {
    /// Part type.
    pub part: usize,
    /// Copy number of that part type.
    pub copy: usize,
    /// Index of its orientation in the part type's.
    pub orientation: usize,
    /// The pose of the part's own coordinates on the sheet.
    pub pose: Pose,
}

/// One used bin.
#[derive(Debug, Clone)]
pub struct SolvedBin {
    /// Bin type.
    pub bin: usize,
    /// Placed copies.
    pub placed: Vec<Placed>,
    /// Placed part area / bin area.
    pub utilization: f64,
}

/// Search state reported to the progress callback.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Progress {
    /// Seconds since the search started.
    pub elapsed_s: f64,
    /// Improvement iterations done.
    pub iteration: usize,
    /// Iteration budget.
    pub max_iterations: usize,
    /// Sheets of the best solution so far.
    pub sheets: usize,
    /// Overall utilization of the best solution so far.
    pub utilization: f64,
}

/// The result of a search.
#[derive(Debug, Clone)]
pub struct Solved {
    /// Bins used, fullest first.
    pub bins: Vec<SolvedBin>,
    /// Copies placed nowhere (part, copy): the part fits no bin type, or stock ran out.
    pub unplaced: Vec<(usize, usize)>,
    /// Part types that fit no empty bin of any type in any allowed orientation.
    pub fits_nowhere: Vec<usize>,
    /// Iterations done.
    pub iterations: usize,
    /// The time limit stopped the search before its iteration budget: the layout then
    /// depends on the machine's speed.
    pub time_capped: bool,
    /// An interrupt stopped the search: the layout is the best found so far.
    pub interrupted: bool,
    /// The time limit ran out while the first layout was built: `unplaced` are the copies it
    /// had not reached (not copies without stock).
    pub construction_cut: bool,
    /// Seconds spent.
    pub time_s: f64,
}

/// Errors setting up jagua-rs (bad geometry in an instance).
#[derive(Debug, thiserror::Error)]
pub enum SetupError {
    /// A part's polygon is not a valid simple polygon for jagua-rs.
    #[error("part {part}: {why}")]
    Part {
        /// Part type index.
        part: usize,
        /// jagua-rs's message.
        why: String,
    },
    /// A bin's shape is not valid.
    #[error("bin {bin}: {why}")]
    Bin {
        /// Bin type index.
        bin: usize,
        /// jagua-rs's message.
        why: String,
    },
}

/// A deterministic SplitMix64 generator (the search must not depend on a crate's stream).
#[derive(Debug, Clone)]
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Per part type: the jagua-rs item and, per orientation, the oriented raw polygon and bbox.
struct PartData {
    item: Arc<Item>,
    /// jagua-rs's centring: internal = original + pre.
    pre: DVec2,
    area: f64,
    perimeter: f64,
    /// (lo, hi) of the oriented shape (pose without translation).
    oriented: Vec<(DVec2, DVec2)>,
    /// The oriented shape (pose without translation), counter-clockwise.
    polys: Vec<Vec<DVec2>>,
    /// Per orientation and edge (vertex i to i + 1): the direction bucket of the reversed edge,
    /// where its anti-parallel obstacle edges are indexed (an atan2 saved per lookup).
    reversed_buckets: Vec<Vec<usize>>,
    /// The fail-fast poles shrunk by the touching band and the clearance (see [`core_of`]), if
    /// the largest is larger than that.
    core: Option<SPSurrogate>,
    /// Per orientation: the centres of the fail-fast poles and the corners of the raw polygon
    /// (pose without translation), points of the part grown by half the separation: one inside
    /// a placed part's raw polygon proves a collision (see [`Cover`]).
    probes: Vec<Vec<DVec2>>,
    /// Per orientation: the centres of the core's poles, likewise: one inside a placed part's
    /// raw polygon proves a deep collision (see [`Solver::collides_deeply`]).
    core_probes: Vec<Vec<DVec2>>,
    /// The touching band (see [`Solver::band`]), set with the solver's clearance.
    band: f64,
    /// Per orientation: [`Solver::touch_gaps`], set with the band (looked up for every value
    /// and every candidate a new part may touch, so computed once here).
    touch_gaps: Vec<((f64, f64, f64), f64)>,
}

impl PartData {
    /// A part's data from its imported item and its problem part.
    fn new(item: Arc<Item>, p: &PartType) -> PartData {
        let (tx, ty) = item.shape_orig().pre_transform.translation();
        let pre = DVec2::new(f64::from(tx), f64::from(ty));
        let polys: Vec<Vec<DVec2>> = p
            .orientations
            .iter()
            .map(|o| o.at(DVec2::ZERO).apply_polygon(&p.shape))
            .collect();
        let probes = p
            .orientations
            .iter()
            .zip(&polys)
            .map(|(o, corners)| {
                pole_centres(item.shape_cd().surrogate(), o, pre)
                    .chain(corners.iter().copied())
                    .collect()
            })
            .collect();
        PartData {
            probes,
            item,
            pre,
            area: super::geometry::signed_area(&p.shape).abs(),
            perimeter: super::geometry::perimeter(&p.shape),
            oriented: polys.iter().map(|q| bbox(q)).collect(),
            reversed_buckets: polys
                .iter()
                .map(|q| {
                    (0..q.len())
                        .map(|i| {
                            Edge::new(q[i], q[(i + 1) % q.len()]).map_or(0, |e| bucket_of(-e.t))
                        })
                        .collect()
                })
                .collect(),
            polys,
            core: None,
            core_probes: Vec::new(),
            band: 0.0,
            touch_gaps: Vec::new(),
        }
    }
}

/// The centres of the fail-fast poles of `surrogate` (jagua-rs's centred frame, `pre` its
/// centring) in orientation `o`, without translation.
fn pole_centres<'s>(
    surrogate: &'s SPSurrogate,
    o: &Orientation,
    pre: DVec2,
) -> impl Iterator<Item = DVec2> + 's {
    let pose = o.at(DVec2::ZERO);
    surrogate
        .ff_poles()
        .iter()
        .map(move |c| pose.linear(DVec2::new(c.center.0.into(), c.center.1.into()) - pre))
}

/// `surrogate` with its fail-fast poles shrunk by `shrink`; a pole no larger than that becomes
/// a copy of the largest one, shrunk. Where one of them collides, so does the part at every pose
/// moved by less than `shrink` from it: the pole moved with the part holds the shrunk one (jagua
/// -rs's pole tests, "an edge within the radius or the centre inside", grow with the circle).
/// `None` if no pole is larger than `shrink`.
fn core_of(surrogate: &SPSurrogate, shrink: f64) -> Option<SPSurrogate> {
    let n = surrogate.ff_poles().len();
    let largest = *surrogate
        .ff_poles()
        .iter()
        .max_by(|a, b| a.radius.total_cmp(&b.radius))?;
    let shrunk = |r: f32| f64::from(r) - shrink;
    if shrunk(largest.radius) <= 0.0 {
        return None;
    }
    let mut core = surrogate.clone();
    for pole in &mut core.poles[..n] {
        if shrunk(pole.radius) <= 0.0 {
            *pole = largest;
        }
        pole.radius = shrunk(pole.radius) as f32;
    }
    Some(core)
}

struct BinData {
    container: Container,
    /// Where a part's raw polygon may lie: the container's bbox less the separation.
    lo: DVec2,
    hi: DVec2,
    /// The container's boundary as obstacle edges (outward = into the bin).
    walls: Vec<Edge>,
}

/// A directed edge of an obstacle (a placed part, counter-clockwise, or the container's
/// boundary, oriented so that its outward side faces the free room).
#[derive(Debug, Clone, Copy)]
struct Edge {
    a: DVec2,
    /// Unit direction.
    t: DVec2,
    len: f64,
}

impl Edge {
    fn new(a: DVec2, b: DVec2) -> Option<Edge> {
        let len = a.distance(b);
        (len > 0.0).then(|| Edge {
            a,
            t: (b - a) / len,
            len,
        })
    }
    /// Outward normal (the right-hand side of a counter-clockwise edge).
    fn normal(&self) -> DVec2 {
        DVec2::new(self.t.y, -self.t.x)
    }
    fn b(&self) -> DVec2 {
        self.a + self.t * self.len
    }
    /// Bounding box (lo, hi).
    fn bbox(&self) -> (DVec2, DVec2) {
        (self.a.min(self.b()), self.a.max(self.b()))
    }
}

/// Whether the boxes (lo, hi) `a` and `b` meet (touching counts).
fn meets((alo, ahi): (DVec2, DVec2), (blo, bhi): (DVec2, DVec2)) -> bool {
    alo.cmple(bhi).all() && blo.cmple(ahi).all()
}

/// The direction buckets: ⌈2π ÷ ANGLE_BUCKET⌉ (a test checks it; `ceil` is not a const fn).
const N_BUCKETS: usize = 126;
// A sheet keeps each edge's bucket in a byte.
const _: () = assert!(N_BUCKETS <= 256);

/// Direction buckets either side of a direction's own that may hold a leaning edge:
/// ⌈asin(LEAN_SINE) ÷ ANGLE_BUCKET⌉ + 1 (a test checks it). A constant, not an asin where it
/// is used: a bucket span is walked for every part edge of every value.
const LEAN_BUCKETS: usize = 6;

fn bucket_of(t: DVec2) -> usize {
    let a = t.y.atan2(t.x) + std::f64::consts::PI;
    ((a / ANGLE_BUCKET).floor() as usize).min(N_BUCKETS - 1)
}

#[derive(Clone)]
struct SheetState {
    bin: usize,
    layout: JLayout,
    placed: Vec<Placed>,
    /// Raw bbox of each placed copy, for candidate positions.
    boxes: Vec<(DVec2, DVec2)>,
    /// The index of each placed copy's first obstacle edge (its edges follow, up to the next).
    first_edges: Vec<usize>,
    area: f64,
    /// Obstacle edges: the walls and every placed part's edges.
    edges: Vec<Edge>,
    /// The edges per direction bucket.
    index: Vec<Bucket>,
    /// The edges by where they are.
    grid: EdgeGrid,
    /// The cells wholly inside a placed part.
    cover: Cover,
    /// Per part type: every dock of it against the obstacle edges below this index was tried
    /// and settles nowhere free. Placing parts only adds obstacles, so that stays true and a
    /// later fill of the sheet makes the type's docks from there on: an improvement step offers
    /// the removed parts to every unchanged sheet, most of them full.
    docks_tried: Vec<usize>,
    /// Per part type: `Some(k)` once a bottom-left search found the sheet's corner and the
    /// anchors beside the first `k` placed boxes all colliding (and no other anchor free).
    /// Those anchors stay where they are and only gain obstacles, so a later search tests only
    /// the fixed anchors of the boxes placed since. It tests no random anchors either: the
    /// room they might find was there for the random anchors of the search that failed, and
    /// none of those drawn on such sheets was ever found free where it was counted (see
    /// benches/README.md). They are still drawn, so that the stream of random numbers stays
    /// the same and a layout changes only where one would have been.
    anchors_tried: Vec<Option<usize>>,
}

/// The obstacle edges of one direction bucket, in the order they were added, with the bounding
/// box of each and of each run of [`BLOCK`] of them: a search near a pose skips the runs far
/// from it, tests the boxes of the edges of the others, and meets the edges it keeps in the same
/// order as a full scan.
#[derive(Clone, Default)]
struct Bucket {
    edges: Vec<usize>,
    /// (lo, hi) of each edge, beside `edges`.
    boxes: Vec<(DVec2, DVec2)>,
    /// (lo, hi) of edges[BLOCK·i ..][.. BLOCK].
    blocks: Vec<(DVec2, DVec2)>,
}

impl Bucket {
    fn push(&mut self, i: usize, e: &Edge) {
        let (lo, hi) = e.bbox();
        if self.edges.len().is_multiple_of(BLOCK) {
            self.blocks.push((lo, hi));
        } else if let Some(b) = self.blocks.last_mut() {
            *b = (b.0.min(lo), b.1.max(hi));
        }
        self.edges.push(i);
        self.boxes.push((lo, hi));
    }

    /// Visits the edges whose box meets the box `lo`–`hi`, in order, with their boxes.
    fn visit_near(&self, lo: DVec2, hi: DVec2, mut visit: impl FnMut(usize, (DVec2, DVec2))) {
        for (k, (a, b)) in self.blocks.iter().enumerate() {
            if meets((*a, *b), (lo, hi)) {
                let run = BLOCK * k..(BLOCK * (k + 1)).min(self.edges.len());
                for (&i, &bbox) in self.edges[run.clone()].iter().zip(&self.boxes[run]) {
                    if meets(bbox, (lo, hi)) {
                        visit(i, bbox);
                    }
                }
            }
        }
    }

    /// The edges with an index from `from` on, in order.
    fn from(&self, from: usize) -> &[usize] {
        &self.edges[self.edges.partition_point(|&i| i < from)..]
    }
}

/// A few edges found near a box, as (place of their bucket in a span, index): a fixed buffer,
/// as a search runs for every edge of every value.
struct Hits {
    len: usize,
    found: [(u32, u32); EDGE_HITS],
}

impl Default for Hits {
    fn default() -> Self {
        Hits {
            len: 0,
            found: [(0, 0); EDGE_HITS],
        }
    }
}

impl Hits {
    /// Adds `hit`; false if the buffer is full.
    fn push(&mut self, hit: (u32, u32)) -> bool {
        let Some(slot) = self.found.get_mut(self.len) else {
            return false;
        };
        *slot = hit;
        self.len += 1;
        true
    }

    /// Sorts the hits and drops repeats (an edge lies in every cell its box meets).
    fn sort_dedup(&mut self) {
        let found = &mut self.found[..self.len];
        found.sort_unstable();
        let mut kept = 0;
        for i in 0..found.len() {
            if kept == 0 || found[kept - 1] != found[i] {
                found[kept] = found[i];
                kept += 1;
            }
        }
        self.len = kept;
    }

    fn as_slice(&self) -> &[(u32, u32)] {
        &self.found[..self.len]
    }
}

/// The columns and rows of an [`EdgeGrid`]'s cells that a box meets.
type CellSpan = (RangeInclusive<usize>, RangeInclusive<usize>);

/// A sheet's obstacle edges by the cells of a square grid over its bin that their boxes meet
/// (cells beyond the grid's edge clamped to it), for the edges near a small box: the touching
/// of a value asks for those beside each part edge, and on a crowded sheet each of the 13
/// direction buckets it would walk holds edges from all along the sheet.
#[derive(Clone)]
struct EdgeGrid {
    lo: DVec2,
    cell: f64,
    nx: usize,
    ny: usize,
    /// Per cell (row by row): the edges whose box meets it, in the order they were added, each
    /// with its direction bucket, so that a search tests the direction without a look-up.
    cells: Vec<Vec<GridEdge>>,
}

/// An edge in a cell of an [`EdgeGrid`]: its index among the sheet's edges and its direction
/// bucket.
#[derive(Debug, Clone, Copy)]
struct GridEdge {
    index: u32,
    bucket: u8,
}

impl EdgeGrid {
    /// An empty grid over the box `lo`–`hi` with cells about `cell` wide.
    fn new(lo: DVec2, hi: DVec2, cell: f64) -> EdgeGrid {
        let size = (hi - lo).max(DVec2::splat(f64::MIN_POSITIVE));
        let fewest = (size.x * size.y / EDGE_CELLS_MAX as f64).sqrt();
        let cell = cell.max(fewest).max(f64::MIN_POSITIVE);
        let count = |l: f64| ((l / cell).ceil() as usize).clamp(1, EDGE_CELLS_MAX);
        let (nx, ny) = (count(size.x), count(size.y));
        EdgeGrid {
            lo,
            cell,
            nx,
            ny,
            cells: vec![Vec::new(); nx * ny],
        }
    }

    /// The columns and rows of the cells the box `lo`–`hi` meets: a point's cell is monotone
    /// in it, so two boxes that meet share a cell.
    fn span(&self, lo: DVec2, hi: DVec2) -> CellSpan {
        // (Truncated: the floor of what is positive, without a call; NaN in the first cell.)
        let at = |v: f64, o: f64, n: usize| {
            let q = (v - o) / self.cell;
            if q > 0.0 {
                (q as usize).min(n - 1)
            } else {
                0
            }
        };
        (
            at(lo.x, self.lo.x, self.nx)..=at(hi.x, self.lo.x, self.nx),
            at(lo.y, self.lo.y, self.ny)..=at(hi.y, self.lo.y, self.ny),
        )
    }

    /// Whether a search of the cells `(xs, ys)` goes through the grid: they are at most
    /// EDGE_CELLS_VISITED.
    fn is_small((xs, ys): &CellSpan) -> bool {
        xs.clone().count() * ys.clone().count() <= EDGE_CELLS_VISITED
    }

    fn add(&mut self, edge: GridEdge, (lo, hi): (DVec2, DVec2)) {
        let (xs, ys) = self.span(lo, hi);
        for y in ys {
            for x in xs.clone() {
                self.cells[y * self.nx + x].push(edge);
            }
        }
    }

    /// Visits the edges in the cells `(xs, ys)` (of a box, from [`EdgeGrid::span`]), an edge
    /// once per cell: every edge whose box meets the box among them.
    fn visit(&self, (xs, ys): CellSpan, mut visit: impl FnMut(GridEdge)) {
        for y in ys {
            for x in xs.clone() {
                for &e in &self.cells[y * self.nx + x] {
                    visit(e);
                }
            }
        }
    }
}

/// The cells of a square grid over a bin that lie wholly inside a placed part's raw polygon, a
/// bit each. A point of a part grown by half the separation (a fail-fast pole's centre, or a
/// corner of its raw polygon) in one of them lies inside the placed part grown likewise, by half
/// the separation more than the rounding of jagua-rs's f32 shapes: a collision, found with a
/// lookup instead of a collision test. Parts are only ever added to a sheet, so a cell once
/// covered stays covered.
#[derive(Clone)]
struct Cover {
    lo: DVec2,
    cell: f64,
    nx: usize,
    ny: usize,
    bits: Vec<u64>,
}

impl Cover {
    /// An empty grid over the box `lo`–`hi`, COVER_CELLS cells along its longer side.
    fn new(lo: DVec2, hi: DVec2) -> Cover {
        let size = (hi - lo).max(DVec2::splat(f64::MIN_POSITIVE));
        let cell = size.max_element() / COVER_CELLS as f64;
        let (nx, ny) = (
            ((size.x / cell).ceil() as usize).max(1),
            ((size.y / cell).ceil() as usize).max(1),
        );
        Cover {
            lo,
            cell,
            nx,
            ny,
            bits: vec![0; (nx * ny).div_ceil(64)],
        }
    }

    /// The cell holding `p`, if it is on the grid.
    fn cell_of(&self, p: DVec2) -> Option<usize> {
        let q = (p - self.lo) / self.cell;
        // (Truncation is the floor from 0 on; a NaN fails the test.)
        if !(q.x >= 0.0 && q.y >= 0.0) {
            return None;
        }
        let (i, j) = (q.x as usize, q.y as usize);
        (i < self.nx && j < self.ny).then(|| j * self.nx + i)
    }

    /// Whether `p` lies in a covered cell.
    fn holds(&self, p: DVec2) -> bool {
        self.cell_of(p)
            .is_some_and(|k| self.bits[k / 64] & (1 << (k % 64)) != 0)
    }

    /// The centre of the cell in column `i`, row `j`.
    fn centre(&self, i: usize, j: usize) -> DVec2 {
        self.lo + (DVec2::new(i as f64, j as f64) + 0.5) * self.cell
    }

    /// Covers cells wholly inside the simple polygon `poly`: row by row, the cells whose centre
    /// lies between two of the polygon's crossings of the row's centre line and, along the row,
    /// farther than half a cell's diagonal beyond each edge's stretch within that much of the
    /// line, so farther than that from the boundary. (Some cells wholly inside are missed
    /// beside edges slanted across the row; none outside is covered.)
    fn add(&mut self, poly: &[DVec2]) {
        let (lo, hi) = bbox(poly);
        let reach = self.cell * std::f64::consts::FRAC_1_SQRT_2;
        let row = |y: f64| (y - self.lo.y) / self.cell - 0.5;
        let (j0, j1) = (
            row(lo.y).ceil().max(0.0) as usize,
            (row(hi.y).floor() + 1.0).clamp(0.0, self.ny as f64) as usize,
        );
        let (mut cuts, mut near) = (Vec::new(), Vec::new());
        for j in j0..j1 {
            let y = self.centre(0, j).y;
            cuts.clear();
            near.clear();
            for (k, &a) in poly.iter().enumerate() {
                let b = poly[(k + 1) % poly.len()];
                if (a.y > y) != (b.y > y) {
                    cuts.push(a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y));
                }
                if let Some((xa, xb)) = stretch_near(a, b, y, reach) {
                    near.push((xa - reach, xb + reach));
                }
            }
            cuts.sort_by(f64::total_cmp);
            for inside in cuts.chunks_exact(2) {
                let col = |x: f64| (x - self.lo.x) / self.cell - 0.5;
                let i0 = col(inside[0]).ceil().max(0.0) as usize;
                let i1 = (col(inside[1]).floor() + 1.0).clamp(0.0, self.nx as f64) as usize;
                for i in i0..i1 {
                    let x = self.centre(i, j).x;
                    if near.iter().all(|&(xa, xb)| x < xa || x > xb) {
                        let k = j * self.nx + i;
                        self.bits[k / 64] |= 1 << (k % 64);
                    }
                }
            }
        }
    }
}

/// The x-range of the points of segment `a`–`b` within `reach` of the line at height `y`, if
/// any: a point on that line nearer the segment than `reach` lies within `reach` of it in x.
fn stretch_near(a: DVec2, b: DVec2, y: f64, reach: f64) -> Option<(f64, f64)> {
    let (ylo, yhi) = (y - reach, y + reach);
    if a.y.max(b.y) < ylo || a.y.min(b.y) > yhi {
        return None;
    }
    if a.y == b.y {
        return Some((a.x.min(b.x), a.x.max(b.x)));
    }
    let at = |yy: f64| {
        let s = ((yy - a.y) / (b.y - a.y)).clamp(0.0, 1.0);
        a.x + s * (b.x - a.x)
    };
    let (x1, x2) = (at(ylo), at(yhi));
    Some((x1.min(x2), x1.max(x2)))
}

impl SheetState {
    fn add_edge(&mut self, e: Edge) {
        let b = bucket_of(e.t);
        self.index[b].push(self.edges.len(), &e);
        // (N_BUCKETS is at most 256, asserted where it is set.)
        let edge = GridEdge {
            index: self.edges.len() as u32,
            bucket: b as u8,
        };
        self.grid.add(edge, e.bbox());
        self.edges.push(e);
    }

    /// The direction buckets that may hold an edge within LEAN_SINE of anti-parallel to a
    /// direction whose reverse is in bucket `k`.
    fn lean_span(k: usize) -> impl Iterator<Item = usize> {
        let first = Self::lean_first(k);
        (first..=first + 2 * LEAN_BUCKETS).map(|b| if b < N_BUCKETS { b } else { b - N_BUCKETS })
    }

    /// The first bucket of [`SheetState::lean_span`]`(k)`.
    fn lean_first(k: usize) -> usize {
        (k + N_BUCKETS - LEAN_BUCKETS) % N_BUCKETS
    }

    /// Obstacle edges within LEAN_SINE of anti-parallel to the unit direction `t` with an index
    /// from `from` on (and some more: every such edge of the direction buckets that may hold
    /// one), given `k`, the direction bucket of −`t`.
    fn antiparallel_from(
        &self,
        k: usize,
        t: DVec2,
        from: usize,
    ) -> impl Iterator<Item = (usize, &Edge)> + '_ {
        Self::lean_span(k)
            .flat_map(move |b| {
                self.index[b]
                    .from(from)
                    .iter()
                    .map(|&i| (i, &self.edges[i]))
            })
            .filter(move |(_, f)| f.t.dot(t) < 0.0)
    }

    /// Visits the edges [`SheetState::antiparallel_from`] gives from 0 whose box meets the box
    /// `lo`–`hi`, in the same order, with their indices.
    fn visit_antiparallel_near(
        &self,
        k: usize,
        t: DVec2,
        (lo, hi): (DVec2, DVec2),
        mut visit: impl FnMut(usize, &Edge),
    ) {
        let cells = self.grid.span(lo, hi);
        if EdgeGrid::is_small(&cells) {
            let mut hits = Hits::default();
            if self.antiparallel_in_grid(k, t, (lo, hi), cells, &mut hits) {
                for &(_, i) in hits.as_slice() {
                    visit(i as usize, &self.edges[i as usize]);
                }
                return;
            }
        }
        for b in Self::lean_span(k) {
            self.index[b].visit_near(lo, hi, |i, _| {
                let f = &self.edges[i];
                if f.t.dot(t) < 0.0 {
                    visit(i, f);
                }
            });
        }
    }

    /// Puts in `hits` [`SheetState::visit_antiparallel_near`]'s edges found through the grid's
    /// `cells`, as (place of the bucket in the span, index) in order; false if they are more
    /// than EDGE_HITS.
    fn antiparallel_in_grid(
        &self,
        k: usize,
        t: DVec2,
        (lo, hi): (DVec2, DVec2),
        cells: CellSpan,
        hits: &mut Hits,
    ) -> bool {
        let first = Self::lean_first(k);
        let mut full = false;
        self.grid.visit(cells, |GridEdge { index, bucket }| {
            let b = usize::from(bucket) + N_BUCKETS - first;
            let at = if b >= N_BUCKETS { b - N_BUCKETS } else { b };
            if at > 2 * LEAN_BUCKETS {
                return;
            }
            let f = &self.edges[index as usize];
            if meets(f.bbox(), (lo, hi)) && f.t.dot(t) < 0.0 {
                full |= !hits.push((at as u32, index));
            }
        });
        hits.sort_dedup();
        !full
    }

    /// The bounding box of the obstacle edges from index `from` on, if there are any.
    fn box_from(&self, from: usize) -> Option<(DVec2, DVec2)> {
        self.edges
            .get(from..)?
            .iter()
            .map(Edge::bbox)
            .reduce(|(a, b), (lo, hi)| (a.min(lo), b.max(hi)))
    }
}

/// What placing a part does to a live candidate (see [`Solver::refresh`]).
#[derive(Debug, Clone, Copy)]
enum Effect {
    /// Its type has no copies left, or it died before.
    Gone,
    /// Nothing: a bottom-left search (it stands for its type anywhere on the sheet), or a pose
    /// too far from the part to collide with it or touch it.
    Untouched,
    /// The part does not touch it, so its value stands; `near`: it may collide with it.
    Current { near: bool },
    /// The part touches it or leans on it: its value changes.
    Touched { near: bool },
}

/// See [`Solver::touch`].
#[derive(Debug, Clone, Copy, Default)]
struct Touch {
    length: f64,
    full: f64,
    locked: bool,
}

/// See [`Solver::contact`].
enum Contact {
    /// Along the obstacle edge within the touching band, over this length.
    Along(f64),
    /// Leaning on it, this length weighted by the gap.
    Leaning(f64),
    /// Neither.
    Apart,
}

/// A candidate of the greedy construction.
#[derive(Debug, Clone, Copy)]
struct Cand {
    value: f64,
    part: usize,
    orient: usize,
    translation: DVec2,
    kind: CandKind,
    /// Found by (or standing for) the part's bottom-left search: when it stops being free, the
    /// search runs again.
    from_fallback: bool,
    /// The number of obstacle edges on the sheet when `value` was set: the edges added since
    /// are those that may have changed it.
    valued_with: usize,
}

impl Cand {
    /// An unscored, unchecked dock of `part` in orientation `orient` at `translation`.
    fn dock(
        part: usize,
        orient: usize,
        translation: DVec2,
        slide: DVec2,
        max_slide: f64,
        exact: bool,
    ) -> Self {
        Cand {
            value: 0.0,
            part,
            orient,
            translation,
            kind: CandKind::Dock {
                slide,
                max_slide,
                exact,
            },
            from_fallback: false,
            valued_with: 0,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum CandKind {
    /// Docked to an obstacle edge with direction `slide`; not collision-checked yet. Only an
    /// `exact` dock (every edge along a parallel obstacle edge) is slid or jiggled free when it
    /// collides: a leaning one that collides has a third part in its wedge and is dropped, which
    /// keeps the collision tests few where leaning docks are many.
    Dock {
        slide: DVec2,
        max_slide: f64,
        exact: bool,
    },
    /// The bottom-left search of the part, not run yet.
    Fallback,
    /// Checked: free at `translation`.
    Free,
    /// Was free, but a part has been placed near it since: free if it still does not collide.
    Recheck,
}

/// Heap key: value, then the earlier candidate (deterministic ties).
struct Key(f64, std::cmp::Reverse<usize>);
impl PartialEq for Key {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == std::cmp::Ordering::Equal
    }
}
impl Eq for Key {}
impl PartialOrd for Key {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Key {
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        self.0.total_cmp(&o.0).then(self.1.cmp(&o.1))
    }
}

/// The candidates waiting to be tried, best first: a heap, and before it the entries a
/// look-ahead took from it, still in order. Popping takes the better of the two fronts, so the
/// order is the heap's alone; putting the look-ahead's entries back costs nothing.
#[derive(Default)]
struct Queue {
    heap: BinaryHeap<Key>,
    front: VecDeque<Key>,
}

impl Queue {
    fn push(&mut self, key: Key) {
        self.heap.push(key);
    }

    fn pop(&mut self) -> Option<Key> {
        match (self.front.front(), self.heap.peek()) {
            (Some(f), Some(h)) if h > f => self.heap.pop(),
            (Some(_), _) => self.front.pop_front(),
            (None, _) => self.heap.pop(),
        }
    }

    /// Empties the queue, keeping its buffers.
    fn clear(&mut self) {
        self.heap.clear();
        self.front.clear();
    }

    /// The number of entries, dead ones included.
    fn len(&self) -> usize {
        self.heap.len() + self.front.len()
    }

    /// Keeps only the entries of the candidates `keep` holds.
    fn retain(&mut self, keep: impl Fn(usize) -> bool) {
        self.heap.retain(|k| keep(k.1 .0));
        self.front.retain(|k| keep(k.1 .0));
    }

    /// Puts back entries just taken by [`Queue::pop`], in the order they were taken.
    fn unpop(&mut self, taken: Vec<Key>) {
        for key in taken.into_iter().rev() {
            self.front.push_front(key);
        }
    }
}

/// A live candidate's entry in [`Pool::live`].
#[derive(Clone, Copy)]
struct Live {
    /// Its index in the pool's candidates.
    index: usize,
    part: usize,
    reach: (DVec2, DVec2),
}

/// The candidates of one fill: every one made so far (by index), whether each is still alive,
/// the entries of those alive (and some that died since), and their queue.
#[derive(Default)]
struct Pool {
    cands: Vec<Cand>,
    alive: Vec<bool>,
    /// The live candidates, each with its part type and the box a new part must meet to change
    /// anything about it (see [`Solver::reach_of`]): a scan of them after a placement reads
    /// little of most.
    live: Vec<Live>,
    queue: Queue,
}

impl Pool {
    /// Empties the pool, keeping its buffers.
    fn clear(&mut self) {
        self.cands.clear();
        self.alive.clear();
        self.live.clear();
        self.queue.clear();
    }

    /// Adds a live candidate of `solver`'s, queued by its value.
    fn push(&mut self, c: Cand, solver: &Solver) {
        let i = self.cands.len();
        self.queue.push(Key(c.value, std::cmp::Reverse(i)));
        self.live.push(Live {
            index: i,
            part: c.part,
            reach: solver.reach_of(&c),
        });
        self.cands.push(c);
        self.alive.push(true);
    }
}

struct Solver<'a> {
    problem: &'a Problem,
    parts: Vec<PartData>,
    bins: Vec<BinData>,
    rng: Rng,
    /// The cell size of the sheets' [`EdgeGrid`]s.
    edge_cell: f64,
    /// Matches of a part edge up to which [`Slots`] scans them: [`SLOTS_SCANNED`]; the tests
    /// set it to compare the search with the scan.
    slots_scanned: usize,
    /// The candidates' buffers, kept from fill to fill: a fill of a large job makes millions
    /// of candidates, and fresh buffers per sheet would be zeroed and copied as they grow;
    /// kept, they cost their peak size in memory for the solver's life.
    pool: Pool,
    /// When the time limit runs out: a fill stops placing then, leaving the rest unplaced.
    deadline: Option<Instant>,
}

fn ext_shape_of(poly: &[DVec2]) -> ExtShape {
    ExtShape::SimplePolygon(jagua_rs::io::ext_repr::ExtSPolygon(
        poly.iter().map(|p| (p.x as f32, p.y as f32)).collect(),
    ))
}

impl<'a> Solver<'a> {
    fn new(problem: &'a Problem, seed: u64) -> Result<Self, SetupError> {
        // Parts grown here are imported as they are; the bins, and a part whose growth
        // fails, get jagua-rs's own offset by half the separation.
        let grown_importer = Importer::new(
            CDEConfig {
                item_surrogate_config: SURROGATE,
            },
            None,
            None,
        );
        let importer = grown_importer
            .with_min_item_separation(problem.separation as f32)
            .map_err(|e| SetupError::Bin {
                bin: 0,
                why: e.to_string(),
            })?;
        // Importing a part (its inflated shape and what jagua-rs derives from it) is the slow
        // part of the setup: the parts are imported in parallel, and the first error in part
        // order is the one reported.
        let parts = problem
            .parts
            .par_iter()
            .enumerate()
            .map(|(i, p)| {
                // Each part is grown by half the separation here, its corners by a few chords
                // (see `geometry::inflated`), and given to jagua-rs as it is; only a part whose
                // growth is not one polygon is left to jagua-rs's buffer, a chord every 0.1 rad.
                // The collision tests' cost follows the parts' edge counts, so a few chords
                // per corner (a regular hexagon: 24 edges, against 66 from the buffer) keep
                // them cheap at a slightly larger grown outline.
                let grown = super::geometry::inflated(&p.shape, problem.separation / 2.0);
                let ext = ExtItem {
                    id: i as u64,
                    orientation: ExtOrientation {
                        rotation: ExtRotation::Continuous {},
                        reflection_axes: vec![],
                    },
                    shape: ext_shape_of(grown.as_deref().unwrap_or(&p.shape)),
                    min_quality: None,
                };
                let by = if grown.is_some() {
                    &grown_importer
                } else {
                    &importer
                };
                let item = by.import_item(&ext, i).map_err(|e| SetupError::Part {
                    part: i,
                    why: format!("{e:#}"),
                })?;
                Ok(PartData::new(item, p))
            })
            .collect::<Vec<Result<PartData, SetupError>>>()
            .into_iter()
            .collect::<Result<Vec<_>, _>>()?;
        let mut bins = Vec::with_capacity(problem.bins.len());
        for (i, b) in problem.bins.iter().enumerate() {
            let container = importer
                .import_container(&ExtContainer {
                    id: i as u64,
                    shape: b.shape.clone(),
                    zones: vec![],
                })
                .map_err(|e| SetupError::Bin {
                    bin: i,
                    why: format!("{e:#}"),
                })?;
            let outline = super::geometry::ccw(super::shape::shape_outline(&b.shape));
            let (lo, hi) = bbox(&outline);
            let sep = DVec2::splat(problem.separation);
            // The outer ring clockwise and the holes counter-clockwise: outward = into the bin.
            let mut rings = vec![outline.into_iter().rev().collect::<Vec<_>>()];
            rings.extend(
                super::shape::shape_holes(&b.shape)
                    .into_iter()
                    .map(super::geometry::ccw),
            );
            let walls = rings
                .iter()
                .flat_map(|r| (0..r.len()).filter_map(|i| Edge::new(r[i], r[(i + 1) % r.len()])))
                .collect();
            bins.push(BinData {
                container,
                lo: lo + sep,
                hi: hi - sep,
                walls,
            });
        }
        let mut diagonals: Vec<f64> = parts
            .iter()
            .map(|p| p.oriented[0].0.distance(p.oriented[0].1))
            .collect();
        diagonals.sort_by(f64::total_cmp);
        let median = diagonals.get(diagonals.len() / 2).copied().unwrap_or(0.0);
        let mut solver = Solver {
            problem,
            parts,
            bins,
            edge_cell: EDGE_CELL_PER_PART * median,
            rng: Rng(seed),
            pool: Pool::default(),
            deadline: None,
            slots_scanned: SLOTS_SCANNED,
        };
        // The jiggle of `settle` moves a part by up to its band; the clearance covers the
        // rounding of jagua-rs's f32 (1e-7 of the sheet, the clearance at least 2e-5 of it).
        for p in 0..solver.parts.len() {
            let (lo, hi) = solver.parts[p].oriented[0];
            solver.parts[p].band =
                (TOUCH_BAND * problem.clearance).max(TOUCH_REL * lo.distance(hi));
            solver.parts[p].touch_gaps = (0..solver.parts[p].polys.len())
                .map(|oi| solver.gaps_of(p, oi))
                .collect();
            let shrink = solver.band(p) + problem.clearance;
            let part = &mut solver.parts[p];
            part.core = core_of(part.item.shape_cd().surrogate(), shrink);
            part.core_probes = problem.parts[p]
                .orientations
                .iter()
                .map(|o| {
                    let centres = part.core.iter().flat_map(|c| pole_centres(c, o, part.pre));
                    centres.collect()
                })
                .collect();
        }
        Ok(solver)
    }

    fn empty_sheet(&self, bin: usize) -> SheetState {
        let mut sheet = SheetState {
            bin,
            layout: JLayout::new(self.bins[bin].container.clone()),
            placed: Vec::new(),
            boxes: Vec::new(),
            first_edges: Vec::new(),
            area: 0.0,
            edges: Vec::new(),
            index: vec![Bucket::default(); N_BUCKETS],
            grid: EdgeGrid::new(self.bins[bin].lo, self.bins[bin].hi, self.edge_cell),
            cover: Cover::new(self.bins[bin].lo, self.bins[bin].hi),
            docks_tried: vec![0; self.parts.len()],
            anchors_tried: vec![None; self.parts.len()],
        };
        for &w in &self.bins[bin].walls {
            sheet.add_edge(w);
        }
        sheet
    }

    /// The jagua-rs transformation of part `part` at `pose`.
    fn d_transf(&self, part: usize, pose: &Pose) -> DTransformation {
        let pre = self.parts[part].pre;
        let t = pose.translation - pose.linear(pre);
        DTransformation::new(
            pose.rotation_deg.to_radians() as f32,
            (t.x as f32, t.y as f32),
        )
        .with_reflection(pose.mirrored)
    }

    /// Whether `part` at `pose` stays clear of the sheet's border and its placed parts: its
    /// fail-fast poles first (a hit proves a collision), then its polygon.
    fn is_free(&self, sheet: &SheetState, part: usize, pose: &Pose) -> bool {
        let t = self.d_transf(part, pose).compose();
        let cd = self.parts[part].item.shape_cd();
        let cde = sheet.layout.cde();
        if cde.detect_surrogate_collision(cd.surrogate(), &t, &NoFilter) {
            return false;
        }
        !cde.detect_poly_collision(&cd.transform_clone(&t), &NoFilter)
    }

    /// [`Solver::is_free`] at the pose of `part` oriented `oi` at translation `t`, where a pole
    /// centre or a corner in a cell wholly inside a placed part proves the collision first
    /// (most collision tests end there, before any edge is tested).
    fn is_free_at(&self, sheet: &SheetState, part: usize, oi: usize, t: DVec2) -> bool {
        if self.parts[part].probes[oi]
            .iter()
            .any(|&c| sheet.cover.holds(c + t))
        {
            return false;
        }
        self.is_free(sheet, part, &self.pose_of(part, oi, t))
    }

    /// Whether `part` oriented `oi` at translation `t` collides even shrunk by its band (a pole
    /// of its core collides): then it collides at every pose moved by at most the band from
    /// there. A core pole's centre in a covered cell proves it before jagua-rs is asked.
    fn collides_deeply(&self, sheet: &SheetState, part: usize, oi: usize, t: DVec2) -> bool {
        self.covers_core(sheet, part, oi, t)
            || self.core_collides(sheet, part, &self.pose_of(part, oi, t))
    }

    /// Whether a pole centre of `part`'s core, oriented `oi` at translation `t`, lies in a
    /// covered cell: the cheap half of [`Solver::collides_deeply`].
    fn covers_core(&self, sheet: &SheetState, part: usize, oi: usize, t: DVec2) -> bool {
        self.parts[part].core_probes[oi]
            .iter()
            .any(|&c| sheet.cover.holds(c + t))
    }

    /// Whether a pole of `part`'s core collides at `pose`, by jagua-rs's test.
    fn core_collides(&self, sheet: &SheetState, part: usize, pose: &Pose) -> bool {
        self.parts[part].core.as_ref().is_some_and(|core| {
            let t = self.d_transf(part, pose).compose();
            sheet
                .layout
                .cde()
                .detect_surrogate_collision(core, &t, &NoFilter)
        })
    }

    /// Pushes a free pose along `dir` (a unit axis, negative) as far as it stays free.
    fn push(&self, sheet: &SheetState, part: usize, pose: Pose, dir: DVec2, room: f64) -> Pose {
        let eps = self.problem.clearance;
        if room <= eps {
            return pose;
        }
        let at = |d: f64| Pose {
            translation: pose.translation + dir * d,
            ..pose
        };
        if self.is_free(sheet, part, &at(room)) {
            return at(room);
        }
        let (mut free, mut hit) = (0.0, room);
        while hit - free > eps {
            let mid = 0.5 * (free + hit);
            if self.is_free(sheet, part, &at(mid)) {
                free = mid;
            } else {
                hit = mid;
            }
        }
        at(free)
    }

    /// The best bottom-left free pose of `part` on `sheet`, if any: (score, orientation, pose).
    /// The anchors (random ones included) are drawn first, in order, and then checked and pushed
    /// in parallel; the result does not depend on the thread count.
    fn best_pose(&mut self, sheet: &SheetState, part: usize) -> Option<(f64, usize, Pose)> {
        let anchors = self.anchors(sheet, part);
        let this = &*self;
        let mut starts: Vec<(usize, Pose)> = Vec::new();
        for (oi, anchors) in anchors {
            let (lo, hi) = this.parts[part].oriented[oi];
            let mut free: Vec<(f64, Pose)> = anchors
                .par_iter()
                .with_min_len(ANCHOR_CHUNK)
                .filter_map(|&a| {
                    let pose = this.pose_of(part, oi, a - lo);
                    this.is_free(sheet, part, &pose)
                        .then(|| (score(&pose, lo, hi), pose))
                })
                .collect();
            free.sort_by(|a, b| a.0.total_cmp(&b.0));
            free.dedup_by(|a, b| {
                a.1.translation.distance(b.1.translation) < this.problem.clearance
            });
            starts.extend(free.iter().take(PUSHED_CANDIDATES).map(|&(_, p)| (oi, p)));
        }
        let pushed: Vec<(f64, usize, Pose)> = starts
            .par_iter()
            .map(|&(oi, start)| {
                let pose = this.pushed_bottom_left(sheet, part, oi, start);
                let (lo, hi) = this.parts[part].oriented[oi];
                (score(&pose, lo, hi), oi, pose)
            })
            .collect();
        pushed.into_iter().fold(None, |best, (s, oi, pose)| {
            if best.is_none_or(|(b, _, _)| s < b) {
                Some((s, oi, pose))
            } else {
                best
            }
        })
    }

    /// The anchors of the bottom-left search for each orientation of `part` that fits the
    /// sheet: candidate places of its oriented bounding box's lower-left corner (the sheet's
    /// corner, beside and above each placed part's box, and RANDOM_CANDIDATES seeded samples),
    /// those that keep the box on the sheet. After a search of the part found none free on the
    /// sheet, only the fixed anchors of the boxes placed since are kept (see
    /// `SheetState::anchors_tried`); the random ones are still drawn, and dropped.
    fn anchors(&mut self, sheet: &SheetState, part: usize) -> Vec<(usize, Vec<DVec2>)> {
        let bin = &self.bins[sheet.bin];
        let (ulo, uhi) = (bin.lo, bin.hi);
        let gap = self.problem.separation + 2.0 * self.problem.clearance;
        let mut all = Vec::new();
        for oi in 0..self.problem.parts[part].orientations.len() {
            let (lo, hi) = self.parts[part].oriented[oi];
            let size = hi - lo;
            if size.x > uhi.x - ulo.x || size.y > uhi.y - ulo.y {
                continue;
            }
            let tried = sheet.anchors_tried[part];
            let mut anchors = if tried.is_some() { vec![] } else { vec![ulo] };
            for &(a, b) in &sheet.boxes[tried.unwrap_or(0)..] {
                anchors.push(DVec2::new(b.x + gap, a.y));
                anchors.push(DVec2::new(a.x, b.y + gap));
                anchors.push(DVec2::new(b.x + gap, ulo.y));
                anchors.push(DVec2::new(ulo.x, b.y + gap));
            }
            for _ in 0..RANDOM_CANDIDATES {
                let a = DVec2::new(
                    ulo.x + self.rng.unit() * (uhi.x - ulo.x - size.x),
                    ulo.y + self.rng.unit() * (uhi.y - ulo.y - size.y),
                );
                if tried.is_none() {
                    anchors.push(a);
                }
            }
            anchors.retain(|a| a.x + size.x <= uhi.x && a.y + size.y <= uhi.y);
            all.push((oi, anchors));
        }
        all
    }

    /// A free pose pushed down and then left, as far as it stays free, for up to PUSH_ROUNDS
    /// rounds or until it no longer moves.
    fn pushed_bottom_left(&self, sheet: &SheetState, part: usize, oi: usize, start: Pose) -> Pose {
        let ulo = self.bins[sheet.bin].lo;
        let lo = self.parts[part].oriented[oi].0;
        let mut pose = start;
        for _ in 0..PUSH_ROUNDS {
            let before = pose.translation;
            let room_y = pose.translation.y + lo.y - ulo.y;
            pose = self.push(sheet, part, pose, DVec2::NEG_Y, room_y);
            let room_x = pose.translation.x + lo.x - ulo.x;
            pose = self.push(sheet, part, pose, DVec2::NEG_X, room_x);
            if pose.translation.distance(before) <= self.problem.clearance {
                break;
            }
        }
        pose
    }

    fn place(&self, sheet: &mut SheetState, part: usize, copy: usize, oi: usize, pose: Pose) {
        let d = self.d_transf(part, &pose);
        sheet.layout.place_item(&self.parts[part].item, d);
        let (lo, hi) = self.parts[part].oriented[oi];
        sheet
            .boxes
            .push((lo + pose.translation, hi + pose.translation));
        sheet.first_edges.push(sheet.edges.len());
        let poly = &self.parts[part].polys[oi];
        for i in 0..poly.len() {
            let t = pose.translation;
            if let Some(e) = Edge::new(poly[i] + t, poly[(i + 1) % poly.len()] + t) {
                sheet.add_edge(e);
            }
        }
        let placed: Vec<DVec2> = poly.iter().map(|&p| p + pose.translation).collect();
        sheet.cover.add(&placed);
        sheet.placed.push(Placed {
            part,
            copy,
            orientation: oi,
            pose,
        });
        sheet.area += self.parts[part].area;
    }

    fn pose_of(&self, part: usize, oi: usize, translation: DVec2) -> Pose {
        self.problem.parts[part].orientations[oi].at(translation)
    }

    /// The touching band of a part beyond the separation: TOUCH_BAND clearances, or
    /// TOUCH_REL of the part's size if that is more.
    fn band(&self, part: usize) -> f64 {
        self.parts[part].band
    }

    /// Whether obstacle edge `f` and part edge `e` are anti-parallel enough to touch along
    /// their length.
    fn parallel(&self, e: &Edge, f: &Edge) -> bool {
        e.t.perp_dot(f.t).abs() * e.len.min(f.len) <= DOCK_DRIFT * self.problem.clearance
    }

    /// Whether part edge `e` leans on the anti-parallel obstacle edge `f` (see LEAN_SINE).
    fn leans(e: &Edge, f: &Edge) -> bool {
        e.t.perp_dot(f.t).abs() <= LEAN_SINE
    }

    /// The box of the translations t = `base` + s · f.t (`base` on f's normal) at which part
    /// edge `e` [`runs_along`] obstacle edge `f`, grown by the clearance to hold such a t
    /// computed with rounding.
    fn run_along(&self, e: &Edge, f: &Edge, base: DVec2) -> (DVec2, DVec2) {
        let along = |x: DVec2| (x - f.a).dot(f.t);
        let (u, w) = (along(e.a).min(along(e.b())), along(e.a).max(along(e.b())));
        let (p, q) = (base - f.t * w, base + f.t * (f.len - u));
        let c = DVec2::splat(self.problem.clearance);
        (p.min(q) - c, p.max(q) + c)
    }

    /// How the part edge `e`, from `p` to `q` (placed), touches the obstacle edge `f`, given the
    /// gaps (dmin, dmax, lean gap) of [`Solver::touch`].
    fn contact(
        &self,
        (p, q): (DVec2, DVec2),
        e: &Edge,
        f: &Edge,
        (dmin, dmax, lean_gap): (f64, f64, f64),
    ) -> Contact {
        if !Self::leans(e, f) {
            return Contact::Apart;
        }
        let n = f.normal();
        let (d1, d2) = ((p - f.a).dot(n), (q - f.a).dot(n));
        // Wholly behind f's line, or beyond both the band and the leaning gaps: neither
        // touching nor leaning (most of the sheet's edges, skipped before the rest).
        let near = d1.min(d2);
        if d1.max(d2) < dmin || (near > dmax && near >= dmin + lean_gap) {
            return Contact::Apart;
        }
        let (s1, s2) = ((p - f.a).dot(f.t), (q - f.a).dot(f.t));
        if self.parallel(e, f) && d1.min(d2) >= dmin && d1.max(d2) <= dmax {
            let lo = s1.min(s2).max(0.0);
            let hi = s1.max(s2).min(f.len);
            return if hi > lo {
                Contact::Along(hi - lo)
            } else {
                Contact::Apart
            };
        }
        // Leaning: the part of e beside f, at gaps from ga to gb.
        if s1 == s2 {
            return Contact::Apart;
        }
        let u = |s: f64| ((s - s1) / (s2 - s1)).clamp(0.0, 1.0);
        let (u1, u2) = (u(0.0), u(f.len));
        let (u1, u2) = (u1.min(u2), u1.max(u2));
        if u2 <= u1 {
            return Contact::Apart;
        }
        let (ga, gb) = (d1 + u1 * (d2 - d1), d1 + u2 * (d2 - d1));
        Contact::Leaning((u2 - u1) * e.len * lean_weight(ga, gb, dmin, lean_gap))
    }

    /// The gaps at which an obstacle edge touches `part` oriented `oi` (dmin, dmax, leaning
    /// gap; see [`Solver::contact`]) and the reach beyond which it adds nothing to the touching.
    fn touch_gaps(&self, part: usize, oi: usize) -> ((f64, f64, f64), f64) {
        self.parts[part].touch_gaps[oi]
    }

    /// [`Solver::touch_gaps`], computed from the part's band.
    fn gaps_of(&self, part: usize, oi: usize) -> ((f64, f64, f64), f64) {
        let c = self.problem.clearance;
        let (dmin, dmax) = (
            self.problem.separation - c,
            self.problem.separation + self.band(part),
        );
        let (blo, bhi) = self.parts[part].oriented[oi];
        let lean_gap = LEAN_GAP_REL * blo.distance(bhi);
        // An obstacle edge adds to the touching only where a point of the part's edge lies
        // beside it (its projection on the edge's segment) at a gap from dmin to the band or
        // the leaning gap: within `reach` of the segment. The clearance covers rounding.
        let reach = dmin.abs().max(dmax).max((dmin + lean_gap).abs()) + c;
        ((dmin, dmax, lean_gap), reach)
    }

    /// How the part (oriented `oi`, at `t`) runs along the obstacle edges within the touching
    /// band: the touching length, the length of its edges touched over their whole length, and
    /// whether those fully touched edges run in two directions (the pose is locked, as a jigsaw
    /// piece between its neighbours or in a corner).
    fn touch(&self, sheet: &SheetState, part: usize, oi: usize, t: DVec2) -> Touch {
        let (gaps, reach) = self.touch_gaps(part, oi);
        let poly = &self.parts[part].polys[oi];
        let mut out = Touch::default();
        let mut first_full: Option<DVec2> = None;
        for i in 0..poly.len() {
            let (p, q) = (poly[i] + t, poly[(i + 1) % poly.len()] + t);
            let Some(e) = Edge::new(p, q) else { continue };
            let (mut along, mut leaning) = (0.0, 0.0);
            let k = self.parts[part].reversed_buckets[oi][i];
            let (lo, hi) = (p.min(q) - reach, p.max(q) + reach);
            sheet.visit_antiparallel_near(k, e.t, (lo, hi), |_, f| {
                match self.contact((p, q), &e, f, gaps) {
                    Contact::Along(l) => along += l,
                    Contact::Leaning(l) => leaning += l,
                    Contact::Apart => {}
                }
            });
            out.length += (along + leaning).min(e.len);
            if along >= e.len * (1.0 - FULL_TOUCH) {
                out.full += e.len;
                match first_full {
                    None => first_full = Some(e.t),
                    Some(d) if d.perp_dot(e.t).abs() > LOCK_SINE => out.locked = true,
                    Some(_) => {}
                }
            }
        }
        out
    }

    /// Whether an edge of the parts placed since the sheet had `from` obstacle edges touches the
    /// part (oriented `oi`, at `t`) or leans on it. If none does, the pose's value is what it was
    /// then, bit for bit: the other edges are visited in the same order, and an edge adds to the
    /// sums of [`Solver::touch`] only where [`Solver::contact`] finds it touching or leaning,
    /// within the touching reach of the part.
    fn touched_from(
        &self,
        sheet: &SheetState,
        part: usize,
        oi: usize,
        t: DVec2,
        from: usize,
    ) -> bool {
        let (gaps, reach) = self.touch_gaps(part, oi);
        let (lo, hi) = self.parts[part].oriented[oi];
        let (lo, hi) = (lo + t - reach, hi + t + reach);
        let poly = &self.parts[part].polys[oi];
        let first = sheet.first_edges.partition_point(|&e| e < from);
        (first..sheet.placed.len())
            .filter(|&k| meets(sheet.boxes[k], (lo, hi)))
            .any(|k| {
                let end = sheet.first_edges.get(k + 1).copied();
                let edges = &sheet.edges[sheet.first_edges[k]..end.unwrap_or(sheet.edges.len())];
                (0..poly.len()).any(|i| {
                    let (p, q) = (poly[i] + t, poly[(i + 1) % poly.len()] + t);
                    // (As in `touch`: an edge farther than the reach from part k adds nothing.)
                    if !meets((p.min(q) - reach, p.max(q) + reach), sheet.boxes[k]) {
                        return false;
                    }
                    let Some(e) = Edge::new(p, q) else {
                        return false;
                    };
                    // All of them, not only those of the anti-parallel buckets touch visits: the
                    // others do not lean on e.
                    edges.iter().any(|f| {
                        f.t.dot(e.t) < 0.0
                            && !matches!(self.contact((p, q), &e, f, gaps), Contact::Apart)
                    })
                })
            })
    }

    /// The greedy value of a pose: the touching fractions, the lock bonus, the area weight and
    /// the bottom-left tie-break.
    fn value(&self, sheet: &SheetState, part: usize, oi: usize, t: DVec2, base: f64) -> f64 {
        let bin = &self.bins[sheet.bin];
        let hi = self.parts[part].oriented[oi].1 + t;
        let span = (bin.hi - bin.lo).x + (bin.hi - bin.lo).y;
        let bl = (hi.x + hi.y - bin.lo.x - bin.lo.y) / span.max(f64::MIN_POSITIVE);
        let touch = self.touch(sheet, part, oi, t);
        let per = self.parts[part].perimeter;
        touch.length / per
            + FULL_WEIGHT * touch.full / per
            + if touch.locked { LOCK_WEIGHT } else { 0.0 }
            + base
            - BOTTOM_LEFT_WEIGHT * bl
    }

    /// Docking translations of `part` in orientation `oi`: each of its edges laid along an
    /// anti-parallel obstacle edge at the docking distance, one end at either end of it. Only
    /// docks that use an obstacle edge with index ≥ `new_from` (added since the last call).
    fn docks(&self, sheet: &SheetState, part: usize, oi: usize, new_from: usize) -> Vec<Cand> {
        let bin = &self.bins[sheet.bin];
        let (lo, hi) = self.parts[part].oriented[oi];
        let d = self.problem.separation + DOCK_SLACK * self.problem.clearance;
        let poly = &self.parts[part].polys[oi];
        let mut out = Vec::new();
        for i in 0..poly.len() {
            let (p, q) = (poly[i], poly[(i + 1) % poly.len()]);
            let Some(e) = Edge::new(p, q) else { continue };
            let kb = self.parts[part].reversed_buckets[oi][i];
            for (_, f) in sheet.antiparallel_from(kb, e.t, new_from) {
                if !Self::leans(&e, f) {
                    continue;
                }
                let n = f.normal();
                // One end of e at the docking distance from f's end; a leaning e moved out so
                // that its nearer end keeps the docking distance from f's line.
                let out_of = |t: DVec2| {
                    let near = (p + t - f.a).dot(n).min((q + t - f.a).dot(n));
                    t + n * (d - near).max(0.0)
                };
                for (t, slide) in [
                    (out_of(f.a + n * d - q), f.t),
                    (out_of(f.b() + n * d - p), -f.t),
                ] {
                    if (lo + t).cmplt(bin.lo).any() || (hi + t).cmpgt(bin.hi).any() {
                        continue;
                    }
                    let dock =
                        Cand::dock(part, oi, t, slide, e.len.min(f.len), self.parallel(&e, f));
                    if self.worth_keeping(sheet, &dock) {
                        out.push(dock);
                    }
                }
            }
        }
        // Locked docks: two non-parallel edges of the part laid along two obstacle edges at
        // once — at a vertex (a corner of the bin, the notch between placed parts) or apart (a
        // panel between a neighbour's slanted edge and the far wall, as in a zigzag of panels
        // wider than half the sheet).
        // Each uses an obstacle edge from `new_from` on. At the dock, a point of each of the two
        // part edges lies beside its obstacle edge, at most d + LEAN_SINE · its length from it
        // (its nearer end at d; the edges lean by LEAN_SINE at most), and the two points are
        // within the part's diameter of each other. So both obstacle edges lie within `reach`
        // of the new edges' box (the clearance covers rounding).
        let edges: Vec<Edge> = (0..poly.len())
            .filter_map(|i| Edge::new(poly[i], poly[(i + 1) % poly.len()]))
            .collect();
        let (Some((new_lo, new_hi)), Some(longest)) = (
            sheet.box_from(new_from),
            edges.iter().map(|e| e.len).max_by(f64::total_cmp),
        ) else {
            return dedup_docks(out, self.problem.clearance);
        };
        let reach = lo.distance(hi) + 2.0 * d + 2.0 * LEAN_SINE * longest + self.problem.clearance;
        let near_new = (new_lo - reach, new_hi + reach);
        // Per part edge: the obstacle edges it leans on near the new ones, each with its normal,
        // the offset r of the part's translation along that normal at which the part edge's
        // nearer end is at the docking distance (n · t = r), and its slots: the translations
        // on that line at which the part edge runs along it inside the bin. A pair of them
        // docks only where their slots meet.
        let near = |e: &Edge, n: DVec2| n.dot(e.a).min(n.dot(e.b()));
        // The translations that keep the part inside the bin, as the test below makes it.
        let c = DVec2::splat(self.problem.clearance);
        let inside = (bin.lo - lo - c, bin.hi - hi + c);
        let matches: Vec<Vec<Match>> = edges
            .iter()
            .map(|e| {
                let mut m = Vec::new();
                sheet.visit_antiparallel_near(bucket_of(-e.t), e.t, near_new, |k, f| {
                    if !Self::leans(e, f) {
                        return;
                    }
                    let n = f.normal();
                    let r = n.dot(f.a) + d - near(e, n);
                    let slots = clip(self.run_along(e, f, n * r), inside);
                    if let Some(slots) = slots {
                        m.push(Match {
                            k,
                            f: *f,
                            slots,
                            n,
                            r,
                        });
                    }
                });
                m
            })
            .collect();
        let new_matches: Vec<Vec<Match>> = matches
            .iter()
            .map(|m| m.iter().filter(|m| m.k >= new_from).copied().collect())
            .collect();
        let (all, new): (Vec<Slots>, Vec<Slots>) = (
            (matches.iter())
                .map(|m| Slots::new(m, c.x, self.slots_scanned))
                .collect(),
            (new_matches.iter())
                .map(|m| Slots::new(m, c.x, self.slots_scanned))
                .collect(),
        );
        let mut hits = SlotsFound::default();
        let (mut cursors_all, mut cursors_new) = (Vec::new(), Vec::new());
        // A part edge's matches pair in order of their slots' low x when some partners are
        // searched, so that their cursors move forward. (The deduplication goes by the docks'
        // translations; the order they are made in only breaks exact ties.)
        let searched: Vec<bool> = (0..edges.len())
            .map(|j| all[j].searched() || new[j].searched())
            .collect();
        let mut by_x = Vec::new();
        for i in 0..edges.len() {
            let sorted = searched[i + 1..].contains(&true);
            if sorted {
                by_x.clear();
                by_x.extend(0..matches[i].len());
                by_x.sort_unstable_by(|&a, &b| {
                    let x = |k: usize| matches[i][k].slots.0.x;
                    x(a).total_cmp(&x(b)).then(a.cmp(&b))
                });
            }
            for j in i + 1..edges.len() {
                let (e1, e2) = (&edges[i], &edges[j]);
                if e1.t.perp_dot(e2.t).abs() <= LOCK_SINE {
                    continue;
                }
                all[j].restart(&mut cursors_all);
                new[j].restart(&mut cursors_new);
                for n in 0..matches[i].len() {
                    let m1 = &matches[i][if sorted { by_x[n] } else { n }];
                    // At least one of the two obstacle edges new: an old one pairs only with
                    // the new ones (in the same order).
                    let (partners, cursors) = if m1.k < new_from {
                        (&new[j], &mut cursors_new)
                    } else {
                        (&all[j], &mut cursors_all)
                    };
                    // The dock is a translation both edges run along their obstacle edges at.
                    for m2 in partners.around(m1.slots, cursors, &mut hits) {
                        let dock = self.locked_dock(part, oi, (e1, m1), (e2, m2), bin);
                        if let Some(dock) = dock.filter(|c| self.worth_keeping(sheet, c)) {
                            out.push(dock);
                        }
                    }
                }
            }
        }
        dedup_docks(out, self.problem.clearance)
    }

    /// The locked dock of part edges `e1` and `e2` along the obstacle edges of matches `m1` and
    /// `m2`, if their slots meet, the obstacle edges are not parallel, the part lies in the bin
    /// there and both edges run along their obstacle edges.
    fn locked_dock(
        &self,
        part: usize,
        oi: usize,
        (e1, m1): (&Edge, &Match),
        (e2, m2): (&Edge, &Match),
        bin: &BinData,
    ) -> Option<Cand> {
        if !meets(m1.slots, m2.slots) {
            return None;
        }
        let (n1, n2) = (m1.n, m2.n);
        let det = n1.perp_dot(n2);
        if det.abs() <= LOCK_SINE {
            return None;
        }
        // The nearer end of each edge at the docking distance from its obstacle edge's line:
        // n1 · (x1 + t) = n1 · f1.a + d, and so for n2.
        let (r1, r2) = (m1.r, m2.r);
        let t = DVec2::new(r1 * n2.y - r2 * n1.y, n1.x * r2 - n2.x * r1) / det;
        let (lo, hi) = self.parts[part].oriented[oi];
        if (lo + t).cmplt(bin.lo).any() || (hi + t).cmpgt(bin.hi).any() {
            return None;
        }
        // Both edges must actually run along their obstacle edges.
        if !runs_along(e1, &m1.f, t) || !runs_along(e2, &m2.f, t) {
            return None;
        }
        let parallel = self.parallel(e1, &m1.f) && self.parallel(e2, &m2.f);
        Some(Cand::dock(part, oi, t, DVec2::ZERO, 0.0, parallel))
    }

    /// A free translation at or near a docked one: as docked, or slid along the docking edge
    /// (both ways, doubling) and refined by bisection.
    fn settle(
        &self,
        sheet: &SheetState,
        part: usize,
        oi: usize,
        t: DVec2,
        slide: DVec2,
        max_slide: f64,
    ) -> Option<DVec2> {
        let free = |t: DVec2| self.is_free_at(sheet, part, oi, t);
        if free(t) {
            return Some(t);
        }
        let mut step = self.first_slide();
        let mut last = 0.0;
        for _ in 0..SLIDE_STEPS {
            if step > max_slide {
                break;
            }
            for dir in [slide, -slide] {
                if free(t + dir * step) {
                    let (mut bad, mut good) = (last, step);
                    for _ in 0..SLIDE_REFINE {
                        let mid = 0.5 * (bad + good);
                        if free(t + dir * mid) {
                            good = mid;
                        } else {
                            bad = mid;
                        }
                    }
                    return Some(t + dir * good);
                }
            }
            last = step;
            step *= 2.0;
        }
        // Jiggle: the nearest free pose in a few directions, up to the touching band; none if
        // the part collides at t even shrunk by the band (almost every dock that slides nowhere
        // free: on the 280 panels of a large saddle roof, 1.6M of them, 172 of which jiggled
        // free).
        if self.collides_deeply(sheet, part, oi, t) {
            return None;
        }
        let band = self.band(part);
        let mut step = self.problem.clearance;
        while step <= band {
            for k in 0..JIGGLE_DIRECTIONS {
                let a = std::f64::consts::TAU * k as f64 / JIGGLE_DIRECTIONS as f64;
                let u = t + DVec2::from_angle(a) * step;
                if free(u) {
                    return Some(u);
                }
            }
            step *= 2.0;
        }
        None
    }

    /// The first step of a dock's slide in [`Solver::settle`]: a dock that may slide less does
    /// not slide.
    fn first_slide(&self) -> f64 {
        self.problem.separation.max(self.problem.clearance)
    }

    /// Whether the check of dock `c` must fail: it collides deeply (see
    /// [`Solver::collides_deeply`]) and does not slide, being leaning or locked. Placing parts
    /// only adds obstacles, so it fails on the sheet from now on.
    fn hopeless(&self, sheet: &SheetState, c: &Cand) -> bool {
        self.stays_put(c) && self.collides_deeply(sheet, c.part, c.orient, c.translation)
    }

    /// Whether `c` is a dock that does not slide, being leaning or locked (or too short to):
    /// its check tests it where it is, and the jiggle near it.
    fn stays_put(&self, c: &Cand) -> bool {
        let CandKind::Dock {
            max_slide, exact, ..
        } = c.kind
        else {
            return false;
        };
        !exact || max_slide < self.first_slide()
    }

    /// Whether dock `c` is worth keeping: one that does not slide and whose core lies in a
    /// placed part is hopeless, on its sheet from now on, and is dropped when made, before the
    /// docks are deduplicated and the rest of the deep test is asked. Most docks of a type
    /// admitted to a crowded sheet lie on its parts, so this cheap test spares most of them
    /// the deduplication and the deep test.
    fn worth_keeping(&self, sheet: &SheetState, c: &Cand) -> bool {
        !(self.stays_put(c) && self.covers_core(sheet, c.part, c.orient, c.translation))
    }

    /// The free pose a docked or re-checked candidate settles at (orientation, translation), or
    /// `None` if it collides: a pure function of the sheet and the candidate.
    fn check(&self, sheet: &SheetState, c: &Cand) -> Option<(usize, DVec2)> {
        let t = match c.kind {
            CandKind::Dock {
                slide,
                max_slide,
                exact: true,
            } => self.settle(sheet, c.part, c.orient, c.translation, slide, max_slide),
            CandKind::Dock { .. } | CandKind::Recheck => self
                .is_free_at(sheet, c.part, c.orient, c.translation)
                .then_some(c.translation),
            CandKind::Free | CandKind::Fallback => None,
        };
        t.map(|t| (c.orient, t))
    }

    /// Up to LOOK_AHEAD − 1 of the live docked or re-checked candidates next in `queue`, best
    /// first, stopping at one of another kind; the queue is left as it was, but for dead entries
    /// dropped from its top (the search skips those anyway).
    fn look_ahead(
        &self,
        queue: &mut Queue,
        cands: &[Cand],
        alive: &[bool],
        count: &[usize],
    ) -> Vec<usize> {
        let mut next = Vec::new();
        let mut popped = Vec::new();
        while next.len() + 1 < LOOK_AHEAD {
            let Some(key) = queue.pop() else { break };
            let j = key.1 .0;
            if !alive[j] {
                continue;
            }
            let c = &cands[j];
            popped.push(key);
            if count[c.part] == 0 || !matches!(c.kind, CandKind::Recheck | CandKind::Dock { .. }) {
                break;
            }
            next.push(j);
        }
        queue.unpop(popped);
        next
    }

    /// The docks of each of `types` (part type, `new_from`) in every orientation against the
    /// obstacle edges from its `new_from` on, valued, in the order [`Solver::docks`] lists
    /// them. With `precheck`, those that settle nowhere free now are dropped before they are
    /// valued: placing parts only adds obstacles, so their check when popped would fail too, and
    /// the search goes on exactly as if they had been queued. The types are worked on in
    /// parallel, and so are their orientations, the checks and the values of one type's docks;
    /// the result does not depend on the thread count.
    fn valued_docks(
        &self,
        sheet: &SheetState,
        types: &[(usize, usize)],
        bias: &[f64],
        base: &(impl Fn(&Self, usize) -> f64 + Sync),
        precheck: bool,
    ) -> Vec<Vec<Cand>> {
        types
            .par_iter()
            .map(|&(p, new_from)| {
                let mut docks: Vec<Cand> = (0..self.problem.parts[p].orientations.len())
                    .into_par_iter()
                    .flat_map_iter(|oi| self.docks(sheet, p, oi, new_from))
                    .collect();
                docks = if precheck {
                    docks
                        .into_par_iter()
                        .filter(|c| self.check(sheet, c).is_some())
                        .collect()
                } else {
                    docks
                        .into_par_iter()
                        .with_min_len(VALUE_CHUNK)
                        .filter(|c| !self.hopeless(sheet, c))
                        .collect()
                };
                self.revalue(sheet, &mut docks, bias, base);
                docks
            })
            .collect()
    }

    /// Sets each candidate's value on `sheet` (scaled by its type's `bias`), in parallel.
    fn revalue<'c>(
        &self,
        sheet: &SheetState,
        cands: impl IntoParallelIterator<Item = &'c mut Cand, Iter: IndexedParallelIterator>,
        bias: &[f64],
        base: &(impl Fn(&Self, usize) -> f64 + Sync),
    ) {
        cands
            .into_par_iter()
            .with_min_len(VALUE_CHUNK)
            .for_each(|c| {
                c.value = bias[c.part]
                    * self.value(sheet, c.part, c.orient, c.translation, base(self, c.part));
                c.valued_with = sheet.edges.len();
            });
    }

    /// Fills `sheet` greedily from `left`: at each step the free pose of highest value over the
    /// part types in the window (docked candidates, and each part's bottom-left pose), until
    /// none fits. `bias` scales each part type's values.
    ///
    /// The candidates are kept from step to step: placing a part only adds obstacles, so a
    /// candidate that collided stays dropped, docks are generated only against the new part's
    /// edges, only the candidates near enough to the new part to collide are re-checked, and
    /// those within its touching reach re-valued if a part placed since their value was set
    /// touches them (their touching grows; see [`Solver::refresh`]). The window holds
    /// the GREEDY_WINDOW largest part types left that may still fit this sheet; a type leaves it
    /// when its copies are placed or its bottom-left search finds no room, and the next largest
    /// type enters.
    fn fill(&mut self, sheet: &mut SheetState, left: &mut Vec<(usize, usize)>, bias: &[f64]) {
        // A type admitted while the sheet holds parts docks against all of their edges, and
        // most of those docks collide: an unchanged sheet an improvement step offers the
        // removed parts is mostly full, and a type that enters the window late in a fill
        // finds its sheet crowded. They are checked as they are made and only the free ones
        // valued (see `valued_docks`): the same layout, without valuing docks that collide.
        self.fill_checking(sheet, left, bias, true);
    }

    /// [`Solver::fill`], checking the docks of a type it admits while the sheet holds parts as
    /// they are made when `precheck` is set (the same placements either way).
    fn fill_checking(
        &mut self,
        sheet: &mut SheetState,
        left: &mut Vec<(usize, usize)>,
        bias: &[f64],
        precheck: bool,
    ) {
        let mut pool = std::mem::take(&mut self.pool);
        pool.clear();
        self.fill_from(sheet, left, bias, precheck, &mut pool);
        self.pool = pool;
    }

    /// [`Solver::fill_checking`] with the candidates in `pool` (empty).
    fn fill_from(
        &mut self,
        sheet: &mut SheetState,
        left: &mut Vec<(usize, usize)>,
        bias: &[f64],
        precheck: bool,
        pool: &mut Pool,
    ) {
        let n = self.problem.parts.len();
        let mut count = vec![0usize; n];
        for &(p, _) in left.iter() {
            count[p] += 1;
        }
        let mut order: Vec<usize> = (0..n).filter(|&p| count[p] > 0).collect();
        order.sort_by(|&a, &b| {
            self.parts[b]
                .area
                .total_cmp(&self.parts[a].area)
                .then(a.cmp(&b))
        });
        let Some(&first) = order.first() else { return };
        let max_area = self.parts[first].area;
        // Admission order: a spread of sizes first (every k-th type by area, so that small
        // parts are at hand to fill the room the large ones leave), then by area.
        if order.len() > GREEDY_WINDOW {
            let spread = GREEDY_WINDOW / 2;
            let mut taken = vec![false; order.len()];
            let mut admit: Vec<usize> = Vec::with_capacity(order.len());
            for j in 0..spread {
                let k = j * order.len() / spread;
                if !taken[k] {
                    taken[k] = true;
                    admit.push(order[k]);
                }
            }
            admit.extend((0..order.len()).filter(|&k| !taken[k]).map(|k| order[k]));
            order = admit;
        }
        let base = |s: &Self, p: usize| AREA_WEIGHT * s.parts[p].area / max_area;
        let mut next = 0;
        let mut in_window = 0;
        let mut active = vec![false; n];
        // Per type: the docks made so far in this fill use the obstacle edges below this.
        let mut made_to = vec![0usize; n];
        let fallback = |s: &Self, p: usize| Cand {
            value: bias[p] * (base(s, p) - BOTTOM_LEFT_WEIGHT),
            part: p,
            orient: 0,
            translation: DVec2::ZERO,
            kind: CandKind::Fallback,
            from_fallback: true,
            valued_with: 0,
        };
        loop {
            if self.deadline.is_some_and(|d| Instant::now() >= d) {
                return;
            }
            // Admit the next types into the window.
            let mut admitted = Vec::new();
            while in_window < GREEDY_WINDOW && next < order.len() {
                let p = order[next];
                next += 1;
                active[p] = true;
                in_window += 1;
                admitted.push(p);
            }
            // Each type's docks from the edges its earlier fills of this sheet have not tried.
            let from: Vec<(usize, usize)> = admitted
                .iter()
                .map(|&p| (p, sheet.docks_tried[p]))
                .collect();
            let crowded = precheck && !sheet.placed.is_empty();
            let valued = self.valued_docks(sheet, &from, bias, &base, crowded);
            for &p in &admitted {
                made_to[p] = sheet.edges.len();
            }
            for (&p, docks) in admitted.iter().zip(valued) {
                for c in docks {
                    pool.push(c, self);
                }
                pool.push(fallback(self, p), self);
            }
            let mut chosen = None;
            let mut admit = false;
            // Checks of the candidates next in line, made beside the one popped (the sheet does
            // not change until a part is placed): (candidate, result).
            let mut ahead: Vec<(usize, Option<(usize, DVec2)>)> = Vec::new();
            while let Some(Key(_, std::cmp::Reverse(i))) = pool.queue.pop() {
                if !pool.alive[i] {
                    continue;
                }
                pool.alive[i] = false;
                let c = pool.cands[i];
                if count[c.part] == 0 {
                    continue;
                }
                let b = base(self, c.part);
                let checked = if matches!(c.kind, CandKind::Recheck | CandKind::Dock { .. }) {
                    match ahead.iter().position(|&(j, _)| j == i) {
                        Some(k) => ahead.swap_remove(k).1,
                        None => {
                            let next =
                                self.look_ahead(&mut pool.queue, &pool.cands, &pool.alive, &count);
                            let mut batch: Vec<(usize, Option<(usize, DVec2)>)> =
                                std::iter::once(i).chain(next).map(|j| (j, None)).collect();
                            batch
                                .par_iter_mut()
                                .for_each(|(j, r)| *r = self.check(sheet, &pool.cands[*j]));
                            let first = batch.swap_remove(0).1;
                            ahead.extend(batch);
                            first
                        }
                    }
                } else {
                    None
                };
                let settled = match c.kind {
                    CandKind::Free => {
                        chosen = Some(c);
                        break;
                    }
                    CandKind::Recheck => {
                        if checked.is_some() {
                            chosen = Some(c);
                            break;
                        }
                        if c.from_fallback && active[c.part] {
                            pool.push(fallback(self, c.part), self);
                        }
                        None
                    }
                    CandKind::Dock { .. } => checked,
                    CandKind::Fallback => match self.best_pose(sheet, c.part) {
                        Some((_, oi, pose)) => Some((oi, pose.translation)),
                        None => {
                            sheet.anchors_tried[c.part] = Some(sheet.boxes.len());
                            // No room left for it on this sheet: the next type takes its slot.
                            if active[c.part] {
                                active[c.part] = false;
                                in_window -= 1;
                                if next < order.len() {
                                    admit = true;
                                    break;
                                }
                            }
                            None
                        }
                    },
                };
                if let Some((oi, t)) = settled {
                    let v = bias[c.part] * self.value(sheet, c.part, oi, t, b);
                    let free = Cand {
                        value: v,
                        orient: oi,
                        translation: t,
                        kind: CandKind::Free,
                        valued_with: sheet.edges.len(),
                        ..c
                    };
                    pool.push(free, self);
                }
            }
            if admit {
                continue;
            }
            let Some(c) = chosen else {
                // Every candidate was popped: each type with copies left has tried all the docks
                // made for it, and they settle nowhere free.
                for p in (0..n).filter(|&p| count[p] > 0) {
                    sheet.docks_tried[p] = sheet.docks_tried[p].max(made_to[p]);
                }
                return;
            };
            let Some(k) = left.iter().position(|&(p, _)| p == c.part) else {
                return;
            };
            let (part, copy) = left.remove(k);
            count[part] -= 1;
            if count[part] == 0 && active[part] {
                active[part] = false;
                in_window -= 1;
            } else if count[part] > 0 {
                // The next copy may take the same pose's neighbourhood again.
                if c.from_fallback {
                    pool.push(fallback(self, part), self);
                }
            }
            let pose = self.pose_of(part, c.orient, c.translation);
            let e0 = sheet.edges.len();
            self.place(sheet, part, copy, c.orient, pose);
            self.refresh(sheet, pool, &count, bias, &base);
            // Docks against the new part's edges.
            let window: Vec<(usize, usize)> =
                (0..n).filter(|&p| active[p]).map(|p| (p, e0)).collect();
            for &(p, _) in &window {
                made_to[p] = sheet.edges.len();
            }
            for c in self
                .valued_docks(sheet, &window, bias, &base, false)
                .into_iter()
                .flatten()
            {
                pool.push(c, self);
            }
        }
    }

    /// Brings the pool up to date after a part was placed on `sheet` (its last): drops the
    /// candidates of types with no copies left; marks those near enough to collide with it (a
    /// dock as far as it may slide), a free one to be re-checked; and gives every candidate
    /// that a part placed since its value was set touches or leans on its new value, in a new
    /// entry (the others keep theirs, and their place in the queue). Every live candidate's
    /// value is then the one [`Solver::value`] gives it on the sheet.
    fn refresh(
        &self,
        sheet: &SheetState,
        pool: &mut Pool,
        count: &[usize],
        bias: &[f64],
        base: &(impl Fn(&Self, usize) -> f64 + Sync),
    ) {
        let now = sheet.edges.len();
        let Pool {
            cands, alive, live, ..
        } = pool;
        let placed = *sheet.boxes.last().expect("a part was placed");
        // What the new part does to each live candidate, found in parallel (the list is long:
        // hundreds of thousands on large jobs); the changes are then made in the list's order.
        // Those out of its reach are untouched, or gone, without a look at the candidate.
        let effects: Vec<Effect> = live
            .par_iter()
            .with_min_len(VALUE_CHUNK)
            .map(
                |&Live {
                     index: i,
                     part,
                     reach,
                 }| {
                    if !alive[i] || count[part] == 0 {
                        Effect::Gone
                    } else if !meets(reach, placed) {
                        Effect::Untouched
                    } else {
                        self.effect(sheet, &cands[i], alive[i], count)
                    }
                },
            )
            .collect();
        let (mut near, mut leaned): (Vec<Cand>, Vec<Cand>) = (Vec::new(), Vec::new());
        let mut effect = effects.into_iter();
        live.retain(|&Live { index: i, .. }| {
            let c = &mut cands[i];
            let (recheck, touched) = match effect.next() {
                Some(Effect::Untouched) | None => return true,
                Some(Effect::Gone) => {
                    alive[i] = false;
                    return false;
                }
                Some(Effect::Current { near }) => (near, false),
                Some(Effect::Touched { near }) => (near, true),
            };
            if recheck && c.kind == CandKind::Free {
                c.kind = CandKind::Recheck;
            }
            if !touched {
                c.valued_with = now;
                return true;
            }
            // Its value changes, and so does its place in the queue.
            alive[i] = false;
            if recheck { &mut near } else { &mut leaned }.push(*c);
            false
        });
        self.revalue(sheet, &mut near, bias, base);
        self.revalue(sheet, &mut leaned, bias, base);
        for c in near.into_iter().chain(leaned) {
            pool.push(c, self);
        }
        // Every entry left alive is in `live`: the dead ones are dropped from the queue once
        // they are most of it (the order it pops in is the same).
        if pool.queue.len() > 2 * pool.live.len() + COMPACT_MIN {
            let alive = &pool.alive;
            pool.queue.retain(|i| alive[i]);
        }
    }

    /// What placing the sheet's last part does to candidate `c` (see [`Solver::refresh`]).
    fn effect(&self, sheet: &SheetState, c: &Cand, alive: bool, count: &[usize]) -> Effect {
        if !alive || count[c.part] == 0 {
            return Effect::Gone;
        }
        if c.kind == CandKind::Fallback {
            return Effect::Untouched;
        }
        let placed = *sheet.boxes.last().expect("a part was placed");
        let within = |r: f64| meets(self.grown(c, r), placed);
        let (collide, touch) = self.reaches(c);
        // Near: it may collide with the part (a dock as far as it may slide). Farther, only
        // within the touching reach may the part touch it or lean on it.
        let near = within(collide);
        if !near && !within(touch) {
            return Effect::Untouched;
        }
        if self.touched_from(sheet, c.part, c.orient, c.translation, c.valued_with) {
            Effect::Touched { near }
        } else {
            Effect::Current { near }
        }
    }

    /// How far from candidate `c` a new part may collide with it (a dock as far as it may
    /// slide), and how far it may touch it.
    fn reaches(&self, c: &Cand) -> (f64, f64) {
        let reach = self.problem.separation + self.band(c.part) + self.problem.clearance;
        let slack = match c.kind {
            CandKind::Dock { max_slide, .. } => max_slide,
            _ => 0.0,
        };
        (reach + slack, self.touch_gaps(c.part, c.orient).1)
    }

    /// The box of candidate `c`'s part at its pose, grown by `r`.
    fn grown(&self, c: &Cand, r: f64) -> (DVec2, DVec2) {
        let (lo, hi) = self.parts[c.part].oriented[c.orient];
        let r = DVec2::splat(r);
        (lo + c.translation - r, hi + c.translation + r)
    }

    /// The box a new part's box must meet to change anything about candidate `c` (see
    /// [`Solver::effect`]): its box grown by the larger of its reaches, which holds the box
    /// grown by the other, rounded as it is; none for a bottom-left fallback, which no new
    /// part changes.
    fn reach_of(&self, c: &Cand) -> (DVec2, DVec2) {
        if c.kind == CandKind::Fallback {
            return (DVec2::INFINITY, DVec2::NEG_INFINITY);
        }
        let (collide, touch) = self.reaches(c);
        self.grown(c, collide.max(touch))
    }

    /// Fills `sheets` in order with the copies, then opens new ones from the stock in `used`
    /// (the first bin type, in order, that takes a copy). Returns the copies that found no place.
    fn insert(
        &mut self,
        sheets: &mut Vec<SheetState>,
        used: &mut [usize],
        copies: &[(usize, usize)],
        bias: &[f64],
    ) -> Vec<(usize, usize)> {
        let mut left = copies.to_vec();
        for sheet in sheets.iter_mut() {
            if left.is_empty() {
                break;
            }
            self.fill(sheet, &mut left, bias);
        }
        let mut opened = false;
        'open: while !left.is_empty() {
            for (bin, n_used) in used.iter_mut().enumerate() {
                if *n_used >= self.problem.bins[bin].stock {
                    continue;
                }
                let mut sheet = self.empty_sheet(bin);
                let before = left.len();
                self.fill(&mut sheet, &mut left, bias);
                if left.len() < before {
                    *n_used += 1;
                    sheets.push(sheet);
                    opened = true;
                    continue 'open;
                }
            }
            break;
        }
        if opened && left.is_empty() {
            self.shrink_last(sheets, used, bias);
        }
        left
    }

    /// Moves the copies on the last sheet onto a sheet of the smallest stock size with less area
    /// that takes them all, if there is one in stock. The sizes are opened in order, the largest
    /// first, so the last sheet holds only what the others left, often a small part of it.
    fn shrink_last(&mut self, sheets: &mut [SheetState], used: &mut [usize], bias: &[f64]) {
        let Some(last) = sheets.last_mut() else {
            return;
        };
        let bins = &self.problem.bins;
        let mut smaller: Vec<usize> = (0..bins.len())
            .filter(|&b| {
                bins[b].area < bins[last.bin].area
                    && bins[b].area >= last.area
                    && used[b] < bins[b].stock
            })
            .collect();
        smaller.sort_by(|&a, &b| bins[a].area.total_cmp(&bins[b].area).then(a.cmp(&b)));
        let mut copies: Vec<(usize, usize)> =
            last.placed.iter().map(|p| (p.part, p.copy)).collect();
        self.largest_first(&mut copies);
        for bin in smaller {
            let mut sheet = self.empty_sheet(bin);
            let mut left = copies.clone();
            self.fill(&mut sheet, &mut left, bias);
            if left.is_empty() {
                used[last.bin] -= 1;
                used[bin] += 1;
                *last = sheet;
                return;
            }
        }
    }

    /// Sorts copies (part type, copy) by their type's area, the largest first, then by type
    /// and copy: the order the construction places them in.
    fn largest_first(&self, copies: &mut [(usize, usize)]) {
        copies.sort_by(|a, b| {
            self.parts[b.0]
                .area
                .total_cmp(&self.parts[a.0].area)
                .then(a.cmp(b))
        });
    }

    fn utilization(&self, s: &SheetState) -> f64 {
        s.area / self.problem.bins[s.bin].area
    }

    /// Lexicographic objective, smaller is better.
    fn objective(&self, sheets: &[SheetState], unplaced: usize) -> (usize, u64, usize, f64, f64) {
        let cost = sheets.iter().map(|s| self.problem.bins[s.bin].cost).sum();
        let area: f64 = sheets.iter().map(|s| self.problem.bins[s.bin].area).sum();
        let sq: f64 = sheets.iter().map(|s| self.utilization(s).powi(2)).sum();
        (unplaced, cost, sheets.len(), area, -sq)
    }
}

/// An obstacle edge `f` (index `k`) a part edge leans on, for the locked docks of
/// [`Solver::docks`]: its normal `n`, the `r` at which the part's translation t puts the part
/// edge's nearer end at the docking distance from f's line (n · t = r), and the box of the
/// translations on that line at which the part edge runs along f and the part lies in the bin.
#[derive(Clone, Copy)]
struct Match {
    k: usize,
    f: Edge,
    slots: (DVec2, DVec2),
    n: DVec2,
    r: f64,
}

/// The matches of one part edge, for finding those whose slots meet a box: scanned in order
/// when they are few, else sorted by their slots' low x in levels of width (up to the median,
/// twice that, four times, …), so that a box scans in each level only the slots that start
/// within that level's widest of it: the long slots (along the walls, the longest edges) do
/// not widen the search among the short ones. Crowded sheets need this: a type admitted to a
/// sheet of 250 small panels matches each of its edges with hundreds of obstacle edges, and
/// the pairs of them were most of the work of a 1,000-panel roof.
struct Slots<'m> {
    matches: &'m [Match],
    /// The levels that hold slots, narrowest first; none when the matches are few.
    levels: Vec<SlotLevel>,
}

/// One level of [`Slots`]: its slots by their low x (then index), side by side.
struct SlotLevel {
    /// The widest slot it may hold in x, grown by a margin for the rounding of the differences.
    widest: f64,
    /// The slots' low x, in order.
    xs: Vec<f64>,
    /// The slots, beside `xs`: a search scans them in a row, not through the matches.
    boxes: Vec<(DVec2, DVec2)>,
    /// The matches' indices, beside `xs`.
    indices: Vec<usize>,
}

/// Levels of [`Slots`] below the last, which holds whatever is wider.
const SLOT_LEVELS: u32 = 30;

/// The buffers [`Slots::around`] fills: indices found, and their matches.
type SlotsFound = (Vec<usize>, Vec<Match>);

impl<'m> Slots<'m> {
    /// The slots of `matches`, searched when there are more than `scanned` (margin: the
    /// rounding of the differences).
    fn new(matches: &'m [Match], margin: f64, scanned: usize) -> Self {
        let mut slots = Slots {
            matches,
            levels: Vec::new(),
        };
        if matches.len() <= scanned {
            return slots;
        }
        let width = |m: &Match| m.slots.1.x - m.slots.0.x;
        let mut widths: Vec<f64> = matches.iter().map(width).collect();
        let median = *widths
            .select_nth_unstable_by(matches.len() / 2, f64::total_cmp)
            .1;
        let base = median.max(margin);
        let cap = |level: u32| base * f64::from(1u32 << level);
        let mut levels: Vec<(f64, Vec<(f64, usize)>)> = Vec::new();
        for (k, m) in matches.iter().enumerate() {
            // (A slot wider than 2³⁰ medians, none on a sheet, goes in the last level.)
            let level = (0..SLOT_LEVELS)
                .find(|&l| width(m) <= cap(l))
                .unwrap_or(SLOT_LEVELS);
            let level = level as usize;
            if levels.len() <= level {
                levels.resize_with(level + 1, || (0.0, Vec::new()));
            }
            let widest = &mut levels[level].0;
            *widest = widest.max(cap(level as u32).max(width(m)) + margin);
            levels[level].1.push((m.slots.0.x, k));
        }
        for (widest, mut by_x) in levels.into_iter().filter(|(_, l)| !l.is_empty()) {
            by_x.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            slots.levels.push(SlotLevel {
                widest,
                xs: by_x.iter().map(|&(x, _)| x).collect(),
                boxes: by_x.iter().map(|&(_, k)| matches[k].slots).collect(),
                indices: by_x.iter().map(|&(_, k)| k).collect(),
            });
        }
        slots
    }

    /// Whether the slots are searched in levels (many), not scanned.
    fn searched(&self) -> bool {
        !self.levels.is_empty()
    }

    /// Sets `cursors` to the start of every level, for a run of [`Slots::around`] calls.
    fn restart(&self, cursors: &mut Vec<usize>) {
        cursors.clear();
        cursors.resize(self.levels.len(), 0);
    }

    /// The matches that may meet `b`, in order: all of them when they are few, else those whose
    /// slots meet it (copied into `found`). The caller tests each with [`meets`], as it does
    /// the few. The boxes of one run of calls after [`Slots::restart`] come in order of their
    /// low x: each level's `cursors` entry then only moves forward (by a galloping search),
    /// where two binary searches over the whole level per box would dominate the locked
    /// docks' pair search on large jobs.
    fn around<'s>(
        &'s self,
        b: (DVec2, DVec2),
        cursors: &mut [usize],
        found: &'s mut SlotsFound,
    ) -> &'s [Match] {
        if !self.searched() {
            return self.matches;
        }
        let (indices, hits) = found;
        indices.clear();
        for (level, from) in self.levels.iter().zip(cursors.iter_mut()) {
            // A slot meeting b starts at most its level's width before b does, and before b
            // ends.
            *from = gallop(&level.xs, *from, b.0.x - level.widest);
            let starting = level.xs[*from..].iter().take_while(|&&x| x <= b.1.x);
            let meeting = (*from..)
                .zip(starting)
                .filter(|&(r, _)| meets(level.boxes[r], b));
            indices.extend(meeting.map(|(r, _)| level.indices[r]));
        }
        indices.sort_unstable();
        hits.clear();
        hits.extend(indices.iter().map(|&k| self.matches[k]));
        hits
    }
}

/// The first place at or after `from` in the sorted `xs` whose value is not below `x`, found
/// by steps doubling from `from` and a binary search within the last: a cursor moving through
/// a sorted list pays for how far it moves, not for the list's length. `from` must be at most
/// that place.
fn gallop(xs: &[f64], from: usize, x: f64) -> usize {
    if xs.get(from).is_none_or(|&v| v >= x) {
        return from;
    }
    // xs[from + step / 2] < x throughout.
    let mut step = 1;
    while xs.get(from + step).is_some_and(|&v| v < x) {
        step *= 2;
    }
    let (below, end) = (from + step / 2, (from + step).min(xs.len()));
    below + 1 + xs[below + 1..end].partition_point(|&v| v < x)
}

/// Whether part edge `e`, moved by `t`, and obstacle edge `f` overlap in their projections
/// onto f.
fn runs_along(e: &Edge, f: &Edge, t: DVec2) -> bool {
    let (s1, s2) = ((e.a + t - f.a).dot(f.t), (e.b() + t - f.a).dot(f.t));
    s1.min(s2).max(0.0) < s1.max(s2).min(f.len)
}

/// The part of box `a` inside box `b`, if any (touching counts).
fn clip((alo, ahi): (DVec2, DVec2), (blo, bhi): (DVec2, DVec2)) -> Option<(DVec2, DVec2)> {
    let (lo, hi) = (alo.max(blo), ahi.min(bhi));
    lo.cmple(hi).all().then_some((lo, hi))
}

/// Docks that coincide (two edges giving the same pose, within the clearance `c`) are tried
/// once: in the order of their translations (x, then y, then the order they were made in), the
/// first of each run kept. A crowded sheet makes tens of thousands of docks at a type's
/// admission, so the sort moves small keys, not the candidates.
fn dedup_docks(out: Vec<Cand>, c: f64) -> Vec<Cand> {
    let mut keys: Vec<(u64, u64, usize)> = out
        .iter()
        .enumerate()
        .map(|(i, d)| (ordered(d.translation.x), ordered(d.translation.y), i))
        .collect();
    keys.sort_unstable();
    let mut kept: Vec<Cand> = Vec::with_capacity(keys.len());
    for &(_, _, i) in &keys {
        // The docks are in order of x, so most are farther than c in x alone from the last
        // kept: no distance needed (rounded, it is at least |dx|, which c far exceeds the
        // underflow of).
        let near = |k: &Cand| {
            let t = out[i].translation;
            t.x - k.translation.x < c && k.translation.distance(t) < c
        };
        if kept.last().is_some_and(near) {
            continue;
        }
        kept.push(out[i]);
    }
    kept
}

/// `x` as an unsigned key in the order of [`f64::total_cmp`]: negative numbers' bits reversed
/// below the positive ones'.
fn ordered(x: f64) -> u64 {
    let bits = x.to_bits();
    if bits >> 63 == 1 {
        !bits
    } else {
        bits | 1 << 63
    }
}

/// Runs `work` on a thread of rayon's pool. The search's parallel steps are many and short (a
/// batch of collision tests, the values of one type's docks): started from a worker, each is
/// shared with the other threads and the starting thread takes its part, instead of the pool
/// being woken from outside and the caller sleeping until the step is done.
fn in_pool<R: Send>(work: impl FnOnce() -> R + Send) -> R {
    rayon::scope(|_| work())
}

/// The mean touching weight of a leaning edge whose gap runs linearly from `ga` to `gb`: 1 at
/// the separation `dmin`, falling linearly to 0 at `dmin + width`, 0 below `dmin` (the pose
/// collides there).
fn lean_weight(ga: f64, gb: f64, dmin: f64, width: f64) -> f64 {
    // ∫ of the weight over the gap, from dmin: x − x²/(2·width) up to width, then width/2.
    let integral = |g: f64| {
        let x = (g - dmin).clamp(0.0, width);
        x - x * x / (2.0 * width)
    };
    let w = |g: f64| {
        if g < dmin {
            0.0
        } else {
            (1.0 - (g - dmin) / width).max(0.0)
        }
    };
    if ga.min(gb) < dmin || width <= 0.0 {
        return 0.0;
    }
    if (gb - ga).abs() <= f64::EPSILON * width {
        return w(ga);
    }
    (integral(gb) - integral(ga)) / (gb - ga)
}

/// Bottom-left score along the sheet's length: the part's right edge, then its top edge.
fn score(pose: &Pose, lo: DVec2, hi: DVec2) -> f64 {
    let right = pose.translation.x + hi.x;
    let top = pose.translation.y + hi.y;
    let _ = lo;
    right + top
}

fn better(a: (usize, u64, usize, f64, f64), b: (usize, u64, usize, f64, f64)) -> bool {
    // Strictly better by the lexicographic order; areas compared with a relative tolerance so
    // that float noise never decides.
    const REL: f64 = 1e-12;
    if a.0 != b.0 {
        return a.0 < b.0;
    }
    if a.1 != b.1 {
        return a.1 < b.1;
    }
    if a.2 != b.2 {
        return a.2 < b.2;
    }
    if (a.3 - b.3).abs() > REL * a.3.abs().max(1.0) {
        return a.3 < b.3;
    }
    a.4 < b.4 - REL
}

/// Solves `problem` (pure apart from the clock for the time cap).
pub fn solve(
    problem: &Problem,
    budget: Budget<'_>,
    progress: &dyn Fn(Progress),
) -> Result<Solved, SetupError> {
    let start = Instant::now();
    // The time limit bounds the whole search, the first layout's construction included.
    let deadline = Duration::try_from_secs_f64(budget.time_limit_s)
        .ok()
        .and_then(|d| start.checked_add(d));
    let (mut solver, fits_nowhere) = in_pool(|| {
        let mut solver = Solver::new(problem, budget.seed)?;
        // Which part types fit an empty bin at all.
        let mut fits_nowhere = Vec::new();
        for part in 0..problem.parts.len() {
            let fits = (0..solver.bins.len()).any(|b| {
                let sheet = solver.empty_sheet(b);
                solver.best_pose(&sheet, part).is_some()
            });
            if !fits {
                fits_nowhere.push(part);
            }
        }
        Ok::<_, SetupError>((solver, fits_nowhere))
    })?;
    solver.deadline = deadline;
    let mut copies: Vec<(usize, usize)> = problem
        .parts
        .iter()
        .enumerate()
        .filter(|(i, _)| !fits_nowhere.contains(i))
        .flat_map(|(i, p)| (0..p.demand).map(move |c| (i, c)))
        .collect();
    solver.largest_first(&mut copies);
    let mut used = vec![0usize; problem.bins.len()];
    let mut sheets = Vec::new();
    let unit_bias = vec![1.0; problem.parts.len()];
    let mut unplaced = in_pool(|| solver.insert(&mut sheets, &mut used, &copies, &unit_bias));
    let construction_cut = deadline.is_some_and(|d| Instant::now() >= d) && !unplaced.is_empty();
    let mut best = (sheets.clone(), unplaced.clone());
    let mut best_obj = solver.objective(&sheets, unplaced.len());
    let report = |it: usize, sheets: &[SheetState]| {
        let area: f64 = sheets.iter().map(|s| s.area).sum();
        let total: f64 = sheets.iter().map(|s| problem.bins[s.bin].area).sum();
        progress(Progress {
            elapsed_s: start.elapsed().as_secs_f64(),
            iteration: it,
            max_iterations: budget.max_iterations,
            sheets: sheets.len(),
            utilization: if total > 0.0 { area / total } else { 0.0 },
        });
    };
    report(0, &sheets);
    // Fewer sheets than Σ part area / the largest bin's area, or the problem's own bound, are
    // impossible: the search stops there (deterministically: it depends on the solution, not
    // the clock). The problem's bound counts every part, so it holds only if all can be placed.
    let total_area: f64 = copies.iter().map(|&(p, _)| solver.parts[p].area).sum();
    let largest = problem.bins.iter().map(|b| b.area).fold(0.0, f64::max);
    let area_bound = if largest > 0.0 {
        (total_area / largest).ceil() as usize
    } else {
        0
    };
    let lower_bound = if fits_nowhere.is_empty() {
        area_bound.max(problem.min_bins)
    } else {
        area_bound
    };
    let mut iterations = 0;
    let mut time_capped = construction_cut;
    let mut interrupted = false;
    while !construction_cut
        && iterations < budget.max_iterations
        && sheets.len() > 1
        && !(best.1.is_empty() && best.0.len() <= lower_bound)
    {
        if budget.interrupt.is_some_and(|i| i.load(Ordering::Relaxed)) {
            interrupted = true;
            break;
        }
        if start.elapsed().as_secs_f64() > budget.time_limit_s {
            time_capped = true;
            break;
        }
        iterations += 1;
        // The weakest sheet, and one or two others at random.
        let weakest = (0..sheets.len())
            .min_by(|&a, &b| {
                solver
                    .utilization(&sheets[a])
                    .total_cmp(&solver.utilization(&sheets[b]))
                    .then(b.cmp(&a))
            })
            .unwrap_or(0);
        let mut chosen = vec![weakest];
        let extra = 1 + solver.rng.below(2);
        for _ in 0..extra {
            let s = solver.rng.below(sheets.len());
            if !chosen.contains(&s) {
                chosen.push(s);
            }
        }
        let mut trial: Vec<SheetState> = Vec::with_capacity(sheets.len());
        let mut removed: Vec<(usize, usize)> = unplaced.clone();
        let mut trial_used = vec![0usize; problem.bins.len()];
        for (i, s) in sheets.iter().enumerate() {
            if chosen.contains(&i) {
                removed.extend(s.placed.iter().map(|p| (p.part, p.copy)));
            } else {
                trial_used[s.bin] += 1;
                trial.push(s.clone());
            }
        }
        // Reopen the chosen non-weakest sheets empty, so their parts have a home first.
        let mut reopened: Vec<SheetState> = Vec::new();
        for &c in &chosen[1..] {
            trial_used[sheets[c].bin] += 1;
            reopened.push(solver.empty_sheet(sheets[c].bin));
        }
        // Perturbed greedy values.
        let bias: Vec<f64> = (0..problem.parts.len())
            .map(|_| 1.0 + BIAS * (2.0 * solver.rng.unit() - 1.0))
            .collect();
        removed.sort_unstable();
        let mut pool: Vec<SheetState> = reopened;
        pool.append(&mut trial);
        let left = in_pool(|| solver.insert(&mut pool, &mut trial_used, &removed, &bias));
        pool.retain(|s| !s.placed.is_empty());
        let obj = solver.objective(&pool, left.len());
        let cur = solver.objective(&sheets, unplaced.len());
        if !better(cur, obj) {
            sheets = pool;
            unplaced = left;
            if better(obj, best_obj) {
                best_obj = obj;
                best = (sheets.clone(), unplaced.clone());
            }
        }
        report(iterations, &best.0);
    }
    let (mut sheets, unplaced) = best;
    sheets.sort_by(|a, b| solver.utilization(b).total_cmp(&solver.utilization(a)));
    let bins = sheets
        .iter()
        .map(|s| SolvedBin {
            bin: s.bin,
            placed: s.placed.clone(),
            utilization: solver.utilization(s),
        })
        .collect();
    Ok(Solved {
        bins,
        unplaced,
        fits_nowhere,
        iterations,
        time_capped,
        interrupted,
        construction_cut,
        time_s: start.elapsed().as_secs_f64(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nest::geometry::{boundary_distance, inside};
    use proptest::prelude::*;
    use std::cmp::Reverse;

    /// One step on the candidates' queue: push a value (many equal, so the index breaks ties),
    /// pop one, take up to n and put them back as the look-ahead does, or give up every
    /// candidate so far whose index is a multiple of n and drop them from the queue.
    #[derive(Debug, Clone)]
    enum Step {
        Push(i8),
        Pop,
        LookAhead(usize),
        GiveUp(usize),
    }

    fn step() -> impl Strategy<Value = Step> {
        prop_oneof![
            any::<i8>().prop_map(Step::Push),
            Just(Step::Pop),
            (1usize..6).prop_map(Step::LookAhead),
            (2usize..5).prop_map(Step::GiveUp),
        ]
    }

    /// A problem of `parts` (each in 0° and 180°) on 1000 × 600 bins, 2 mm apart.
    fn problem(parts: Vec<Vec<DVec2>>) -> Problem {
        let orientations = || {
            [0.0, 180.0]
                .map(|rotation_deg| Orientation {
                    rotation_deg,
                    mirrored: false,
                })
                .to_vec()
        };
        let bin = [(0.0, 0.0), (1000.0, 0.0), (1000.0, 600.0), (0.0, 600.0)].map(DVec2::from);
        Problem {
            parts: parts
                .into_iter()
                .map(|shape| PartType {
                    shape,
                    orientations: orientations(),
                    demand: 8,
                })
                .collect(),
            bins: vec![BinType {
                shape: ext_shape_of(&bin),
                stock: usize::MAX,
                cost: 1,
                area: 600_000.0,
            }],
            separation: 2.0,
            clearance: clearance(2.0, 1000.0),
            min_bins: 0,
        }
    }

    /// A solver of `problem` from `seed`, a sheet it filled from `copies` (unbiased), and the
    /// copies that did not fit.
    fn filled(
        problem: &Problem,
        seed: u64,
        mut copies: Vec<(usize, usize)>,
    ) -> (Solver<'_>, SheetState, Vec<(usize, usize)>) {
        let mut solver = Solver::new(problem, seed).expect("valid parts");
        let mut sheet = solver.empty_sheet(0);
        solver.fill(&mut sheet, &mut copies, &vec![1.0; problem.parts.len()]);
        (solver, sheet, copies)
    }

    /// `n` copies of each of the first six part types.
    fn six_times(n: usize) -> Vec<(usize, usize)> {
        (0..6).flat_map(|p| (0..n).map(move |c| (p, c))).collect()
    }

    /// `shapes` moved far from the origin, so that jagua-rs's centring moves them.
    fn far_from_the_origin(shapes: Vec<Vec<DVec2>>) -> Vec<Vec<DVec2>> {
        let far = DVec2::new(700.0, -400.0);
        shapes
            .into_iter()
            .map(|q| q.into_iter().map(|v| v + far).collect())
            .collect()
    }

    /// Convex pentagons of circumradius 40–160 mm, corners jittered, from `seed`.
    fn pentagons(seed: u64, n: usize) -> Vec<Vec<DVec2>> {
        let mut rng = Rng(seed);
        (0..n)
            .map(|_| {
                let r = 40.0 + 120.0 * rng.unit();
                (0..5)
                    .map(|k| {
                        let a = std::f64::consts::TAU * (k as f64 + 0.3 * rng.unit()) / 5.0;
                        DVec2::from_angle(a) * r
                    })
                    .collect()
            })
            .collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(12))]
        /// A fill of a sheet that earlier fills left full makes each type's docks only against
        /// the edges they have not tried, and checks them before valuing them; it places
        /// exactly what a fill that makes every dock again, or values them all, places, and
        /// draws the same random numbers. So does the first fill, checking the docks of the
        /// types it admits onto the sheet as it fills, or not.
        #[test]
        fn tried_docks_are_not_made_again(seed in any::<u64>()) {
            let problem = problem(pentagons(seed, 12));
            // How the fills run: checking the docks of the types admitted onto a sheet that
            // holds parts as they are made (as `fill` does) or not; the second one remembering
            // the first one's tried docks or forgetting them.
            let fill_twice = |forget: bool, precheck: bool| {
                let mut solver = Solver::new(&problem, seed).expect("valid parts");
                let mut sheet = solver.empty_sheet(0);
                let ones = vec![1.0; problem.parts.len()];
                // The large half first (more than one sheet holds, but for a few seeds of
                // small pentagons, which are rejected), then the rest with what did not fit,
                // under another bias.
                let mut left: Vec<(usize, usize)> =
                    (0..6).flat_map(|p| (0..8).map(move |c| (p, c))).collect();
                solver.fill_checking(&mut sheet, &mut left, &ones, precheck);
                let overfull = !left.is_empty();
                if forget {
                    sheet.docks_tried.iter_mut().for_each(|d| *d = 0);
                }
                left.extend((6..12).flat_map(|p| [(p, 0), (p, 1)]));
                let bias: Vec<f64> = (0..problem.parts.len())
                    .map(|p| 0.8 + 0.03 * p as f64)
                    .collect();
                solver.fill_checking(&mut sheet, &mut left, &bias, precheck);
                let placed: Vec<(usize, usize, [u64; 2])> = sheet
                    .placed
                    .iter()
                    .map(|p| (p.part, p.copy, p.pose.translation.to_array().map(f64::to_bits)))
                    .collect();
                (placed, left, solver.rng.0, overfull)
            };
            let remembered = fill_twice(false, true);
            // Only a first fill that leaves copies leaves tried docks to remember.
            prop_assume!(remembered.3);
            prop_assert_eq!(&remembered, &fill_twice(true, true));
            prop_assert_eq!(&remembered, &fill_twice(false, false));
        }
    }

    /// Seventeen 190 mm squares on 1000 × 600 sheets, 15 to a sheet: the two left over move to
    /// the smallest stock size that takes them both (500 × 600, not 600 × 600; 380 × 200 is too
    /// narrow for two), the next one up when that is out of stock, and stay where they are when
    /// no smaller size is left.
    #[test]
    fn the_last_sheet_moves_to_the_smallest_stock_size_that_takes_it() {
        let square = [(0.0, 0.0), (190.0, 0.0), (190.0, 190.0), (0.0, 190.0)];
        let mut problem = problem(vec![square.map(DVec2::from).to_vec()]);
        let large = problem.bins[0].clone();
        problem.bins = [
            (1000.0, 600.0),
            (600.0, 600.0),
            (500.0, 600.0),
            (380.0, 200.0),
        ]
        .map(|(w, h)| BinType {
            shape: ext_shape_of(&[(0.0, 0.0), (w, 0.0), (w, h), (0.0, h)].map(DVec2::from)),
            area: w * h,
            ..large.clone()
        })
        .to_vec();
        let copies: Vec<(usize, usize)> = (0..17).map(|c| (0, c)).collect();
        let nest = |problem: &Problem| {
            let mut solver = Solver::new(problem, 1).expect("valid parts");
            let (mut sheets, mut used) = (Vec::new(), vec![0; 4]);
            let left = solver.insert(&mut sheets, &mut used, &copies, &[1.0]);
            assert!(left.is_empty());
            let placed: Vec<(usize, usize)> =
                sheets.iter().map(|s| (s.bin, s.placed.len())).collect();
            (placed, used)
        };
        assert_eq!(nest(&problem), (vec![(0, 15), (2, 2)], vec![1, 0, 1, 0]));
        problem.bins[2].stock = 0;
        assert_eq!(nest(&problem), (vec![(0, 15), (1, 2)], vec![1, 1, 0, 0]));
        problem.bins[1].stock = 0;
        assert_eq!(nest(&problem), (vec![(0, 15), (0, 2)], vec![2, 0, 0, 0]));
    }

    /// A trapezoid between the sheet's left edge and a neighbour's slanted side, its part's
    /// width away (the zigzag of panels): the locked dock that lays its two sides along both is
    /// found from the neighbour's edges, exactly where both gaps are the docking distance, and
    /// it is free.
    #[test]
    fn a_part_locks_between_the_wall_and_a_slanted_neighbour() {
        let neighbour = [(300.0, 0.0), (600.0, 0.0), (600.0, 400.0), (200.0, 400.0)];
        let trapezoid = [(0.0, 0.0), (280.0, 0.0), (180.0, 400.0), (0.0, 400.0)];
        let problem = problem(vec![
            neighbour.map(DVec2::from).to_vec(),
            trapezoid.map(DVec2::from).to_vec(),
        ]);
        let solver = Solver::new(&problem, 1).expect("valid parts");
        let mut sheet = solver.empty_sheet(0);
        let up = DVec2::new(0.0, 100.0);
        solver.place(&mut sheet, 0, 0, 0, solver.pose_of(0, 0, up));
        let d = problem.separation + DOCK_SLACK * problem.clearance;
        // The slanted sides run 1 across per 4 up: the trapezoid's is 20 mm left of the
        // neighbour's at the same height, and moving up by y takes it y / 4 further left.
        let slant = DVec2::new(4.0, 1.0).normalize();
        let y = 4.0 * (20.0 - d - d / slant.x);
        let expected = DVec2::new(d, 100.0 + y);
        let locked: Vec<Cand> = solver
            .docks(&sheet, 1, 0, sheet.first_edges[0])
            .into_iter()
            .filter(|c| matches!(c.kind, CandKind::Dock { max_slide, .. } if max_slide == 0.0))
            .collect();
        let found = locked
            .iter()
            .find(|c| c.translation.distance(expected) < 1e-6)
            .unwrap_or_else(|| panic!("no locked dock at {expected}: {locked:?}"));
        assert!(solver.is_free(&sheet, 1, &solver.pose_of(1, 0, found.translation)));
    }

    proptest! {
        /// Entries a look-ahead took and put back wait in front of the heap, and the entries of
        /// candidates given up are dropped; the queue still pops exactly in the order a plain
        /// heap of the same pushes does, skipping those given up.
        #[test]
        fn the_queue_pops_in_heap_order(steps in prop::collection::vec(step(), 0..200)) {
            let mut queue = Queue::default();
            let mut heap = BinaryHeap::new();
            let mut alive: Vec<bool> = Vec::new();
            let live_pop = |heap: &mut BinaryHeap<Key>, alive: &[bool]| {
                std::iter::from_fn(|| heap.pop()).find(|k| alive[k.1 .0]).map(|k| k.1 .0)
            };
            for s in steps {
                match s {
                    Step::Push(v) => {
                        let next = alive.len();
                        queue.push(Key(f64::from(v), Reverse(next)));
                        heap.push(Key(f64::from(v), Reverse(next)));
                        alive.push(true);
                    }
                    Step::Pop => {
                        prop_assert_eq!(queue.pop().map(|k| k.1 .0), live_pop(&mut heap, &alive));
                    }
                    Step::LookAhead(n) => {
                        let taken: Vec<Key> = (0..n).map_while(|_| queue.pop()).collect();
                        queue.unpop(taken);
                    }
                    Step::GiveUp(n) => {
                        (0..alive.len()).step_by(n).for_each(|i| alive[i] = false);
                        queue.retain(|i| alive[i]);
                    }
                }
            }
            while let Some(i) = live_pop(&mut heap, &alive) {
                prop_assert_eq!(queue.pop().map(|k| k.1 .0), Some(i));
            }
            prop_assert!(queue.pop().is_none());
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// A sheet's search for the anti-parallel edges near a box, through the grid (small
        /// boxes) or the direction buckets (large ones, or more edges than the grid's buffer
        /// holds), visits what a scan of the leaning buckets visits, in that order: the edges of
        /// each bucket whose box meets the box and that run against the direction. The edges
        /// are short and long, some of them piled on one spot, some beyond the bin; the boxes
        /// small and large, some beyond the bin.
        #[test]
        fn a_sheets_search_near_a_box_visits_what_its_buckets_hold(
            edges in prop::collection::vec(
                (-100.0..1100.0f64, -100.0..1100.0f64, 0.0..6.3f64, 0.0..1.0f64), 0..300),
            piled in 0usize..60,
            queries in prop::collection::vec(
                (-100.0..1100.0f64, -100.0..1100.0f64, 0.0..1.0f64, 0.0..6.3f64), 24),
        ) {
            let problem = problem(pentagons(1, 3));
            let solver = Solver::new(&problem, 1).expect("valid parts");
            let mut sheet = solver.empty_sheet(0);
            // More edges along one direction on one spot than the grid's buffer holds.
            let pile = (0..piled).map(|k| (500.0 + 0.1 * k as f64, 500.0, 0.001 * k as f64, 0.05));
            for (x, y, a, l) in edges.iter().copied().chain(pile) {
                let a0 = DVec2::new(x, y);
                let e = Edge::new(a0, a0 + DVec2::from_angle(a) * 1000.0 * l.powi(3));
                if let Some(e) = e {
                    sheet.add_edge(e);
                }
            }
            let mut by_grid = 0;
            let at_the_pile = (495.0, 495.0, 0.5, std::f64::consts::PI);
            for (x, y, size, a) in queries.into_iter().chain([at_the_pile]) {
                let t = DVec2::from_angle(a);
                let k = bucket_of(-t);
                let lo = DVec2::new(x, y);
                let b = (lo, lo + DVec2::splat(400.0 * size.powi(4)));
                let mut found = Vec::new();
                sheet.visit_antiparallel_near(k, t, b, |i, _| found.push(i));
                let scanned: Vec<usize> = SheetState::lean_span(k)
                    .flat_map(|bucket| sheet.index[bucket].edges.iter().copied())
                    .filter(|&i| meets(sheet.edges[i].bbox(), b) && sheet.edges[i].t.dot(t) < 0.0)
                    .collect();
                prop_assert_eq!(&found, &scanned);
                let cells = sheet.grid.span(b.0, b.1);
                let small = EdgeGrid::is_small(&cells);
                by_grid += usize::from(
                    small && sheet.antiparallel_in_grid(k, t, b, cells, &mut Hits::default()),
                );
            }
            prop_assert!(by_grid > 0);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// A bucket's search near a box meets exactly the edges whose box meets it, in the order
        /// the edges were added, with their boxes, and its edges from an index on are exactly
        /// those.
        #[test]
        fn a_bucket_finds_the_edges_near_a_box_in_order(
            ends in prop::collection::vec((0.0..1000.0f64, 0.0..1000.0f64, 1.0..200.0f64), 0..60),
            corner in (0.0..1000.0f64, 0.0..1000.0f64),
            size in (0.0..300.0f64, 0.0..300.0f64),
            from in 0usize..80,
        ) {
            let mut bucket = Bucket::default();
            let mut all = Vec::new();
            for (i, &(x, y, len)) in ends.iter().enumerate() {
                let a = DVec2::new(x, y);
                // Indices with gaps, as a bucket holds only the edges of its direction.
                let index = 3 * i + 1;
                let e = Edge::new(a, a + DVec2::new(len, 0.3 * len)).expect("not degenerate");
                bucket.push(index, &e);
                all.push((index, e));
            }
            let lo = DVec2::new(corner.0, corner.1);
            let hi = lo + DVec2::new(size.0, size.1);
            let mut found = Vec::new();
            bucket.visit_near(lo, hi, |i, bbox| found.push((i, bbox)));
            let meeting: Vec<(usize, (DVec2, DVec2))> = all
                .iter()
                .map(|(i, e)| (*i, e.bbox()))
                .filter(|&(_, bbox)| meets(bbox, (lo, hi)))
                .collect();
            prop_assert_eq!(found, meeting);
            let after: Vec<usize> = all.iter().map(|&(i, _)| i).filter(|&i| i >= from).collect();
            prop_assert_eq!(bucket.from(from), &after[..]);
        }

        /// `Slots::around`, filtered by `meets` as the docks filter it, gives the matches whose
        /// slots meet a box, in order, whether it scans them (few) or searches them sorted
        /// (many): the same as a filter of the list. The slots are segments' boxes on a 16 m
        /// sheet, most of them short, a few as long as the sheet, some of them points.
        #[test]
        fn the_slots_meeting_a_box_are_those_a_scan_finds(
            slots in prop::collection::vec(
                (0.0..16000.0f64, 0.0..3000.0f64, 0.0..1.0f64, 0.0..1.0f64), 0..400),
            queries in prop::collection::vec(
                (0.0..16000.0f64, 0.0..3000.0f64, 0.0..2000.0f64, 0.0..2000.0f64), 16),
        ) {
            let f = Edge::new(DVec2::ZERO, DVec2::X).expect("not degenerate");
            let matches: Vec<Match> = slots
                .iter()
                .enumerate()
                .map(|(k, &(x, y, u, h))| (k, x, y, 16000.0 * u.powi(4), h))
                .map(|(k, x, y, w, h)| Match {
                    k,
                    f,
                    slots: (DVec2::new(x, y), DVec2::new(x + w, y + w * h)),
                    n: DVec2::Y,
                    r: 0.0,
                })
                .collect();
            let index = Slots::new(&matches, 1e-3, SLOTS_SCANNED);
            let levelled: usize = index.levels.iter().map(|l| l.xs.len()).sum();
            prop_assert_eq!(levelled, matches.len() * usize::from(matches.len() > SLOTS_SCANNED));
            let mut buf = SlotsFound::default();
            let mut cursors = Vec::new();
            let scan = |b| -> Vec<usize> {
                (0..matches.len()).filter(|&k| meets(matches[k].slots, b)).collect()
            };
            let found = |b, cursors: &mut Vec<usize>, buf: &mut SlotsFound| -> Vec<usize> {
                index.around(b, cursors, buf).iter().filter(|m| meets(m.slots, b)).map(|m| m.k).collect()
            };
            let boxes: Vec<(DVec2, DVec2)> = queries
                .iter()
                .map(|&(x, y, w, h)| (DVec2::new(x, y), DVec2::new(x + w, y + h)))
                .collect();
            let mut hits = 0;
            for &b in &boxes {
                // Each box on its own, from the levels' starts.
                index.restart(&mut cursors);
                let alone = found(b, &mut cursors, &mut buf);
                prop_assert_eq!(&alone, &scan(b));
                hits += alone.len();
                // A point at a slot's low corner meets it (touching counts).
                if let Some(m) = matches.get(hits % matches.len().max(1)) {
                    let at = (m.slots.0, m.slots.0);
                    index.restart(&mut cursors);
                    prop_assert!(index.around(at, &mut cursors, &mut buf).iter().any(|n| n.k == m.k));
                }
            }
            // The boxes in order of their low x, one run of calls: the cursors move on.
            let mut by_x = boxes.clone();
            by_x.sort_by(|a, b| a.0.x.total_cmp(&b.0.x));
            index.restart(&mut cursors);
            for &b in &by_x {
                prop_assert_eq!(found(b, &mut cursors, &mut buf), scan(b));
            }
        }

        /// The galloping search finds, from any place at or before it, the first place whose
        /// value is not below x: the same as a binary search of the whole list.
        #[test]
        fn a_gallop_finds_what_a_binary_search_finds(
            mut xs in prop::collection::vec(0.0..100.0f64, 0..300),
            x in -1.0..101.0f64,
            back in 0.0..1.0f64,
        ) {
            xs.sort_by(f64::total_cmp);
            let place = xs.partition_point(|&v| v < x);
            let from = (place as f64 * back) as usize;
            prop_assert_eq!(gallop(&xs, from, x), place);
            prop_assert_eq!(gallop(&xs, place, x), place);
        }

        /// Every translation on (or within rounding of) the line n · t = r at which a part edge
        /// runs along a leaning obstacle edge lies in the box `run_along` gives, which is no
        /// larger than the box of a segment as long as both edges together; and some
        /// translations on the line run along, some do not.
        #[test]
        fn a_part_edge_runs_along_an_obstacle_edge_only_within_its_slots(
            f in (0.0..1000.0f64, 0.0..1000.0f64, 0.0..std::f64::consts::TAU, 1.0..500.0f64),
            e in (-300.0..300.0f64, -300.0..300.0f64, -0.2..0.2f64, 1.0..500.0f64),
            r in -500.0..500.0f64,
            along in prop::collection::vec((-1500.0..1500.0f64, -1e-7..1e-7f64), 64),
        ) {
            let problem = problem(pentagons(7, 1));
            let solver = Solver::new(&problem, 7).expect("valid part");
            let c = problem.clearance;
            let (fa, fdir) = (DVec2::new(f.0, f.1), DVec2::from_angle(f.2));
            let f = Edge::new(fa, fa + fdir * f.3).expect("not degenerate");
            let ea = DVec2::new(e.0, e.1);
            let e = Edge::new(ea, ea - DVec2::from_angle(f.t.to_angle() + e.2) * e.3)
                .expect("not degenerate");
            let n = f.normal();
            let (lo, hi) = solver.run_along(&e, &f, n * r);
            let diagonal = (hi - lo - DVec2::splat(2.0 * c)).element_sum();
            prop_assert!(diagonal <= std::f64::consts::SQRT_2 * (e.len + f.len) + 1e-9);
            // The part edge's middle beside the obstacle edge's middle runs along it.
            let middle = (fa + f.t * 0.5 * f.len - 0.5 * (e.a + e.b())).dot(f.t);
            let (mut running, mut not) = (0, 0);
            for (s, off) in along.into_iter().chain([(middle, 0.0)]) {
                let t = n * (r + off) + f.t * s;
                if !runs_along(&e, &f, t) {
                    not += 1;
                    continue;
                }
                running += 1;
                prop_assert!(meets((t, t), (lo, hi)), "{} outside {:?}", t, (lo, hi));
            }
            prop_assert!(running > 0 && not > 0, "{} running, {} not", running, not);
        }
    }

    /// Every probe of a part (its poles' centres, then its corners), in every orientation,
    /// mirrored ones too, lies in the part grown by half the separation, the poles' centres
    /// inside the raw polygon: the points the cover looks up stand for the part jagua-rs tests.
    /// The parts lie far from the origin, so that jagua-rs's centring moves them.
    #[test]
    fn a_parts_probes_lie_in_the_part() {
        let mut problem = problem(far_from_the_origin(pentagons(5, 6)));
        for part in &mut problem.parts {
            part.orientations = [(0.0, false), (90.0, false), (180.0, true), (270.0, true)]
                .map(|(rotation_deg, mirrored)| Orientation {
                    rotation_deg,
                    mirrored,
                })
                .to_vec();
        }
        let solver = Solver::new(&problem, 5).expect("valid parts");
        for (p, part) in solver.parts.iter().enumerate() {
            let poles = part.item.shape_cd().surrogate().ff_poles().len();
            for (oi, probes) in part.probes.iter().enumerate() {
                let poly = &part.polys[oi];
                assert_eq!(probes.len(), poles + poly.len());
                assert!(poles > 0);
                for (k, &q) in probes.iter().enumerate() {
                    let inside = inside(poly, q);
                    if k < poles {
                        assert!(inside, "part {p} orientation {oi}: pole {k} at {q}");
                    } else {
                        assert_eq!(q, poly[k - poles]);
                    }
                }
                let core = &part.core_probes[oi];
                assert_eq!(
                    core.len(),
                    part.core.as_ref().map_or(0, |c| c.ff_poles().len())
                );
                for q in core {
                    assert!(
                        probes[..poles].contains(q),
                        "part {p} orientation {oi}: {q}"
                    );
                }
            }
        }
    }

    proptest! {
        /// A sheet's cover holds only points inside the polygons added to it: every covered
        /// cell's centre lies inside one, at least half the cell's diagonal from its boundary,
        /// and so does every random point `holds` accepts; and the cover holds at least half
        /// the cells wholly inside (of star-shaped polygons, convex or not, 20–60 cells across).
        #[test]
        fn a_sheet_cover_holds_only_points_inside_its_parts(
            stars in prop::collection::vec(
                (200.0..15800.0f64, 200.0..2800.0f64, 150.0..450.0f64,
                 prop::collection::vec((0.6..1.0f64, -0.4..0.4f64), 3..12)),
                1..4),
            points in prop::collection::vec((-100.0..16100.0f64, -100.0..3100.0f64), 400),
        ) {
            let (lo, hi) = (DVec2::ZERO, DVec2::new(16000.0, 2950.0));
            let mut cover = Cover::new(lo, hi);
            let polys: Vec<Vec<DVec2>> = stars
                .iter()
                .map(|(x, y, r, spokes)| {
                    let n = spokes.len() as f64;
                    spokes
                        .iter()
                        .enumerate()
                        .map(|(k, &(f, jitter))| {
                            let a = (k as f64 + jitter) * std::f64::consts::TAU / n;
                            DVec2::new(*x, *y) + DVec2::from_angle(a) * r * f
                        })
                        .collect()
                })
                .collect();
            for poly in &polys {
                cover.add(poly);
            }
            let reach = cover.cell * std::f64::consts::FRAC_1_SQRT_2;
            let (mut held, mut wholly_inside) = (0, 0);
            for j in 0..cover.ny {
                for i in 0..cover.nx {
                    let c = cover.centre(i, j);
                    let wholly = polys
                        .iter()
                        .any(|q| inside(q, c) && boundary_distance(q, c) >= reach);
                    let covered = cover.holds(c);
                    prop_assert!(!covered || wholly, "cell {} {} at {}", i, j, c);
                    held += usize::from(covered);
                    wholly_inside += usize::from(wholly);
                }
            }
            prop_assert!(2 * held >= wholly_inside && held > 0, "{} of {} cells", held, wholly_inside);
            for (x, y) in points {
                let p = DVec2::new(x, y);
                if cover.holds(p) {
                    prop_assert!(polys.iter().any(|q| inside(q, p)), "{}", p);
                }
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(8))]

        /// Where a core pole's centre lies in a covered cell, jagua-rs finds the core colliding
        /// too: the cover's shortcut of the deep test never says what the full test would not.
        /// Random poses of six part types over a sheet a fill placed copies of them on; some
        /// are proved by the cover, some only by jagua-rs.
        #[test]
        fn a_covered_core_pole_collides_by_jagua_rs_too(seed in any::<u64>()) {
            let problem = problem(far_from_the_origin(pentagons(seed, 6)));
            let (solver, sheet, _) = filled(&problem, seed, six_times(2));
            let mut rng = Rng(seed ^ 0xc0e);
            let (lo, hi) = (solver.bins[0].lo, solver.bins[0].hi);
            let (mut covered, mut by_jagua) = (0, 0);
            for _ in 0..2000 {
                let (p, oi) = (rng.below(6), rng.below(2));
                let (a, b) = solver.parts[p].oriented[oi];
                let t = lo + (hi - lo) * DVec2::new(rng.unit(), rng.unit()) - 0.5 * (a + b);
                let pose = solver.pose_of(p, oi, t);
                let probes = &solver.parts[p].core_probes[oi];
                if probes.iter().any(|&c| sheet.cover.holds(c + t)) {
                    covered += 1;
                    prop_assert!(solver.core_collides(&sheet, p, &pose), "part {} at {}", p, t);
                } else {
                    by_jagua += usize::from(solver.core_collides(&sheet, p, &pose));
                }
            }
            prop_assert!(covered > 0 && by_jagua > 0, "{} covered, {} by jagua-rs", covered, by_jagua);
        }

        /// A part's docks are the same, in the same order, whether its edges' partners are
        /// searched in the slots' levels (every one here, the matches taken in order of low x)
        /// or scanned (in the order they were found): the galloping cursors miss no slot and the
        /// order of the pairs changes nothing after the deduplication. Six types in both
        /// orientations on a sheet a fill placed copies of them on, against all its edges and
        /// against the last third of them.
        #[test]
        fn docks_are_the_same_whether_the_slots_are_searched_or_scanned(seed in any::<u64>()) {
            let problem = problem(pentagons(seed, 6));
            let (mut solver, sheet, _) = filled(&problem, seed, six_times(2));
            let key = |c: &Cand| (c.orient, c.translation.to_array().map(f64::to_bits), c.kind);
            let mut locked = 0;
            for (p, oi) in (0..6).flat_map(|p| [(p, 0), (p, 1)]) {
                for new_from in [0, 2 * sheet.edges.len() / 3] {
                    solver.slots_scanned = 0;
                    let searched: Vec<_> = solver.docks(&sheet, p, oi, new_from).iter().map(key).collect();
                    solver.slots_scanned = usize::MAX;
                    let scanned: Vec<_> = solver.docks(&sheet, p, oi, new_from).iter().map(key).collect();
                    prop_assert!(searched == scanned, "part {} orientation {} from {}", p, oi, new_from);
                    let is_locked = |k: &&(usize, [u64; 2], CandKind)| {
                        matches!(k.2, CandKind::Dock { slide, .. } if slide == DVec2::ZERO)
                    };
                    locked += searched.iter().filter(is_locked).count();
                }
            }
            prop_assert!(locked > 0);
        }

        /// The docks dropped when made (they do not slide and their core lies in a covered
        /// cell) fail their check, so dropping them loses nothing; every other dock made on the
        /// sheet without its cover is kept, or lies within the clearance of one kept. Three
        /// pentagons and three rectangles (whose parallel edges make docks that slide) in both
        /// orientations, on a sheet a fill placed copies of them on.
        #[test]
        fn a_dock_dropped_when_made_fails_its_check(seed in any::<u64>()) {
            let mut shapes = pentagons(seed, 3);
            let mut rng = Rng(seed ^ 0x4ec7);
            shapes.extend((0..3).map(|_| {
                let (w, h) = (60.0 + 200.0 * rng.unit(), 40.0 + 120.0 * rng.unit());
                vec![DVec2::ZERO, DVec2::new(w, 0.0), DVec2::new(w, h), DVec2::new(0.0, h)]
            }));
            let problem = problem(shapes);
            let (solver, sheet, _) = filled(&problem, seed, six_times(2));
            let mut bare = sheet.clone();
            bare.cover.bits.fill(0);
            let c = problem.clearance;
            let (mut dropped, mut made) = (0, 0);
            for (p, oi) in (0..6).flat_map(|p| [(p, 0), (p, 1)]) {
                let kept = solver.docks(&sheet, p, oi, 0);
                prop_assert!(kept.iter().all(|k| solver.worth_keeping(&sheet, k)));
                for d in solver.docks(&bare, p, oi, 0) {
                    made += 1;
                    if solver.worth_keeping(&sheet, &d) {
                        let near = |k: &Cand| k.translation.distance(d.translation) < c;
                        prop_assert!(kept.iter().any(near), "part {} at {}", p, d.translation);
                    } else {
                        dropped += 1;
                        prop_assert!(solver.check(&sheet, &d).is_none(), "part {} at {}", p, d.translation);
                    }
                }
            }
            prop_assert!(dropped > 0 && dropped < made, "{} of {} dropped", dropped, made);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(8))]

        /// Where a part collides even shrunk by its band, it collides at every pose within the
        /// band: at the jiggle's poses and at random ones, from poses a few bands and half a band
        /// from each dock of six part types on a sheet a fill placed three of them on; and some
        /// poses collide deeply, some only shallowly.
        #[test]
        fn a_deep_collision_holds_within_the_band(seed in any::<u64>()) {
            let problem = problem(pentagons(seed, 6));
            // Three parts leave room on the sheet, so some docks are free (a full sheet can have
            // none, and then no pose near a dock collides only shallowly).
            let three = (0..3).map(|p| (p, 0)).collect();
            let (solver, sheet, _) = filled(&problem, seed, three);
            let mut rng = Rng(seed ^ 0x5eed);
            let (mut deep, mut shallow) = (0, 0);
            let docks: Vec<Cand> = (0..6)
                .flat_map(|p| (0..2).map(move |oi| (p, oi)))
                .flat_map(|(p, oi)| solver.docks(&sheet, p, oi, 0))
                .collect();
            // Each dock is tried a few bands off, where deep collisions are common, and within
            // half a band, where a free dock can collide only shallowly.
            let reaches = docks.iter().flat_map(|c| [(c, 4.0), (c, 0.5)]);
            for (c, reach) in reaches {
                let (p, oi) = (c.part, c.orient);
                let off = DVec2::from_angle(std::f64::consts::TAU * rng.unit()) * rng.unit();
                let t = c.translation + off * reach * solver.band(p);
                let pose = solver.pose_of(p, oi, t);
                if !solver.collides_deeply(&sheet, p, oi, t) {
                    shallow += usize::from(!solver.is_free(&sheet, p, &pose));
                    continue;
                }
                deep += 1;
                let band = solver.band(p);
                let jiggled = (0..JIGGLE_DIRECTIONS).map(|k| {
                    DVec2::from_angle(std::f64::consts::TAU * k as f64 / JIGGLE_DIRECTIONS as f64)
                });
                let random: Vec<DVec2> = (0..8)
                    .map(|_| DVec2::from_angle(std::f64::consts::TAU * rng.unit()) * rng.unit())
                    .collect();
                for u in jiggled.chain(random) {
                    let moved = solver.pose_of(p, oi, t + u * band);
                    prop_assert!(!solver.is_free(&sheet, p, &moved), "part {} at {} + {}", p, t, u);
                }
            }
            prop_assert!(deep > 0 && shallow > 0, "{} deep, {} shallow", deep, shallow);
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(8))]

        /// Part by part as a fill placed them, every dock against the sheet of one, two or three
        /// parts before keeps its value, bit for bit, when none of the parts placed since
        /// touches it; and some docks are touched.
        #[test]
        fn a_pose_the_new_parts_do_not_touch_keeps_its_value(seed in any::<u64>()) {
            let problem = problem(pentagons(seed, 6));
            let (solver, full, _) = filled(&problem, seed, six_times(8));
            let mut sheet = solver.empty_sheet(0);
            // The sheets of the last three steps, with their docks.
            let mut earlier: VecDeque<(SheetState, Vec<Cand>)> = VecDeque::new();
            let (mut touched, mut kept) = (0, 0);
            for placed in &full.placed {
                let poses: Vec<Cand> = (0..6)
                    .flat_map(|p| (0..2).map(move |oi| (p, oi)))
                    .flat_map(|(p, oi)| solver.docks(&sheet, p, oi, 0))
                    .collect();
                earlier.push_back((sheet.clone(), poses));
                if earlier.len() > 3 {
                    earlier.pop_front();
                }
                solver.place(&mut sheet, placed.part, placed.copy, placed.orientation, placed.pose);
                for (before, poses) in &earlier {
                    for &Cand { part: p, orient: oi, translation: t, .. } in poses {
                        if solver.touched_from(&sheet, p, oi, t, before.edges.len()) {
                            touched += 1;
                            continue;
                        }
                        kept += 1;
                        let value = |s: &SheetState| solver.value(s, p, oi, t, 0.3).to_bits();
                        prop_assert_eq!(value(before), value(&sheet), "part {} at {}", p, t);
                    }
                }
            }
            prop_assert!(touched > 0 && kept > 0, "{} touched, {} kept", touched, kept);
        }
    }

    /// Part by part as a fill placed them, with every dock made (queued both as a dock and as a
    /// free pose) against the sheet so far: after each placement, every live candidate holds
    /// the value it has on the sheet, bit for bit, and a free one near enough to collide waits
    /// to be re-checked. Returns how many beyond that took a new value.
    fn live_values_are_current(seed: u64) -> Result<usize, TestCaseError> {
        let problem = problem(pentagons(seed, 6));
        let (solver, full, _) = filled(&problem, seed, six_times(8));
        let (ones, count) = ([1.0; 6], [1; 6]);
        let base = |s: &Solver, p: usize| AREA_WEIGHT * s.parts[p].area / 1e5;
        let mut sheet = solver.empty_sheet(0);
        let mut pool = Pool::default();
        let mut leaned = 0;
        for placed in &full.placed {
            let types: Vec<(usize, usize)> = (0..6).map(|p| (p, 0)).collect();
            for c in solver
                .valued_docks(&sheet, &types, &ones, &base, false)
                .concat()
            {
                pool.push(c, &solver);
                let free = Cand {
                    kind: CandKind::Free,
                    ..c
                };
                pool.push(free, &solver);
            }
            let queued = pool.cands.len();
            solver.place(
                &mut sheet,
                placed.part,
                placed.copy,
                placed.orientation,
                placed.pose,
            );
            solver.refresh(&sheet, &mut pool, &count, &ones, &base);
            for (i, c) in pool
                .cands
                .iter()
                .enumerate()
                .filter(|&(i, _)| pool.alive[i])
            {
                let now = solver.value(
                    &sheet,
                    c.part,
                    c.orient,
                    c.translation,
                    base(&solver, c.part),
                );
                prop_assert_eq!(c.value.to_bits(), now.to_bits(), "{:?}", c);
                let (lo, hi) = solver.parts[c.part].oriented[c.orient];
                let r = DVec2::splat(problem.separation + solver.band(c.part) + problem.clearance);
                let near = meets(
                    (lo + c.translation - r, hi + c.translation + r),
                    *sheet.boxes.last().expect("placed"),
                );
                prop_assert!(!(near && c.kind == CandKind::Free), "{:?}", c);
                leaned += usize::from(i >= queued && c.kind == CandKind::Free);
            }
        }
        Ok(leaned)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(8))]

        #[test]
        fn every_live_candidate_holds_its_current_value(seed in any::<u64>()) {
            live_values_are_current(seed)?;
        }
    }

    /// The docks' deduplication keeps what a stable sort by translation and a scan keep: the
    /// first of each run of docks within the clearance of the last one kept.
    fn dedup_by_stable_sort(mut docks: Vec<Cand>, c: f64) -> Vec<Cand> {
        docks.sort_by(|a, b| {
            (a.translation.x.total_cmp(&b.translation.x))
                .then(a.translation.y.total_cmp(&b.translation.y))
        });
        let mut kept: Vec<Cand> = Vec::new();
        for d in docks {
            if kept
                .last()
                .is_none_or(|k| k.translation.distance(d.translation) >= c)
            {
                kept.push(d);
            }
        }
        kept
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Keys in the order of `total_cmp`, over all bit patterns (NaNs, zeros, infinities).
        #[test]
        fn ordered_keys_sort_as_total_cmp(a in any::<u64>(), b in any::<u64>()) {
            for (x, y) in [(a, b), (a, a ^ 1 << 63), (0, 1 << 63)] {
                let (x, y) = (f64::from_bits(x), f64::from_bits(y));
                prop_assert_eq!(ordered(x).cmp(&ordered(y)), x.total_cmp(&y), "{} {}", x, y);
            }
        }

        /// Docks on a coarse grid (many equal translations, many within the clearance, of
        /// either sign), told apart by their part: the same docks kept, in the same order.
        #[test]
        fn dock_dedup_keeps_what_a_stable_sort_keeps(
            grid in prop::collection::vec((-20i32..20, -20i32..20), 0..300),
        ) {
            let docks: Vec<Cand> = grid
                .iter()
                .enumerate()
                .map(|(i, &(x, y))| {
                    let t = DVec2::new(f64::from(x), f64::from(y)) * 0.3;
                    Cand::dock(i, 0, t, DVec2::ZERO, 0.0, false)
                })
                .collect();
            let parts = |v: Vec<Cand>| v.iter().map(|d| d.part).collect::<Vec<_>>();
            prop_assert_eq!(
                parts(dedup_docks(docks.clone(), 0.5)),
                parts(dedup_by_stable_sort(docks, 0.5))
            );
        }
    }

    /// The bucket counts, constants, are those their angles give.
    #[test]
    fn the_bucket_counts_are_those_their_angles_give() {
        let all = (std::f64::consts::TAU / ANGLE_BUCKET).ceil() as usize;
        let lean = (LEAN_SINE.asin() / ANGLE_BUCKET).ceil() as usize + 1;
        assert_eq!((N_BUCKETS, LEAN_BUCKETS), (all, lean));
    }

    /// The buckets an edge leans from are the LEAN_BUCKETS on either side of its own, in
    /// order round the circle, wrapping at both ends.
    #[test]
    fn the_leaning_buckets_wrap_round_the_circle() {
        let n = N_BUCKETS as isize;
        for k in 0..N_BUCKETS {
            let around: Vec<usize> = (-(LEAN_BUCKETS as isize)..=LEAN_BUCKETS as isize)
                .map(|j| (k as isize + j).rem_euclid(n) as usize)
                .collect();
            assert_eq!(
                SheetState::lean_span(k).collect::<Vec<_>>(),
                around,
                "bucket {k}"
            );
        }
    }

    /// Some candidates too far from a new part to collide with it do take a new value from it
    /// (on some sheets none does): the proptest above is not vacuous.
    #[test]
    fn a_part_leans_on_candidates_beyond_its_collision_reach() {
        let leaned: usize = (1..=8)
            .map(|seed| live_values_are_current(seed).expect("values are current"))
            .sum();
        assert!(leaned > 0);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(8))]

        /// After two fills of a sheet (the second with other parts), the bottom-left search of
        /// a part type that found none free on it leaves out only fixed anchors that collide,
        /// and its random ones, drawing the same random numbers as a search that remembers
        /// nothing; any other gives what that search gives; and some anchors are left out.
        #[test]
        fn the_anchors_left_out_collide(seed in any::<u64>()) {
            let problem = problem(pentagons(seed, 12));
            let (mut solver, mut sheet, mut left) = filled(&problem, seed, six_times(8));
            let ones = vec![1.0; problem.parts.len()];
            left.extend((6..12).flat_map(|p| [(p, 0), (p, 1)]));
            solver.fill(&mut sheet, &mut left, &ones);
            let mut forgot = sheet.clone();
            forgot.anchors_tried.iter_mut().for_each(|a| *a = None);
            let mut left_out = 0;
            for p in 0..problem.parts.len() {
                let rng = solver.rng.clone();
                let all = solver.anchors(&forgot, p);
                let drawn = solver.rng.0;
                solver.rng = rng;
                let kept = solver.anchors(&sheet, p);
                prop_assert_eq!(solver.rng.0, drawn, "part {}: other random numbers", p);
                prop_assert_eq!(all.len(), kept.len());
                if sheet.anchors_tried[p].is_none() {
                    prop_assert_eq!(&all, &kept);
                    continue;
                }
                for ((oi, all), (_, kept)) in all.into_iter().zip(kept) {
                    // The random anchors come last: the forgetting search's are not kept.
                    let fixed = &all[..all.len().saturating_sub(RANDOM_CANDIDATES)];
                    let mut rest = kept.iter().peekable();
                    for &a in fixed {
                        if rest.peek() == Some(&&a) {
                            rest.next();
                            continue;
                        }
                        left_out += 1;
                        let pose = solver.pose_of(p, oi, a - solver.parts[p].oriented[oi].0);
                        prop_assert!(!solver.is_free(&sheet, p, &pose), "part {} at {}", p, a);
                    }
                    prop_assert!(rest.next().is_none(), "part {}: an anchor it did not draw", p);
                }
            }
            prop_assert!(left_out > 0);
        }

        /// Every dock on a sheet a fill placed six parts on that is dropped as hopeless before
        /// it is valued fails its check; and some are dropped.
        #[test]
        fn a_hopeless_dock_fails_its_check(seed in any::<u64>()) {
            let problem = problem(pentagons(seed, 6));
            let (solver, sheet, _) = filled(&problem, seed, six_times(1));
            let mut hopeless = 0;
            for p in 0..6 {
                for oi in 0..2 {
                    for c in solver.docks(&sheet, p, oi, 0) {
                        if solver.hopeless(&sheet, &c) {
                            hopeless += 1;
                            prop_assert!(solver.check(&sheet, &c).is_none(), "{:?}", c);
                        }
                    }
                }
            }
            prop_assert!(hopeless > 0);
        }
    }
}
