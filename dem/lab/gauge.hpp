#pragma once
// A lab's strain gauges on a virtual specimen. The platens' travel includes seating at the
// specimen's ends, and the specimen's outline moves with every edge particle a crack frees; a lab
// reads E and nu with gauges or LVDTs on the central part instead. Here: the particles whose
// centres lie in the central area (the middle third of the height, the central 80 % of the
// width), their positions when loading starts, and the homogeneous strain that fits their
// displacements since then best (least squares per direction:
// eps_xx = cov(x0, u) / var(x0), eps_yy = cov(y0, v) / var(y0)). 2D, read as plane stress: a
// disk assembly's in-plane E and nu are compared with the lab's directly (spec 6.2, pitfall 1).
#include <cstdint>
#include <vector>

#include "dem/engine/particles.hpp"

namespace gbmlab::dem {

struct StrainGauge {
  std::vector<std::uint32_t> particle;  // the gauged particles
  std::vector<double> x0, y0;           // their positions when it was placed [m]
};

// The gauge on the central area of the specimen whose outline is [x0, x1] x [y0, y1] [m].
StrainGauge place_gauge(const ParticleStore& p, double x0, double y0, double x1, double y1);

struct GaugeStrain {
  double axial = 0;    // [-] along y, shortening positive (the lab's sign for compression)
  double lateral = 0;  // [-] along x, widening negative
};
GaugeStrain read_gauge(const StrainGauge& g, const ParticleStore& p);

}  // namespace gbmlab::dem
