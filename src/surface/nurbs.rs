//! Rational B-spline (NURBS) surfaces: validation, evaluation and exact derivatives to second
//! order (basis-function derivatives, Piegl & Tiller A2.3, and the rational quotient rule,
//! A4.4). Parameters are knot values; control points are in mm.

use super::{Derivatives, FirstDerivatives, Surface, UvDomain};
use glam::{DVec3, DVec4};

/// A NURBS definition that cannot be evaluated: names the field, the value and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field} = {value}: {why}")]
pub struct NurbsError {
    /// The JSON field, e.g. `knots_u[4]` or `weights[2][3]`.
    pub field: String,
    /// The bad value as written.
    pub value: String,
    /// What is wrong.
    pub why: String,
}

fn bad(
    field: impl Into<String>,
    value: impl std::fmt::Display,
    why: impl Into<String>,
) -> NurbsError {
    NurbsError {
        field: field.into(),
        value: value.to_string(),
        why: why.into(),
    }
}

/// A rational B-spline surface; `control[i][j]` with i along u and j along v.
#[derive(Debug, Clone, PartialEq)]
pub struct Nurbs {
    degree: [usize; 2],
    knots: [Vec<f64>; 2],
    /// Homogeneous control points (w·P, w), row by row (row i along u, `stride` points each).
    homogeneous: Vec<DVec4>,
    /// Control points per row (the count along v).
    stride: usize,
}

impl Nurbs {
    /// A NURBS surface of degrees (`degree_u`, `degree_v`) with full knot vectors
    /// (length = control count + degree + 1; clamped ones repeat the end knots degree + 1
    /// times), control points `control[i][j]` (i along u, mm) and optional positive weights of
    /// the same shape (all 1 when absent). Every rule is checked; the first broken one is
    /// returned.
    pub fn new(
        degree_u: usize,
        degree_v: usize,
        knots_u: Vec<f64>,
        knots_v: Vec<f64>,
        control: Vec<Vec<DVec3>>,
        weights: Option<Vec<Vec<f64>>>,
    ) -> Result<Self, NurbsError> {
        let nu = control.len();
        let nv = control.first().map_or(0, Vec::len);
        check_grid(&control, weights.as_deref())?;
        check_knots("u", degree_u, &knots_u, nu)?;
        check_knots("v", degree_v, &knots_v, nv)?;
        let homogeneous = control
            .iter()
            .enumerate()
            .flat_map(|(i, row)| {
                let weights = weights.as_ref();
                row.iter().enumerate().map(move |(j, p)| {
                    let w = weights.map_or(1.0, |w| w[i][j]);
                    (*p * w).extend(w)
                })
            })
            .collect();
        Ok(Nurbs {
            degree: [degree_u, degree_v],
            knots: [knots_u, knots_v],
            homogeneous,
            stride: nv,
        })
    }

    /// The knot range [knots[p], knots[n]] along u (`axis` 0) or v (1).
    fn range(&self, axis: usize) -> [f64; 2] {
        let k = &self.knots[axis];
        let p = self.degree[axis];
        [k[p], k[k.len() - p - 1]]
    }
}

impl Surface for Nurbs {
    fn eval(&self, u: f64, v: f64) -> Derivatives {
        let d = self.derivatives::<2>(u, v);
        Derivatives {
            s: d[0][0],
            su: d[1][0],
            sv: d[0][1],
            suu: d[2][0],
            suv: d[1][1],
            svv: d[0][2],
        }
    }

    fn eval_first(&self, u: f64, v: f64) -> FirstDerivatives {
        let d = self.derivatives::<1>(u, v);
        FirstDerivatives {
            s: d[0][0],
            su: d[1][0],
            sv: d[0][1],
        }
    }

    fn natural_domain(&self) -> UvDomain {
        UvDomain {
            u: self.range(0),
            v: self.range(1),
        }
    }
}

