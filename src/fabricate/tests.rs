//! Plates of closed-form polyhedra: the cube of six tangent planes of a sphere, checked against
//! the exact inner cube, 45° mitres and frustum volumes.

use super::*;
use crate::planarize::{Edge, Panel, SeedPoint, Vertex, VertexKind};
use crate::surface::{CurvatureClass, Derivatives, LocalGeometry, UvDomain};

/// A surface that is never evaluated for the default grain rule.
#[derive(Debug)]
struct Unused;

impl Surface for Unused {
    fn eval(&self, _: f64, _: f64) -> Derivatives {
        let z = DVec3::ZERO;
        Derivatives {
            s: z,
            su: DVec3::X,
            sv: DVec3::Y,
            suu: z,
            suv: z,
            svv: z,
        }
    }
    fn natural_domain(&self) -> UvDomain {
        UvDomain {
            u: [0.0, 1.0],
            v: [0.0, 1.0],
        }
    }
}

fn seed(id: usize, point: DVec3, normal: DVec3, r: f64) -> SeedPoint {
    let t1 = normal.any_orthonormal_vector();
    SeedPoint {
        id,
        uv: glam::DVec2::ZERO,
        geo: LocalGeometry {
            point,
            normal,
            first: [1.0, 0.0, 1.0],
            second: [-1.0 / r, 0.0, -1.0 / r],
            gauss: 1.0 / (r * r),
            mean: -1.0 / r,
            k1: -1.0 / r,
            k2: -1.0 / r,
            t1,
            t2: normal.cross(t1),
            class: CurvatureClass::Elliptic,
        },
    }
}

/// A closed polyhedral mesh from face planes and faces (vertex cycles counter-clockwise seen
/// from each face's normal); every vertex interior.
fn closed_mesh(seeds: Vec<SeedPoint>, points: Vec<DVec3>, faces: Vec<Vec<usize>>) -> PanelMesh {
    let panels: Vec<Panel> = faces
        .iter()
        .enumerate()
        .map(|(id, f)| Panel {
            id,
            seed: seeds[id].id,
            plane: seeds[id].tangent_plane(),
            vertices: f.clone(),
            neighbours: vec![None; f.len()],
            boundary: false,
        })
        .collect();
    let mut panels = panels;
    let mut edges: Vec<Edge> = Vec::new();
    for p in 0..panels.len() {
        let n = panels[p].vertices.len();
        for i in 0..n {
            let (a, b) = (panels[p].vertices[i], panels[p].vertices[(i + 1) % n]);
            let q = (0..panels.len())
                .find(|&q| {
                    let vs = &panels[q].vertices;
                    let m = vs.len();
                    (0..m).any(|j| vs[j] == b && vs[(j + 1) % m] == a)
                })
                .expect("closed");
            panels[p].neighbours[i] = Some(q);
            if p < q {
                edges.push(Edge {
                    id: edges.len(),
                    vertices: [a, b],
                    panels: vec![p, q],
                    length: (points[b] - points[a]).length(),
                    fold_deg: fold_deg(panels[p].plane.normal, panels[q].plane.normal),
                });
            }
        }
    }
    let vertices = points
        .iter()
        .enumerate()
        .map(|(id, &point)| {
            let mut around: Vec<usize> = (0..faces.len())
                .filter(|&f| faces[f].contains(&id))
                .collect();
            around.sort_unstable();
            Vertex {
                id,
                point,
                kind: VertexKind::Interior,
                planes: [0, 1, 2].map(|k| PlaneRef::Panel(around[k])),
                flags: Vec::new(),
            }
        })
        .collect();
    PanelMesh {
        seeds,
        vertices,
        panels,
        edges,
        cuts: Vec::new(),
        spacing: 1.0,
        diagnostics: Vec::new(),
    }
}

