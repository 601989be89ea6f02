//! Tests of the ornament stage: orbit sizes and generator invariance for all 17 groups, the hex
//! Voronoi, id stability under jitter, adjust, merges, region, spacing, and bad input.

use super::*;
use crate::surface::Derivatives;
use glam::{DMat2, DVec3};

/// The plane S(u, v) = (u, v, 0): uv distances are surface distances (mm).
#[derive(Debug)]
struct Plane;

impl Surface for Plane {
    fn eval(&self, u: f64, v: f64) -> Derivatives {
        Derivatives {
            s: DVec3::new(u, v, 0.0),
            su: DVec3::X,
            sv: DVec3::Y,
            suu: DVec3::ZERO,
            suv: DVec3::ZERO,
            svv: DVec3::ZERO,
        }
    }
    fn natural_domain(&self) -> UvDomain {
        UvDomain {
            u: [-1e6, 1e6],
            v: [-1e6, 1e6],
        }
    }
}

/// The domain that equals the pattern rectangle of `cells` cells, so uv = pattern coordinates.
fn pattern_domain(lattice: Lattice, cells: [usize; 2]) -> UvDomain {
    UvDomain {
        u: [0.0, cells[0] as f64],
        v: [0.0, cells[1] as f64 * lattice.row_height()],
    }
}

fn pattern(
    lattice: Lattice,
    symmetry: WallpaperGroup,
    motif: &[[f64; 2]],
    cells: [usize; 2],
) -> ResolvedOrnament {
    ResolvedOrnament {
        source: SeedSource::Lattice(Pattern {
            lattice,
            size: CellSize::Cells(cells),
            motif: motif.iter().map(|&p| DVec2::from(p)).collect(),
            symmetry,
        }),
        ..ResolvedOrnament::default()
    }
}

/// A motif point on no mirror, glide or rotation centre of any group on any lattice.
const GENERIC: [f64; 2] = [0.137, 0.291];

/// Copies per cell of a general point, from the tables of the crystallographic literature
/// (conventional cell for cm/cmm on the rectangular cells, primitive on the rhombic ones).
fn expected_orbit(g: WallpaperGroup, lattice: Lattice) -> usize {
    use WallpaperGroup::*;
    match g {
        P1 => 1,
        P2 | Pm | Pg => 2,
        Cm if lattice.is_rectangular() => 4,
        Cm => 2,
        Pmm | Pmg | Pgg | P4 => 4,
        Cmm if lattice.is_rectangular() => 8,
        Cmm => 4,
        P4m | P4g => 8,
        P3 => 3,
        P3m1 | P31m | P6 => 6,
        P6m => 12,
    }
}

#[test]
fn every_group_gives_its_orbit_size_for_a_general_point() {
    let mut checked = 0;
    for lattice in Lattice::ALL {
        for g in WallpaperGroup::fitting(lattice) {
            let cells = [6, 6];
            let o = pattern(lattice, g, &[GENERIC], cells);
            let set = generate(&o, &Plane, &pattern_domain(lattice, cells)).unwrap();
            assert_eq!(
                set.orbit_size,
                expected_orbit(g, lattice),
                "{} on {}",
                g.name(),
                lattice.name()
            );
            assert_eq!(
                set.merged,
                0,
                "{} on {}: a general point must not merge",
                g.name(),
                lattice.name()
            );
            // Each orbit copy appears: the copies used by the seeds are 0..orbit.
            let mut copies: Vec<usize> = set.seeds.iter().map(|s| s.copy).collect();
            copies.sort_unstable();
            copies.dedup();
            assert_eq!(copies.len(), set.orbit_size);
            checked += 1;
        }
    }
    // 9 + 12 + 9 + 9 + 4 (hex, square, triangle, brick, rhombic).
    assert_eq!(checked, 43);
}

