//! Ornament → seeds (DESIGN §3). Being written.
