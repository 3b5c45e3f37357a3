#pragma once
// A flexible lateral boundary for biaxial tests (spec 5.4, option 2): the confining pressure as
// forces on the specimen's outermost particles instead of two rigid servo walls. Rigid walls keep
// each side straight, so they hold a specimen's edges in line and stop it from barrelling or
// spalling; a lab's membrane does neither. Here the height between the platens is cut into strips
// of about one particle diameter, and the outermost free particle of each strip on either side
// carries sigma3 t h inwards (h the strip's height): each side carries sigma3 t H in all, the
// confinement exactly, wherever the outline moves. The force is horizontal, along sigma3, not along
// the local outline (Potyondy's chaining takes the local normal); a strip's outermost particle is
// found afresh before every step, so the boundary follows cracks and bulges.
#include <cstdint>

#include "dem/engine/world.hpp"

namespace gbmlab::dem {

struct MembraneLoad {
  double left = 0, right = 0;  // [N] the horizontal force on each side, both >= 0 (inward)
  std::uint32_t strips = 0;
};

// Replaces every free particle's applied force by the membrane's: sigma3 [Pa] over the height
// [y_bottom, y_top] [m], strips of about strip_height [m], thickness t [m].
MembraneLoad apply_membrane(World& w, double sigma3, double y_bottom, double y_top, double strip_height, double t);

}  // namespace gbmlab::dem
