//! TPI vertices and panels as the dual of the neighbour triangulation.
