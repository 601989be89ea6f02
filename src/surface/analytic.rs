//! Analytic surfaces of the job file: sphere, ellipsoid, torus (angles in degrees) and the graphs
//! z = f(x, y) paraboloid, hypar and monkey saddle (x, y in mm). Every derivative is exact.
//!
//! `center` translates the whole surface: S(u, v) = center + S₀(u, v). For the graph types the
//! uv domain is therefore relative to the center (u = x − center.x, v = y − center.y).

use super::{Derivatives, Surface, UvDomain};
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// Radians per degree: the chain-rule factor of every angular parameter.
const RAD: f64 = std::f64::consts::PI / 180.0;

/// Longitude and torus angles: [-360, 360] so a patch may straddle ±180°; the job layer also
/// limits a periodic range to one turn (360°).
const ANGLE_DOMAIN: [f64; 2] = [-360.0, 360.0];

/// An unbounded (x, y) domain of the graph types.
const PLANE_DOMAIN: UvDomain = UvDomain {
    u: [f64::NEG_INFINITY, f64::INFINITY],
    v: [f64::NEG_INFINITY, f64::INFINITY],
};

/// Sphere of radius `radius` (mm) about `center`; (u, v) = (longitude, latitude) in degrees.
/// S = center + R (cos v cos u, cos v sin u, sin v); the normal S_u × S_v points outward.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Sphere {
    /// Radius, mm (> 0).
    pub radius: f64,
    /// Center, mm.
    pub center: DVec3,
}

impl Sphere {
    /// A sphere; `radius` must be positive and finite (the job layer checks it).
    pub fn new(radius: f64, center: DVec3) -> Self {
        Sphere { radius, center }
    }
}

impl Surface for Sphere {
    fn eval(&self, u: f64, v: f64) -> Derivatives {
        ellipsoid_eval(DVec3::splat(self.radius), self.center, u, v)
    }

    fn natural_domain(&self) -> UvDomain {
        lon_lat_domain()
    }
}

/// Ellipsoid with semi-axes `radii = [a, b, c]` along x, y, z (mm) about `center`;
/// (u, v) = (longitude, latitude) in degrees, S = center + (a cos v cos u, b cos v sin u,
/// c sin v); the normal points outward.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Ellipsoid {
    /// Semi-axes along x, y, z, mm (each > 0).
    pub radii: DVec3,
    /// Center, mm.
    pub center: DVec3,
}

impl Ellipsoid {
    /// An ellipsoid; every radius must be positive and finite (the job layer checks it).
    pub fn new(radii: [f64; 3], center: DVec3) -> Self {
        Ellipsoid {
            radii: DVec3::from_array(radii),
            center,
        }
    }
}

impl Surface for Ellipsoid {
    fn eval(&self, u: f64, v: f64) -> Derivatives {
        ellipsoid_eval(self.radii, self.center, u, v)
    }

    fn natural_domain(&self) -> UvDomain {
        lon_lat_domain()
    }
}

fn lon_lat_domain() -> UvDomain {
    UvDomain {
        u: ANGLE_DOMAIN,
        v: [-90.0, 90.0],
    }
}

/// Longitude/latitude ellipsoid with derivatives per degree.
fn ellipsoid_eval(r: DVec3, center: DVec3, u: f64, v: f64) -> Derivatives {
    let (sl, cl) = (u * RAD).sin_cos();
    let (sp, cp) = (v * RAD).sin_cos();
    let d2 = RAD * RAD;
    Derivatives {
        s: center + r * DVec3::new(cp * cl, cp * sl, sp),
        su: RAD * r * DVec3::new(-cp * sl, cp * cl, 0.0),
        sv: RAD * r * DVec3::new(-sp * cl, -sp * sl, cp),
        suu: d2 * r * DVec3::new(-cp * cl, -cp * sl, 0.0),
        suv: d2 * r * DVec3::new(sp * sl, -sp * cl, 0.0),
        svv: d2 * r * DVec3::new(-cp * cl, -cp * sl, -sp),
    }
}

/// Torus with axis z about `center`: tube radius `minor` around a circle of radius `major` (mm).
/// u = angle about z, v = angle about the tube (degrees; v = 0 outer equator, 90 top, ±180 inner
/// equator). S = center + ((R + r cos v) cos u, (R + r cos v) sin u, r sin v); the normal
/// points out of the tube.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Torus {
    /// Major radius R, mm.
    pub major: f64,
    /// Minor (tube) radius r, mm, 0 < r < R.
    pub minor: f64,
    /// Center, mm.
    pub center: DVec3,
}

