//! Borders that follow the surface (`kind = "normal"`, DESIGN §4 "Boundary", docs/borders.md):
//! the border curves, the ruled surface the surface normal sweeps along each, and which panels
//! a border reaches.
//!
//! A border is a uv polyline (a domain side, or an ornament region's border). A point x lies on
//! the swept surface when its foot on the curve — where x − B(t) is perpendicular to the curve's
//! tangent T(t) — leaves it along the surface normal there; its side is the sign of
//! (x − B(t))·m with m = T × N pointing out of the shell. Each panel side that crosses the swept
//! surface is split where it does ([`BorderCurve::crossing`]), found by bisection from the
//! side's two corners taken in their key order, so both panels of the side find the same bits
//! and the mesh stays watertight. [`super::border_planes`] then gives each border side of a
//! panel its own plane.

use super::options::Side;
use crate::surface::Surface;
use glam::{DVec2, DVec3};

/// Points sampled along a border curve to start the foot search from the nearest one. The
/// search then refines the foot by Newton steps on the exact curve, so this only has to put
/// the start in the right basin: a few hundred resolve any border a shell is drawn with.
pub const BORDER_SAMPLES: usize = 512;

/// Newton steps of the foot search (each a surface evaluation); quadratic convergence from a
/// sample within a few hundredths of the curve settles in four or five.
const FOOT_STEPS: usize = 12;

/// The most steps of a side's crossing search with the swept surface (bisection alone reaches
/// 2⁻⁶⁰ of the side's length in as many, far below the f64 resolution of any point of a shell;
/// regula falsi takes a handful).
const CROSSING_STEPS: usize = 60;

/// A crossing is found when its bracket is this fraction of the side's length: 1e-14 of a side
/// is below the f64 resolution of a point on it.
const CROSSING_TOL: f64 = 1e-14;

/// A border curve in uv and the outward sense across it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct BorderCurve {
    /// The polyline's vertices in uv.
    uv: Vec<DVec2>,
    /// Whether the last vertex joins the first.
    closed: bool,
    /// Whether the outside lies to the left of the direction of travel (in uv).
    outward_left: bool,
    /// (t, B(t)) at the curve's samples, for the foot search's start.
    samples: Vec<(f64, DVec3)>,
}

/// The foot of a point on a border curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Foot {
    /// B(t), on the surface.
    pub point: DVec3,
    /// The unit surface normal there (either sense).
    pub normal: DVec3,
    /// The unit normal of the swept surface there, pointing out of the shell.
    pub outward: DVec3,
}

impl BorderCurve {
    /// The curve through `uv` (at least two points), sampled on `surface`.
    pub fn new(surface: &dyn Surface, uv: Vec<DVec2>, closed: bool, outward_left: bool) -> Self {
        let mut curve = BorderCurve {
            uv,
            closed,
            outward_left,
            samples: Vec::new(),
        };
        let span = curve.segments() as f64;
        curve.samples = (0..=BORDER_SAMPLES)
            .map(|k| {
                let t = span * k as f64 / BORDER_SAMPLES as f64;
                let (p, _) = curve.at(t);
                (t, surface.eval_first(p.x, p.y).s)
            })
            .filter(|(_, p)| p.is_finite())
            .collect();
        curve
    }

    /// Number of polyline segments: t runs over [0, segments].
    fn segments(&self) -> usize {
        if self.closed {
            self.uv.len()
        } else {
            self.uv.len().saturating_sub(1)
        }
    }

    /// uv(t) and duv/dt.
    fn at(&self, t: f64) -> (DVec2, DVec2) {
        let n = self.segments();
        if n == 0 {
            return (self.uv[0], DVec2::ZERO);
        }
        let j = (t.floor().max(0.0) as usize).min(n - 1);
        let a = self.uv[j];
        let b = self.uv[(j + 1) % self.uv.len()];
        (a.lerp(b, t - j as f64), b - a)
    }

