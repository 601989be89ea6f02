//! Provable lower bounds on the number of sheets a nesting needs, so report.json can say how far
//! a layout is from the best possible and the search can stop as soon as it meets one.
//!
//! Every part is placed in one of its allowed orientations inside a sheet's usable rectangle
//! (the sheet less the edge margin, L′ × W′) at least the spacing s from every other part. Two
//! families of bounds follow; each holds for any layout, so their maximum does.
//!
//! **Area.** The parts grown by s/2 do not overlap and lie in the usable rectangle grown by s/2,
//! so the sheets number at least Σ area(part ⊕ disk(s/2)) ÷ the largest grown usable area. The
//! grown area of a convex part is Steiner's A + P·s/2 + π(s/2)²; of any other part, Brunn and
//! Minkowski's (√A + √π·s/2)², which never exceeds it.
//!
//! **Chords.** A line across the sheet's width, x = const, meets each part it crosses in a
//! chord of length c; on one line the chords lie in [0, W′] at least s apart, so
//! Σ (c + s) ≤ W′ + s — or, counting a part whose line crosses it in several pieces by its
//! total c without the s, still Σ a ≤ 1 for a = (c [+ s]) ÷ (W′ + s). A *dual feasible
//! function* f maps [0, 1] to [0, 1] such that any numbers with Σ a ≤ 1 have Σ f(a) ≤ 1.
//! Integrating along the sheet's length, Σ over a sheet's parts of ∫ f(a(x)) dx ≤ L′, so the
//! sheets number at least Σ over parts of min over orientations of ∫ f(a(x)) dx ÷ L′. With
//! f(a) = a this is the area bound again; the functions below count wide parts fully where
//! they are more than half the width, which the area bound cannot: a row of panels a little
//! wider than half the sheet leaves a strip beside it that no other such panel can use. The
//! same holds for lines across the length (chords along x, integrated over y). With several
//! stock sizes each part counts with its smallest share of any size's capacity.
//!
//! The functions (Fekete and Schepers): f_ε(a) = 1 above 1 − ε, a between ε and 1 − ε and 0
//! below ε (ε ≤ ½), and u⁽ᵏ⁾(a) = ⌊(k + 1)a⌋ ÷ k (a itself where (k + 1)a is whole). All
//! are non-decreasing, so evaluating them a hair to the left, f(a − [`ROUNDING_SLACK`]), is
//! smaller and still valid: that covers rounding of a chord exactly at a step (two panels of
//! exactly half the width).

use crate::geom::{perimeter, signed_area};
use glam::DVec2;
use rayon::prelude::*;
use std::f64::consts::PI;

/// How far left of a step the functions are evaluated, in units of the sheet width: far above
/// the rounding of a chord (1e-16 relative), far below anything a real part's size resolves.
const ROUNDING_SLACK: f64 = 1e-9;

/// Relative amount taken off a bound before it is rounded up, so that an exact whole number
/// summed with rounding (12.000000000001 sheets) does not count one sheet too many.
const CEIL_SLACK: f64 = 1e-9;

/// The ε of the f_ε used: 0 (f(a) = a) to ½ in steps of 1/20.
const EPSILON_STEPS: usize = 10;

/// The k of the u⁽ᵏ⁾ used: 1 to this.
const MAX_STEP_K: usize = 10;

/// The usable rectangle of one stock size (the sheet less the edge margin), mm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Usable {
    /// Along the sheet's length (x).
    pub length: f64,
    /// Across it (y).
    pub width: f64,
}

/// Lower bounds on the number of sheets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SheetBounds {
    /// From the parts' areas grown by half the spacing.
    pub area: usize,
    /// From the parts' chords across the sheet (see the module doc).
    pub chord: usize,
}

impl SheetBounds {
    /// The larger of the two.
    pub fn best(&self) -> usize {
        self.area.max(self.chord)
    }
}

/// A dual feasible function (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Dff {
    /// f_ε.
    Wide(f64),
    /// u⁽ᵏ⁾.
    Steps(usize),
}

