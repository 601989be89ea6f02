//! The property tests' configuration, shared: a fixed number of cases from a fixed RNG seed, so
//! a run is reproducible; `PROPTEST_CASES=…` and `PROPTEST_RNG_SEED=…` explore further.

use proptest::prelude::ProptestConfig;
use proptest::test_runner::RngSeed;

/// `cases` cases from RNG seed `seed`, unless the environment asks for others; no failure
/// files written.
pub fn config(cases: u32, seed: u64) -> ProptestConfig {
    let default = ProptestConfig::default();
    ProptestConfig {
        cases: if std::env::var_os("PROPTEST_CASES").is_some() {
            default.cases
        } else {
            cases
        },
        rng_seed: match default.rng_seed {
            RngSeed::Random => RngSeed::Fixed(seed),
            fixed => fixed,
        },
        failure_persistence: None,
        ..default
    }
}
