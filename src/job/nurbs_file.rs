//! The NURBS surface JSON file (DESIGN §9): reading and validating it.