impl Dff {
    fn family() -> impl Iterator<Item = Dff> {
        (0..=EPSILON_STEPS)
            .map(|j| Dff::Wide(0.5 * j as f64 / EPSILON_STEPS as f64))
            .chain((1..=MAX_STEP_K).map(Dff::Steps))
    }

    /// f(a − slack), a in units of the capacity.
    fn at(self, a: f64) -> f64 {
        let a = (a - ROUNDING_SLACK).clamp(0.0, 1.0);
        match self {
            Dff::Wide(eps) if a > 1.0 - eps => 1.0,
            Dff::Wide(eps) if a >= eps => a,
            Dff::Wide(_) => 0.0,
            Dff::Steps(k) => ((k + 1) as f64 * a).floor() / k as f64,
        }
    }

    /// Where f jumps or changes slope, in (0, 1).
    fn breaks(self) -> Vec<f64> {
        match self {
            Dff::Wide(eps) if eps > 0.0 => vec![eps, 1.0 - eps],
            Dff::Wide(_) => Vec::new(),
            Dff::Steps(k) => (1..=k).map(|j| j as f64 / (k + 1) as f64).collect(),
        }
    }
}

/// One stretch of a part's chord profile: between two consecutive vertex x, the chord length
/// runs linearly from `c0` to `c1`; `single` when the line meets the part in one piece there.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Stretch {
    x0: f64,
    x1: f64,
    c0: f64,
    c1: f64,
    single: bool,
}

/// The total length of the line x = `x` inside `poly` and how many pieces it has (`x` must not
/// be a vertex's x: every side it meets, it crosses).
fn chord_at(poly: &[DVec2], x: f64) -> (f64, usize) {
    let n = poly.len();
    let mut ys: Vec<f64> = (0..n)
        .filter_map(|i| {
            let (p, q) = (poly[i], poly[(i + 1) % n]);
            ((p.x < x) != (q.x < x)).then(|| p.y + (q.y - p.y) * (x - p.x) / (q.x - p.x))
        })
        .collect();
    ys.sort_by(f64::total_cmp);
    let length = ys.chunks_exact(2).map(|w| w[1] - w[0]).sum();
    (length, ys.len() / 2)
}

/// The chord profile of `poly` along x: linear between consecutive distinct vertex x (each
/// stretch is read at its quarter points, strictly inside, and extended to its ends).
fn profile(poly: &[DVec2]) -> Vec<Stretch> {
    let mut xs: Vec<f64> = poly.iter().map(|p| p.x).collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    xs.windows(2)
        .filter(|w| w[1] > w[0])
        .map(|w| {
            let (x0, x1) = (w[0], w[1]);
            let (ca, pieces) = chord_at(poly, 0.75 * x0 + 0.25 * x1);
            let (cb, _) = chord_at(poly, 0.25 * x0 + 0.75 * x1);
            // c(t) linear in t: ca at t = ¼, cb at t = ¾.
            Stretch {
                x0,
                x1,
                c0: (1.5 * ca - 0.5 * cb).max(0.0),
                c1: (1.5 * cb - 0.5 * ca).max(0.0),
                single: pieces == 1,
            }
        })
        .collect()
}

/// ∫ f(a(x)) dx over the profile, a = (c + s when single) ÷ (capacity + s).
fn integral(profile: &[Stretch], f: Dff, spacing: f64, capacity: f64) -> f64 {
    let breaks = f.breaks();
    let norm = capacity + spacing;
    profile
        .iter()
        .map(|st| {
            let extra = if st.single { spacing } else { 0.0 };
            let (a0, a1) = ((st.c0 + extra) / norm, (st.c1 + extra) / norm);
            let a = |t: f64| a0 + (a1 - a0) * t;
            // f∘a is linear (or constant) between the t where a crosses a break: the midpoint
            // rule is exact on each piece.
            let mut ts = vec![0.0, 1.0];
            if a1 != a0 {
                ts.extend(
                    breaks
                        .iter()
                        .map(|&b| (b - a0) / (a1 - a0))
                        .filter(|t| *t > 0.0 && *t < 1.0),
                );
            }
            ts.sort_by(f64::total_cmp);
            let width = st.x1 - st.x0;
            ts.windows(2)
                .map(|w| (w[1] - w[0]) * width * f.at(a(0.5 * (w[0] + w[1]))))
                .sum::<f64>()
        })
        .sum()
}

