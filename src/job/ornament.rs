//! `[ornament]`: lattice, cell count or spacing, motif, wallpaper symmetry, jitter, region, seed
//! file and local adjustments. Validation that needs no seeds happens here (every bad value
//! names its key); conversion to internal uv uses `surface.uv_scale`.

use super::{limits, seeds_file, Invalid, JobError, ResolvedSurface};
use crate::ornament::{
    Adjust, CellSize, Lattice, Pattern, Region, SeedSource, WallpaperGroup, MAX_JITTER, MAX_SEEDS,
};
pub use crate::ornament::{ResolvedOrnament, DEFAULT_CELLS};
use glam::DVec2;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// `region` as written (job uv units).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum RegionSpec {
    /// `{ ellipse = { center = [u, v], radii = [ru, rv] } }`.
    Ellipse {
        /// Centre.
        center: [f64; 2],
        /// Semi-axes along u and v.
        radii: [f64; 2],
    },
    /// `{ polygon = [[u, v], ...] }`: a simple polygon, either orientation.
    Polygon(Vec<[f64; 2]>),
}

/// One `[[ornament.adjust]]` entry as written: `id` with `du`/`dv` (move), `id` with
/// `remove = true`, or `add = [u, v]` alone.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdjustSpec {
    /// The seed to move or remove.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub id: Option<usize>,
    /// Move along u (job uv units).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub du: Option<f64>,
    /// Move along v (job uv units).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dv: Option<f64>,
    /// Remove the seed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub remove: Option<bool>,
    /// Add a seed here (job uv units).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub add: Option<[f64; 2]>,
}

/// `[ornament]` as written. Every key is optional; the default is a hex lattice of
/// [`DEFAULT_CELLS`] with one seed per cell.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OrnamentSpec {
    /// `hex` | `square` | `triangle` | `brick` | `rhombic` (default `hex`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub lattice: Option<String>,
    /// Cells along u and v over the domain.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cells: Option<[i64; 2]>,
    /// Target seed distance on the surface (job units); replaces `cells`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spacing: Option<f64>,
    /// Motif points in cell coordinates, each in [0, 1]² (default: the lattice's own).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motif: Option<Vec<[f64; 2]>>,
    /// One of the 17 wallpaper groups (default `p1`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub symmetry: Option<String>,
    /// Random displacement, a fraction of the cell in [0, 0.5) (default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub jitter: Option<f64>,
    /// Seed of the jitter's random generator (default 1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub random_seed: Option<u64>,
    /// Keep only seeds inside this uv region.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub region: Option<RegionSpec>,
    /// A CSV of uv seeds, relative to the job file; replaces the lattice.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub points: Option<PathBuf>,
    /// Local control: move, remove or add one seed each.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub adjust: Vec<AdjustSpec>,
    /// The most seeds a job may ask for (default [`MAX_SEEDS`], 2 million): more is refused
    /// before any seed is made.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_seeds: Option<i64>,
}

fn fmt_pair(p: [f64; 2]) -> String {
    format!("[{}, {}]", p[0], p[1])
}

fn finite_pair(key: &str, p: [f64; 2]) -> Result<DVec2, Invalid> {
    if p.iter().all(|x| x.is_finite()) {
        Ok(DVec2::from(p))
    } else {
        Err(Invalid::new(key, fmt_pair(p), "must be finite numbers"))
    }
}

