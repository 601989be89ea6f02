//! Property tests of the whole model: random NURBS nets and random quadric coefficients, with
//! random lattices, jitter and jitter seeds, through the pipeline up to the panels. Either the
//! run is refused with a one-line error, or the panel mesh keeps its invariants — finite,
//! planar, trivalent (valence by vertex kind), watertight (every side on exactly one edge,
//! open sides only on cuts), counter-clockwise — where the only violation allowed is a folded
//! (clockwise) panel that the unbuildable-panel gate rejects; and every seed is a panel or is
//! named by a diagnostic.

mod props;

use plateshell::pipeline::{self, Options, Stop};
use proptest::prelude::*;
use std::fmt::Write as _;
use std::path::Path;

/// Runs the job text (with `nurbs` written beside it as `s.json`) and checks the invariants.
fn check_job(job: &str, nurbs: Option<&str>) -> Result<(), TestCaseError> {
    let tmp = tempfile::tempdir().map_err(|e| TestCaseError::fail(e.to_string()))?;
    if let Some(text) = nurbs {
        std::fs::write(tmp.path().join("s.json"), text)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
    }
    let path = tmp.path().join("job.toml");
    let job = match plateshell::job::parse(job, &path) {
        Ok(j) => j,
        Err(e) => {
            let msg = e.to_string();
            prop_assert!(!msg.contains('\n'), "multi-line error: {msg}");
            return Ok(());
        }
    };
    let options = Options {
        stop: Stop::AfterPlates,
        ..Options::default()
    };
    let outcome = match pipeline::run(&job, &options, &|_| {}) {
        Ok(o) => o,
        Err(e) => {
            let msg = e.to_string();
            prop_assert!(!msg.contains('\n'), "multi-line error: {msg}");
            prop_assert!(msg.contains("job.toml"), "error names no file: {msg}");
            return Ok(());
        }
    };
    let mesh = &outcome.planarized.mesh;
    let diagnostics = outcome.diagnostics();
    for p in &mesh.panels {
        prop_assert!(
            p.plane.normal.is_finite() && p.plane.offset.is_finite(),
            "panel {} plane not finite",
            p.id
        );
    }
    let rejected = outcome.gate.rejected_ids();
    if !rejected.is_empty() {
        prop_assert!(
            diagnostics.iter().any(|d| d.code == "unbuildable-panel"),
            "rejected panels without an unbuildable-panel error"
        );
    }
    if let Err(bad) = mesh.sanity_check() {
        for b in bad {
            let announced = b
                .strip_prefix("simple panel ")
                .and_then(|r| r.strip_suffix(" is not counter-clockwise"))
                .and_then(|id| id.parse::<usize>().ok())
                .is_some_and(|id| rejected.contains(&id));
            prop_assert!(announced, "invariant broken without a diagnostic: {b}");
        }
    }
    // Conservation: every seed a panel or named by a diagnostic.
    let named: Vec<usize> = diagnostics
        .iter()
        .flat_map(|d| d.seeds.iter().copied())
        .collect();
    for s in &outcome.seeds.seeds {
        prop_assert!(
            mesh.panels.iter().any(|p| p.seed == s.id) || named.contains(&s.id),
            "seed {} is neither a panel nor in a diagnostic",
            s.id
        );
    }
    Ok(())
}

/// `[ornament]` with a random lattice, cell count, jitter and jitter seed.
fn ornament() -> impl Strategy<Value = String> {
    (
        prop::sample::select(vec!["hex", "square", "triangle", "brick", "rhombic"]),
        3i64..8,
        3i64..7,
        prop_oneof![Just(0.0), 0.0..0.3f64],
        any::<u64>(),
    )
        .prop_map(|(lattice, nu, nv, jitter, seed)| {
            format!(
                "[ornament]\nlattice = \"{lattice}\"\ncells = [{nu}, {nv}]\njitter = {jitter:?}\nrandom_seed = {seed}\n"
            )
        })
}

