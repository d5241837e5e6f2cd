//! Convex polyhedra and everything built from them.