impl OrnamentSpec {
    /// Validates and converts to internal uv (`surface.uv_scale`), reading `points` relative
    /// to `base`; `job` names the job file in errors.
    pub fn resolve(
        &self,
        len_mm: f64,
        surface: &ResolvedSurface,
        base: &Path,
        job: &Path,
    ) -> Result<ResolvedOrnament, JobError> {
        let invalid = |e: Invalid| JobError::invalid(job, e);
        let scale = surface.uv_scale;
        let domain = surface.domain;
        let max_seeds = self.max_seeds().map_err(invalid)?;
        let source = match &self.points {
            Some(file) => {
                let conflicts = [
                    ("lattice", self.lattice.is_some()),
                    ("cells", self.cells.is_some()),
                    ("spacing", self.spacing.is_some()),
                    ("motif", self.motif.is_some()),
                    ("symmetry", self.symmetry.is_some()),
                    ("jitter", self.jitter.is_some_and(|j| j != 0.0)),
                ];
                if let Some((key, _)) = conflicts.iter().find(|c| c.1) {
                    return Err(invalid(Invalid::new(
                        "ornament.points",
                        format!("{:?}", file.display().to_string()),
                        format!("a points file replaces the lattice; remove ornament.{key}"),
                    )));
                }
                let path = base.join(file);
                let rows = seeds_file::read(&path, max_seeds)?;
                let mut uv = Vec::with_capacity(rows.len());
                for (line, p) in rows {
                    let q = p * scale;
                    if !domain.contains(q.x, q.y) {
                        return Err(JobError::SideFile {
                            path: path.clone(),
                            line: Some(line),
                            detail: format!(
                                "seed ({}, {}) lies outside the surface domain u = [{}, {}], \
                                 v = [{}, {}]",
                                p.x,
                                p.y,
                                domain.u[0] / scale,
                                domain.u[1] / scale,
                                domain.v[0] / scale,
                                domain.v[1] / scale
                            ),
                        });
                    }
                    uv.push(q);
                }
                SeedSource::Points { file: path, uv }
            }
            None => SeedSource::Lattice(self.pattern(len_mm, max_seeds).map_err(invalid)?),
        };
        let jitter = self.jitter.unwrap_or(0.0);
        if !(0.0..MAX_JITTER).contains(&jitter) {
            return Err(invalid(Invalid::new(
                "ornament.jitter",
                jitter,
                "must be in [0, 0.5): a fraction of the cell (at 0.5 neighbouring seeds could \
                 coincide)",
            )));
        }
        let region = match &self.region {
            None => None,
            Some(r) => Some(resolve_region(r, scale).map_err(invalid)?),
        };
        let mut adjust = Vec::with_capacity(self.adjust.len());
        for (i, a) in self.adjust.iter().enumerate() {
            adjust.push(resolve_adjust(i, a, scale, &domain).map_err(invalid)?);
        }
        Ok(ResolvedOrnament {
            source,
            jitter,
            random_seed: self.random_seed.unwrap_or(1),
            region,
            adjust,
            uv_scale: scale,
            max_seeds,
        })
    }

    /// `max_seeds`, validated (≥ 1), or the default.
    fn max_seeds(&self) -> Result<usize, Invalid> {
        match self.max_seeds {
            None => Ok(MAX_SEEDS),
            Some(n) if n >= 1 => Ok(usize::try_from(n).unwrap_or(usize::MAX)),
            Some(n) => Err(Invalid::new(
                "ornament.max_seeds",
                n,
                "must be at least 1 (the default is 2000000)",
            )),
        }
    }

