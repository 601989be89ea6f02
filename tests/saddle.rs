//! The untangle pass on a strongly hyperbolic shell, through the pipeline as `check` runs it:
//! z = ½(x² − 0.2y²) per m over 2 × 2 m, a jittered hex lattice of about 1200 seeds.

use plateshell::pipeline::{self, Options, Stop};
use std::path::Path;

/// The saddle job with `cells` and `neighbours`.
fn saddle(cells: [usize; 2], neighbours: &str) -> pipeline::Outcome {
    let text = format!(
        "[job]\nname = \"saddle\"\nunits = \"m\"\n\
         [surface]\ntype = \"paraboloid\"\nkx = 1.0\nky = -0.2\n\
         [surface.domain]\nu = [-1.0, 1.0]\nv = [-1.0, 1.0]\n\
         [ornament]\nlattice = \"hex\"\ncells = [{}, {}]\njitter = 0.3\n\
         [planarize]\nneighbours = \"{neighbours}\"\n",
        cells[0], cells[1]
    );
    let job = plateshell::job::parse(&text, Path::new("saddle.toml")).expect("the job is valid");
    let options = Options {
        stop: Stop::AfterPlates,
        ..Options::default()
    };
    pipeline::run(&job, &options, &|_| {}).expect("the saddle planarizes")
}

/// Border panels the pass opens by peeling hull triangles are judged as the cuts finish them:
/// none may reach a far corner of the domain (before that check, peels whose new rays grazed a
/// cut left 4 far vertices here), and the pass still repairs the outer rows.
#[test]
fn peeled_border_panels_stay_near_their_seeds() {
    for neighbours in ["exact", "curvature"] {
        let o = saddle([40, 30], neighbours);
        let q = &o.planarized.quality;
        assert_eq!(q.far_vertices, 0, "{neighbours}");
        assert!(q.all.non_simple * 100 <= q.all.panels, "{neighbours} {q:?}");
        let peels: usize = o
            .planarized
            .neighbour_stats
            .phases
            .iter()
            .map(|p| p.peeled)
            .sum();
        assert!(peels > 0, "{neighbours}");
    }
}
