// The three plug-ins of this example, each added to its dvr registry by one call (the registries
// are function-local statics, so registration is explicit and survives static linking).
#pragma once

#include "geometry/shape.h"
#include "logic/search.h"
#include "solvers/solver.h"

namespace dvr_extension {

// Shape type "ellipsoid": {type: ellipsoid, semi_axes: [a, b, c]} (meters, along x, y, z).
void register_ellipsoid_shape(dvr::geometry::ShapeRegistry& registry);

// Solver backend "example/projected_gradient": bound-constrained programs only (cost and
// sum-of-squares rows); refuses programs with constraint rows as kUnsupported.
void register_projected_gradient_backend(dvr::solvers::SolverRegistry& registry);

// Search strategy "dfs": depth first, children in action order, the path NLP of every leaf.
void register_depth_first_search(dvr::logic::SearchRegistry& registry);

}  // namespace dvr_extension