/// A quadric: sphere, ellipsoid, paraboloid (either sign) or hypar, with its domain.
fn quadric() -> impl Strategy<Value = String> {
    prop_oneof![
        (2.0..10.0f64, -60.0..-10.0f64, 10.0..60.0f64, 5.0..40.0f64).prop_map(
            |(r, u0, u1, v0)| format!(
                "[surface]\ntype = \"sphere\"\nradius = {r:?}\n[surface.domain]\nu = [{u0:?}, {u1:?}]\nv = [{v0:?}, {:?}]\n",
                v0 + 35.0
            )
        ),
        (
            prop::array::uniform3(2.0..8.0f64),
            -50.0..-10.0f64,
            10.0..50.0f64
        )
            .prop_map(|(r, u0, u1)| format!(
                "[surface]\ntype = \"ellipsoid\"\nradii = [{:?}, {:?}, {:?}]\n[surface.domain]\nu = [{u0:?}, {u1:?}]\nv = [-30.0, 30.0]\n",
                r[0], r[1], r[2]
            )),
        (-0.3..0.3f64, -0.3..0.3f64, 1.0..4.0f64, 1.0..4.0f64)
            .prop_filter("not flat", |(kx, ky, _, _)| kx.abs() + ky.abs() > 0.01)
            .prop_map(|(kx, ky, w, h)| format!(
                "[surface]\ntype = \"paraboloid\"\nkx = {kx:?}\nky = {ky:?}\n[surface.domain]\nu = [{:?}, {w:?}]\nv = [{:?}, {h:?}]\n",
                -w, -h
            )),
        (-0.3..0.3f64)
            .prop_filter("not flat", |c| c.abs() > 0.01)
            .prop_map(|c| format!("[surface]\ntype = \"hypar\"\nc = {c:?}\n")),
    ]
}

/// A NURBS JSON: degree 2 or 3, a 4–6 × 4–6 net over a 10 × 8 m grid with random heights
/// (±2 m), xy jitter under 30 % of the grid step, and (sometimes) random weights in
/// [0.5, 2].
fn nurbs_net() -> impl Strategy<Value = String> {
    (2usize..=3, 4usize..=6, 4usize..=6).prop_flat_map(|(degree, nu, nv)| {
        (
            Just(degree),
            Just(nu),
            Just(nv),
            prop::collection::vec((-0.3..0.3f64, -0.3..0.3f64, -2.0..2.0f64), nu * nv),
            prop::option::of(prop::collection::vec(0.5..2.0f64, nu * nv)),
        )
            .prop_map(|(degree, nu, nv, net, weights)| {
                let knots = |n: usize| {
                    let inner = n - degree;
                    let mut k = vec![0.0; degree + 1];
                    k.extend((1..inner).map(|i| i as f64));
                    k.extend(vec![inner as f64; degree + 1]);
                    k
                };
                let (dx, dy) = (10.0 / (nu - 1) as f64, 8.0 / (nv - 1) as f64);
                let mut cps = String::from("[");
                let mut ws = String::from("[");
                for i in 0..nu {
                    cps.push('[');
                    ws.push('[');
                    for j in 0..nv {
                        let (jx, jy, z) = net[i * nv + j];
                        let sep = if j + 1 < nv { ", " } else { "" };
                        let _ = write!(
                            cps,
                            "[{:?}, {:?}, {z:?}]{sep}",
                            i as f64 * dx + jx * dx,
                            j as f64 * dy + jy * dy
                        );
                        let w = weights.as_ref().map_or(1.0, |w| w[i * nv + j]);
                        let _ = write!(ws, "{w:?}{sep}");
                    }
                    let sep = if i + 1 < nu { "], " } else { "]" };
                    cps.push_str(sep);
                    ws.push_str(sep);
                }
                cps.push(']');
                ws.push(']');
                format!(
                    "{{\"degree_u\": {degree}, \"degree_v\": {degree}, \"knots_u\": {:?}, \"knots_v\": {:?}, \"control_points\": {cps}, \"weights\": {ws}}}",
                    knots(nu),
                    knots(nv)
                )
            })
    })
}

proptest! {
    #![proptest_config(props::config(24, 10))]

    #[test]
    fn quadrics_with_random_seeds_keep_the_model_invariants(
        surface in quadric(),
        ornament in ornament(),
    ) {
        check_job(&format!("{surface}{ornament}"), None)?;
    }

    #[test]
    fn nurbs_nets_with_random_seeds_keep_the_model_invariants(
        net in nurbs_net(),
        ornament in ornament(),
    ) {
        let job = format!("[surface]\ntype = \"nurbs\"\nfile = \"s.json\"\n{ornament}");
        check_job(&job, Some(&net))?;
    }
}

#[test]
fn the_sample_nurbs_keeps_the_model_invariants() {
    let net = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("samples/pavilion-surface.json"),
    )
    .unwrap();
    let job = "[surface]\ntype = \"nurbs\"\nfile = \"s.json\"\n[ornament]\ncells = [6, 5]\n";
    check_job(job, Some(&net)).unwrap();
}