impl Torus {
    /// A torus; 0 < `minor` < `major` is required (the job layer checks it: r ≥ R
    /// self-intersects).
    pub fn new(major: f64, minor: f64, center: DVec3) -> Self {
        Torus {
            major,
            minor,
            center,
        }
    }
}

impl Surface for Torus {
    fn eval(&self, u: f64, v: f64) -> Derivatives {
        let (su_, cu) = (u * RAD).sin_cos();
        let (sv_, cv) = (v * RAD).sin_cos();
        let (big, r) = (self.major, self.minor);
        let rho = big + r * cv;
        let d2 = RAD * RAD;
        Derivatives {
            s: self.center + DVec3::new(rho * cu, rho * su_, r * sv_),
            su: RAD * DVec3::new(-rho * su_, rho * cu, 0.0),
            sv: RAD * r * DVec3::new(-sv_ * cu, -sv_ * su_, cv),
            suu: d2 * DVec3::new(-rho * cu, -rho * su_, 0.0),
            suv: d2 * r * DVec3::new(sv_ * su_, -sv_ * cu, 0.0),
            svv: d2 * r * DVec3::new(-cv * cu, -cv * su_, -sv_),
        }
    }

    fn natural_domain(&self) -> UvDomain {
        UvDomain {
            u: ANGLE_DOMAIN,
            v: ANGLE_DOMAIN,
        }
    }
}

/// Elliptic paraboloid (kx·ky > 0), parabolic cylinder or saddle (kx·ky < 0):
/// z = ½(kx x² + ky y²), (u, v) = (x, y) in mm; kx, ky in 1/mm are the curvatures at the apex.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Paraboloid {
    /// Curvature along x at the apex, 1/mm.
    pub kx: f64,
    /// Curvature along y at the apex, 1/mm.
    pub ky: f64,
    /// Apex, mm.
    pub center: DVec3,
}

impl Paraboloid {
    /// z = ½(kx x² + ky y²) translated by `center`.
    pub fn new(kx: f64, ky: f64, center: DVec3) -> Self {
        Paraboloid { kx, ky, center }
    }
}

impl Surface for Paraboloid {
    fn eval(&self, u: f64, v: f64) -> Derivatives {
        let (kx, ky) = (self.kx, self.ky);
        let z = 0.5 * (kx * u * u + ky * v * v);
        graph(self.center, u, v, [z, kx * u, ky * v, kx, 0.0, ky])
    }

    fn natural_domain(&self) -> UvDomain {
        PLANE_DOMAIN
    }
}

/// Hyperbolic paraboloid z = c·x·y, (u, v) = (x, y) in mm, c in 1/mm.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Hypar {
    /// Twist c, 1/mm.
    pub c: f64,
    /// Saddle point, mm.
    pub center: DVec3,
}

impl Hypar {
    /// z = c·x·y translated by `center`.
    pub fn new(c: f64, center: DVec3) -> Self {
        Hypar { c, center }
    }
}

impl Surface for Hypar {
    fn eval(&self, u: f64, v: f64) -> Derivatives {
        let c = self.c;
        graph(self.center, u, v, [c * u * v, c * v, c * u, 0.0, c, 0.0])
    }

    fn natural_domain(&self) -> UvDomain {
        PLANE_DOMAIN
    }
}

/// Monkey saddle z = c·(x³ − 3xy²), (u, v) = (x, y) in mm, c in 1/mm²; flat at the origin.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MonkeySaddle {
    /// Coefficient c, 1/mm².
    pub c: f64,
    /// The flat point, mm.
    pub center: DVec3,
}

impl MonkeySaddle {
    /// z = c·(x³ − 3xy²) translated by `center`.
    pub fn new(c: f64, center: DVec3) -> Self {
        MonkeySaddle { c, center }
    }
}

impl Surface for MonkeySaddle {
    fn eval(&self, u: f64, v: f64) -> Derivatives {
        let c = self.c;
        let z = c * (u * u * u - 3.0 * u * v * v);
        let zu = 3.0 * c * (u * u - v * v);
        let zv = -6.0 * c * u * v;
        graph(
            self.center,
            u,
            v,
            [z, zu, zv, 6.0 * c * u, -6.0 * c * v, -6.0 * c * u],
        )
    }

    fn natural_domain(&self) -> UvDomain {
        PLANE_DOMAIN
    }
}

