#include "dem/lab/grains.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

namespace gbmlab::dem {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, K, CGAL::Regular_triangulation_vertex_base_2<K>>;
using Fb = CGAL::Regular_triangulation_face_base_2<K>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Rt = CGAL::Regular_triangulation_2<K, Tds>;
using Weighted = Rt::Weighted_point;
using Point = K::Point_2;
using Polygon = std::vector<std::pair<double, double>>;

Rt triangulate(const GrainStructure& g) {
  std::vector<std::pair<Weighted, std::uint32_t>> points;
  for (std::uint32_t k = 0; k < g.size(); ++k)
    points.emplace_back(Weighted(Point(g.cx[k], g.cy[k]), g.radius[k] * g.radius[k]), k);
  return Rt(points.begin(), points.end());
}

// Keeps the part of a polygon where power(x, a) <= power(x, b) (Sutherland-Hodgman on a line).
Polygon clip(const Polygon& poly, const GrainStructure& g, std::uint32_t a, std::uint32_t b) {
  // power_a - power_b = -2 (c_a - c_b).x + |c_a|^2 - |c_b|^2 - (w_a - w_b) <= 0
  const double nx = 2 * (g.cx[b] - g.cx[a]), ny = 2 * (g.cy[b] - g.cy[a]);
  const double d = g.cx[b] * g.cx[b] + g.cy[b] * g.cy[b] - g.radius[b] * g.radius[b] -
                   (g.cx[a] * g.cx[a] + g.cy[a] * g.cy[a] - g.radius[a] * g.radius[a]);
  auto side = [&](const std::pair<double, double>& p) { return nx * p.first + ny * p.second - d; };  // <= 0 inside
  Polygon out;
  for (std::size_t k = 0; k < poly.size(); ++k) {
    const auto& p = poly[k];
    const auto& q = poly[(k + 1) % poly.size()];
    const double sp = side(p), sq = side(q);
    if (sp <= 0) out.push_back(p);
    if ((sp <= 0) != (sq <= 0)) {
      const double t = sp / (sp - sq);
      out.emplace_back(p.first + t * (q.first - p.first), p.second + t * (q.second - p.second));
    }
  }
  return out;
}

}  // namespace

double GrainStructure::area(std::size_t g) const {
  const auto& p = polygons[g];
  double a = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto& u = p[k];
    const auto& v = p[(k + 1) % p.size()];
    a += u.first * v.second - v.first * u.second;
  }
  return 0.5 * std::abs(a);
}

GrainStructure laguerre_grains(std::vector<double> cx, std::vector<double> cy, std::vector<double> radius, double x0,
                               double y0, double x1, double y1) {
  GrainStructure g;
  g.cx = std::move(cx), g.cy = std::move(cy), g.radius = std::move(radius);
  g.x0 = x0, g.y0 = y0, g.x1 = x1, g.y1 = y1;
  g.polygons.resize(g.size());
  const Rt rt = triangulate(g);
  // Neighbours in the regular triangulation bound each cell; clip the box by each radical line.
  std::vector<std::vector<std::uint32_t>> neighbours(g.size());
  for (auto e = rt.finite_edges_begin(); e != rt.finite_edges_end(); ++e) {
    const auto a = e->first->vertex(Rt::cw(e->second))->info(), b = e->first->vertex(Rt::ccw(e->second))->info();
    neighbours[a].push_back(b), neighbours[b].push_back(a);
  }
  for (auto v = rt.finite_vertices_begin(); v != rt.finite_vertices_end(); ++v) {
    const auto a = v->info();
    // The clipping order sets the polygon's first vertex and its last bits: take it from the grain
    // indices, not from CGAL's edge order (an implementation detail; one run in ~30 gave another).
    std::sort(neighbours[a].begin(), neighbours[a].end());
    Polygon poly{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    for (auto b : neighbours[a]) {
      poly = clip(poly, g, a, b);
      if (poly.empty()) break;
    }
    g.polygons[a] = std::move(poly);
  }
  return g;
}

std::vector<std::uint32_t> assign_to_grains(const GrainStructure& g, const std::vector<double>& x,
                                            const std::vector<double>& y) {
  const Rt rt = triangulate(g);
  std::vector<std::uint32_t> out(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) out[k] = rt.nearest_power_vertex(Point(x[k], y[k]))->info();
  return out;
}

std::pair<double, double> boundary_normal(const GrainStructure& g, std::uint32_t a, std::uint32_t b) {
  const double dx = g.cx[b] - g.cx[a], dy = g.cy[b] - g.cy[a], n = std::hypot(dx, dy);
  return {dx / n, dy / n};
}

}  // namespace gbmlab::dem
