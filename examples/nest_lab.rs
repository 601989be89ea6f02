//! One nesting run of a bench set, for studying the nester: prints the sheets used, the lower
//! bounds (the best and the area's), the utilization, the improvement iterations and the time,
//! and can dump the placed polygons.
//!
//! ```text
//! cargo run --release --example nest_lab -- --set hex --count 1000
//! cargo run --release --example nest_lab -- --set roof --iterations 200 --dump roof.json
//! ```
//!
//! The sets: `hex` (`--count` random CLT hexagons of 1–3 m across), `dome` (the 960 plates of
//! an ellipsoid dome at CLT scale), `roof` and `pavilion` (that sample's plates, its ornament
//! grown to 40 × 25 cells: the roof's non-convex butterflies, the pavilion's convex hexagons).
//! All nest on CLT master panels of 2950 × 16000 mm (`benches/nest_sets/mod.rs`).

#[path = "../benches/nest_sets/mod.rs"]
mod nest_sets;

use clap::{Parser, ValueEnum};
use glam::DVec2;
use nest_sets::{clt_panels, clt_spec, dome_panels, sample_panels, SHELL_CELLS};
use plateshell::nest::nest_parts;
use std::path::PathBuf;
use std::time::Instant;

/// The command's allocator, so the nesting runs as `plateshell` runs it.
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

/// Which parts to nest.
#[derive(Debug, Clone, Copy, ValueEnum)]
enum Set {
    Hex,
    Dome,
    Roof,
    Pavilion,
}

/// One nesting run of a bench set.
#[derive(Debug, Parser)]
struct Args {
    /// The part set.
    #[arg(long, value_enum, default_value = "hex")]
    set: Set,
    /// How many hexagons `hex` makes.
    #[arg(long, default_value_t = 1000)]
    count: usize,
    /// Improvement iterations after the construction (0: construction only).
    #[arg(long, default_value_t = 0)]
    iterations: usize,
    /// The search's seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// The time limit, seconds.
    #[arg(long, default_value_t = 60.0)]
    time: f64,
    /// Write the placed polygons here as JSON `[[sheet, [[x, y], …]], …]`.
    #[arg(long)]
    dump: Option<PathBuf>,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    let parts = match args.set {
        Set::Hex => clt_panels(args.count),
        Set::Dome => dome_panels(),
        Set::Roof => sample_panels("saddle-roof.toml", SHELL_CELLS),
        Set::Pavilion => sample_panels("pavilion.toml", SHELL_CELLS),
    };
    let mut spec = clt_spec();
    spec.max_iterations = Some(args.iterations);
    spec.random_seed = args.seed;
    spec.time_limit_s = args.time;
    let t = Instant::now();
    let layout = nest_parts(&parts, &spec, &|_| {});
    let s = &layout.summary;
    println!(
        "{:?} {} panels: {} sheets, lower bound {} (area {}), utilization {:.3}, {} iterations, \
         {:.1} s",
        args.set,
        parts.len(),
        s.sheets_used,
        s.lower_bound,
        s.area_lower_bound,
        s.utilization,
        s.iterations,
        t.elapsed().as_secs_f64()
    );
    if let Some(path) = args.dump {
        let placed: Vec<(usize, Vec<DVec2>)> = layout
            .placements
            .iter()
            .zip(&parts)
            .filter_map(|(pl, p)| pl.map(|pl| (pl.sheet, pl.pose().apply_polygon(p))))
            .collect();
        std::fs::write(path, serde_json::to_string(&placed)?)?;
    }
    Ok(())
}
