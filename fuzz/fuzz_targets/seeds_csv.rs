//! The seeds CSV reader: any text gives finite seeds or a one-line error, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match plateshell::job::parse_seeds(text, Path::new("fuzz.csv"), 1000) {
        Ok(seeds) => {
            assert!(!seeds.is_empty() && seeds.len() <= 1000);
            assert!(seeds.iter().all(|(_, p)| p.is_finite()));
        }
        Err(e) => assert!(!e.to_string().contains('\n'), "{e}"),
    }
});