impl Nurbs {
    /// S^(k,l) for k + l ≤ `D` (1 or 2; the others are left 0).
    fn derivatives<const D: usize>(&self, u: f64, v: f64) -> [[DVec3; 3]; 3] {
        match self.degree {
            // Bicubic, the common freeform patch: with the degrees constant (the helpers are
            // inlined) every basis and sum loop unrolls.
            [3, 3] => self.derivatives_with::<SMALL_ORDER, D>([3, 3], u, v),
            [pu, pv] if pu < SMALL_ORDER && pv < SMALL_ORDER => {
                self.derivatives_with::<SMALL_ORDER, D>([pu, pv], u, v)
            }
            degree => self.derivatives_with::<MAX_ORDER, D>(degree, u, v),
        }
    }

    /// [`Nurbs::derivatives`] for `degree` with basis arrays of order `N` (> both degrees).
    #[inline(always)]
    fn derivatives_with<const N: usize, const D: usize>(
        &self,
        [pu, pv]: [usize; 2],
        u: f64,
        v: f64,
    ) -> [[DVec3; 3]; 3] {
        let (su, bu) = basis_ders::<N, D>(pu, &self.knots[0], u);
        let (sv, bv) = basis_ders::<N, D>(pv, &self.knots[1], v);
        // Homogeneous derivatives H^(k,l) = Σ_r N_r^(k)(u) Σ_s N_s^(l)(v) P^w_rs: the sums
        // along v once per row, then weighted by the u basis.
        let mut h = [[DVec4::ZERO; 3]; 3];
        for (r, row) in (su - pu..=su).enumerate() {
            let start = row * self.stride + sv - pv;
            let mut along_v = [DVec4::ZERO; 3];
            for (s, pw) in self.homogeneous[start..=start + pv].iter().enumerate() {
                for (l, sum) in along_v.iter_mut().enumerate().take(D + 1) {
                    *sum += *pw * bv[l][s];
                }
            }
            for k in 0..=D {
                for l in 0..=D - k {
                    h[k][l] += along_v[l] * bu[k][r];
                }
            }
        }
        rational::<D>(&h)
    }
}

/// Highest degree supported plus one (Rhino allows up to 11; 15 is generous).
const MAX_DEGREE: usize = 15;
const MAX_ORDER: usize = MAX_DEGREE + 1;
/// Order of the basis arrays for the common cubic-and-below surfaces: the (order²) scratch
/// table of A2.3 is then 16 values instead of 256, which is most of an evaluation's cost.
const SMALL_ORDER: usize = 4;

/// S^(k,l) for k + l ≤ `D` ≤ 2 from the homogeneous derivatives (w·S, w)^(k,l) (Piegl &
/// Tiller A4.4).
fn rational<const D: usize>(h: &[[DVec4; 3]; 3]) -> [[DVec3; 3]; 3] {
    const BIN: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [1.0, 1.0, 0.0], [1.0, 2.0, 1.0]];
    let mut s = [[DVec3::ZERO; 3]; 3];
    for k in 0..=D {
        for l in 0..=D - k {
            let mut v = h[k][l].truncate();
            for j in 1..=l {
                v -= BIN[l][j] * h[0][j].w * s[k][l - j];
            }
            for i in 1..=k {
                v -= BIN[k][i] * h[i][0].w * s[k - i][l];
                let mut v2 = DVec3::ZERO;
                for j in 1..=l {
                    v2 += BIN[l][j] * h[i][j].w * s[k - i][l - j];
                }
                v -= BIN[k][i] * v2;
            }
            s[k][l] = v / h[0][0].w;
        }
    }
    s
}

/// The knot span of `t` (Piegl & Tiller A2.1): the index i with knots[i] ≤ t < knots[i+1],
/// clamped into [p, n − 1] so the end of the range and values just outside evaluate the
/// nearest polynomial piece.
fn find_span(p: usize, knots: &[f64], t: f64) -> usize {
    let n = knots.len() - p - 1; // control count
    if t >= knots[n] {
        // The last non-empty span.
        let mut i = n - 1;
        while i > p && knots[i] >= knots[n] {
            i -= 1;
        }
        return i;
    }
    if t <= knots[p] {
        let mut i = p;
        while i + 1 < n && knots[i + 1] <= knots[p] {
            i += 1;
        }
        return i;
    }
    // knots[p] < t < knots[n]: the last i with knots[i] ≤ t.
    let i = knots[..n].partition_point(|&k| k <= t) - 1;
    i.clamp(p, n - 1)
}

