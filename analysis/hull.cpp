#include "hull.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <array>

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
    // The hull's triangles in a canonical order before summing: the mesh's own face order
    // follows where its elements were allocated, so summing in it moves the last digits of the
    // area and volume with unrelated changes to the program. Each triangle starts at its
    // smallest vertex (orientation kept), and the triangles are sorted.
    using Triangle = std::array<Vec3, 3>;
    auto less = [](const Vec3& a, const Vec3& b) { return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3); };
    std::vector<Triangle> faces;
    faces.reserve(mesh.number_of_faces());
    for (const auto f : mesh.faces()) {
        Triangle t;
        int k = 0;
        for (const auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh)) {
            if (k == 3) break;  // convex_hull_3 gives triangles
            const Point& q = mesh.point(v);
            t[k++] = Vec3(q.x(), q.y(), q.z());
        }
        std::rotate(t.begin(), std::min_element(t.begin(), t.end(), less), t.end());
        faces.push_back(t);
    }
    std::sort(faces.begin(), faces.end(), [&](const Triangle& a, const Triangle& b) {
        return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(), less);
    });
    // Area: half the cross products' norms; volume: the divergence theorem, each outward
    // triangle with p0 a tetrahedron of signed volume (a - p0) . ((b - p0) x (c - p0)) / 6.
    for (const Triangle& t : faces) {
        const Vec3 a = t[0] - p0, b = t[1] - p0, c = t[2] - p0;
        m.area += 0.5 * (b - a).cross(c - a).norm();
        m.volume += a.dot(b.cross(c)) / 6;
    }
    return m;
}

}  // namespace fragkit
