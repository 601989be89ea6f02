//! Surfaces: the `Surface` trait, the analytic and freeform surface types of the job file, and
//! their differential geometry.
//!
//! Parameters are "internal uv": degrees for angular parameters (sphere, ellipsoid, torus), mm
//! for surfaces parametrised by (x, y), knot values for NURBS. Points and all derivatives are in
//! mm (per unit of the internal parameter). Curvatures are parametrisation-invariant, so the
//! choice of parameter unit only scales the first and second fundamental forms.
//!
//! Sign convention: the normal is n = S_u × S_v / |S_u × S_v| (reversed by `flip_normal`), and
//! L = S_uu·n, so a curvature is positive where the surface bends towards n. The sphere,
//! ellipsoid and torus have outward normals (κ = −1/R on a sphere); the (x, y) graphs have
//! upward normals (κ = kx, ky at a paraboloid's apex). K = κ1κ2 does not depend on the sign, so
//! a dome is elliptic (K > 0) either way.

pub(crate) mod analytic;
pub(crate) mod diffgeo;
pub(crate) mod expr;
pub(crate) mod height_field;
pub(crate) mod nurbs;
mod options;
mod summary;

pub use analytic::{Ellipsoid, Hypar, MonkeySaddle, Paraboloid, Sphere, Torus};
pub use diffgeo::{local_geometry, CurvatureClass, DegenerateNormal, LocalGeometry};
pub use expr::ParseError as ExprError;
pub use height_field::HeightField;
pub use nurbs::{Nurbs, NurbsError};
pub use options::{ResolvedSurface, SurfaceType};
pub use summary::{summary, Range, SurfaceSummary};

use glam::DVec3;
use serde::{Deserialize, Serialize};

/// S and its partial derivatives to second order at one (u, v).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Derivatives {
    /// The point S(u, v).
    pub s: DVec3,
    /// ∂S/∂u.
    pub su: DVec3,
    /// ∂S/∂v.
    pub sv: DVec3,
    /// ∂²S/∂u².
    pub suu: DVec3,
    /// ∂²S/∂u∂v.
    pub suv: DVec3,
    /// ∂²S/∂v².
    pub svv: DVec3,
}

/// S and its first derivatives at a point: all a closest-point iteration needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstDerivatives {
    /// The point S(u, v).
    pub s: DVec3,
    /// ∂S/∂u.
    pub su: DVec3,
    /// ∂S/∂v.
    pub sv: DVec3,
}

impl From<Derivatives> for FirstDerivatives {
    fn from(d: Derivatives) -> Self {
        FirstDerivatives {
            s: d.s,
            su: d.su,
            sv: d.sv,
        }
    }
}

/// A closed uv rectangle `[u0, u1] × [v0, v1]` with u0 < u1 and v0 < v1.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct UvDomain {
    /// `[u0, u1]`.
    pub u: [f64; 2],
    /// `[v0, v1]`.
    pub v: [f64; 2],
}

impl UvDomain {
    /// Whether (u, v) lies in the closed rectangle.
    pub fn contains(&self, u: f64, v: f64) -> bool {
        u >= self.u[0] && u <= self.u[1] && v >= self.v[0] && v <= self.v[1]
    }

    /// Width along u.
    pub fn width(&self) -> f64 {
        self.u[1] - self.u[0]
    }

    /// Height along v.
    pub fn height(&self) -> f64 {
        self.v[1] - self.v[0]
    }
}

/// A parametric surface patch S(u, v) with exact derivatives to second order.
///
/// Implementations are pure and cheap to share across threads.
pub trait Surface: Send + Sync + std::fmt::Debug {
    /// S and its derivatives at (u, v) (internal uv; lengths in mm).
    fn eval(&self, u: f64, v: f64) -> Derivatives;

    /// S and its first derivatives only; surfaces where the second derivatives cost extra
    /// (NURBS) skip them.
    fn eval_first(&self, u: f64, v: f64) -> FirstDerivatives {
        self.eval(u, v).into()
    }

    /// The surface's natural parameter domain (the job may restrict it further).
    fn natural_domain(&self) -> UvDomain;

    /// Local geometry (normal, curvatures, principal frame) at (u, v); `flip` reverses the
    /// normal. Fails where S_u × S_v vanishes.
    fn geometry(&self, u: f64, v: f64, flip: bool) -> Result<LocalGeometry, DegenerateNormal> {
        local_geometry(&self.eval(u, v), flip)
    }
}

/// Every surface type of the job file, constructed and validated: what
/// [`ResolvedSurface::kind`] holds and [`build`] boxes.
#[derive(Debug, Clone, PartialEq)]
pub enum SurfaceKind {
    /// `type = "sphere"`.
    Sphere(Sphere),
    /// `type = "ellipsoid"`.
    Ellipsoid(Ellipsoid),
    /// `type = "paraboloid"`.
    Paraboloid(Paraboloid),
    /// `type = "hypar"`.
    Hypar(Hypar),
    /// `type = "torus"`.
    Torus(Torus),
    /// `type = "monkey_saddle"`.
    MonkeySaddle(MonkeySaddle),
    /// `type = "height_field"`.
    HeightField(HeightField),
    /// `type = "nurbs"`.
    Nurbs(Nurbs),
}

impl SurfaceKind {
    /// The surface as a trait object.
    pub fn as_surface(&self) -> &dyn Surface {
        match self {
            SurfaceKind::Sphere(s) => s,
            SurfaceKind::Ellipsoid(s) => s,
            SurfaceKind::Paraboloid(s) => s,
            SurfaceKind::Hypar(s) => s,
            SurfaceKind::Torus(s) => s,
            SurfaceKind::MonkeySaddle(s) => s,
            SurfaceKind::HeightField(s) => s,
            SurfaceKind::Nurbs(s) => s,
        }
    }
}