/// The span of `t` and the derivatives 0..=`D` (≤ 2) of the p + 1 basis functions that are
/// non-zero there (Piegl & Tiller A2.3); derivatives above the degree or `D` are 0. `N` is the
/// array order, greater than `p`.
#[inline(always)]
fn basis_ders<const N: usize, const D: usize>(
    p: usize,
    knots: &[f64],
    t: f64,
) -> (usize, [[f64; N]; 3]) {
    let span = find_span(p, knots, t);
    let mut ndu = [[0.0; N]; N];
    let mut left = [0.0; N];
    let mut right = [0.0; N];
    ndu[0][0] = 1.0;
    for j in 1..=p {
        left[j] = t - knots[span + 1 - j];
        right[j] = knots[span + j] - t;
        let mut saved = 0.0;
        for r in 0..j {
            ndu[j][r] = right[r + 1] + left[j - r];
            let temp = ndu[r][j - 1] / ndu[j][r];
            ndu[r][j] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        ndu[j][j] = saved;
    }
    let mut ders = [[0.0; N]; 3];
    for j in 0..=p {
        ders[0][j] = ndu[j][p];
    }
    if D == 1 {
        first_ders(p, &ndu, &mut ders[1]);
        return (span, ders);
    }
    let n_der = p.min(D);
    let p_i = p as isize;
    for r in 0..=p_i {
        let mut a = [[0.0; N]; 2];
        let (mut s1, mut s2) = (0, 1);
        a[0][0] = 1.0;
        for k in 1..=n_der as isize {
            let mut d = 0.0;
            let rk = r - k;
            let pk = p_i - k;
            if r >= k {
                a[s2][0] = a[s1][0] / ndu[(pk + 1) as usize][rk as usize];
                d = a[s2][0] * ndu[rk as usize][pk as usize];
            }
            let j1 = if rk >= -1 { 1 } else { -rk };
            let j2 = if r - 1 <= pk { k - 1 } else { p_i - r };
            for j in j1..=j2 {
                let (ju, idx) = (j as usize, (rk + j) as usize);
                a[s2][ju] = (a[s1][ju] - a[s1][ju - 1]) / ndu[(pk + 1) as usize][idx];
                d += a[s2][ju] * ndu[idx][pk as usize];
            }
            if r <= pk {
                let ku = k as usize;
                a[s2][ku] = -a[s1][ku - 1] / ndu[(pk + 1) as usize][r as usize];
                d += a[s2][ku] * ndu[r as usize][pk as usize];
            }
            ders[k as usize][r as usize] = d;
            std::mem::swap(&mut s1, &mut s2);
        }
    }
    let mut factor = p as f64;
    for (k, row) in ders.iter_mut().enumerate().take(n_der + 1).skip(1) {
        for x in row.iter_mut().take(p + 1) {
            *x *= factor;
        }
        factor *= (p - k) as f64;
    }
    (span, ders)
}

/// The first derivatives of the p + 1 basis functions from A2.3's table `ndu`, which holds the
/// degree p − 1 values in column p − 1 and the knot gaps in row p:
/// N′_r = p·(N_{r−1,p−1} / gap_{r−1} − N_{r,p−1} / gap_r), the same sums as A2.3's k = 1 step
/// without its general recurrence.
#[inline(always)]
fn first_ders<const N: usize>(p: usize, ndu: &[[f64; N]; N], out: &mut [f64; N]) {
    if p == 0 {
        return;
    }
    let factor = p as f64;
    for r in 0..=p {
        let mut d = 0.0;
        if r >= 1 {
            d = ndu[r - 1][p - 1] / ndu[p][r - 1];
        }
        if r < p {
            d -= ndu[r][p - 1] / ndu[p][r];
        }
        out[r] = factor * d;
    }
}

/// Control grid rectangular, finite, non-empty; weights (if any) of the same shape, positive.
fn check_grid(control: &[Vec<DVec3>], weights: Option<&[Vec<f64>]>) -> Result<(), NurbsError> {
    let nv = control.first().map_or(0, Vec::len);
    if control.is_empty() || nv == 0 {
        return Err(bad(
            "control_points",
            "[]",
            "needs at least one row of control points",
        ));
    }
    for (i, row) in control.iter().enumerate() {
        if row.len() != nv {
            return Err(bad(
                format!("control_points[{i}]"),
                format!("{} points", row.len()),
                format!("every row needs the same count as row 0 ({nv})"),
            ));
        }
        if let Some(j) = row.iter().position(|p| !p.is_finite()) {
            return Err(bad(
                format!("control_points[{i}][{j}]"),
                row[j],
                "must be finite",
            ));
        }
    }
    let Some(weights) = weights else {
        return Ok(());
    };
    if weights.len() != control.len() {
        return Err(bad(
            "weights",
            format!("{} rows", weights.len()),
            format!("needs one row per control point row ({})", control.len()),
        ));
    }
    for (i, row) in weights.iter().enumerate() {
        if row.len() != nv {
            return Err(bad(
                format!("weights[{i}]"),
                format!("{} values", row.len()),
                format!("needs one weight per control point ({nv})"),
            ));
        }
        if let Some(j) = row.iter().position(|w| !(*w > 0.0 && w.is_finite())) {
            return Err(bad(
                format!("weights[{i}][{j}]"),
                row[j],
                "must be positive and finite",
            ));
        }
    }
    Ok(())
}

/// Degree in 1..=MAX_DEGREE, count ≥ degree + 1, knot count = count + degree + 1,
/// finite non-decreasing knots, a non-empty range and no interior knot repeated more than the
/// degree (which would tear the surface apart).
fn check_knots(axis: &str, p: usize, knots: &[f64], count: usize) -> Result<(), NurbsError> {
    let deg = format!("degree_{axis}");
    let key = format!("knots_{axis}");
    if p == 0 || p > MAX_DEGREE {
        return Err(bad(deg, p, format!("must be 1 to {MAX_DEGREE}")));
    }
    if count < p + 1 {
        return Err(bad(
            deg,
            p,
            format!(
                "needs at least degree + 1 = {} control points along {axis}, got {count}",
                p + 1
            ),
        ));
    }
    if knots.len() != count + p + 1 {
        return Err(bad(
            &key,
            format!("{} knots", knots.len()),
            format!(
                "needs control count + degree + 1 = {count} + {p} + 1 = {} (Rhino omits the first and last knot: add them back)",
                count + p + 1
            ),
        ));
    }
    if let Some(i) = knots.iter().position(|k| !k.is_finite()) {
        return Err(bad(format!("{key}[{i}]"), knots[i], "must be finite"));
    }
    if let Some(i) = (1..knots.len()).find(|&i| knots[i] < knots[i - 1]) {
        return Err(bad(
            format!("{key}[{i}]"),
            knots[i],
            format!("knots must not decrease (previous {})", knots[i - 1]),
        ));
    }
    let (lo, hi) = (knots[p], knots[count]);
    if lo >= hi {
        return Err(bad(
            &key,
            format!("range [{lo}, {hi}]"),
            "the knot range is empty",
        ));
    }
    let interior = knots.iter().filter(|&&k| k > lo && k < hi);
    for k in interior {
        let mult = knots.iter().filter(|&&x| x == *k).count();
        if mult > p {
            return Err(bad(
                &key,
                k,
                format!("interior knot repeated {mult} times, more than the degree {p}: the surface would break apart"),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::super::testutil::*;
    use super::super::{Hypar, Surface};
    use super::*;

    const TOL: f64 = CLOSED_FORM_REL_TOL;
    const H: f64 = std::f64::consts::FRAC_1_SQRT_2;

    /// Weighted control points of a quarter circle of unit radius in the first quadrant.
    const QUARTER: [([f64; 2], f64); 3] = [([1.0, 0.0], 1.0), ([1.0, 1.0], H), ([0.0, 1.0], 1.0)];

    /// The octant x, y, z ≥ 0 of a sphere of radius r about the origin, exact: a rational
    /// biquadratic surface of revolution (u about z, v from the equator to the pole).
    pub(crate) fn sphere_octant(r: f64) -> Nurbs {
        let mut control = Vec::new();
        let mut weights = Vec::new();
        for (cu, wu) in QUARTER {
            let (row, wrow) = QUARTER
                .iter()
                .map(|(pv, wv)| {
                    let (rho, z) = (r * pv[0], r * pv[1]);
                    (DVec3::new(rho * cu[0], rho * cu[1], z), wu * wv)
                })
                .unzip();
            control.push(row);
            weights.push(wrow);
        }
        let k = vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0];
        Nurbs::new(2, 2, k.clone(), k, control, Some(weights)).unwrap()
    }

    fn samples(n: usize) -> impl Iterator<Item = (f64, f64)> {
        (0..n).flat_map(move |i| {
            (0..n).map(move |j| (i as f64 / (n - 1) as f64, j as f64 / (n - 1) as f64))
        })
    }

    #[test]
    fn bilinear_patch_is_the_hypar() {
        let c = 0.3;
        let corner = |x: f64, y: f64| DVec3::new(x, y, c * x * y);
        let control = vec![
            vec![corner(-1.0, -1.0), corner(-1.0, 1.0)],
            vec![corner(1.0, -1.0), corner(1.0, 1.0)],
        ];
        let k = vec![0.0, 0.0, 1.0, 1.0];
        let n = Nurbs::new(1, 1, k.clone(), k, control, None).unwrap();
        let hypar = Hypar::new(c, DVec3::ZERO);
        for (s, t) in samples(9) {
            let (x, y) = (2.0 * s - 1.0, 2.0 * t - 1.0);
            let (a, b) = (
                n.geometry(s, t, false).unwrap(),
                hypar.geometry(x, y, false).unwrap(),
            );
            assert!((a.point - b.point).length() < TOL, "point at ({s}, {t})");
            assert!((a.normal - b.normal).length() < TOL, "normal at ({s}, {t})");
            for (what, p, q) in [
                ("k1", a.k1, b.k1),
                ("k2", a.k2, b.k2),
                ("K", a.gauss, b.gauss),
            ] {
                assert_near(what, p, q, TOL, c);
            }
            assert!((a.t1 - b.t1).length() < TOL || (a.t1 + b.t1).length() < TOL);
        }
    }

    #[test]
    fn rational_quadratic_cylinder_is_exact() {
        let (r, h) = (2.5, 4.0);
        let mut control = Vec::new();
        let mut weights = Vec::new();
        for (p, w) in QUARTER {
            control.push(vec![
                DVec3::new(r * p[0], r * p[1], 0.0),
                DVec3::new(r * p[0], r * p[1], h),
            ]);
            weights.push(vec![w, w]);
        }
        let n = Nurbs::new(
            2,
            1,
            vec![0.0, 0.0, 0.0, 1.0, 1.0, 1.0],
            vec![0.0, 0.0, 1.0, 1.0],
            control,
            Some(weights),
        )
        .unwrap();
        for (s, t) in samples(11) {
            let g = n.geometry(s, t, false).unwrap();
            let p = g.point;
            assert_near("radius", p.truncate().length(), r, TOL, r);
            assert_near("height", p.z, h * t, TOL, h);
            // Su runs counter-clockwise, Sv up: the normal points outward.
            let radial = DVec3::new(p.x, p.y, 0.0) / r;
            assert!((g.normal - radial).length() < TOL);
            assert_near("k1", g.k1, 0.0, TOL, 1.0 / r);
            assert_near("k2", g.k2, -1.0 / r, TOL, 1.0 / r);
            assert!((g.t1.abs() - DVec3::Z).length() < TOL, "ruling direction");
        }
    }

    #[test]
    fn rational_biquadratic_sphere_octant_is_exact() {
        let r = 3.0;
        let n = sphere_octant(r);
        for (s, t) in samples(11) {
            let t = 0.95 * t; // the pole (t = 1) has no normal
            let g = n.geometry(s, t, false).unwrap();
            assert_near("|S|", g.point.length(), r, TOL, r);
            assert!((g.normal - g.point / r).length() < TOL, "outward normal");
            assert_near("k1", g.k1, -1.0 / r, TOL, 1.0 / r);
            assert_near("k2", g.k2, -1.0 / r, TOL, 1.0 / r);
        }
        assert!(n.geometry(0.5, 1.0, false).is_err(), "pole");
    }

    #[test]
    fn bicubic_derivatives_match_central_differences() {
        // A non-uniform rational bicubic with an interior knot; the analytic derivatives must
        // agree with central differences to O(h²) (h = 1e-4 ⇒ ~1e-7 relative, checked at 1e-6).
        let control: Vec<Vec<DVec3>> = (0..5)
            .map(|i| {
                (0..4)
                    .map(|j| DVec3::new(i as f64, j as f64, ((i * 7 + j * 3) % 5) as f64 * 0.3))
                    .collect()
            })
            .collect();
        let weights: Vec<Vec<f64>> = (0..5)
            .map(|i| {
                (0..4)
                    .map(|j| 1.0 + 0.1 * ((i + 2 * j) % 3) as f64)
                    .collect()
            })
            .collect();
        let n = Nurbs::new(
            3,
            3,
            vec![0.0, 0.0, 0.0, 0.0, 0.4, 1.0, 1.0, 1.0, 1.0],
            vec![0.0, 0.0, 0.0, 0.0, 2.0, 2.0, 2.0, 2.0],
            control,
            Some(weights),
        )
        .unwrap();
        let h = 1e-4;
        const FD_TOL: f64 = 1e-6;
        for (u, v) in [(0.1, 0.3), (0.55, 1.7), (0.39, 1.0), (0.9, 0.05)] {
            let d = n.eval(u, v);
            let (du0, du1) = (n.eval(u - h, v), n.eval(u + h, v));
            let (dv0, dv1) = (n.eval(u, v - h), n.eval(u, v + h));
            let pairs = [
                ("Su", d.su, (du1.s - du0.s) / (2.0 * h)),
                ("Sv", d.sv, (dv1.s - dv0.s) / (2.0 * h)),
                ("Suu", d.suu, (du1.su - du0.su) / (2.0 * h)),
                ("Suv", d.suv, (dv1.su - dv0.su) / (2.0 * h)),
                ("Svv", d.svv, (dv1.sv - dv0.sv) / (2.0 * h)),
            ];
            for (what, a, b) in pairs {
                assert!(
                    (a - b).length() <= FD_TOL * a.length().max(1.0),
                    "{what} at ({u}, {v}): {a} vs {b}"
                );
            }
            // The first-order evaluation is the same arithmetic, without the second order.
            assert_eq!(n.eval_first(u, v), FirstDerivatives::from(d), "({u}, {v})");
        }
        // The range end evaluates the last piece (clamped: the last control point).
        assert!(
            (n.eval(1.0, 2.0).s - DVec3::new(4.0, 3.0, ((4 * 7 + 3 * 3) % 5) as f64 * 0.3))
                .length()
                < TOL
        );
    }

    #[test]
    fn high_degree_patch_reproduces_a_plane() {
        // Degrees 4 and 5 take the wide basis arrays. Control points at the Greville abscissae
        // of a linear map reproduce it exactly (linear precision): S = (3u, 2v, u − 4v).
        let (pu, pv) = (4, 5);
        let map = |x: f64, y: f64| DVec3::new(3.0 * x, 2.0 * y, x - 4.0 * y);
        let control: Vec<Vec<DVec3>> = (0..=pu)
            .map(|i| {
                (0..=pv)
                    .map(|j| map(i as f64 / pu as f64, j as f64 / pv as f64))
                    .collect()
            })
            .collect();
        let knots = |p: usize| [vec![0.0; p + 1], vec![1.0; p + 1]].concat();
        let n = Nurbs::new(pu, pv, knots(pu), knots(pv), control, None).unwrap();
        for (u, v) in [(0.0, 0.0), (0.2, 0.7), (0.65, 0.35), (1.0, 1.0)] {
            let d = n.eval(u, v);
            assert!((d.s - map(u, v)).length() < TOL, "S at ({u}, {v}): {}", d.s);
            assert!(
                (d.su - DVec3::new(3.0, 0.0, 1.0)).length() < TOL,
                "Su {}",
                d.su
            );
            assert!(
                (d.sv - DVec3::new(0.0, 2.0, -4.0)).length() < TOL,
                "Sv {}",
                d.sv
            );
            for (what, second) in [("Suu", d.suu), ("Suv", d.suv), ("Svv", d.svv)] {
                assert!(second.length() < TOL, "{what} at ({u}, {v}): {second}");
            }
            assert_eq!(n.eval_first(u, v), FirstDerivatives::from(d), "({u}, {v})");
        }
    }

    fn one_by_one() -> (Vec<f64>, Vec<Vec<DVec3>>) {
        (
            vec![0.0, 0.0, 1.0, 1.0],
            vec![vec![DVec3::ZERO, DVec3::Y], vec![DVec3::X, DVec3::ONE]],
        )
    }

    #[test]
    fn rejects_bad_definitions() {
        let (k, c) = one_by_one();
        let err = |r: Result<Nurbs, NurbsError>| r.unwrap_err().field;
        assert_eq!(
            err(Nurbs::new(
                1,
                1,
                vec![0.0, 0.0, 1.0],
                k.clone(),
                c.clone(),
                None
            )),
            "knots_u"
        );
        assert_eq!(
            err(Nurbs::new(
                1,
                1,
                k.clone(),
                vec![0.0, 1.0, 0.5, 1.0],
                c.clone(),
                None
            )),
            "knots_v[2]"
        );
        assert_eq!(
            err(Nurbs::new(0, 1, k.clone(), k.clone(), c.clone(), None)),
            "degree_u"
        );
        assert_eq!(
            err(Nurbs::new(2, 1, vec![0.0; 5], k.clone(), c.clone(), None)),
            "degree_u"
        );
        assert_eq!(
            err(Nurbs::new(
                1,
                1,
                k.clone(),
                k.clone(),
                c.clone(),
                Some(vec![vec![1.0, 1.0], vec![1.0, 0.0]])
            )),
            "weights[1][1]"
        );
        assert_eq!(
            err(Nurbs::new(
                1,
                1,
                k.clone(),
                k.clone(),
                c.clone(),
                Some(vec![vec![1.0, 1.0]])
            )),
            "weights"
        );
        assert_eq!(
            err(Nurbs::new(
                1,
                1,
                k.clone(),
                k.clone(),
                c.clone(),
                Some(vec![vec![1.0], vec![1.0, 1.0]])
            )),
            "weights[0]"
        );
        let ragged = vec![vec![DVec3::ZERO, DVec3::Y], vec![DVec3::X]];
        assert_eq!(
            err(Nurbs::new(1, 1, k.clone(), k.clone(), ragged, None)),
            "control_points[1]"
        );
        let nan = vec![vec![DVec3::ZERO, DVec3::Y], vec![DVec3::X, DVec3::NAN]];
        assert_eq!(
            err(Nurbs::new(1, 1, k.clone(), k.clone(), nan, None)),
            "control_points[1][1]"
        );
        assert_eq!(
            err(Nurbs::new(1, 1, vec![0.0; 4], k.clone(), c.clone(), None)),
            "knots_u"
        );
        assert!(Nurbs::new(1, 1, k.clone(), k, c, None).is_ok());
    }
}
