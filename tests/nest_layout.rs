//! Layouts checked with our own f64 polygon geometry, independently of jagua-rs: every part
//! inside its sheet less the edge margin, every pair at least `spacing_mm` apart, every panel
//! placed exactly once or named in an error diagnostic, grain along the sheet's length.

use glam::DVec2;
use plateshell::geom::{contains_even_odd, point_segment_distance};
use plateshell::job::{Nesting, Rotation, Sheet};
use plateshell::nest::{nest_parts, Layout};

/// Float noise allowed in the checks, mm: coordinates are ≤ 16 m, f64 gives 1e-12 relative.
const CHECK_TOL: f64 = 1e-6;

fn seg_dist(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> f64 {
    let orient = |p: DVec2, q: DVec2, r: DVec2| (q - p).perp_dot(r - p);
    let (o1, o2, o3, o4) = (
        orient(a, b, c),
        orient(a, b, d),
        orient(c, d, a),
        orient(c, d, b),
    );
    if o1 * o2 < 0.0 && o3 * o4 < 0.0 {
        return 0.0;
    }
    point_segment_distance(a, c, d)
        .min(point_segment_distance(b, c, d))
        .min(point_segment_distance(c, a, b))
        .min(point_segment_distance(d, a, b))
}

fn poly_dist(p: &[DVec2], q: &[DVec2]) -> f64 {
    if contains_even_odd(q, p[0]) || contains_even_odd(p, q[0]) {
        return 0.0;
    }
    let mut d = f64::INFINITY;
    for i in 0..p.len() {
        for j in 0..q.len() {
            d = d.min(seg_dist(
                p[i],
                p[(i + 1) % p.len()],
                q[j],
                q[(j + 1) % q.len()],
            ));
        }
    }
    d
}

/// Mirror y, rotate, translate: DESIGN §7, written out again here.
fn place(poly: &[DVec2], x: f64, y: f64, rot_deg: f64, mirrored: bool) -> Vec<DVec2> {
    let (s, c) = rot_deg.to_radians().sin_cos();
    poly.iter()
        .map(|p| {
            let py = if mirrored { -p.y } else { p.y };
            DVec2::new(c * p.x - s * py + x, s * p.x + c * py + y)
        })
        .collect()
}

/// Checks a layout and returns the placed polygons per sheet.
fn check(layout: &Layout, parts: &[Vec<DVec2>], spec: &Nesting) -> Vec<Vec<Vec<DVec2>>> {
    assert_eq!(layout.placements.len(), parts.len());
    let mut on_sheets = vec![Vec::new(); layout.sheets.len()];
    for (id, pl) in layout.placements.iter().enumerate() {
        match pl {
            Some(pl) => {
                let sheet = &layout.sheets[pl.sheet];
                assert!(
                    sheet.panels.contains(&id),
                    "panel {id} not listed on its sheet"
                );
                let poly = place(&parts[id], pl.x, pl.y, pl.rotation_deg, pl.mirrored);
                let m = spec.edge_margin_mm;
                for p in &poly {
                    assert!(
                        p.x >= m - CHECK_TOL
                            && p.y >= m - CHECK_TOL
                            && p.x <= sheet.length_mm - m + CHECK_TOL
                            && p.y <= sheet.width_mm - m + CHECK_TOL,
                        "panel {id} leaves sheet {} at {p}",
                        pl.sheet
                    );
                }
                on_sheets[pl.sheet].push((id, poly));
            }
            None => assert!(
                layout
                    .diagnostics
                    .iter()
                    .any(|d| d.level == plateshell::Level::Error && d.panels.contains(&id)),
                "panel {id} neither placed nor reported"
            ),
        }
    }
    let listed: usize = layout.sheets.iter().map(|s| s.panels.len()).sum();
    let placed = layout.placements.iter().filter(|p| p.is_some()).count();
    assert_eq!(listed, placed, "a panel is listed on two sheets or on none");
    for sheet in &on_sheets {
        for i in 0..sheet.len() {
            for j in i + 1..sheet.len() {
                let d = poly_dist(&sheet[i].1, &sheet[j].1);
                assert!(
                    d >= spec.spacing_mm - CHECK_TOL,
                    "panels {} and {} are {d} mm apart (spacing {})",
                    sheet[i].0,
                    sheet[j].0,
                    spec.spacing_mm
                );
            }
        }
    }
    on_sheets
        .into_iter()
        .map(|s| s.into_iter().map(|(_, p)| p).collect())
        .collect()
}

/// Deterministic pseudo-random numbers for the test parts.
struct Lcg(u64);
impl Lcg {
    fn unit(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Star-shaped (often non-convex) polygons around the origin, like plates in their frames.
fn parts(n: usize, size: f64, seed: u64) -> Vec<Vec<DVec2>> {
    let mut r = Lcg(seed);
    (0..n)
        .map(|_| {
            let k = 5 + (r.unit() * 4.0) as usize;
            let s = size * (0.4 + 0.6 * r.unit());
            let aspect = 0.5 + r.unit();
            (0..k)
                .map(|i| {
                    let a = std::f64::consts::TAU * (i as f64 + 0.3 * r.unit()) / k as f64;
                    let rad = s * (0.55 + 0.45 * r.unit());
                    DVec2::new(rad * a.cos() * aspect, rad * a.sin())
                })
                .collect()
        })
        .collect()
}

fn spec(rotation: Rotation, mirror: bool) -> Nesting {
    Nesting {
        sheets: vec![
            Sheet {
                name: "big".into(),
                width_mm: 600.0,
                length_mm: 1200.0,
                count: Some(2),
            },
            Sheet {
                name: "small".into(),
                width_mm: 400.0,
                length_mm: 600.0,
                count: None,
            },
        ],
        spacing_mm: 4.0,
        edge_margin_mm: 5.0,
        rotation,
        mirror,
        time_limit_s: 20.0,
        random_seed: 7,
        max_iterations: Some(30),
    }
}

#[test]
fn free_layout_keeps_margin_and_spacing_and_places_every_panel_once() {
    let mut ps = parts(40, 110.0, 3);
    // One panel larger than every sheet: reported, never dropped silently.
    ps.push(vec![
        DVec2::new(-700.0, -10.0),
        DVec2::new(700.0, -10.0),
        DVec2::new(700.0, 10.0),
        DVec2::new(-700.0, 10.0),
    ]);
    let spec = spec(Rotation::Free, true);
    let layout = nest_parts(&ps, &spec, &|_| {});
    check(&layout, &ps, &spec);
    assert!(layout.placements[40].is_none());
    let d = layout
        .diagnostics
        .iter()
        .find(|d| d.code == "panel-fits-no-sheet")
        .expect("the oversize panel is reported");
    assert_eq!(d.panels, vec![40]);
    assert!(layout.placements[..40].iter().all(Option::is_some));
    assert!(layout.summary.sheets_used >= layout.summary.lower_bound);
    println!(
        "free: {} sheets, lower bound {}, utilization {:.3}",
        layout.summary.sheets_used, layout.summary.lower_bound, layout.summary.utilization
    );
}

#[test]
fn grain_layout_keeps_every_grain_along_the_sheet_length() {
    let ps = parts(30, 120.0, 11);
    let spec = spec(Rotation::Grain, false);
    let layout = nest_parts(&ps, &spec, &|_| {});
    check(&layout, &ps, &spec);
    for (id, pl) in layout.placements.iter().enumerate() {
        let pl = pl.expect("every panel fits");
        // The frame's x axis (the grain) mapped to the sheet must be ±x (the sheet's length).
        let g = place(&[DVec2::X], 0.0, 0.0, pl.rotation_deg, pl.mirrored)[0];
        assert!(
            g.y.abs() < 1e-9 && g.x.abs() > 1.0 - 1e-9,
            "panel {id} grain {g}"
        );
        assert!(!pl.mirrored);
    }
}

#[test]
fn same_seed_same_layout() {
    let ps = parts(20, 100.0, 5);
    let spec = spec(Rotation::Steps(90.0), false);
    let a = nest_parts(&ps, &spec, &|_| {});
    let b = nest_parts(&ps, &spec, &|_| {});
    assert_eq!(a.placements, b.placements);
    check(&a, &ps, &spec);
}

#[test]
fn an_exact_fit_is_reported_not_overlapped() {
    // 590 = 600 − 2 × 5 mm margin exactly: touching the margin line counts as collision.
    let exact = vec![
        DVec2::new(0.0, 0.0),
        DVec2::new(100.0, 0.0),
        DVec2::new(100.0, 390.0),
        DVec2::new(0.0, 390.0),
    ];
    let mut spec = spec(Rotation::Grain, false);
    spec.sheets.remove(0);
    let layout = nest_parts(std::slice::from_ref(&exact), &spec, &|_| {});
    assert!(layout.placements[0].is_none());
    assert_eq!(layout.diagnostics[0].code, "panel-fits-no-sheet");
    // One clearance smaller fits.
    let shrink = layout.summary.clearance_mm;
    let fits: Vec<DVec2> = exact
        .iter()
        .map(|p| *p * (1.0 - 2.0 * shrink / 390.0))
        .collect();
    let layout = nest_parts(std::slice::from_ref(&fits), &spec, &|_| {});
    check(&layout, &[fits], &spec);
    assert!(layout.placements[0].is_some());
}

#[test]
fn panels_wider_than_half_the_sheet_prove_their_layout_optimal() {
    // 12 CLT panels 2000 long and 1500 across, grain along the sheet, on 2950 × 8000 stock:
    // two never fit side by side across the 2890 mm usable width and three fit in its length,
    // so 4 sheets are needed although their area would fit on 2. The chord bound proves 4,
    // the layout reaches it, and the improvement stops at once.
    let panel = vec![
        DVec2::new(0.0, 0.0),
        DVec2::new(2000.0, 0.0),
        DVec2::new(2000.0, 1500.0),
        DVec2::new(0.0, 1500.0),
    ];
    let ps = vec![panel; 12];
    let spec = Nesting {
        sheets: vec![Sheet {
            name: "master".into(),
            width_mm: 2950.0,
            length_mm: 8000.0,
            count: None,
        }],
        spacing_mm: 25.0,
        edge_margin_mm: 30.0,
        rotation: Rotation::Grain,
        mirror: false,
        time_limit_s: 20.0,
        random_seed: 1,
        max_iterations: Some(30),
    };
    let layout = nest_parts(&ps, &spec, &|_| {});
    check(&layout, &ps, &spec);
    let s = &layout.summary;
    assert_eq!((s.area_lower_bound, s.lower_bound), (2, 4));
    assert_eq!(s.sheets_used, 4);
    assert_eq!(s.iterations, 0);
}

#[test]
fn one_thread_and_many_give_the_same_layout() {
    // The candidates' checks and values are made in parallel, ahead of the serial choice; the
    // choice must not depend on how many threads made them.
    let ps = parts(40, 110.0, 3);
    let spec = spec(Rotation::Free, true);
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("a one-thread pool")
        .install(|| nest_parts(&ps, &spec, &|_| {}));
    let many = rayon::ThreadPoolBuilder::new()
        .num_threads(4)
        .build()
        .expect("a four-thread pool")
        .install(|| nest_parts(&ps, &spec, &|_| {}));
    assert_eq!(one.placements, many.placements);
    assert_eq!(one.summary.iterations, many.summary.iterations);
}

/// Panels of one shape (turned half way in their frames, moved, listed from another vertex, a
/// hair off) nest as one part type, and each copy still lands on its own footprint: the layout
/// keeps margin and spacing for every panel's own outline, and the grain of every copy along
/// the sheet. Mirror images are another part unless mirroring is allowed.
#[test]
fn panels_of_one_shape_nest_as_one_part_and_each_lands_on_its_own_outline() {
    let base = parts(10, 110.0, 21);
    let turn = |p: &[DVec2], shift: DVec2| -> Vec<DVec2> {
        let mut q: Vec<DVec2> = p.iter().map(|&v| -v + shift).collect();
        q.rotate_left(1);
        q[0].x += 1e-7;
        q
    };
    let mirror =
        |p: &[DVec2]| -> Vec<DVec2> { p.iter().rev().map(|v| DVec2::new(v.x, -v.y)).collect() };
    let mut ps = base.clone();
    ps.extend(base.iter().map(|p| turn(p, DVec2::new(37.5, -12.0))));
    ps.extend(base.iter().map(|p| mirror(p)));
    let grain = spec(Rotation::Grain, false);
    let layout = nest_parts(&ps, &grain, &|_| {});
    check(&layout, &ps, &grain);
    assert_eq!(layout.summary.part_types, 20);
    for pl in layout.placements.iter().flatten() {
        assert!(pl.rotation_deg == 0.0 || pl.rotation_deg == 180.0);
    }
    let mirrored = spec(Rotation::Grain, true);
    let layout = nest_parts(&ps, &mirrored, &|_| {});
    check(&layout, &ps, &mirrored);
    assert_eq!(layout.summary.part_types, 10);
}

/// A footprint the collision engine cannot take (a polygon with no area) stops the nesting
/// with an error naming that panel and its copies of the same shape, and nothing is placed.
#[test]
fn a_degenerate_footprint_is_named_with_its_copies() {
    let flat = vec![
        DVec2::new(0.0, 0.0),
        DVec2::new(100.0, 0.0),
        DVec2::new(200.0, 0.0),
    ];
    let moved: Vec<DVec2> = flat.iter().map(|&v| v + DVec2::new(5.0, 7.0)).collect();
    let mut ps = parts(3, 100.0, 9);
    ps.insert(1, flat);
    ps.push(moved);
    let spec = spec(Rotation::Grain, false);
    let layout = nest_parts(&ps, &spec, &|_| {});
    let failed = layout
        .diagnostics
        .iter()
        .find(|d| d.code == "nest-failed")
        .expect("the nesting reports the footprint");
    assert_eq!(failed.panels, vec![1, 4], "{}", failed.message);
    assert!(layout.placements.iter().all(Option::is_none));
    // The other panels are named as not nested, not as out of stock.
    let others = layout
        .diagnostics
        .iter()
        .find(|d| d.code == "nest-not-started")
        .expect("the nesting names the panels it did not nest");
    assert_eq!(others.panels, vec![0, 2, 3], "{}", others.message);
    assert!(layout
        .diagnostics
        .iter()
        .all(|d| d.code != "sheet-stock-exhausted"));
}

/// A search the time limit stops short says so (and names what it did not place); one that
/// runs its budget does not.
#[test]
fn a_search_stopped_by_the_clock_is_flagged_and_warned() {
    let ps = parts(60, 110.0, 5);
    let mut capped = spec(Rotation::Free, false);
    capped.time_limit_s = 1e-9;
    let layout = nest_parts(&ps, &capped, &|_| {});
    // The limit bounds the construction too: what it did not reach is named as not nested.
    let not_nested = layout
        .diagnostics
        .iter()
        .find(|d| d.code == "panel-not-nested")
        .expect("the panels the construction did not reach are named");
    let placed: usize = layout.sheets.iter().map(|s| s.panels.len()).sum();
    assert_eq!(placed + not_nested.panels.len(), ps.len());
    assert!(layout.summary.time_limit_reached);
    assert_eq!(layout.summary.iterations, 0);
    let warning = layout
        .diagnostics
        .iter()
        .find(|d| d.code == "nest-time-limit")
        .expect("the cut-short search is warned");
    assert!(
        warning.message.contains("after 0 of 30 iterations"),
        "{}",
        warning.message
    );
    let mut free = spec(Rotation::Free, false);
    free.max_iterations = Some(3);
    let layout = nest_parts(&ps, &free, &|_| {});
    assert!(!layout.summary.time_limit_reached);
    assert_eq!(layout.summary.max_iterations, 3);
    assert!(!layout
        .diagnostics
        .iter()
        .any(|d| d.code == "nest-time-limit"));
}