    fn pattern(&self, len_mm: f64, max_seeds: usize) -> Result<Pattern, Invalid> {
        let lattice = match &self.lattice {
            None => Lattice::Hex,
            Some(name) => Lattice::from_name(name).ok_or_else(|| {
                Invalid::new(
                    "ornament.lattice",
                    format!("{name:?}"),
                    "unknown lattice; use hex, square, triangle, brick or rhombic",
                )
            })?,
        };
        let symmetry = match &self.symmetry {
            None => WallpaperGroup::P1,
            Some(name) => WallpaperGroup::from_name(name).ok_or_else(|| {
                Invalid::new(
                    "ornament.symmetry",
                    format!("{name:?}"),
                    format!(
                        "unknown wallpaper group; use one of {}",
                        names(&WallpaperGroup::ALL)
                    ),
                )
            })?,
        };
        if !symmetry.fits(lattice) {
            return Err(Invalid::new(
                "ornament.symmetry",
                format!("{:?}", symmetry.name()),
                format!(
                    "{} needs {}, not lattice = {:?}; with {} use one of {}",
                    symmetry.name(),
                    symmetry.needs(),
                    lattice.name(),
                    lattice.name(),
                    names(&WallpaperGroup::fitting(lattice))
                ),
            ));
        }
        let motif = match &self.motif {
            None => lattice.default_motif(),
            Some(pts) => {
                if pts.is_empty() {
                    return Err(Invalid::new(
                        "ornament.motif",
                        "[]",
                        "needs at least one point (or leave it out for the lattice's own)",
                    ));
                }
                let mut out = Vec::with_capacity(pts.len());
                for (i, &p) in pts.iter().enumerate() {
                    let inside = p.iter().all(|x| x.is_finite() && (0.0..=1.0).contains(x));
                    if !inside {
                        return Err(Invalid::new(
                            format!("ornament.motif[{i}]"),
                            fmt_pair(p),
                            "lies outside the unit cell: cell coordinates must be in [0, 1]",
                        ));
                    }
                    out.push(DVec2::from(p));
                }
                out
            }
        };
        let copies = motif.len() * symmetry.cell_ops(lattice).map_or(1, |o| o.len());
        let size = match (self.cells, self.spacing) {
            (Some(c), Some(s)) => {
                return Err(Invalid::new(
                    "ornament.spacing",
                    s,
                    format!(
                        "give either cells ({}) or spacing, not both",
                        fmt_pair([c[0] as f64, c[1] as f64])
                    ),
                ))
            }
            (Some(c), None) => {
                if c[0] < 1 || c[1] < 1 {
                    return Err(Invalid::new(
                        "ornament.cells",
                        format!("[{}, {}]", c[0], c[1]),
                        "needs at least one cell along u and along v",
                    ));
                }
                let count = (c[0] as f64) * (c[1] as f64) * copies as f64;
                if count > max_seeds as f64 {
                    return Err(Invalid::new(
                        "ornament.cells",
                        format!("[{}, {}]", c[0], c[1]),
                        format!(
                            "gives about {count} seeds, more than ornament.max_seeds = \
                             {max_seeds}; use fewer cells or raise max_seeds"
                        ),
                    ));
                }
                CellSize::Cells([c[0] as usize, c[1] as usize])
            }
            (None, Some(s)) => {
                if !(s.is_finite() && s > 0.0) {
                    return Err(Invalid::new(
                        "ornament.spacing",
                        s,
                        "must be a positive length (job units)",
                    ));
                }
                CellSize::Spacing {
                    mm: s * len_mm,
                    written: s,
                }
            }
            (None, None) => CellSize::Cells(DEFAULT_CELLS),
        };
        Ok(Pattern {
            lattice,
            size,
            motif,
            symmetry,
        })
    }
}

fn names(groups: &[WallpaperGroup]) -> String {
    groups
        .iter()
        .map(|g| g.name())
        .collect::<Vec<_>>()
        .join(", ")
}

fn resolve_region(r: &RegionSpec, scale: f64) -> Result<Region, Invalid> {
    match r {
        RegionSpec::Ellipse { center, radii } => {
            let c = finite_pair("ornament.region.ellipse.center", *center)?;
            let rr = finite_pair("ornament.region.ellipse.radii", *radii)?;
            if rr.x <= 0.0 || rr.y <= 0.0 {
                return Err(Invalid::new(
                    "ornament.region.ellipse.radii",
                    fmt_pair(*radii),
                    "both semi-axes must be positive",
                ));
            }
            for (k, x) in [
                ("center", c.x),
                ("center", c.y),
                ("radii", rr.x),
                ("radii", rr.y),
            ] {
                let key = format!("ornament.region.ellipse.{k}");
                limits::at_most(&key, x, x * scale, limits::MAX_EXTENT_MM)?;
            }
            Ok(Region::Ellipse {
                center: c * scale,
                radii: rr * scale,
            })
        }
        RegionSpec::Polygon(pts) => {
            let key = "ornament.region.polygon";
            let shown = || {
                let s: Vec<String> = pts.iter().map(|&p| fmt_pair(p)).collect();
                format!("[{}]", s.join(", "))
            };
            if pts.len() < 3 {
                return Err(Invalid::new(key, shown(), "needs at least three points"));
            }
            let mut poly = Vec::with_capacity(pts.len());
            for (i, &p) in pts.iter().enumerate() {
                let k = format!("{key}[{i}]");
                let q = finite_pair(&k, p)?;
                for x in [q.x, q.y] {
                    limits::at_most(&k, x, x * scale, limits::MAX_EXTENT_MM)?;
                }
                poly.push(q * scale);
            }
            let area = crate::geom::signed_area(&poly);
            if area == 0.0 || !crate::geom::is_simple(&poly) {
                return Err(Invalid::new(
                    key,
                    shown(),
                    "must be a simple polygon (no crossing sides) with non-zero area",
                ));
            }
            if area < 0.0 {
                poly.reverse();
            }
            Ok(Region::Polygon(poly))
        }
    }
}