/// The cube circumscribing a sphere of radius `r`: faces at ±x, ±y, ±z.
fn cube(r: f64) -> PanelMesh {
    let axes = [
        DVec3::X,
        -DVec3::X,
        DVec3::Y,
        -DVec3::Y,
        DVec3::Z,
        -DVec3::Z,
    ];
    let mut points = Vec::new();
    for sx in [-1.0, 1.0] {
        for sy in [-1.0, 1.0] {
            for sz in [-1.0, 1.0] {
                points.push(DVec3::new(sx, sy, sz) * r);
            }
        }
    }
    let faces = axes
        .iter()
        .map(|&n| {
            let a = n.any_orthonormal_vector();
            let b = n.cross(a);
            let mut f: Vec<usize> = (0..8).filter(|&i| points[i].dot(n) > 0.0).collect();
            f.sort_by(|&i, &j| {
                let ang = |k: usize| points[k].dot(b).atan2(points[k].dot(a));
                ang(i).total_cmp(&ang(j))
            });
            f
        })
        .collect();
    let seeds = axes
        .iter()
        .enumerate()
        .map(|(i, &n)| seed(i, n * r, n, r))
        .collect();
    closed_mesh(seeds, points, faces)
}

/// A plain board of thickness `t` mm with the job's default limits (45° bevel, 10 mm edge, 15°
/// corner, 1 mm gap), mitred, tangent planes on the outer face, at full scale.
fn board(t: f64) -> Fabrication {
    Fabrication {
        material_name: "custom".to_string(),
        material: Material {
            description: format!("board, {t} mm"),
            thickness_mm: t,
            layers_mm: Vec::new(),
            density_kg_m3: 470.0,
            symmetric: true,
        },
        reference: Reference::default(),
        joint: Joint::default(),
        grain: Grain::default(),
        grain_direction: None,
        max_bevel_deg: 45.0,
        min_edge_mm: 10.0,
        min_angle_deg: 15.0,
        max_gap_mm: 1.0,
        scale: 1.0,
    }
}

const R: f64 = 1000.0;
const T: f64 = 100.0;
const TOL: f64 = 1e-9 * R;

#[test]
fn cube_plates_have_the_exact_inner_cube_and_45_degree_mitres() {
    let plates = make_plates(cube(R).into(), &Unused, &board(T));
    for (v, inner) in plates.mesh.vertices.iter().zip(&plates.inner) {
        let want = v.point * ((R - T) / R);
        assert!((*inner - want).length() < TOL, "{inner} vs {want}");
    }
    for (e, cut) in plates.mesh.edges.iter().zip(&plates.edges) {
        assert!((e.fold_deg - 90.0).abs() < 1e-12);
        assert!(
            (cut.bevel_deg - 45.0).abs() < 1e-12,
            "a convex cube is all ridges"
        );
    }
    // Inner vertices on all their plates' offset planes (≤ 1e-9 of t).
    for p in &plates.mesh.panels {
        for &v in &p.vertices {
            let d = p.plane.signed_distance(plates.inner[v]) + T;
            assert!(d.abs() <= 1e-9 * T, "{d}");
        }
    }
}

#[test]
fn side_quads_are_planar_in_the_bisector_plane_and_shared() {
    let plates = make_plates(cube(R).into(), &Unused, &board(T));
    let m = &plates.mesh;
    for e in &m.edges {
        let [a, b] = e.vertices;
        let (np, nq) = (
            m.panels[e.panels[0]].plane.normal,
            m.panels[e.panels[1]].plane.normal,
        );
        let mitre = (np - nq).normalize();
        let quad = [
            m.vertices[a].point,
            m.vertices[b].point,
            plates.inner[b],
            plates.inner[a],
        ];
        for q in quad {
            assert!((q - quad[0]).dot(mitre).abs() < TOL);
        }
    }
}

#[test]
fn plate_volumes_sum_to_the_hollow_cube() {
    let plates = make_plates(cube(R).into(), &Unused, &board(T));
    let frustum = T / 3.0 * (4.0 * R * R + 4.0 * (R - T) * (R - T) + 4.0 * R * (R - T));
    for p in &plates.plates {
        assert!(
            (p.volume - frustum).abs() < 1e-9 * frustum,
            "{} vs {frustum}",
            p.volume
        );
        assert!((p.area_outer - 4.0 * R * R).abs() < 1e-9 * R * R);
        assert!((p.area_inner - 4.0 * (R - T) * (R - T)).abs() < 1e-9 * R * R);
    }
    let total: f64 = plates.plates.iter().map(|p| p.volume).sum();
    let hollow = (2.0 * R).powi(3) - (2.0 * (R - T)).powi(3);
    assert!((total - hollow).abs() < 1e-9 * hollow);
    assert!((plates.summary.volume_m3 - hollow * 1e-9).abs() < 1e-12);
}

