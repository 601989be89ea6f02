//! Planarization errors.