/// Derivatives of the graph S = center + (u, v, z(u, v)) from
/// `[z, z_u, z_v, z_uu, z_uv, z_vv]`.
pub(crate) fn graph(center: DVec3, u: f64, v: f64, z: [f64; 6]) -> Derivatives {
    Derivatives {
        s: center + DVec3::new(u, v, z[0]),
        su: DVec3::new(1.0, 0.0, z[1]),
        sv: DVec3::new(0.0, 1.0, z[2]),
        suu: DVec3::new(0.0, 0.0, z[3]),
        suv: DVec3::new(0.0, 0.0, z[4]),
        svv: DVec3::new(0.0, 0.0, z[5]),
    }
}

#[cfg(test)]
mod tests {
    use super::super::testutil::*;
    use super::*;

    const TOL: f64 = CLOSED_FORM_REL_TOL;

    fn grid(d: [f64; 2], e: [f64; 2], n: usize) -> Vec<(f64, f64)> {
        let mut out = Vec::new();
        for i in 0..n {
            for j in 0..n {
                let s = i as f64 / (n - 1) as f64;
                let t = j as f64 / (n - 1) as f64;
                out.push((d[0] + s * (d[1] - d[0]), e[0] + t * (e[1] - e[0])));
            }
        }
        out
    }

    #[test]
    fn sphere_is_umbilic_with_outward_normal() {
        let (r, c) = (5000.0, DVec3::new(1.0, 2.0, 3.0));
        let s = Sphere::new(r, c);
        for (u, v) in grid([-170.0, 170.0], [-85.0, 85.0], 9) {
            let g = s.geometry(u, v, false).unwrap();
            let radial = (g.point - c) / r;
            assert_near("|S - c|", (g.point - c).length(), r, TOL, r);
            assert!((g.normal - radial).length() < TOL, "normal outward");
            assert_near("k1", g.k1, -1.0 / r, TOL, 1.0 / r);
            assert_near("k2", g.k2, -1.0 / r, TOL, 1.0 / r);
            assert_near("K", g.gauss, 1.0 / (r * r), TOL, 1.0 / (r * r));
            assert_eq!(g.class, crate::surface::CurvatureClass::Elliptic);
            let f = s.geometry(u, v, true).unwrap();
            assert_near("flipped k1", f.k1, 1.0 / r, TOL, 1.0 / r);
            assert_near("flipped K", f.gauss, g.gauss, TOL, g.gauss);
        }
    }

    #[test]
    fn sphere_pole_has_no_normal() {
        assert!(Sphere::new(1.0, DVec3::ZERO)
            .geometry(30.0, 90.0, false)
            .is_err());
    }

    #[test]
    fn ellipsoid_gauss_curvature_closed_form() {
        // K = 1 / (a² b² c² (x²/a⁴ + y²/b⁴ + z²/c⁴)²) at (x, y, z) on the ellipsoid.
        let (a, b, c) = (6000.0, 4000.0, 3000.0);
        let e = Ellipsoid::new([a, b, c], DVec3::ZERO);
        for (u, v) in grid([-170.0, 170.0], [-85.0, 85.0], 9) {
            let g = e.geometry(u, v, false).unwrap();
            let p = g.point;
            let q = p.x * p.x / a.powi(4) + p.y * p.y / b.powi(4) + p.z * p.z / c.powi(4);
            let k = 1.0 / (a * a * b * b * c * c * q * q);
            assert_near("K", g.gauss, k, TOL, k);
            let grad = DVec3::new(p.x / (a * a), p.y / (b * b), p.z / (c * c)).normalize();
            assert!(
                (g.normal - grad).length() < TOL,
                "normal = outward gradient"
            );
        }
    }

    #[test]
    fn paraboloid_apex_curvatures_are_kx_ky() {
        let p = Paraboloid::new(2e-3, -5e-4, DVec3::new(10.0, 20.0, 30.0));
        let g = p.geometry(0.0, 0.0, false).unwrap();
        assert_near("k1", g.k1, 2e-3, TOL, 2e-3);
        assert_near("k2", g.k2, -5e-4, TOL, 2e-3);
        assert!((g.t1 - DVec3::X).length() < TOL && (g.normal - DVec3::Z).length() < TOL);
        assert_eq!(g.point, DVec3::new(10.0, 20.0, 30.0));
        // Away from the apex: K = kx ky / (1 + kx²x² + ky²y²)².
        for (x, y) in grid([-2000.0, 2000.0], [-1000.0, 3000.0], 7) {
            let g = p.geometry(x, y, false).unwrap();
            let w = 1.0 + (2e-3 * x).powi(2) + (5e-4 * y).powi(2);
            let k = 2e-3 * -5e-4 / (w * w);
            assert_near("K", g.gauss, k, TOL, k);
        }
    }

