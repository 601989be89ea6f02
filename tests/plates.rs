//! Plates of the samples through the library: bevel signs on a dome and a saddle, and the
//! mitre and offset invariants on real meshes.

use plateshell::pipeline::{self, Options, Outcome, Stop};
use std::path::PathBuf;

fn run_sample(name: &str) -> Outcome {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("samples")
        .join(name);
    let job = plateshell::job::load(&path).expect("the sample loads");
    let options = Options {
        stop: Stop::AfterPlates,
        ..Options::default()
    };
    pipeline::run(&job, &options, &|_| {}).expect("the sample runs")
}

fn interior_bevels(o: &Outcome) -> Vec<f64> {
    let plates = o.plates.as_ref().expect("the sample has [fabricate]");
    plates
        .mesh
        .edges
        .iter()
        .zip(&plates.edges)
        .filter(|(e, _)| e.panels.len() == 2)
        .map(|(_, c)| c.bevel_deg)
        .collect()
}

#[test]
fn a_dome_has_only_ridges_and_every_inner_face_is_smaller() {
    let o = run_sample("pavilion.toml");
    let bevels = interior_bevels(&o);
    assert!(!bevels.is_empty());
    let valleys: Vec<_> = bevels.iter().filter(|b| **b <= 0.0).collect();
    assert!(valleys.is_empty(), "valleys on a dome: {valleys:?}");
    // Boundary plates end in their cut planes, which may lean either way; every plate whose
    // sides are all ridges has the smaller inner face.
    let plates = o.plates.as_ref().unwrap();
    let interior: Vec<_> = plates.mesh.panels.iter().filter(|p| !p.boundary).collect();
    assert!(!interior.is_empty());
    for p in interior {
        let plate = &plates.plates[p.id];
        assert!(plate.area_inner < plate.area_outer, "P-{:04}", p.id + 1);
    }
}

#[test]
fn a_saddle_has_ridges_and_valleys() {
    let o = run_sample("saddle-roof.toml");
    let bevels = interior_bevels(&o);
    assert!(bevels.iter().any(|b| *b > 0.0), "no ridge");
    assert!(bevels.iter().any(|b| *b < 0.0), "no valley");
}

#[test]
fn inner_vertices_lie_on_every_plate_offset_plane_and_side_faces_are_mitres() {
    for name in ["pavilion.toml", "saddle-roof.toml", "ellipsoid-cap.toml"] {
        let o = run_sample(name);
        let plates = o.plates.as_ref().unwrap();
        let m = &plates.mesh;
        let t = plates.thickness;
        for p in &m.panels {
            for &v in &p.vertices {
                if !m.vertices[v].flags.is_empty() {
                    continue;
                }
                let d = p.plane.signed_distance(plates.inner[v]) + t;
                assert!(d.abs() <= 1e-9 * t, "{name}: vertex {v}: {d}");
            }
        }
        let size = m.spacing;
        for e in m.edges.iter().filter(|e| e.panels.len() == 2) {
            let [a, b] = e.vertices;
            if !(m.vertices[a].flags.is_empty() && m.vertices[b].flags.is_empty()) {
                continue;
            }
            let (np, nq) = (
                m.panels[e.panels[0]].plane.normal,
                m.panels[e.panels[1]].plane.normal,
            );
            if (np - nq).length() < 1e-6 {
                continue;
            }
            let mitre = (np - nq).normalize();
            let quad = [
                m.vertices[a].point,
                m.vertices[b].point,
                plates.inner[b],
                plates.inner[a],
            ];
            for q in quad {
                let off = (q - quad[0]).dot(mitre);
                assert!(off.abs() < 1e-9 * size, "{name}: edge {}: {off}", e.id);
            }
        }
    }
}

#[test]
fn every_sample_mesh_is_planar_trivalent_and_watertight_with_one_panel_per_seed() {
    for name in [
        "pavilion.toml",
        "pavilion-model.toml",
        "saddle-roof.toml",
        "ellipsoid-cap.toml",
    ] {
        let o = run_sample(name);
        let mesh = &o.planarized.mesh;
        if let Err(problems) = mesh.sanity_check() {
            panic!(
                "{name}: {} problems, first: {:?}",
                problems.len(),
                &problems[..problems.len().min(5)]
            );
        }
        assert_eq!(
            mesh.panels.len(),
            mesh.seeds.len(),
            "{name}: a panel per kept seed"
        );
        assert_eq!(
            mesh.seeds.len(),
            o.seeds.seeds.len(),
            "{name}: every seed kept"
        );
    }
}
