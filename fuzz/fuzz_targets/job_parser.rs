//! The job parser: any text gives a job or a one-line error, never a panic. Side files are
//! looked up beside a job path that does not exist, so they fail as unreadable.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match plateshell::job::parse(text, Path::new("/nonexistent/fuzz/job.toml")) {
        Ok(job) => {
            // A job that parses builds its surface and evaluates it at the domain's corners
            // and centre without panicking.
            let s = plateshell::surface::build(&job.surface);
            let d = job.surface.domain;
            for (u, v) in [
                (d.u[0], d.v[0]),
                (d.u[1], d.v[1]),
                (0.5 * (d.u[0] + d.u[1]), 0.5 * (d.v[0] + d.v[1])),
            ] {
                let _ = s.eval(u, v);
            }
        }
        Err(e) => assert!(!e.to_string().contains('\n'), "{e}"),
    }
});