    #[test]
    fn torus_curvatures_closed_form() {
        let (big, r) = (5000.0, 1500.0);
        let t = Torus::new(big, r, DVec3::ZERO);
        for (u, v) in grid([-180.0, 180.0], [-179.0, 179.0], 11) {
            let g = t.geometry(u, v, false).unwrap();
            let cv = (v * RAD).cos();
            let (tube, ring) = (-1.0 / r, -cv / (big + r * cv));
            let (k1, k2) = (tube.max(ring), tube.min(ring));
            assert_near("k1", g.k1, k1, TOL, 1.0 / r);
            assert_near("k2", g.k2, k2, TOL, 1.0 / r);
            assert_near("K", g.gauss, tube * ring, TOL, 1.0 / (r * r));
        }
        // Outer equator: normal points away from the axis.
        let g = t.geometry(0.0, 0.0, false).unwrap();
        assert!((g.normal - DVec3::X).length() < TOL);
    }

    #[test]
    fn hypar_gauss_curvature_closed_form() {
        let c = 3e-4;
        let h = Hypar::new(c, DVec3::ZERO);
        for (x, y) in grid([-3000.0, 3000.0], [-2000.0, 2500.0], 9) {
            let g = h.geometry(x, y, false).unwrap();
            let w = 1.0 + c * c * (x * x + y * y);
            let k = -c * c / (w * w);
            assert_near("K", g.gauss, k, TOL, k);
            assert_eq!(g.class, crate::surface::CurvatureClass::Hyperbolic);
        }
        let g = h.geometry(0.0, 0.0, false).unwrap();
        assert_near("k1 at saddle", g.k1, c, TOL, c);
        assert_near("H at saddle", g.mean, 0.0, TOL, c);
    }

    #[test]
    fn monkey_saddle_is_flat_at_the_origin_and_hyperbolic_elsewhere() {
        let c = 1e-7;
        let m = MonkeySaddle::new(c, DVec3::ZERO);
        let g = m.geometry(0.0, 0.0, false).unwrap();
        assert_eq!((g.k1, g.k2, g.gauss), (0.0, 0.0, 0.0));
        assert_eq!(g.class, crate::surface::CurvatureClass::Parabolic);
        // K = −36 c² (x² + y²) / w², w = 1 + z_x² + z_y².
        for (x, y) in grid([-1000.0, 1000.0], [-800.0, 1200.0], 6) {
            if x == 0.0 && y == 0.0 {
                continue;
            }
            let g = m.geometry(x, y, false).unwrap();
            let (zx, zy) = (3.0 * c * (x * x - y * y), -6.0 * c * x * y);
            let w = 1.0 + zx * zx + zy * zy;
            let k = -36.0 * c * c * (x * x + y * y) / (w * w);
            assert_near("K", g.gauss, k, TOL, k);
        }
    }

    #[test]
    fn principal_directions_are_eigenvectors_of_the_shape_operator() {
        // II(t, t) = κ for a unit principal direction, and II(t1, t2) = 0, with
        // II(a, b) = (a in uv)ᵀ [[L, M], [M, N]] (b in uv).
        let surfaces: Vec<(Box<dyn Surface>, f64, f64)> = vec![
            (
                Box::new(Ellipsoid::new([6.0, 4.0, 3.0], DVec3::ZERO)),
                20.0,
                35.0,
            ),
            (Box::new(Torus::new(5.0, 2.0, DVec3::ZERO)), 10.0, 130.0),
            (Box::new(Hypar::new(0.7, DVec3::ZERO)), 0.4, -0.9),
            (Box::new(Paraboloid::new(1.0, 0.2, DVec3::ZERO)), 0.3, 0.8),
        ];
        for (s, u, v) in surfaces {
            let d = s.eval(u, v);
            let g = s.geometry(u, v, false).unwrap();
            let to_uv = |t: DVec3| {
                // Solve t = a Su + b Sv via the first fundamental form.
                let [e, f, gg] = g.first;
                let (p, q) = (t.dot(d.su), t.dot(d.sv));
                let det = e * gg - f * f;
                ((gg * p - f * q) / det, (e * q - f * p) / det)
            };
            let ii = |a: (f64, f64), b: (f64, f64)| {
                let [l, m, n] = g.second;
                a.0 * (l * b.0 + m * b.1) + a.1 * (m * b.0 + n * b.1)
            };
            let (a1, a2) = (to_uv(g.t1), to_uv(g.t2));
            let scale = g.k1.abs().max(g.k2.abs());
            assert_near("II(t1,t1)", ii(a1, a1), g.k1, TOL, scale);
            assert_near("II(t2,t2)", ii(a2, a2), g.k2, TOL, scale);
            assert_near("II(t1,t2)", ii(a1, a2), 0.0, TOL, scale);
        }
    }
}