/// An isometry of the pattern plane, written from the geometry of each group (not from the
/// operation tables): rotation about a lattice point, or a mirror (with an optional glide shift)
/// in a line through a given point at a given angle, or a translation.
#[derive(Debug, Clone, Copy)]
enum Gen {
    /// Rotation by degrees about the centre.
    Rot(f64),
    /// Mirror in the line at `angle` degrees through centre + `through` (cell fractions), then
    /// a shift by `glide` cell fractions.
    Mirror {
        angle: f64,
        through: [f64; 2],
        glide: [f64; 2],
    },
    /// Translation by cell fractions.
    Shift([f64; 2]),
}

fn mirror(angle: f64) -> Gen {
    Gen::Mirror {
        angle,
        through: [0.0, 0.0],
        glide: [0.0, 0.0],
    }
}

fn generators(g: WallpaperGroup, lattice: Lattice) -> Vec<Gen> {
    use WallpaperGroup::*;
    let bisector = 0.5 * lattice.basis()[1].to_angle().to_degrees();
    match g {
        P1 => vec![Gen::Shift([1.0, 0.0]), Gen::Shift([0.0, 1.0])],
        P2 => vec![Gen::Rot(180.0)],
        Pm => vec![mirror(90.0)],
        Pg => vec![Gen::Mirror {
            angle: 90.0,
            through: [0.0, 0.0],
            glide: [0.0, 0.5],
        }],
        Cm if lattice.is_rectangular() => vec![mirror(90.0), Gen::Shift([0.5, 0.5])],
        Cm => vec![mirror(bisector)],
        Pmm => vec![mirror(0.0), mirror(90.0)],
        // The mirror lines of pmg run along v at x = ¼; glides along u; half-turns at 0.
        Pmg => vec![
            Gen::Mirror {
                angle: 90.0,
                through: [0.25, 0.0],
                glide: [0.0, 0.0],
            },
            Gen::Rot(180.0),
        ],
        Pgg => vec![
            Gen::Mirror {
                angle: 90.0,
                through: [0.25, 0.0],
                glide: [0.0, 0.5],
            },
            Gen::Rot(180.0),
        ],
        Cmm if lattice.is_rectangular() => {
            vec![mirror(0.0), mirror(90.0), Gen::Shift([0.5, 0.5])]
        }
        Cmm => vec![mirror(bisector), Gen::Rot(180.0)],
        P4 => vec![Gen::Rot(90.0)],
        P4m => vec![Gen::Rot(90.0), mirror(0.0), mirror(45.0)],
        // p4g: diagonal mirrors that miss the 4-fold centre at the origin.
        P4g => vec![
            Gen::Rot(90.0),
            Gen::Mirror {
                angle: 45.0,
                through: [0.0, 0.5],
                glide: [0.0, 0.0],
            },
        ],
        P3 => vec![Gen::Rot(120.0)],
        // p3m1: mirrors perpendicular to the shortest lattice vectors (x = 0 is ⟂ a).
        P3m1 => vec![Gen::Rot(120.0), mirror(90.0)],
        // p31m: mirrors along the shortest lattice vectors.
        P31m => vec![Gen::Rot(120.0), mirror(0.0)],
        P6 => vec![Gen::Rot(60.0)],
        P6m => vec![Gen::Rot(60.0), mirror(0.0), mirror(30.0)],
    }
}

fn apply(gen: Gen, basis: [DVec2; 2], c: DVec2, p: DVec2) -> DVec2 {
    let frac = |f: [f64; 2]| f[0] * basis[0] + f[1] * basis[1];
    match gen {
        Gen::Rot(deg) => c + DMat2::from_angle(deg.to_radians()) * (p - c),
        Gen::Mirror {
            angle,
            through,
            glide,
        } => {
            let q = c + frac(through);
            let d = DVec2::from_angle(angle.to_radians());
            let r = p - q;
            q + 2.0 * r.dot(d) * d - r + frac(glide)
        }
        Gen::Shift(t) => p + frac(t),
    }
}

