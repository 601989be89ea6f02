//! Height field z = f(x, y) from an expression ([`expr`](super::expr)), with exact derivatives.
//!
//! The expression is written in job units: with `unit_mm` mm per unit, the surface in mm is
//! z(X, Y) = unit·f(X/unit, Y/unit), so z_X = f_x, z_XX = f_xx / unit, and so on.

use super::analytic::graph;
use super::expr::{Expr, ParseError};
use super::{Derivatives, Surface, UvDomain};
use glam::DVec3;

/// z = f(x, y), parsed once; f and its derivatives come from one jet evaluation.
#[derive(Debug, Clone)]
pub struct HeightField {
    expr: String,
    unit_mm: f64,
    center: DVec3,
    f: Expr,
}

impl PartialEq for HeightField {
    fn eq(&self, other: &Self) -> bool {
        self.expr == other.expr && self.unit_mm == other.unit_mm && self.center == other.center
    }
}

impl HeightField {
    /// Parses `expr` (variables x and y, in job units of `unit_mm` mm).
    pub fn new(expr: &str, unit_mm: f64, center: DVec3) -> Result<Self, ParseError> {
        Ok(HeightField {
            expr: expr.to_string(),
            unit_mm,
            center,
            f: Expr::parse(expr)?,
        })
    }

    /// Millimetres per expression unit.
    pub fn unit_mm(&self) -> f64 {
        self.unit_mm
    }

    /// The expression as written.
    pub fn expr(&self) -> &str {
        &self.expr
    }
}

impl Surface for HeightField {
    fn eval(&self, u: f64, v: f64) -> Derivatives {
        let s = self.unit_mm;
        // A value the expression cannot take there (a pole, a root of a negative) is NaN,
        // which the differential geometry reports as a degenerate point.
        let j = self.f.eval(u / s, v / s);
        graph(
            self.center,
            u,
            v,
            [s * j.v, j.dx, j.dy, j.dxx / s, j.dxy / s, j.dyy / s],
        )
    }

    fn natural_domain(&self) -> UvDomain {
        UvDomain {
            u: [f64::NEG_INFINITY, f64::INFINITY],
            v: [f64::NEG_INFINITY, f64::INFINITY],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::testutil::*;
    use super::super::{MonkeySaddle, Paraboloid};
    use super::*;

    const TOL: f64 = CLOSED_FORM_REL_TOL;

    fn same(a: &dyn Surface, b: &dyn Surface, points: &[(f64, f64)], kscale: f64) {
        for &(u, v) in points {
            let (p, q) = (
                a.geometry(u, v, false).unwrap(),
                b.geometry(u, v, false).unwrap(),
            );
            assert!((p.point - q.point).length() <= TOL * p.point.length().max(1.0));
            assert!((p.normal - q.normal).length() < TOL);
            assert_near("k1", p.k1, q.k1, TOL, kscale);
            assert_near("k2", p.k2, q.k2, TOL, kscale);
        }
    }

    const POINTS: [(f64, f64); 5] = [
        (0.0, 0.0),
        (1200.0, -300.0),
        (-800.0, 1500.0),
        (2000.0, 2000.0),
        (-50.0, -1900.0),
    ];

    #[test]
    fn paraboloid_in_metres_matches_the_analytic_paraboloid_in_mm() {
        // f = ½(2x² − y²) in metres ⇒ kx = 2/m = 0.002/mm, ky = −0.001/mm.
        let c = DVec3::new(5.0, 6.0, 7.0);
        let h = HeightField::new("0.5*(2*x^2 - y^2)", 1000.0, c).unwrap();
        same(&h, &Paraboloid::new(2e-3, -1e-3, c), &POINTS, 2e-3);
    }

    #[test]
    fn monkey_saddle_expression_matches_the_analytic_one() {
        // c = 0.5 / m² = 5e-7 / mm².
        let h = HeightField::new("0.5*(x^3 - 3*x*y^2)", 1000.0, DVec3::ZERO).unwrap();
        same(&h, &MonkeySaddle::new(5e-7, DVec3::ZERO), &POINTS, 1e-3);
    }

    #[test]
    fn expression_in_one_variable_and_functions() {
        let h = HeightField::new("sin(x)", 1.0, DVec3::ZERO).unwrap();
        let d = h.eval(0.3, 7.0);
        assert_near("z_xx", d.suu.z, -(0.3f64).sin(), TOL, 1.0);
        assert_eq!((d.sv.z, d.svv.z, d.suv.z), (0.0, 0.0, 0.0));
    }

    #[test]
    fn rejects_bad_expressions() {
        assert!(
            matches!(HeightField::new("x*t", 1.0, DVec3::ZERO), Err(ParseError::UnknownVariable(v)) if v == "t")
        );
        assert!(matches!(
            HeightField::new("x*(y", 1.0, DVec3::ZERO),
            Err(ParseError::Syntax { .. })
        ));
    }
}