/// Whether `poly` (counter-clockwise) turns left or straight at every corner, up to rounding.
fn is_convex(poly: &[DVec2]) -> bool {
    let n = poly.len();
    let scale = perimeter(poly).powi(2);
    (0..n).all(|i| {
        let (p, q, r) = (poly[i], poly[(i + 1) % n], poly[(i + 2) % n]);
        (q - p).perp_dot(r - q) >= -1e-12 * scale
    })
}

/// The area of `poly` grown by `d`: exact for a convex polygon, a lower bound otherwise.
fn grown_area(poly: &[DVec2], d: f64) -> f64 {
    let a = signed_area(poly).abs();
    if is_convex(poly) {
        a + perimeter(poly) * d + PI * d * d
    } else {
        (a.sqrt() + PI.sqrt() * d).powi(2)
    }
}

/// ⌈x⌉, less the rounding slack.
fn ceil(x: f64) -> usize {
    (x - CEIL_SLACK * x.abs()).ceil().max(0.0) as usize
}

/// Swaps x and y (a line across the length becomes one across the width), keeping the
/// polygon counter-clockwise.
fn transposed(poly: &[DVec2]) -> Vec<DVec2> {
    poly.iter().rev().map(|p| DVec2::new(p.y, p.x)).collect()
}

/// The sheet bounds for parts given, each, as its polygon in every allowed orientation
/// (counter-clockwise, mm), on `stock` (at least one size) with `spacing` between parts.
pub fn sheet_bounds(parts: &[Vec<Vec<DVec2>>], stock: &[Usable], spacing: f64) -> SheetBounds {
    if parts.is_empty() || stock.is_empty() {
        return SheetBounds { area: 0, chord: 0 };
    }
    let d = 0.5 * spacing;
    let grown_sheet = stock
        .iter()
        .map(|u| u.length * u.width + spacing * (u.length + u.width) + PI * d * d)
        .fold(0.0, f64::max);
    let area: f64 = parts
        .iter()
        .filter_map(|p| p.first())
        .map(|p| grown_area(p, d))
        .sum();
    let family: Vec<Dff> = Dff::family().collect();
    // Per part, per (direction, function): its smallest share of a sheet.
    let shares: Vec<Vec<f64>> = parts
        .par_iter()
        .map(|orientations| {
            if orientations.is_empty() {
                // Placed in no orientation: it takes no room.
                return vec![0.0; 2 * family.len()];
            }
            let across: Vec<Vec<Stretch>> = orientations.iter().map(|p| profile(p)).collect();
            let along: Vec<Vec<Stretch>> = orientations
                .iter()
                .map(|p| profile(&transposed(p)))
                .collect();
            let share = |profiles: &[Vec<Stretch>],
                         f: Dff,
                         width: fn(&Usable) -> f64,
                         length: fn(&Usable) -> f64| {
                stock
                    .iter()
                    .map(|u| {
                        profiles
                            .iter()
                            .map(|pr| integral(pr, f, spacing, width(u)))
                            .fold(f64::INFINITY, f64::min)
                            / length(u)
                    })
                    .fold(f64::INFINITY, f64::min)
            };
            family
                .iter()
                .flat_map(|&f| {
                    [
                        share(&across, f, |u| u.width, |u| u.length),
                        share(&along, f, |u| u.length, |u| u.width),
                    ]
                })
                .collect()
        })
        .collect();

    let chord = (0..2 * family.len())
        .map(|k| ceil(shares.iter().map(|s| s[k]).sum()))
        .max()
        .unwrap_or(0);
    SheetBounds {
        area: ceil(area / grown_sheet),
        chord,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rect(w: f64, h: f64) -> Vec<DVec2> {
        vec![
            DVec2::ZERO,
            DVec2::new(w, 0.0),
            DVec2::new(w, h),
            DVec2::new(0.0, h),
        ]
    }

    fn sheet(length: f64, width: f64) -> Usable {
        Usable { length, width }
    }

    #[test]
    fn dual_feasible_functions_keep_sums_within_one() {
        // Numbers summing to at most 1: every function's values sum to at most 1.
        let sets: [&[f64]; 5] = [
            &[0.5, 0.5],
            &[0.51, 0.49],
            &[0.34, 0.33, 0.33],
            &[0.9, 0.05, 0.05],
            &[0.2; 5],
        ];
        for f in Dff::family() {
            for set in sets {
                let sum: f64 = set.iter().map(|&a| f.at(a)).sum();
                assert!(sum <= 1.0 + 1e-12, "{f:?} on {set:?}: {sum}");
            }
        }
        // And the steps count a part over half the width as a whole line.
        assert_eq!(Dff::Steps(1).at(0.51), 1.0);
        assert_eq!(Dff::Steps(1).at(0.49), 0.0);
    }

    #[test]
    fn the_chord_profile_of_a_triangle_integrates_to_its_area() {
        let tri = vec![DVec2::ZERO, DVec2::new(4.0, 0.0), DVec2::new(1.0, 3.0)];
        let pr = profile(&tri);
        assert_eq!(pr.len(), 2);
        // f(a) = a with no spacing, capacity 10: ∫ c/10 dx = area/10.
        let got = integral(&pr, Dff::Wide(0.0), 0.0, 10.0);
        assert!((got - 0.6).abs() < 1e-6, "{got}");
        assert!(pr.iter().all(|s| s.single));
    }

    #[test]
    fn a_notch_splits_the_chord_into_pieces() {
        // A U: two prongs 1 wide, 2 apart, on a base 1 high.
        let u = vec![
            DVec2::new(0.0, 0.0),
            DVec2::new(4.0, 0.0),
            DVec2::new(4.0, 3.0),
            DVec2::new(3.0, 3.0),
            DVec2::new(3.0, 1.0),
            DVec2::new(1.0, 1.0),
            DVec2::new(1.0, 3.0),
            DVec2::new(0.0, 3.0),
        ];
        let t = transposed(&u);
        assert!(signed_area(&t) > 0.0);
        let pr = profile(&t);
        // Lines y = const above the base cut both prongs.
        assert!(pr.iter().any(|s| !s.single && (s.c0 - 2.0).abs() < 1e-9));
        let area = integral(&pr, Dff::Wide(0.0), 0.0, 10.0);
        assert!((area - 0.8).abs() < 1e-6, "{area}");
        assert!(!is_convex(&u));
        assert!(grown_area(&u, 1.0) < 8.0 + perimeter(&u) + PI);
    }

    #[test]
    fn panels_a_little_wider_than_half_the_sheet_need_their_length_in_sheet_length() {
        // 10 panels 1000 long and 0.55 × the width across: the area bound allows two rows, but
        // no two of them can share a line across the sheet, so 10 000 mm of length are needed.
        let (l, w, s) = (5000.0, 2000.0, 20.0);
        let panel = rect(1000.0, 0.55 * w);
        let parts: Vec<Vec<Vec<DVec2>>> = (0..10).map(|_| vec![panel.clone()]).collect();
        let b = sheet_bounds(&parts, &[sheet(l, w)], s);
        assert_eq!(b.area, 2, "area 11 m² on 10 m² sheets");
        assert_eq!(b.chord, 2);
        // 11 of them need 11 000 mm: three sheets.
        let parts: Vec<Vec<Vec<DVec2>>> = (0..11).map(|_| vec![panel.clone()]).collect();
        assert_eq!(sheet_bounds(&parts, &[sheet(l, w)], s).chord, 3);
        // On a sheet 2100 wide, turned a quarter (1100 long, 1000 across), two rows would fit.
        let turned = rect(0.55 * w, 1000.0);
        let parts: Vec<Vec<Vec<DVec2>>> = (0..11)
            .map(|_| vec![panel.clone(), turned.clone()])
            .collect();
        assert_eq!(sheet_bounds(&parts, &[sheet(l, 2100.0)], s).chord, 2);
        let parts: Vec<Vec<Vec<DVec2>>> = (0..11).map(|_| vec![panel.clone()]).collect();
        assert_eq!(sheet_bounds(&parts, &[sheet(l, 2100.0)], s).chord, 3);
    }

    #[test]
    fn halves_that_fit_exactly_two_across_are_not_overcounted() {
        // Width exactly 2c + s and length 4 × 1000 + 3s: one sheet holds 2 rows of 4 exactly.
        let (s, c) = (20.0, 990.0);
        let panel = rect(1000.0, c);
        let parts: Vec<Vec<Vec<DVec2>>> = (0..8).map(|_| vec![panel.clone()]).collect();
        let b = sheet_bounds(&parts, &[sheet(4000.0 + 3.0 * s, 2.0 * c + s)], s);
        assert_eq!(b.best(), 1);
    }

    #[test]
    fn the_area_bound_counts_the_spacing_at_the_usable_edge_too() {
        // Four squares of side x fill a usable square of side 2x + s exactly: one sheet.
        let (x, s) = (100.0, 10.0);
        let parts: Vec<Vec<Vec<DVec2>>> = (0..4).map(|_| vec![rect(x, x)]).collect();
        let b = sheet_bounds(&parts, &[sheet(2.0 * x + s, 2.0 * x + s)], s);
        assert_eq!(b, SheetBounds { area: 1, chord: 1 });
        let parts: Vec<Vec<Vec<DVec2>>> = (0..5).map(|_| vec![rect(x, x)]).collect();
        assert_eq!(
            sheet_bounds(&parts, &[sheet(2.0 * x + s, 2.0 * x + s)], s).best(),
            2
        );
    }

    /// Lengths in `total` with `gap` between them, proportional to `weights`.
    fn split(total: f64, gap: f64, weights: &[f64]) -> Vec<f64> {
        let free = total - gap * (weights.len() - 1) as f64;
        let sum: f64 = weights.iter().sum();
        weights.iter().map(|w| free * w / sum).collect()
    }

    proptest::proptest! {
        /// Parts cut from one sheet — columns of cells at exactly the spacing, each cell's
        /// rectangle, or a hexagon with its corners on the cell's sides — fit on one sheet,
        /// and no bound may say otherwise, in whatever orientations are allowed.
        #[test]
        fn parts_that_fill_one_sheet_exactly_are_bounded_by_one(
            columns in proptest::collection::vec(
                (0.2f64..1.0, proptest::collection::vec(0.2f64..1.0, 1..5)), 1..7),
            hexagons in proptest::collection::vec(proptest::bool::ANY, 32),
            spacing in 0.0f64..50.0,
        ) {
            let (l, w) = (16000.0, 2890.0);
            let widths = split(l, spacing, &columns.iter().map(|c| c.0).collect::<Vec<_>>());
            let mut parts = Vec::new();
            for (cw, (_, rows)) in widths.iter().zip(&columns) {
                for ch in split(w, spacing, rows) {
                    let poly = if hexagons[parts.len() % hexagons.len()] {
                        vec![
                            DVec2::new(0.25 * cw, 0.0),
                            DVec2::new(0.75 * cw, 0.0),
                            DVec2::new(*cw, 0.5 * ch),
                            DVec2::new(0.75 * cw, ch),
                            DVec2::new(0.25 * cw, ch),
                            DVec2::new(0.0, 0.5 * ch),
                        ]
                    } else {
                        rect(*cw, ch)
                    };
                    let turned: Vec<DVec2> = poly.iter().map(|&p| -p).collect();
                    parts.push(vec![poly, turned]);
                }
            }
            let b = sheet_bounds(&parts, &[sheet(l, w)], spacing);
            proptest::prop_assert_eq!(b.best(), 1, "{:?}", b);
        }
    }
}