#[test]
fn outlines_are_congruent_with_the_faces_and_counter_clockwise() {
    let plates = make_plates(cube(R).into(), &Unused, &board(T));
    let m = &plates.mesh;
    for (p, plate) in m.panels.iter().zip(&plates.plates) {
        assert!(crate::geom::signed_area(&plate.outline) > 0.0);
        assert!(crate::geom::signed_area(&plate.inner_outline) > 0.0);
        for (face, ring) in [(false, &plate.outline), (true, &plate.inner_outline)] {
            let pts: Vec<DVec3> = p
                .vertices
                .iter()
                .map(|&v| {
                    if face {
                        plates.inner[v]
                    } else {
                        m.vertices[v].point
                    }
                })
                .collect();
            for i in 0..pts.len() {
                for j in 0..pts.len() {
                    let d3 = (pts[i] - pts[j]).length();
                    let d2 = (ring[i] - ring[j]).length();
                    assert!((d3 - d2).abs() < TOL);
                }
            }
        }
        let f = plate.frame;
        assert!((f.x.length() - 1.0).abs() < 1e-12 && f.x.dot(p.plane.normal).abs() < 1e-12);
        assert!((f.y - p.plane.normal.cross(f.x)).length() < 1e-12);
    }
}

#[test]
fn mid_and_inner_references_keep_the_tangent_planes_inside_the_plate() {
    for (reference, depth) in [(Reference::Mid, 0.5), (Reference::Inner, 1.0)] {
        let fab = Fabrication {
            reference,
            ..board(T)
        };
        let plates = make_plates(cube(R).into(), &Unused, &fab);
        for (p, s) in plates.mesh.panels.iter().zip(&plates.mesh.seeds) {
            // The seed lies on the reference face, depth·t below the outer face.
            let d = p.plane.signed_distance(s.geo.point) + depth * T;
            assert!(d.abs() < TOL, "{reference:?}: {d}");
            for &v in &p.vertices {
                assert!(p.plane.signed_distance(plates.mesh.vertices[v].point).abs() < TOL);
            }
        }
        let r_out = R + depth * T;
        for v in &plates.mesh.vertices {
            assert!((v.point.abs() - DVec3::splat(r_out)).length() < TOL);
        }
    }
}

#[test]
fn square_joints_make_prisms_and_report_the_inner_overlap() {
    let plates = make_plates(
        cube(R).into(),
        &Unused,
        &Fabrication {
            joint: Joint::Square,
            ..board(T)
        },
    );
    for p in &plates.plates {
        assert_eq!(p.outline, p.inner_outline);
        let prism = 4.0 * R * R * T;
        assert!((p.volume - prism).abs() < 1e-9 * prism);
    }
    // At a 90° ridge the prisms overlap by 2t·sin 45° at the inner face.
    let want = -2.0 * T * std::f64::consts::FRAC_1_SQRT_2;
    for c in &plates.edges {
        assert!((c.square_gap_mm.unwrap() - want).abs() < 1e-9);
    }
}

#[test]
fn scale_multiplies_the_geometry_but_not_the_thickness() {
    let plates = make_plates(
        cube(R).into(),
        &Unused,
        &Fabrication {
            scale: 0.05,
            ..board(3.0)
        },
    );
    let r = R * 0.05;
    for (v, inner) in plates.mesh.vertices.iter().zip(&plates.inner) {
        assert!((v.point.abs() - DVec3::splat(r)).length() < 1e-9 * r);
        assert!((inner.abs() - DVec3::splat(r - 3.0)).length() < 1e-9 * r);
    }
}

#[test]
fn bevels_over_the_limit_are_errors_naming_the_panels() {
    let plates = make_plates(
        cube(R).into(),
        &Unused,
        &Fabrication {
            max_bevel_deg: 30.0,
            ..board(T)
        },
    );
    let d = plates
        .diagnostics
        .iter()
        .find(|d| d.code == "bevel-over-limit")
        .expect("a 45° bevel exceeds 30°");
    assert_eq!(d.level, crate::diagnostics::Level::Error);
    assert_eq!(d.panels, (0..6).collect::<Vec<_>>());
    assert!(d.message.starts_with("12 bevels"), "{}", d.message);
    assert_eq!(plates.summary.bevels_over_limit, 12);
    assert_eq!(plates.summary.bevel_deg, [45.0, 45.0, 45.0]);
}