impl Surface for SurfaceKind {
    fn eval(&self, u: f64, v: f64) -> Derivatives {
        self.as_surface().eval(u, v)
    }

    fn eval_first(&self, u: f64, v: f64) -> FirstDerivatives {
        self.as_surface().eval_first(u, v)
    }

    fn natural_domain(&self) -> UvDomain {
        self.as_surface().natural_domain()
    }
}

/// The surface of a resolved job section (everything was validated by the job layer).
pub fn build(r: &ResolvedSurface) -> Box<dyn Surface> {
    Box::new(r.kind.clone())
}

#[cfg(test)]
pub(crate) mod testutil {
    //! Visible-tolerance comparisons shared by the surface tests.

    /// Relative tolerance for closed-form comparisons: analytic derivatives agree with the
    /// formulas to a few ulps times the condition of the 2×2 solve; 1e-9 leaves ample room.
    pub const CLOSED_FORM_REL_TOL: f64 = 1e-9;

    /// |a − b| ≤ tol · max(1, |a|, |b|) · scale, where `scale` sets what "1" means (e.g. 1/R for
    /// curvatures) so values near zero are compared against the quantity's natural size.
    pub fn near(a: f64, b: f64, tol: f64, scale: f64) -> bool {
        (a - b).abs() <= tol * scale.abs().max(a.abs()).max(b.abs())
    }

    /// Asserts [`near`] with a message naming the quantity.
    #[track_caller]
    pub fn assert_near(what: &str, a: f64, b: f64, tol: f64, scale: f64) {
        assert!(
            near(a, b, tol, scale),
            "{what}: {a} vs {b} (tol {tol}, scale {scale})"
        );
    }
}

#[cfg(test)]
mod tests {
    use super::testutil::*;
    use super::*;
    use proptest::prelude::*;

    /// One surface of every type with a uv point generator in its domain.
    fn every_type() -> Vec<(Box<dyn Surface>, UvDomain)> {
        let c = DVec3::new(100.0, -50.0, 20.0);
        let xy = UvDomain {
            u: [-2000.0, 2000.0],
            v: [-1500.0, 1500.0],
        };
        let cap = UvDomain {
            u: [-170.0, 170.0],
            v: [-85.0, 85.0],
        };
        let nurbs = nurbs::tests::sphere_octant(3000.0);
        vec![
            (Box::new(Sphere::new(5000.0, c)) as Box<dyn Surface>, cap),
            (Box::new(Ellipsoid::new([6000.0, 4000.0, 3000.0], c)), cap),
            (Box::new(Paraboloid::new(1e-3, -4e-4, c)), xy),
            (Box::new(Hypar::new(2e-4, c)), xy),
            (
                Box::new(Torus::new(5000.0, 1500.0, c)),
                UvDomain {
                    u: [-180.0, 180.0],
                    v: [-180.0, 180.0],
                },
            ),
            (Box::new(MonkeySaddle::new(1e-7, c)), xy),
            (
                Box::new(HeightField::new("0.1*x*x - 0.05*y*y + 0.02*x*x*y", 1000.0, c).unwrap()),
                xy,
            ),
            (
                Box::new(nurbs),
                UvDomain {
                    u: [0.0, 1.0],
                    v: [0.0, 0.95],
                },
            ),
        ]
    }

    /// Invariant tolerance: orthogonality and the K, H identities hold to rounding of O(1)
    /// operations on unit vectors and curvatures, far below 1e-9.
    const INVARIANT_REL_TOL: f64 = 1e-9;

    proptest! {
        #[test]
        fn frame_and_curvature_invariants(s in 0.0..1.0f64, t in 0.0..1.0f64, flip: bool) {
            for (surface, d) in every_type() {
                let (u, v) = (d.u[0] + s * d.width(), d.v[0] + t * d.height());
                let g = surface.geometry(u, v, flip).unwrap();
                let tol = INVARIANT_REL_TOL;
                for (name, x) in [("n", g.normal), ("t1", g.t1), ("t2", g.t2)] {
                    prop_assert!((x.length() - 1.0).abs() < tol, "{name} not unit: {surface:?}");
                }
                prop_assert!(g.t1.dot(g.t2).abs() < tol);
                prop_assert!(g.t1.dot(g.normal).abs() < tol);
                prop_assert!(g.t2.dot(g.normal).abs() < tol);
                prop_assert!(g.k1 >= g.k2);
                let scale = g.k1.abs().max(g.k2.abs());
                prop_assert!(near(g.gauss, g.k1 * g.k2, tol, scale * scale), "K: {surface:?}");
                prop_assert!(near(g.mean, 0.5 * (g.k1 + g.k2), tol, scale), "H: {surface:?}");
            }
        }
    }

    #[test]
    fn build_boxes_the_resolved_kind() {
        let r = ResolvedSurface {
            domain: UvDomain {
                u: [0.0, 1.0],
                v: [0.0, 1.0],
            },
            uv_scale: 1.0,
            flip_normal: false,
            surface_type: SurfaceType::Sphere,
            kind: SurfaceKind::Sphere(Sphere::new(2.0, DVec3::ZERO)),
        };
        let s = build(&r);
        assert_near(
            "|S|",
            s.eval(10.0, 20.0).s.length(),
            2.0,
            CLOSED_FORM_REL_TOL,
            1.0,
        );
    }
}