    /// t moved back onto the curve: wrapped on a closed curve, clamped on an open one.
    fn onto(&self, t: f64) -> f64 {
        let span = self.segments() as f64;
        if self.closed {
            t.rem_euclid(span)
        } else {
            t.clamp(0.0, span)
        }
    }

    /// The uv distance from `p` to the curve.
    pub fn uv_distance(&self, p: DVec2) -> f64 {
        (0..self.segments())
            .map(|j| {
                let a = self.uv[j];
                let b = self.uv[(j + 1) % self.uv.len()];
                let d = b - a;
                let s = if d.length_squared() > 0.0 {
                    ((p - a).dot(d) / d.length_squared()).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                (p - a.lerp(b, s)).length()
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// The foot of `x` on the curve, or `None` where the surface is not finite or degenerate.
    pub fn foot(&self, surface: &dyn Surface, x: DVec3) -> Option<Foot> {
        self.foot_from(surface, x, None).map(|(f, _)| f)
    }

    /// The foot of `x` and its t, searched from `start` (a nearby point's t), else from the
    /// nearest sample.
    fn foot_from(
        &self,
        surface: &dyn Surface,
        x: DVec3,
        start: Option<f64>,
    ) -> Option<(Foot, f64)> {
        let nearest = || {
            self.samples
                .iter()
                .min_by(|a, b| {
                    (a.1 - x)
                        .length_squared()
                        .total_cmp(&(b.1 - x).length_squared())
                })
                .map(|s| s.0)
        };
        let mut t = start.or_else(nearest)?;
        for _ in 0..FOOT_STEPS {
            let (p, dp) = self.at(t);
            let d = surface.eval_first(p.x, p.y);
            let tangent = d.su * dp.x + d.sv * dp.y;
            let tt = tangent.length_squared();
            if !(tt > 0.0) {
                break;
            }
            let step = (x - d.s).dot(tangent) / tt;
            let next = self.onto(t + step);
            let moved = (next - t).abs();
            t = next;
            if !(moved > f64::EPSILON * self.segments() as f64) {
                break;
            }
        }
        let (p, dp) = self.at(t);
        let d = surface.eval_first(p.x, p.y);
        let normal = d.su.cross(d.sv).normalize_or_zero();
        let tangent = d.su * dp.x + d.sv * dp.y;
        let across = tangent.cross(normal).normalize_or_zero();
        let out_uv = if self.outward_left {
            dp.perp()
        } else {
            -dp.perp()
        };
        let out3 = d.su * out_uv.x + d.sv * out_uv.y;
        let outward = if across.dot(out3) < 0.0 {
            -across
        } else {
            across
        };
        (d.s.is_finite() && normal != DVec3::ZERO && outward != DVec3::ZERO).then_some((
            Foot {
                point: d.s,
                normal,
                outward,
            },
            t,
        ))
    }

    /// Which side of the swept surface `x` lies on: > 0 outside the shell. A point whose foot
    /// cannot be found counts as outside.
    pub fn side_of(&self, surface: &dyn Surface, x: DVec3) -> f64 {
        self.side_from(surface, x, None).0
    }

    /// [`Self::side_of`] with the foot searched from `start`, and the foot's t.
    fn side_from(&self, surface: &dyn Surface, x: DVec3, start: Option<f64>) -> (f64, Option<f64>) {
        match self.foot_from(surface, x, start) {
            Some((f, t)) => ((x - f.point).dot(f.outward), Some(t)),
            None => (f64::INFINITY, None),
        }
    }

    /// Where the segment between two corners crosses the swept surface: bisection from the
    /// corner with the lower key, so every panel that has the segment finds the same point. A
    /// ray to the far end of an open fan is searched within `reach` of its inner end only:
    /// farther out the swept surface's side means nothing.
    ///
    /// `a` and `b` are (point, whether it is a far end), `a` the corner with the lower key.
    pub fn crossing(
        &self,
        surface: &dyn Surface,
        a: (DVec3, bool),
        b: (DVec3, bool),
        reach: f64,
    ) -> DVec3 {
        let within = |inner: DVec3, far: DVec3| {
            let run = far - inner;
            inner + run * (reach / run.length()).min(1.0)
        };
        let (p, q) = match (a.1, b.1) {
            (false, true) => (a.0, within(a.0, b.0)),
            (true, false) => (b.0, within(b.0, a.0)),
            _ => (a.0, b.0),
        };
        // Regula falsi with the Illinois halving on the side along p → q, bracket kept by
        // sign, each foot searched from the last one's; plain bisection where a side is not
        // finite.
        let (f_lo, t0) = self.side_from(surface, p, None);
        let (f_hi, _) = self.side_from(surface, q, t0);
        let p_out = f_lo > 0.0;
        let (mut lo, mut hi) = ((0.0_f64, f_lo), (1.0_f64, f_hi));
        let mut last = t0;
        let mut kept = 0i8;
        for _ in 0..CROSSING_STEPS {
            let s = if lo.1.is_finite() && hi.1.is_finite() && lo.1 != hi.1 {
                (lo.0 * hi.1 - hi.0 * lo.1) / (hi.1 - lo.1)
            } else {
                0.5 * (lo.0 + hi.0)
            };
            let s = if s > lo.0.min(hi.0) && s < lo.0.max(hi.0) {
                s
            } else {
                0.5 * (lo.0 + hi.0)
            };
            let (f, t) = self.side_from(surface, p.lerp(q, s), last);
            last = t.or(last);
            if (f > 0.0) == p_out {
                lo = (s, f);
                if kept == -1 {
                    hi.1 *= 0.5;
                }
                kept = -1;
            } else {
                hi = (s, f);
                if kept == 1 {
                    lo.1 *= 0.5;
                }
                kept = 1;
            }
            if f == 0.0 || (hi.0 - lo.0).abs() <= CROSSING_TOL {
                break;
            }
        }
        p.lerp(q, 0.5 * (lo.0 + hi.0))
    }
}

/// How a border is closed.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum BorderCut {
    /// By one plane: [`super::mesh::PanelMesh::cuts`] index.
    Plane(usize),
    /// By one plane per border side of a panel, following the swept surface.
    Normal,
}

/// One border of the shell: a domain side or a region border, and how it is closed.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Border {
    /// The side it closes.
    pub side: Side,
    /// Its curve.
    pub curve: BorderCurve,
    /// Its cut.
    pub cut: BorderCut,
}

/// How far into the shell a border reaches, in multiples of a seed's ring radius (per uv axis
/// for a domain side): a panel whose seed lies farther from a border in uv is never cut by it.
/// A panel's polygon lies within about one ring radius of its seed; 2 leaves room for the
/// open fans' long sides and still keeps the far side of a shell that wraps around (a sphere's
/// two meridian sides, 2° apart in space, 358° apart in uv) out of each other's reach.
pub const BORDER_REACH: f64 = 2.0;

impl Border {
    /// Whether the border may cut the panel of a seed at `uv` whose ring neighbours are at
    /// `ring`.
    pub fn reaches(&self, uv: DVec2, ring: impl Iterator<Item = DVec2>) -> bool {
        let mut radius = DVec2::ZERO;
        for q in ring {
            radius = radius.max((q - uv).abs());
        }
        let (first, last) = (self.curve.uv[0], self.curve.uv[self.curve.uv.len() - 1]);
        let reach = BORDER_REACH * radius;
        match self.side {
            Side::U0 | Side::U1 if first.x == last.x => (uv.x - first.x).abs() <= reach.x,
            Side::V0 | Side::V1 if first.y == last.y => (uv.y - first.y).abs() <= reach.y,
            _ => self.curve.uv_distance(uv) <= reach.length(),
        }
    }
}