#[test]
fn every_group_maps_its_seeds_onto_themselves_under_its_generators() {
    let tol = 1e-7; // far below the cell (1) and far above rounding
    for lattice in Lattice::ALL {
        let basis = lattice.basis();
        let cells = [10, 10];
        let dom = pattern_domain(lattice, cells);
        // A lattice point near the middle of the domain as the centre of the generators.
        let c = (5.0 - (5.0 * basis[1].x).round()) * basis[0] + 5.0 * basis[1];
        for g in WallpaperGroup::fitting(lattice) {
            let o = pattern(lattice, g, &[GENERIC, [0.61, 0.13]], cells);
            let set = generate(&o, &Plane, &dom).unwrap();
            let pts: Vec<DVec2> = set.seeds.iter().map(|s| s.uv).collect();
            let interior =
                |p: DVec2| p.x > 2.0 && p.x < dom.u[1] - 2.0 && p.y > 2.0 && p.y < dom.v[1] - 2.0;
            for gen in generators(g, lattice) {
                let mut tested = 0;
                for &p in pts.iter().filter(|&&p| interior(p)) {
                    let q = apply(gen, basis, c, p);
                    if !interior(q) {
                        continue;
                    }
                    let hit = pts.iter().any(|s| s.distance(q) < tol);
                    assert!(
                        hit,
                        "{} on {}: {gen:?} maps seed {p} to {q}, which is no seed",
                        g.name(),
                        lattice.name()
                    );
                    tested += 1;
                }
                assert!(
                    tested > 20,
                    "{} on {}: too few interior seeds tested",
                    g.name(),
                    lattice.name()
                );
            }
        }
    }
}

#[test]
fn a_wrong_generator_is_caught() {
    // p31m's seeds are not symmetric under p3m1's mirror (and vice versa): the check above can
    // tell the two apart, so a swapped table would fail it.
    let lattice = Lattice::Hex;
    let cells = [10, 10];
    let dom = pattern_domain(lattice, cells);
    let basis = lattice.basis();
    let c = 2.0 * basis[0] + 5.0 * basis[1];
    let set = generate(
        &pattern(lattice, WallpaperGroup::P31m, &[GENERIC], cells),
        &Plane,
        &dom,
    )
    .unwrap();
    let pts: Vec<DVec2> = set.seeds.iter().map(|s| s.uv).collect();
    let misses = pts
        .iter()
        .filter(|p| p.x > 2.0 && p.x < 8.0 && p.y > 2.0 && p.y < 6.5)
        .filter(|&&p| {
            let q = apply(mirror(90.0), basis, c, p);
            !pts.iter().any(|s| s.distance(q) < 1e-7)
        })
        .count();
    assert!(misses > 0);
}

#[test]
fn hex_p1_gives_regular_hexagons_inside() {
    let cells = [10, 10];
    let dom = pattern_domain(Lattice::Hex, cells);
    let set = generate(
        &pattern(Lattice::Hex, WallpaperGroup::P1, &[[0.5, 0.5]], cells),
        &Plane,
        &dom,
    )
    .unwrap();
    let flat = voronoi_cells(&set.seeds, &dom);
    let side = 1.0 / 3f64.sqrt(); // hexagon of a unit-spaced lattice
    let mut interior = 0;
    for (s, c) in set.seeds.iter().zip(&flat) {
        let p = s.uv;
        if p.x < 1.5 || p.x > dom.u[1] - 1.5 || p.y < 1.5 || p.y > dom.v[1] - 1.5 {
            continue;
        }
        assert_eq!(
            c.polygon.len(),
            6,
            "seed {} has {} sides",
            s.id,
            c.polygon.len()
        );
        for k in 0..6 {
            let l = c.polygon[k].distance(c.polygon[(k + 1) % 6]);
            assert!((l - side).abs() < 1e-9, "seed {} side {k} = {l}", s.id);
        }
        assert!((crate::geom::signed_area(&c.polygon) - 3f64.sqrt() / 2.0).abs() < 1e-9);
        interior += 1;
    }
    assert!(interior > 30);
    // The cells tile the domain.
    let total: f64 = flat
        .iter()
        .map(|c| crate::geom::signed_area(&c.polygon))
        .sum();
    assert!((total - dom.width() * dom.height()).abs() < 1e-9 * total);
}

