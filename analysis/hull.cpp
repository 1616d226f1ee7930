#include "hull.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

namespace fragkit {

HullMeasure convex_hull(const std::vector<Vec3>& points) {
    using K = CGAL::Exact_predicates_inexact_constructions_kernel;
    using Point = K::Point_3;
    HullMeasure m;
    if (points.size() < 4) return m;
    std::vector<Point> pts;
    pts.reserve(points.size());
    for (const Vec3& p : points) pts.emplace_back(p.x(), p.y(), p.z());
    // A flat (or collinear) set has no volume, and convex_hull_3 would return a polygon: find
    // the largest tetrahedron greedily (farthest point, farthest from that line, farthest from
    // that plane) in O(n) and give up if it is flat.
    const Vec3& p0 = points[0];
    auto farthest = [&](auto dist) {
        std::size_t best = 0;
        double d = -1;
        for (std::size_t i = 0; i < points.size(); ++i)
            if (const double di = dist(points[i]); di > d) {
                d = di;
                best = i;
            }
        return std::pair{best, d};
    };
    const auto [i1, d1] = farthest([&](const Vec3& p) { return (p - p0).squaredNorm(); });
    if (d1 == 0) return m;
    const Vec3 axis = (points[i1] - p0).normalized();
    const auto [i2, d2] = farthest([&](const Vec3& p) {
        const Vec3 r = p - p0;
        return (r - r.dot(axis) * axis).squaredNorm();
    });
    const Vec3 normal = axis.cross(points[i2] - p0).normalized();
    const auto [i3, d3] = farthest([&](const Vec3& p) { return std::abs((p - p0).dot(normal)); });
    if (d2 <= 1e-24 * d1 || d3 <= 1e-12 * std::sqrt(d1)) return m;
    CGAL::Surface_mesh<Point> mesh;
    CGAL::convex_hull_3(pts.begin(), pts.end(), mesh);
    m.volume = CGAL::to_double(CGAL::Polygon_mesh_processing::volume(mesh));
    m.area = CGAL::to_double(CGAL::Polygon_mesh_processing::area(mesh));
    return m;
}

}  // namespace fragkit