/// Found by `nurbs_nets_with_random_seeds_keep_the_model_invariants` before its generator was
/// narrowed: "Corner vertex 66 is in 2 panels (want 1)", with no diagnostic: a panel that
/// passed exactly through a point on two cuts was clipped there twice (fixed in assembly).
#[test]
fn regression_rational_nurbs_corner_vertex_in_two_panels() {
    let net = r#"{"degree_u": 3, "degree_v": 3, "knots_u": [0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0], "knots_v": [0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0], "control_points": [[[0.0, 0.0, -0.7151717171111796], [0.0, 2.6666666666666665, -0.43447033848035327], [0.0, 5.333333333333333, -0.10039798187837168], [0.0, 8.0, 0.6050639530818261]], [[3.3333333333333335, 0.0, -0.19109849987414063], [3.1086095570187293, 2.6666666666666665, 0.69594067258168], [3.3333333333333335, 5.333333333333333, 0.3256374963484451], [3.0734032799421063, 8.0, 0.7085561536401952]], [[6.405857235644436, -0.15408218913242044, -0.28788982705179517], [6.666666666666667, 2.6666666666666665, 0.0], [6.666666666666667, 5.333333333333333, 0.8202791389387089], [6.666666666666667, 8.0, 0.0]], [[10.0, 0.0, 0.9474105621503195], [10.0, 2.6666666666666665, 0.0], [10.0, 5.333333333333333, 0.0], [10.0, 8.0, 0.0]]], "weights": [[0.5, 1.3914327965028703, 1.8434228778971629, 0.5], [0.5, 1.9282630143270294, 0.5, 0.5], [1.7857153517640263, 1.17003987033569, 0.5, 1.4965731845784196], [0.5, 0.5, 0.5, 0.5]]}"#;
    let job = "[surface]\ntype = \"nurbs\"\nfile = \"s.json\"\n[ornament]\nlattice = \"rhombic\"\n\
               cells = [3, 3]\njitter = 0.0\nrandom_seed = 2496468538644927555\n";
    check_job(job, Some(net)).unwrap();
}

/// The first case found, with heights ±2 m and xy jitter ±30 %.
#[test]
fn regression_nurbs_corner_vertex_in_two_panels() {
    let net = r#"{"degree_u": 3, "degree_v": 3, "knots_u": [0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 2.0, 2.0, 2.0], "knots_v": [0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 2.0, 2.0, 2.0], "control_points": [[[0.0, 0.0, 0.0], [0.0, 2.0, 0.0], [0.6807514296400583, 4.0, 0.29792895554198984], [0.0, 6.0, 0.0], [0.0, 8.0, 0.0]], [[2.5, 0.0, 0.0], [2.5, 2.0, 0.0], [2.5, 4.0, 0.0], [2.5, 6.0, 0.0], [2.5, 8.0, 0.0]], [[5.0, 0.0, 0.0], [5.0, 2.0, 0.0], [5.0, 4.0, -1.5699097779978493], [5.0, 6.0, 0.0], [5.0, 8.0, 0.0]], [[7.5, 0.0, 0.0], [7.456390334239648, 2.0, 0.0], [7.5, 4.0, 1.823259590969823], [7.5, 6.0, -1.186612443066457], [7.5, 8.0, 1.8686392428746776]], [[10.0, 0.0, 1.1873035095938174], [10.225473812974286, 2.0, -0.9489871954479997], [10.0, 4.0, -0.1217025241176427], [10.249682690128646, 6.0, -1.0170911479442142], [10.296746338414067, 8.0, 1.2181573716446588]]]}"#;
    let job = "[surface]\ntype = \"nurbs\"\nfile = \"s.json\"\n[ornament]\nlattice = \"brick\"\n\
               cells = [7, 4]\njitter = 0.0\nrandom_seed = 16368091517308081443\n";
    check_job(job, Some(net)).unwrap();
}

/// Found by `quadrics_with_random_seeds_keep_the_model_invariants`: the untangle pass made no
/// flip, but its undone trial flips left triangles at other indices, and the vertices solved
/// before it were matched to the wrong triangles (vertices 136 mm off their panel planes).
#[test]
fn regression_untangle_trial_flips_keep_vertices_on_their_planes() {
    let job =
        "[surface]\ntype = \"paraboloid\"\nkx = -0.26074941861770756\nky = 0.005436437884389436\n\
               [surface.domain]\nu = [-1.0, 1.0]\nv = [-1.0, 1.0]\n\
               [ornament]\nlattice = \"hex\"\ncells = [5, 3]\njitter = 0.15460225535443442\n\
               random_seed = 393122012888900\n";
    check_job(job, None).unwrap();
}