fn resolve_adjust(
    i: usize,
    a: &AdjustSpec,
    scale: f64,
    domain: &crate::surface::UvDomain,
) -> Result<Adjust, Invalid> {
    let key = format!("ornament.adjust[{i}]");
    let remove = a.remove.unwrap_or(false);
    let moves = a.du.is_some() || a.dv.is_some();
    if let Some(p) = a.add {
        if a.id.is_some() || moves || remove {
            return Err(Invalid::new(
                format!("{key}.add"),
                fmt_pair(p),
                "an add entry takes no id, du, dv or remove; put those in their own entry",
            ));
        }
        let uv = finite_pair(&format!("{key}.add"), p)? * scale;
        if !domain.contains(uv.x, uv.y) {
            return Err(Invalid::new(
                format!("{key}.add"),
                fmt_pair(p),
                format!(
                    "lies outside the surface domain u = [{}, {}], v = [{}, {}]",
                    domain.u[0] / scale,
                    domain.u[1] / scale,
                    domain.v[0] / scale,
                    domain.v[1] / scale
                ),
            ));
        }
        return Ok(Adjust::Add { uv });
    }
    let Some(id) = a.id else {
        return Err(Invalid::new(
            key,
            "{}",
            "needs id with du/dv (move) or remove = true, or add = [u, v]",
        ));
    };
    match (remove, moves) {
        (true, true) => Err(Invalid::new(
            format!("{key}.remove"),
            "true",
            "an entry either moves (du/dv) or removes a seed, not both",
        )),
        (true, false) => Ok(Adjust::Remove { id }),
        (false, true) => {
            let d = finite_pair(
                &format!("{key}.du/dv"),
                [a.du.unwrap_or(0.0), a.dv.unwrap_or(0.0)],
            )?;
            Ok(Adjust::Move {
                id,
                delta: d * scale,
            })
        }
        (false, false) => Err(Invalid::new(
            format!("{key}.id"),
            id,
            "nothing to do: add du/dv to move the seed or remove = true",
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ornament::{CellSize, Lattice, SeedSource, WallpaperGroup};
    use std::path::Path;

    fn job(ornament: &str) -> Result<super::super::Job, super::super::JobError> {
        let text = format!(
            "[job]\nunits = \"mm\"\n[surface]\ntype = \"paraboloid\"\nkx = 0.001\nky = 0.001\n\
             [surface.domain]\nu = [0.0, 10.0]\nv = [0.0, 10.0]\n[ornament]\n{ornament}\n"
        );
        super::super::parse(&text, Path::new("job.toml"))
    }

    fn err(ornament: &str) -> String {
        let e = job(ornament).expect_err(ornament).to_string();
        assert!(!e.contains('\n'), "one line: {e}");
        e
    }

    #[test]
    fn good_job_resolves_every_key() {
        let j = job(
            "lattice = \"rhombic\"\ncells = [4, 3]\nmotif = [[0.2, 0.3]]\nsymmetry = \"cmm\"\n\
             jitter = 0.1\nrandom_seed = 7\nregion = { polygon = [[1, 1], [1, 9], [9, 9], [9, 1]] }\n\
             [[ornament.adjust]]\nid = 3\ndu = 0.1\n[[ornament.adjust]]\nid = 4\nremove = true\n\
             [[ornament.adjust]]\nadd = [5.0, 5.0]\n",
        )
        .unwrap();
        let o = &j.ornament;
        assert_eq!(o.jitter, 0.1);
        assert_eq!(o.random_seed, 7);
        assert_eq!(o.adjust.len(), 3);
        // The clockwise polygon was turned counter-clockwise.
        let b = o.region_border(0).unwrap();
        assert!(crate::geom::signed_area(&b) > 0.0);
        match &o.source {
            SeedSource::Lattice(p) => {
                assert_eq!(
                    (p.lattice, p.symmetry, p.size),
                    (
                        Lattice::Rhombic,
                        WallpaperGroup::Cmm,
                        CellSize::Cells([4, 3])
                    )
                );
            }
            SeedSource::Points { .. } => panic!("lattice expected"),
        }
        let _ = OrnamentSpec::default();
    }

    #[test]
    fn bad_ornament_input_is_one_clear_line() {
        let e = err("motif = [[0.5, 1.2]]");
        assert!(
            e.contains("ornament.motif[0] = [0.5, 1.2]: lies outside the unit cell"),
            "{e}"
        );
        let e = err("symmetry = \"p5\"");
        assert!(
            e.contains("ornament.symmetry = \"p5\": unknown wallpaper group"),
            "{e}"
        );
        let e = err("lattice = \"hex\"\nsymmetry = \"p4\"");
        assert!(
            e.contains("p4 needs a square lattice, not lattice = \"hex\""),
            "{e}"
        );
        let e = err("lattice = \"square\"\nsymmetry = \"p6\"");
        assert!(e.contains("p6 needs a hexagonal lattice"), "{e}");
        let e = err("cells = [0, 4]");
        assert!(
            e.contains("ornament.cells = [0, 4]: needs at least one cell"),
            "{e}"
        );
        let e = err("jitter = 0.5");
        assert!(e.contains("ornament.jitter = 0.5"), "{e}");
        let e = err("lattice = \"pentagon\"");
        assert!(
            e.contains("ornament.lattice = \"pentagon\": unknown lattice"),
            "{e}"
        );
        let e = err("cells = [3, 3]\nspacing = 1.0");
        assert!(e.contains("not both"), "{e}");
        let e = err("[[ornament.adjust]]\nid = 2");
        assert!(
            e.contains("ornament.adjust[0].id = 2: nothing to do"),
            "{e}"
        );
        let e = err("[[ornament.adjust]]\nadd = [50.0, 1.0]");
        assert!(
            e.contains("ornament.adjust[0].add = [50, 1]: lies outside"),
            "{e}"
        );
        let e = err("region = { polygon = [[0, 0], [1, 1], [1, 0], [0, 1]] }");
        assert!(e.contains("ornament.region.polygon"), "{e}");
    }

    #[test]
    fn points_file_seeds_and_its_errors() {
        let dir = tempfile::tempdir().unwrap();
        let csv = dir.path().join("seeds.csv");
        std::fs::write(&csv, "u,v\n1,1\n2,2\n# note\n3,1\n").unwrap();
        let text = |o: &str| {
            format!(
                "[job]\nunits = \"mm\"\n[surface]\ntype = \"paraboloid\"\nkx = 0.001\nky = 0.001\n\
                 [surface.domain]\nu = [0.0, 10.0]\nv = [0.0, 10.0]\n[ornament]\n{o}\n"
            )
        };
        let jp = dir.path().join("job.toml");
        let j = super::super::parse(&text("points = \"seeds.csv\""), &jp).unwrap();
        let set = crate::ornament::generate(
            &j.ornament,
            &*crate::surface::build(&j.surface),
            &j.surface.domain,
        )
        .unwrap();
        assert_eq!(
            set.seeds.iter().map(|s| s.id).collect::<Vec<_>>(),
            vec![0, 1, 2]
        );
        assert_eq!(set.seeds[2].uv, DVec2::new(3.0, 1.0));

        std::fs::write(&csv, "1,1\n2;2\n").unwrap();
        let e = super::super::parse(&text("points = \"seeds.csv\""), &jp)
            .unwrap_err()
            .to_string();
        assert!(
            e.ends_with("seeds.csv:2: expected two numbers \"u,v\", found 1 fields in \"2;2\""),
            "{e}"
        );
        std::fs::write(&csv, "1,1\n20,2\n").unwrap();
        let e = super::super::parse(&text("points = \"seeds.csv\""), &jp)
            .unwrap_err()
            .to_string();
        assert!(e.contains("seeds.csv:2: seed (20, 2) lies outside"), "{e}");
        let e = super::super::parse(&text("points = \"seeds.csv\"\nlattice = \"hex\""), &jp)
            .unwrap_err()
            .to_string();
        assert!(e.contains("remove ornament.lattice"), "{e}");
    }
}
