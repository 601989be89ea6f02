//! Panels of one shape nest as one part type with a demand.
//!
//! A symmetric shell has panels that are the same part: the saddle-roof sample's 96 panels are
//! 48 pairs, each turned 180° against its partner. The search makes its candidate poses per
//! part *type*, so a type of two copies costs it half of what two types of one copy cost.
//!
//! Two panels are one type when every allowed orientation of the one gives, up to a
//! translation, the outline of an allowed orientation of the other, vertex for vertex within
//! the tolerance. The type nests its first panel's outline; a copy placed in the first panel's
//! orientation i with translation t is the other panel in its matching orientation j, with
//! translation t − δ, where δ is how far that orientation's outline lies from the first one's.

use super::search::Orientation;
use super::Pose;
use crate::geom::{perimeter, signed_area};
use glam::DVec2;
use std::collections::BTreeMap;

/// The vertex tolerance of a match, mm: one micron, far below anything a cut resolves, far
/// above the rounding (1e-10 mm) that tells the outlines of symmetric panels apart. The nester
/// keeps a clearance beyond the spacing (0.34 mm on a 16 m master panel, 0.03 mm on a 1.2 m
/// laser sheet) and holds the tolerance to a quarter of it, so a copy that far off the outline
/// nested still keeps the spacing.
pub const TOLERANCE_MM: f64 = 1e-3;

/// One panel of a type: its id and, per orientation of the type's first panel, its own
/// matching orientation and the offset δ of that orientation's outline.
#[derive(Debug, Clone, PartialEq)]
pub struct Member {
    /// Panel id (index into the parts).
    pub panel: usize,
    /// Per orientation of the type's first panel: (this panel's orientation, δ).
    pub orientation_map: Vec<(usize, DVec2)>,
}

/// Panels of one shape.
#[derive(Debug, Clone, PartialEq)]
pub struct Group {
    /// The members, by panel id; the first one's outline is the type's.
    pub members: Vec<Member>,
}

impl Group {
    /// Member `copy` (its panel and pose) placed where the type's outline lies in orientation
    /// `i` of the first panel's at `translation`; `orientations` per panel.
    pub fn member_pose(
        &self,
        copy: usize,
        i: usize,
        translation: DVec2,
        orientations: &[Vec<Orientation>],
    ) -> (usize, Pose) {
        let member = &self.members[copy];
        let (j, delta) = member.orientation_map[i];
        let o = orientations[member.panel][j];
        (member.panel, o.at(translation - delta))
    }
}

/// The outline of `shape` in orientation `o`, without translation.
fn oriented(shape: &[DVec2], o: Orientation) -> Vec<DVec2> {
    o.at(DVec2::ZERO).apply_polygon(shape)
}

fn mean(poly: &[DVec2]) -> DVec2 {
    poly.iter().copied().sum::<DVec2>() / poly.len().max(1) as f64
}

/// δ with `b` = `a` + δ vertex for vertex (in some cyclic shift) within `tol`, if there is one.
fn offset(a: &[DVec2], b: &[DVec2], tol: f64) -> Option<DVec2> {
    let n = a.len();
    if n == 0 || b.len() != n {
        return None;
    }
    let delta = mean(b) - mean(a);
    (0..n)
        .find(|&k| (0..n).all(|m| (b[(m + k) % n] - delta).distance(a[m]) <= tol))
        .map(|_| delta)
}

/// How panel `b` (in its orientations `ob`) matches panel `a` (in `oa`): per orientation of
/// `a`, the matching orientation of `b` and its offset; `None` unless each orientation of `b`
/// matches exactly one of `a`.
fn orientation_map(
    a: &[DVec2],
    oa: &[Orientation],
    b: &[DVec2],
    ob: &[Orientation],
    tol: f64,
) -> Option<Vec<(usize, DVec2)>> {
    if oa.len() != ob.len() || a.len() != b.len() {
        return None;
    }
    let outlines_b: Vec<Vec<DVec2>> = ob.iter().map(|&o| oriented(b, o)).collect();
    let mut used = vec![false; ob.len()];
    let mut map = Vec::with_capacity(oa.len());
    for &o in oa {
        let outline_a = oriented(a, o);
        let (j, delta) = outlines_b
            .iter()
            .enumerate()
            .filter(|&(j, _)| !used[j])
            .find_map(|(j, ob)| offset(&outline_a, ob, tol).map(|d| (j, d)))?;
        used[j] = true;
        map.push((j, delta));
    }
    Some(map)
}

