#pragma once
// Grain structure (spec 4.2): a Laguerre (power) tessellation of a packing of grain-sized disks,
// computed with CGAL's regular triangulation (weights R_g^2) and clipped to the specimen box.
// Potyondy's void-centroid construction is replaced by the Laguerre cells, which are always
// space-filling and follow the grain sizes (the spec's recommended alternative); a grain
// boundary between cells g and h lies on their radical line, whose normal is c_h - c_g.
#include <cstdint>
#include <vector>

namespace gbmlab::dem {

struct GrainStructure {
  std::vector<double> cx, cy, radius;  // generating disks [m]
  std::vector<std::vector<std::pair<double, double>>> polygons;  // cell of each grain, clipped [m]; empty if hidden
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // box [m]

  std::size_t size() const { return cx.size(); }
  double area(std::size_t g) const;
};

GrainStructure laguerre_grains(std::vector<double> cx, std::vector<double> cy, std::vector<double> radius, double x0,
                               double y0, double x1, double y1);

// The grain whose Laguerre cell holds each point (CGAL nearest power vertex).
std::vector<std::uint32_t> assign_to_grains(const GrainStructure& g, const std::vector<double>& x,
                                            const std::vector<double>& y);

// Unit normal of the boundary between grains a and b, from a's side to b's.
std::pair<double, double> boundary_normal(const GrainStructure& g, std::uint32_t a, std::uint32_t b);

}  // namespace gbmlab::dem
