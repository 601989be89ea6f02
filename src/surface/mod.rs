//! Surfaces: the `Surface` trait, the analytic and freeform surface types of the job file, and
//! their differential geometry.
//!
//! Parameters are "internal uv": degrees for angular parameters (sphere, ellipsoid, torus), mm
//! for surfaces parametrised by (x, y), knot values for NURBS. Points and all derivatives are in
//! mm (per unit of the internal parameter). Curvatures are parametrisation-invariant, so the
//! choice of parameter unit only scales the first and second fundamental forms.

pub mod diffgeo;

pub use diffgeo::{local_geometry, CurvatureClass, DegenerateNormal, LocalGeometry};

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

    /// The surface's natural parameter domain (the job may restrict it further).
    fn natural_domain(&self) -> UvDomain;

    /// Local geometry (normal, curvatures, principal frame) at (u, v); `flip` reverses the
    /// normal. Fails where S_u × S_v vanishes.
    fn geometry(&self, u: f64, v: f64, flip: bool) -> Result<LocalGeometry, DegenerateNormal> {
        local_geometry(&self.eval(u, v), flip)
    }
}
