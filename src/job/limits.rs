//! The bounds every size in a job must keep, checked when the job is read, before any heavy
//! work: far beyond every real job (shells of 100 m, plates of 0.1 mm at model scale, CLT
//! master panels of 20 m), and close enough that no later figure overflows or loses its
//! precision (a volume of a 1e308 mm plate is not a number; a 1e10 mm sphere leaves the
//! nesting's f32 coordinates no fraction of a millimetre).

use super::Invalid;

/// The largest size or coordinate of a surface, mm (10 km): control points, radii, the
/// centre, an (x, y) domain. f64 keeps 1e-9 mm of resolution at this size.
pub const MAX_EXTENT_MM: f64 = 1e7;

/// The largest sheet side, mm (100 m): the nesting computes in f32, which resolves 0.01 mm
/// at this size.
pub const MAX_SHEET_MM: f64 = 1e5;

/// The thickest plate, mm (2 m; CLT is at most about 0.5 m).
pub const MAX_THICKNESS_MM: f64 = 2000.0;

/// The range of `[fabricate] scale`: 1:10,000 to 10,000:1.
pub const SCALE_RANGE: [f64; 2] = [1e-4, 1e4];

/// The densest material, kg/m³ (osmium is 22,590).
pub const MAX_DENSITY_KG_M3: f64 = 1e5;

/// `value_mm` at `key` when |value_mm| ≤ `max_mm`; else an error naming the key, the value as
/// written (`written`) and the limit.
pub fn at_most(key: &str, written: f64, value_mm: f64, max_mm: f64) -> Result<f64, Invalid> {
    if value_mm.abs() <= max_mm {
        Ok(value_mm)
    } else {
        Err(Invalid::new(
            key,
            written,
            format!(
                "is {} mm, beyond the ±{} mm plateshell accepts",
                readable(value_mm),
                readable(max_mm)
            ),
        ))
    }
}

/// `x` as a reader takes it in: plain between 1e-4 and 1e7, else in exponent notation
/// (`1e308`, not 309 digits).
pub fn readable(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-4..1e7).contains(&x.abs()) {
        x.to_string()
    } else {
        format!("{x:e}")
    }
}
