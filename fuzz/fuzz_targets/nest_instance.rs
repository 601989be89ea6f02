//! The nest instance reader (`plateshell nest`): any text gives an instance or a one-line
//! error, never a panic; small accepted instances are also nested (construction only).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match plateshell::nest::parse_instance(text) {
        Ok(instance) => {
            let demand = instance
                .items
                .iter()
                .fold(0u64, |a, i| a.saturating_add(i.demand));
            if instance.items.len() <= 4 && demand <= 8 && instance.bins.len() <= 3 {
                let budget = plateshell::nest::Budget {
                    max_iterations: 0,
                    time_limit_s: 10.0,
                    seed: 1,
                    interrupt: None,
                };
                let _ = plateshell::nest::nest_instance_within(text, budget, &|_| {});
            }
        }
        Err(e) => assert!(!e.to_string().contains('\n'), "{e}"),
    }
});