#[test]
fn triangle_lattice_gives_triangles_inside() {
    let cells = [8, 8];
    let dom = pattern_domain(Lattice::Triangle, cells);
    let motif = Lattice::Triangle.default_motif();
    let m: Vec<[f64; 2]> = motif.iter().map(|p| [p.x, p.y]).collect();
    let set = generate(
        &pattern(Lattice::Triangle, WallpaperGroup::P1, &m, cells),
        &Plane,
        &dom,
    )
    .unwrap();
    let flat = voronoi_cells(&set.seeds, &dom);
    for (s, c) in set.seeds.iter().zip(&flat) {
        let p = s.uv;
        if p.x > 1.5 && p.x < dom.u[1] - 1.5 && p.y > 1.5 && p.y < dom.v[1] - 1.5 {
            assert_eq!(c.polygon.len(), 3, "seed {}", s.id);
        }
    }
}

#[test]
fn ids_are_stable_under_jitter_and_adjust_works_by_id() {
    let cells = [6, 6];
    let dom = pattern_domain(Lattice::Square, cells);
    let mut o = pattern(Lattice::Square, WallpaperGroup::P1, &[[0.5, 0.5]], cells);
    let plain = generate(&o, &Plane, &dom).unwrap();
    assert_eq!(plain.seeds.len(), 36);
    // Row-major: id 7 is row 1, column 1.
    assert!(plain.seeds[7].uv.abs_diff_eq(DVec2::new(1.5, 1.5), 1e-12));
    o.jitter = 0.3;
    o.random_seed = 42;
    let jit = generate(&o, &Plane, &dom).unwrap();
    let ids = |s: &SeedSet| s.seeds.iter().map(|s| s.id).collect::<Vec<_>>();
    assert_eq!(ids(&plain), ids(&jit));
    for (a, b) in plain.seeds.iter().zip(&jit.seeds) {
        let d = b.uv - a.uv;
        assert!(d.x.abs() <= 0.3 + 1e-12 && d.y.abs() <= 0.3 + 1e-12);
    }
    assert!(plain
        .seeds
        .iter()
        .zip(&jit.seeds)
        .any(|(a, b)| a.uv != b.uv));
    // Same seed, same points; another seed, other points.
    assert_eq!(generate(&o, &Plane, &dom).unwrap(), jit);
    o.random_seed = 43;
    assert_ne!(generate(&o, &Plane, &dom).unwrap().seeds, jit.seeds);

    o.adjust = vec![
        Adjust::Move {
            id: 7,
            delta: DVec2::new(0.1, -0.2),
        },
        Adjust::Remove { id: 8 },
        Adjust::Add {
            uv: DVec2::new(0.1, 0.1),
        },
    ];
    let adj = generate(&o, &Plane, &dom).unwrap();
    let by_id = |s: &SeedSet, id: usize| s.seeds.iter().find(|x| x.id == id).copied();
    let j7 = by_id(
        &generate(
            &ResolvedOrnament {
                adjust: vec![],
                ..o.clone()
            },
            &Plane,
            &dom,
        )
        .unwrap(),
        7,
    )
    .unwrap();
    assert!(by_id(&adj, 7)
        .unwrap()
        .uv
        .abs_diff_eq(j7.uv + DVec2::new(0.1, -0.2), 1e-12));
    assert!(by_id(&adj, 8).is_none());
    assert_eq!(by_id(&adj, 36).map(|s| s.uv), Some(DVec2::new(0.1, 0.1)));
    assert_eq!((adj.moved, adj.removed_by_adjust, adj.added), (1, 1, 1));
    assert_eq!(adj.seeds.len(), 36);
    assert!(adj.seeds.windows(2).all(|w| w[0].id < w[1].id));

    o.adjust = vec![Adjust::Remove { id: 9999 }];
    let e = generate(&o, &Plane, &dom).unwrap_err().to_string();
    assert_eq!(
        e,
        "ornament.adjust[0].id = 9999: no seed has this id (ids 0..=35)"
    );
    o.adjust = vec![
        Adjust::Remove { id: 3 },
        Adjust::Move {
            id: 3,
            delta: DVec2::X * 0.1,
        },
    ];
    let e = generate(&o, &Plane, &dom).unwrap_err().to_string();
    assert!(e.contains("already removed by ornament.adjust[0]"), "{e}");
    o.adjust = vec![Adjust::Move {
        id: 0,
        delta: DVec2::new(-5.0, 0.0),
    }];
    let e = generate(&o, &Plane, &dom).unwrap_err();
    assert!(
        matches!(
            e,
            OrnamentError::MovedOutside {
                index: 0,
                id: 0,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn coinciding_copies_merge_and_are_counted() {
    // p4 on the cell centre: all four copies are the same point.
    let cells = [5, 4];
    let dom = pattern_domain(Lattice::Square, cells);
    let o = pattern(Lattice::Square, WallpaperGroup::P4, &[[0.5, 0.5]], cells);
    let set = generate(&o, &Plane, &dom).unwrap();
    assert_eq!(set.seeds.len(), 20);
    assert_eq!(set.merged, 60);
    assert!(set
        .diagnostics
        .iter()
        .any(|d| d.code == "ornament-merged" && d.seeds.len() == 60));
    // Ids are those of the identity copies: 4 per cell, every fourth survives.
    assert!(set.seeds.iter().all(|s| s.id % 4 == 0 && s.copy == 0));
    // An adjust entry naming a merged copy says where it went.
    let o2 = ResolvedOrnament {
        adjust: vec![Adjust::Remove { id: 5 }],
        ..o
    };
    let e = generate(&o2, &Plane, &dom).unwrap_err();
    assert_eq!(
        e,
        OrnamentError::MergedSeed {
            index: 0,
            id: 5,
            into: 4
        }
    );
}

#[test]
fn region_removes_seeds_but_keeps_ids() {
    let cells = [8, 8];
    let dom = pattern_domain(Lattice::Square, cells);
    let mut o = pattern(Lattice::Square, WallpaperGroup::P1, &[[0.5, 0.5]], cells);
    o.region = Some(Region::Ellipse {
        center: DVec2::splat(4.0),
        radii: DVec2::splat(3.0),
    });
    let set = generate(&o, &Plane, &dom).unwrap();
    assert!(set
        .seeds
        .iter()
        .all(|s| s.uv.distance(DVec2::splat(4.0)) <= 3.0));
    assert_eq!(set.seeds.len() + set.removed_by_region, 64);
    assert!(set.seeds.iter().any(|s| s.id == 27)); // row 3, column 3 = (3.5, 3.5)
    assert!(o.region_contains(DVec2::splat(4.0)) && !o.region_contains(DVec2::ZERO));
    assert_eq!(o.region_border(32).map(|b| b.len()), Some(32));
    o.adjust = vec![Adjust::Remove { id: 0 }];
    assert_eq!(
        generate(&o, &Plane, &dom).unwrap_err(),
        OrnamentError::OutsideRegion { index: 0, id: 0 }
    );
}

#[test]
fn spacing_sizes_the_cells_on_the_surface() {
    let dom = UvDomain {
        u: [0.0, 20.0],
        v: [0.0, 10.0],
    };
    let o = ResolvedOrnament {
        source: SeedSource::Lattice(Pattern {
            lattice: Lattice::Hex,
            size: CellSize::Spacing {
                mm: 1.0,
                written: 1.0,
            },
            motif: vec![DVec2::splat(0.5)],
            symmetry: WallpaperGroup::P1,
        }),
        ..ResolvedOrnament::default()
    };
    let set = generate(&o, &Plane, &dom).unwrap();
    assert_eq!(set.cells, Some([20, 12])); // 10 / (√3/2) = 11.5 rows
                                           // Nearest neighbour distance ≈ 1 (the rows are stretched by 11.547/12).
    let s = &set.seeds;
    let d = s[30..40]
        .iter()
        .map(|a| {
            s.iter()
                .filter(|b| b.id != a.id)
                .map(|b| a.uv.distance(b.uv))
                .fold(f64::MAX, f64::min)
        })
        .fold(0.0, f64::max);
    assert!((d - 1.0).abs() < 0.05, "{d}");
}
