//! Boundary cut planes and the closing of open fans (DESIGN §4 "Boundary").