/// The panels grouped by shape (each panel in exactly one group; the groups in the order of
/// their first panel's id, the members by id), for panels `parts` with their allowed
/// `orientations`.
pub fn group(parts: &[Vec<DVec2>], orientations: &[Vec<Orientation>], tol: f64) -> Vec<Group> {
    let areas: Vec<f64> = parts.iter().map(|p| signed_area(p).abs()).collect();
    let mut groups: Vec<Group> = Vec::new();
    // The groups by their first panel's area (non-negative, so its bits order as it does).
    let mut by_area: BTreeMap<(u64, usize), ()> = BTreeMap::new();
    for (p, part) in parts.iter().enumerate() {
        // Outlines within `tol` of each other differ in area by at most tol × the perimeter
        // (twice, and a little more, for rounding): a cheap test before the vertex match.
        let slack = 2.0 * tol * perimeter(part) + 1e-9 * areas[p];
        let key = |a: f64| a.max(0.0).to_bits();
        let range = (key(areas[p] - slack), 0)..=(key(areas[p] + slack), usize::MAX);
        let home = by_area.range(range).find_map(|(&(_, g), _)| {
            let first = groups[g].members[0].panel;
            orientation_map(
                &parts[first],
                &orientations[first],
                part,
                &orientations[p],
                tol,
            )
            .map(|map| (g, map))
        });
        match home {
            Some((g, map)) => groups[g].members.push(Member {
                panel: p,
                orientation_map: map,
            }),
            None => {
                by_area.insert((key(areas[p]), groups.len()), ());
                groups.push(Group {
                    members: vec![Member {
                        panel: p,
                        orientation_map: (0..orientations[p].len())
                            .map(|j| (j, DVec2::ZERO))
                            .collect(),
                    }],
                });
            }
        }
    }
    groups
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn grain() -> Vec<Orientation> {
        [0.0, 180.0]
            .iter()
            .map(|&a| Orientation {
                rotation_deg: a,
                mirrored: false,
            })
            .collect()
    }

    /// A non-convex hexagon ("butterfly" without symmetry).
    fn butterfly() -> Vec<DVec2> {
        [
            (0.0, 0.0),
            (1200.0, 0.0),
            (900.0, 400.0),
            (1150.0, 820.0),
            (-30.0, 800.0),
            (300.0, 390.0),
        ]
        .iter()
        .map(|&(x, y)| DVec2::new(x, y))
        .collect()
    }

    fn placed(poly: &[DVec2], pose: &Pose) -> Vec<DVec2> {
        pose.apply_polygon(poly)
    }

    #[test]
    fn a_panel_turned_half_way_and_moved_is_the_same_part() {
        let a = butterfly();
        let turn = Pose {
            rotation_deg: 180.0,
            mirrored: false,
            translation: DVec2::new(5000.0, -70.0),
        };
        // Listed from another vertex, and a hair off as a symmetric shell's partner is.
        let mut b = placed(&a, &turn);
        b.rotate_left(2);
        b[3].x += 1e-7;
        let parts = vec![a.clone(), butterfly(), b.clone()];
        let orient = vec![grain(); 3];
        let groups = group(&parts, &orient, TOLERANCE_MM);
        assert_eq!(groups.len(), 1);
        let g = &groups[0];
        assert_eq!(
            g.members.iter().map(|m| m.panel).collect::<Vec<_>>(),
            vec![0, 1, 2]
        );
        // Wherever the type's outline goes, each member's own pose puts its outline there.
        for (i, o) in grain().iter().enumerate() {
            let at = Pose {
                rotation_deg: o.rotation_deg,
                mirrored: false,
                translation: DVec2::new(3210.5, 987.25),
            };
            let target = placed(&a, &at);
            for copy in 0..3 {
                let (panel, pose) = g.member_pose(copy, i, at.translation, &orient);
                let got = placed(&parts[panel], &pose);
                let delta = offset(&target, &got, 1e-6);
                assert!(
                    delta.is_some_and(|d| d.length() < 1e-6),
                    "copy {copy} in orientation {i}: {got:?} is not {target:?}"
                );
            }
        }
    }

    #[test]
    fn a_mirror_image_is_another_part_unless_mirroring_is_allowed() {
        let a = butterfly();
        let mirror = Pose {
            rotation_deg: 0.0,
            mirrored: true,
            translation: DVec2::ZERO,
        };
        let b = placed(&a, &mirror);
        let parts = vec![a, b];
        assert_eq!(group(&parts, &vec![grain(); 2], TOLERANCE_MM).len(), 2);
        let with_mirror: Vec<Orientation> = grain()
            .into_iter()
            .chain(grain().into_iter().map(|o| Orientation {
                mirrored: true,
                ..o
            }))
            .collect();
        assert_eq!(group(&parts, &vec![with_mirror; 2], TOLERANCE_MM).len(), 1);
    }

    #[test]
    fn outlines_apart_by_more_than_the_tolerance_or_turned_otherwise_stay_apart() {
        let a = butterfly();
        let mut b = a.clone();
        b[2].y += 2.0 * TOLERANCE_MM;
        let quarter = placed(
            &a,
            &Pose {
                rotation_deg: 90.0,
                mirrored: false,
                translation: DVec2::ZERO,
            },
        );
        let parts = vec![a, b, quarter];
        assert_eq!(group(&parts, &vec![grain(); 3], TOLERANCE_MM).len(), 3);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]

        /// Random polygons in random grain turns and places: those made from one polygon form
        /// one group, and each member's pose puts its outline on the type's.
        #[test]
        fn copies_of_random_outlines_group_by_shape(
            shapes in prop::collection::vec(
                prop::collection::vec((-500.0..500.0f64, -500.0..500.0f64), 4..8), 1..4),
            copies in prop::collection::vec((0usize..4, any::<bool>(), -1e4..1e4f64, -1e4..1e4f64), 1..10),
        ) {
            let bases: Vec<Vec<DVec2>> = shapes
                .iter()
                .map(|s| crate::geom::convex_hull(
                    &s.iter().map(|&(x, y)| DVec2::new(x, y)).collect::<Vec<_>>()))
                .filter(|h| h.len() >= 3 && signed_area(h) > 1e3)
                .collect();
            prop_assume!(!bases.is_empty());
            let mut parts = Vec::new();
            let mut source = Vec::new();
            for &(k, turn, x, y) in &copies {
                let k = k % bases.len();
                let pose = Pose {
                    rotation_deg: if turn { 180.0 } else { 0.0 },
                    mirrored: false,
                    translation: DVec2::new(x, y),
                };
                parts.push(placed(&bases[k], &pose));
                source.push(k);
            }
            let orient = vec![grain(); parts.len()];
            let groups = group(&parts, &orient, TOLERANCE_MM);
            let mut seen = vec![false; parts.len()];
            for g in &groups {
                let first = g.members[0].panel;
                for (copy, m) in g.members.iter().enumerate() {
                    prop_assert!(!seen[m.panel]);
                    seen[m.panel] = true;
                    prop_assert_eq!(source[m.panel], source[first]);
                    let at = Pose {
                        rotation_deg: 180.0,
                        mirrored: false,
                        translation: DVec2::new(100.0, 200.0),
                    };
                    let (panel, pose) = g.member_pose(copy, 1, at.translation, &orient);
                    prop_assert_eq!(panel, m.panel);
                    let got = placed(&parts[panel], &pose);
                    let target = placed(&parts[first], &at);
                    prop_assert!(offset(&target, &got, 1e-6).is_some_and(|d| d.length() < 1e-6));
                }
            }
            prop_assert!(seen.iter().all(|&s| s));
            // Distinct random hulls are distinct shapes: one group per source polygon used.
            let mut used: Vec<usize> = source.clone();
            used.sort_unstable();
            used.dedup();
            prop_assert_eq!(groups.len(), used.len());
        }
    }
}
