//! Height field z = f(x, y) from an expression, with symbolic derivatives (exmex).
//!
//! The expression is written in job units: with `unit_mm` mm per unit, the surface in mm is
//! z(X, Y) = unit·f(X/unit, Y/unit), so z_X = f_x, z_XX = f_xx / unit, and so on.

use super::analytic::graph;
use super::{Derivatives, Surface, UvDomain};
use exmex::prelude::*;
use glam::DVec3;

/// Why an expression cannot be a height field.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ExprError {
    /// The text does not parse (or cannot be differentiated).
    #[error("does not parse as an expression in x and y: {0}")]
    Parse(String),
    /// A variable other than x and y.
    #[error("uses the variable `{0}`; only x and y are allowed")]
    UnknownVariable(String),
}

/// z = f(x, y) with f, its first and its second partial derivatives parsed once.
#[derive(Debug, Clone)]
pub struct HeightField {
    expr: String,
    unit_mm: f64,
    center: DVec3,
    /// f, f_x, f_y, f_xx, f_xy, f_yy.
    terms: [Term; 6],
}

/// One derivative of f: an expression, or the constant 0 where f does not depend on a variable.
#[derive(Debug, Clone)]
enum Term {
    Zero,
    Expr(Box<FlatEx<f64>>),
}

impl PartialEq for HeightField {
    fn eq(&self, other: &Self) -> bool {
        self.expr == other.expr && self.unit_mm == other.unit_mm && self.center == other.center
    }
}

impl HeightField {
    /// Parses `expr` (variables x and y, in job units of `unit_mm` mm) and differentiates it.
    pub fn new(expr: &str, unit_mm: f64, center: DVec3) -> Result<Self, ExprError> {
        let f = FlatEx::<f64>::parse(expr).map_err(|e| ExprError::Parse(one_line(&e)))?;
        if let Some(bad) = f.var_names().iter().find(|n| *n != "x" && *n != "y") {
            return Err(ExprError::UnknownVariable(bad.clone()));
        }
        let fx = partial(&Term::Expr(Box::new(f.clone())), "x")?;
        let fy = partial(&Term::Expr(Box::new(f.clone())), "y")?;
        let fxx = partial(&fx, "x")?;
        let fxy = partial(&fx, "y")?;
        let fyy = partial(&fy, "y")?;
        Ok(HeightField {
            expr: expr.to_string(),
            unit_mm,
            center,
            terms: [Term::Expr(Box::new(f)), fx, fy, fxx, fxy, fyy],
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

    /// f, f_x, …, f_yy at (x, y) in job units; a term whose evaluation fails is NaN, which the
    /// differential geometry reports as a degenerate point.
    fn eval_terms(&self, x: f64, y: f64) -> [f64; 6] {
        let mut out = [0.0; 6];
        for (o, t) in out.iter_mut().zip(&self.terms) {
            if let Term::Expr(e) = t {
                *o = eval_xy(e, x, y);
            }
        }
        out
    }
}

impl Surface for HeightField {
    fn eval(&self, u: f64, v: f64) -> Derivatives {
        let s = self.unit_mm;
        let t = self.eval_terms(u / s, v / s);
        graph(
            self.center,
            u,
            v,
            [s * t[0], t[1], t[2], t[3] / s, t[4] / s, t[5] / s],
        )
    }

    fn natural_domain(&self) -> UvDomain {
        UvDomain {
            u: [f64::NEG_INFINITY, f64::INFINITY],
            v: [f64::NEG_INFINITY, f64::INFINITY],
        }
    }
}

/// ∂term/∂var; zero when the term does not use the variable.
fn partial(term: &Term, var: &str) -> Result<Term, ExprError> {
    let Term::Expr(e) = term else {
        return Ok(Term::Zero);
    };
    let Some(i) = e.var_names().iter().position(|n| n == var) else {
        return Ok(Term::Zero);
    };
    (**e)
        .clone()
        .partial(i)
        .map(|d| Term::Expr(Box::new(d)))
        .map_err(|err| ExprError::Parse(one_line(&err)))
}

/// Evaluates `e` with its variables (x and/or y, in its own order) bound.
fn eval_xy(e: &FlatEx<f64>, x: f64, y: f64) -> f64 {
    let args: Vec<f64> = e
        .var_names()
        .iter()
        .map(|n| if n == "x" { x } else { y })
        .collect();
    e.eval(&args).unwrap_or(f64::NAN)
}

fn one_line(e: &impl std::fmt::Display) -> String {
    e.to_string()
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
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
            matches!(HeightField::new("x*t", 1.0, DVec3::ZERO), Err(ExprError::UnknownVariable(v)) if v == "t")
        );
        assert!(matches!(
            HeightField::new("x*(y", 1.0, DVec3::ZERO),
            Err(ExprError::Parse(_))
        ));
    }
}
