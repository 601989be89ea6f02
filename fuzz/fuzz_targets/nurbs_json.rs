//! The NURBS JSON reader: any text gives a surface or a one-line error, never a panic; a
//! surface that is accepted evaluates on a grid of its knot range.
#![no_main]

use libfuzzer_sys::fuzz_target;
use plateshell::surface::Surface;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match plateshell::job::parse_nurbs(text, Path::new("fuzz.json"), 1000.0) {
        Ok(s) => {
            let d = s.natural_domain();
            for i in 0..=4 {
                for j in 0..=4 {
                    let u = d.u[0] + (d.u[1] - d.u[0]) * f64::from(i) / 4.0;
                    let v = d.v[0] + (d.v[1] - d.v[0]) * f64::from(j) / 4.0;
                    let _ = s.eval(u, v);
                    let _ = s.geometry(u, v, false);
                }
            }
        }
        Err(e) => assert!(!e.to_string().contains('\n'), "{e}"),
    }
});
