//! The seeds CSV file (`[ornament] points`): one "u,v" per line.
