#include "nothing_drawn.h"

#include <cmath>
#include <vector>

namespace qr::host {

namespace {

std::string triangles(size_t n) { return std::to_string(n) + (n == 1 ? " triangle" : " triangles"); }

}  // namespace

std::string why_nothing_drawn(const Scene& s, int width, int height) {
    const std::vector<ObjectRef> objs = objects(s);
    // The view's edges as planes through the eye (the camera looks along -Z):
    // inside when x <= tx * depth (right), -x <= tx * depth (left), the same in y.
    const double ty = std::tan(s.camera.yfov / 2), tx = ty * width / height;
    const auto outside = [&](const glm::dvec3& p, int edge) {
        const double d = -p.z;
        switch (edge) {
            case 0: return p.x > tx * d;
            case 1: return -p.x > tx * d;
            case 2: return p.y > ty * d;
            default: return -p.y > ty * d;
        }
    };
    size_t behind = 0, out = 0, away = 0, small = 0, n = 0;
    std::vector<glm::dvec3> cam;
    for (const ObjectRef& o : objs) {
        const glm::dmat4 obj_to_cam = glm::inverse(node_to_scene(s, s.camera.node)) * node_to_scene(s, o.node);
        cam.resize(o.mesh.positions.size());
        for (size_t k = 0; k < cam.size(); ++k) cam[k] = glm::dvec3(obj_to_cam * glm::dvec4(o.mesh.positions[k], 1.0));
        n += o.mesh.indices.size() / 3;
        for (size_t t = 0; t + 2 < o.mesh.indices.size(); t += 3) {
            const glm::dvec3& a = cam[o.mesh.indices[t]];
            const glm::dvec3& b = cam[o.mesh.indices[t + 1]];
            const glm::dvec3& c = cam[o.mesh.indices[t + 2]];
            const double zn = s.camera.znear;
            if (-a.z < zn && -b.z < zn && -c.z < zn) {
                ++behind;
                continue;
            }
            bool beyond = false;
            for (int e = 0; e < 4 && !beyond; ++e) beyond = outside(a, e) && outside(b, e) && outside(c, e);
            if (beyond) {
                ++out;
                continue;
            }
            // Counter-clockwise seen from the eye (the origin) is the front.
            if (glm::dot(glm::cross(b - a, c - a), a) >= 0) {
                ++away;
                continue;
            }
            ++small;
        }
    }
    const bool one = objs.size() == 1;
    if (n == 0) return one ? "the mesh has no triangles" : "the meshes have no triangles";
    const std::string all = n == 1 ? "1 triangle," : "all " + triangles(n);
    const std::string mesh = one ? "the mesh is " : "every mesh is ";
    if (behind == n) return mesh + "behind the camera (" + all + " nearer than its near plane)";
    if (out == n) return mesh + "outside the view (" + all + " beyond its edges)";
    if (away == n)
        return (one ? "the mesh faces" : "every mesh faces") + std::string(" away from the camera (") + all +
               " seen from the back; back faces are not drawn)";
    if (small == n) return mesh + "too small to cover a pixel centre (" + all + " between pixel centres)";
    std::string why = "of " + triangles(n);
    const auto part = [&](size_t k, const char* what) {
        if (k) why += ", " + std::to_string(k) + " " + what;
    };
    part(behind, "behind the camera");
    part(out, "outside the view");
    part(away, "facing away (back faces are not drawn)");
    part(small, "covering no pixel centre");
    return why;
}

}  // namespace qr::host
