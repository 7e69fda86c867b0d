#include "convert.h"

#include "clusters.h"
#include "qraster/config.h"

#include "shaders_cpp/shader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace qr::host {
namespace {

[[noreturn]] void fail(const std::string& element, const std::string& problem) {
    throw ConvertError(element + ": " + problem);
}

std::string num(double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
}

// A node as messages name it: by its name from the file, control characters
// escaped so the message stays one line. (Scene node indices are not the
// file's node indices, so they are not shown.)
std::string node_name(const Scene& s, int node) {
    const std::string& name = s.nodes[static_cast<size_t>(node)].name;
    if (name.empty()) return "unnamed node";
    std::string out = "node \"";
    for (unsigned char c : name) {
        if (c < 0x20 || c == 0x7F) {
            char b[8];
            std::snprintf(b, sizeof b, "\\x%02x", c);
            out += b;
        } else {
            out += static_cast<char>(c);
        }
    }
    return out + "\"";
}

int64_t to_mu64(double v, int mfrac, const std::string& element) {
    const double q = std::ldexp(v, mfrac);
    if (!std::isfinite(q) || std::fabs(q) >= std::ldexp(1.0, 45))
        fail(element, "length " + num(v) + " does not fit the frames' fixed-point range (|x| < " +
                          num(std::ldexp(1.0, 45 - mfrac)) + " at this scale)");
    return std::llround(q);
}

int32_t to_lu(double v, int frac, const std::string& element) {
    const double q = std::ldexp(v, frac);
    if (!std::isfinite(q) || std::fabs(q) >= std::ldexp(1.0, 30))
        fail(element, "length " + num(v) + " does not fit the scene's fixed-point range (|x| < " +
                          num(std::ldexp(1.0, 30 - frac)) + " at this scale)");
    return static_cast<int32_t>(std::lround(q));
}

q30_t to_q30(double v) { return static_cast<q30_t>(std::lround(std::ldexp(std::clamp(v, -1.0, 1.0), 30))); }

qc16_t to_colour(double v, const std::string& element) {
    if (!(v >= 0 && v < kColourLimit)) fail(element, "colour term " + num(v) + " outside [0, " + num(kColourLimit) + ")");
    return static_cast<qc16_t>(std::lround(v * 65536.0));
}

// The nodes the render needs: the mesh, camera and light nodes and their
// ancestors, parents first (by depth, then by index). Linear in the nodes
// kept: each walk up stops at a node already kept, which also ends a cycle a
// Scene built in code may have (node_to_scene refuses those).
std::vector<int> needed_nodes(const Scene& s) {
    constexpr int kNotKept = -1;
    std::vector<int> depth(s.nodes.size(), kNotKept), kept, path;
    std::vector<int> wanted = {s.mesh_node};
    for (const Object& o : s.more) wanted.push_back(o.node);
    wanted.push_back(posed_node(s));
    wanted.push_back(s.camera.node);
    if (!s.light.directional) wanted.push_back(s.light.node);  // a directional light gets a frame of its own
    for (int n : wanted) {
        path.clear();
        for (int i = n; i >= 0 && depth[i] == kNotKept; i = s.nodes[i].parent) {
            depth[i] = 0;
            path.push_back(i);
        }
        for (size_t k = path.size(); k-- > 0;) {  // from the top down
            const int p = s.nodes[path[k]].parent;
            depth[path[k]] = p >= 0 ? depth[p] + 1 : 0;
            kept.push_back(path[k]);
        }
    }
    std::sort(kept.begin(), kept.end(), [&](int a, int b) { return std::pair(depth[a], a) < std::pair(depth[b], b); });
    return kept;
}

// Each triangle's plane for the core's object-space back-face test: the
// normal of the integer positions' triangle, rounded to Q1.14, and its offset
// computed from that rounded normal exactly (the core allows for the rounding).
std::vector<FacePlane> face_planes(const std::vector<Vec3i>& mu, const std::vector<Vec3s>& normals,
                                   const std::vector<uint16_t>& idx, int32_t* max_edge) {
    std::vector<FacePlane> out(idx.size() / 3);
    double longest = 0;
    for (size_t t = 0; t < out.size(); ++t) {
        glm::dvec3 p[3];
        Vec3i lu0{};
        for (int k = 0; k < 3; ++k) {
            const Vec3i& q = mu[idx[3 * t + k]];
            const Vec3i l = position_lu(q);
            p[k] = glm::dvec3(l.x, l.y, l.z);
            if (k == 0) lu0 = l;
        }
        FacePlane& f = out[t];
        // The spread of the vertex normals (phong's bound on a highlight).
        double chord = 0;
        for (int k = 0; k < 3; ++k) {
            const Vec3s& a = normals[idx[3 * t + k]];
            const Vec3s& b = normals[idx[3 * t + (k + 1) % 3]];
            chord = std::max(chord, glm::length(glm::dvec3(a.x - b.x, a.y - b.y, a.z - b.z)));
            longest = std::max(longest, glm::length(p[(k + 1) % 3] - p[k]));
        }
        f.normal_chord = static_cast<uint16_t>(std::min(65535.0, std::ceil(chord) + 1));
        const glm::dvec3 n = glm::cross(p[1] - p[0], p[2] - p[0]);
        const double len = glm::length(n);
        if (!(len > 0)) continue;  // degenerate: never culled here
        for (int c = 0; c < 3; ++c) f.n[c] = static_cast<int16_t>(std::lround(n[c] / len * 16384.0));
        f.d = f.n[0] * lu0.x + f.n[1] * lu0.y + f.n[2] * lu0.z;  // |lu| < 2^15: fits int32
    }
    *max_edge = static_cast<int32_t>(std::ceil(longest)) + 1;
    return out;
}

}  // namespace

RigidTransform to_fixed_transform(const glm::dquat& rotation, const glm::dvec3& translation, int length_frac) {
    const glm::dmat3 m = glm::mat3_cast(glm::normalize(rotation));
    RigidTransform t{};
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) t.rotation.m[r][c] = to_q30(m[c][r]);  // glm is column-major
    const int mfrac = length_frac + kMeshFineBits;
    t.translation = {to_mu64(translation.x, mfrac, "translation.x"), to_mu64(translation.y, mfrac, "translation.y"),
                     to_mu64(translation.z, mfrac, "translation.z")};
    return t;
}

namespace {

// An object's name in messages: "mesh" for a scene of one, else with its node.
std::string object_name(const Scene& s, const ObjectRef& o, size_t k, size_t count) {
    return count == 1 ? std::string("mesh") : "mesh " + std::to_string(k) + " (" + node_name(s, o.node) + ")";
}

void check_mesh(const Mesh& mesh, const std::string& el) {
    if (mesh.positions.empty() || mesh.indices.size() < 3) fail(el, "no triangles");
    if (mesh.normals.size() != mesh.positions.size()) fail(el, "normal count differs from position count");
    for (uint32_t i : mesh.indices)
        if (i >= mesh.positions.size()) fail(el + ".indices", "index " + std::to_string(i) + " out of range");
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
        const glm::dvec3 p = mesh.positions[i];
        if (!std::isfinite(p.x + p.y + p.z)) fail(el + ".positions[" + std::to_string(i) + "]", "is not finite");
    }
}

// A mesh of more vertices than 16-bit indices reach, as batches of at most
// kMaxMeshVertices each: its triangles in their order, a batch ending where
// the next triangle's new vertices would not fit (a vertex used on both
// sides of a border is copied into both).
std::vector<Mesh> split_batches(const Mesh& m) {
    std::vector<Mesh> out;
    std::vector<int32_t> at(m.positions.size(), -1);  // index in the current batch
    std::vector<uint32_t> used;
    Mesh cur;
    auto flush = [&] {
        out.push_back(std::move(cur));
        cur = Mesh{};
        for (uint32_t v : used) at[v] = -1;
        used.clear();
    };
    for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
        size_t fresh = 0;
        for (int k = 0; k < 3; ++k) fresh += at[m.indices[t + k]] < 0;
        if (cur.positions.size() + fresh > kMaxMeshVertices) flush();
        for (int k = 0; k < 3; ++k) {
            const uint32_t v = m.indices[t + k];
            if (at[v] < 0) {
                at[v] = static_cast<int32_t>(cur.positions.size());
                used.push_back(v);
                cur.positions.push_back(m.positions[v]);
                cur.normals.push_back(m.normals[v]);
            }
            cur.indices.push_back(static_cast<uint32_t>(at[v]));
        }
    }
    if (!cur.indices.empty()) flush();
    return out;
}

// The mesh's bounding sphere in its frame: box centre, farthest vertex.
void bounds(const Mesh& mesh, glm::dvec3* centre, double* radius) {
    glm::dvec3 lo(1e300), hi(-1e300);
    for (const auto& p : mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
    *centre = (lo + hi) * 0.5;
    *radius = 0;
    for (const auto& p : mesh.positions) *radius = std::max(*radius, glm::length(p - *centre));
}

// The light and the eye in the object's frame must fit too (they are
// computed by the core every frame): checked for every object, also for
// one that shares another's arrays.
void check_frame(const Scene& s, const ObjectRef& o, const std::string& el, int frac, glm::dvec3 light_world) {
    glm::dvec3 centre;
    double radius;
    bounds(o.mesh, &centre, &radius);
    const glm::dmat4 to_obj = glm::inverse(node_to_scene(s, o.node));
    const glm::dvec3 light = glm::dvec3(to_obj * glm::dvec4(light_world, 1));
    const glm::dvec3 eye = glm::dvec3(to_obj * node_to_scene(s, s.camera.node) * glm::dvec4(0, 0, 0, 1));
    // The shaders form L = light - P in LU: |light| < 2^29 LU leaves room for P.
    const double light_limit = std::ldexp(1.0, 29 - frac);
    const std::string frame = el == "mesh" ? std::string("the object frame") : "the frame of " + el;
    for (int c = 0; c < 3; ++c)
        if (!(std::fabs(light[c]) < light_limit))
            fail("light (" + node_name(s, s.light.node) + ")", "position " + num(light[c]) + " in " + frame +
                     " exceeds the shaders' range (|x| < " + num(light_limit) + " at this scale)");
    // Camera space is in MU: the camera must stay within 2^22 LU of the mesh.
    if (std::ldexp(glm::length(eye - centre) + radius, frac) >= std::ldexp(1.0, 22))
        fail("camera (" + node_name(s, s.camera.node) + ")", "distance " + num(glm::length(eye - centre)) + " from the " +
                 (el == "mesh" ? std::string("mesh") : el) + " exceeds the camera-space range (" +
                 num(std::ldexp(1.0, 22 - frac) - radius) + " at this scale)");
}

// One object's arrays and FixedMesh (all but its frame and first record).
void convert_mesh(const Scene& s, const ObjectRef& o, const std::string& el, int frac, glm::dvec3 light_world,
                  int cluster_triangles, ConvertedMesh& out, FixedMesh& f) {
    const Mesh& mesh = o.mesh;
    const int mfrac = frac + kMeshFineBits;  // mesh positions are MU
    out.positions.reserve(mesh.positions.size());
    for (const auto& p : mesh.positions)
        out.positions.push_back({static_cast<int32_t>(std::lround(std::ldexp(p.x, mfrac))),
                                 static_cast<int32_t>(std::lround(std::ldexp(p.y, mfrac))),
                                 static_cast<int32_t>(std::lround(std::ldexp(p.z, mfrac)))});
    for (size_t i = 0; i < mesh.normals.size(); ++i) {
        const glm::dvec3 n = mesh.normals[i];
        const double len = glm::length(n);
        if (!(len > 0) || !std::isfinite(len))
            fail(el + ".normals[" + std::to_string(i) + "]", "(" + num(n.x) + ", " + num(n.y) + ", " + num(n.z) +
                                                              ") is not a direction (zero length or not finite)");
        const glm::dvec3 u = n / len;
        out.normals.push_back({static_cast<int16_t>(std::lround(u.x * 16384.0)), static_cast<int16_t>(std::lround(u.y * 16384.0)),
                               static_cast<int16_t>(std::lround(u.z * 16384.0))});
    }
    for (uint32_t i : mesh.indices) out.indices.push_back(static_cast<uint16_t>(i));  // < 65536: checked, split

    // Bounding sphere, for the depth range.
    glm::dvec3 centre;
    double radius;
    bounds(mesh, &centre, &radius);
    f.bound_centre = {to_lu(centre.x, mfrac, el + " bounds"), to_lu(centre.y, mfrac, el + " bounds"),
                      to_lu(centre.z, mfrac, el + " bounds")};
    f.bound_radius = to_lu(radius, mfrac, el + " bounds") + 2;

    // Material, with the light colour folded in.
    const Material& m = o.material;
    const std::string mat = el == "mesh" ? std::string("material") : el + " material";
    for (int c = 0; c < 3; ++c) {
        const double lc = s.light.color[c];
        const std::string ch = mat + " (channel " + "rgb"[c] + ")";
        f.material.ambient[c] = to_colour(lc * m.ka * m.Ca[c], ch + ".ambient");
        f.material.diffuse[c] = to_colour(lc * m.kd * m.Cd[c], ch + ".diffuse");
        f.material.specular[c] = to_colour(lc * m.ks * m.Cs[c], ch + ".specular");
        if (lc * (m.ka * m.Ca[c] + m.kd * m.Cd[c] + m.ks * m.Cs[c]) >= kColourLimit)
            fail(ch, "light colour x (ka Ca + kd Cd + ks Cs) = " + num(lc * (m.ka * m.Ca[c] + m.kd * m.Cd[c] + m.ks * m.Cs[c])) +
                         " exceeds the colour range " + num(kColourLimit));
    }
    try {
        out.pow = make_pow_table(m.shininess);
    } catch (const std::exception& e) {
        fail(mat + ".shininess", e.what());
    }
    f.material.pow = out.pow.view();
    f.material.specular_behind = m.specular_behind ? 1 : 0;

    check_frame(s, o, el, frac, light_world);

    out.clusters = make_clusters(out.positions, out.normals, out.indices, cluster_triangles);
    if (out.clusters.size() > 65535) fail(el, std::to_string(out.clusters.size()) + " clusters: the core holds 65535");
    out.faces = face_planes(out.positions, out.normals, out.indices, &f.max_edge);
    f.vertex_count = static_cast<uint16_t>(out.positions.size());
    f.triangle_count = static_cast<uint32_t>(out.indices.size() / 3);
}

// Two objects of one mesh and material (a mesh instanced by several nodes):
// the same arrays serve both.
bool same_arrays(const ObjectRef& a, const ObjectRef& b) {
    const Material &x = a.material, &y = b.material;
    return a.mesh.positions == b.mesh.positions && a.mesh.normals == b.mesh.normals && a.mesh.indices == b.mesh.indices &&
           x.Ca == y.Ca && x.Cd == y.Cd && x.Cs == y.Cs && x.ka == y.ka && x.kd == y.kd && x.ks == y.ks &&
           x.shininess == y.shininess && x.specular_behind == y.specular_behind;
}

}  // namespace

std::unique_ptr<ConvertedScene> convert_scene(const Scene& s, int cluster_triangles) {
    if (cluster_triangles < 1) fail("scene", std::to_string(cluster_triangles) + " triangles per cluster: at least 1");
    auto out = std::make_unique<ConvertedScene>();
    // Every object, a mesh beyond 16-bit indices as several batches (each an
    // object of the core with the same frame and material).
    const std::vector<ObjectRef> nodes = objects(s);
    size_t batches = 0;
    for (size_t k = 0; k < nodes.size(); ++k) {
        check_mesh(nodes[k].mesh, object_name(s, nodes[k], k, nodes.size()));
        batches += (nodes[k].mesh.positions.size() + kMaxMeshVertices - 1) / kMaxMeshVertices;
    }
    auto too_many = [&](size_t n) {
        fail("scene", std::to_string(n) + " objects (" + std::to_string(nodes.size()) + " mesh nodes, in batches of " +
                          std::to_string(kMaxMeshVertices) + " vertices): the core draws at most " + std::to_string(kMaxMeshes));
    };
    if (batches > static_cast<size_t>(kMaxMeshes)) too_many(batches);  // at least this many
    std::vector<Mesh> split;
    split.reserve(kMaxMeshes);
    std::vector<ObjectRef> objs;
    for (const ObjectRef& o : nodes) {
        if (o.mesh.positions.size() <= kMaxMeshVertices) {
            objs.push_back(o);
            continue;
        }
        for (Mesh& b : split_batches(o.mesh)) {
            // (split never reallocates: it holds fewer than kMaxMeshes, so the references stay valid)
            if (objs.size() >= static_cast<size_t>(kMaxMeshes)) too_many(objs.size() + 1);
            split.push_back(std::move(b));
            objs.push_back(ObjectRef{o.node, split.back(), o.material});
        }
    }
    // A split can take more batches than its count / 65,535 estimate (border copies).
    if (objs.size() > static_cast<size_t>(kMaxMeshes)) too_many(objs.size());
    const size_t count = objs.size();

    // Length scale: the largest power of two that keeps every mesh coordinate in int16.
    double extent = 0;
    for (const ObjectRef& o : objs)
        for (const glm::dvec3& p : o.mesh.positions) extent = std::max({extent, std::fabs(p.x), std::fabs(p.y), std::fabs(p.z)});
    if (!(extent > 0) || !std::isfinite(extent)) fail("mesh", "positions are all zero or not finite");
    const int frac = static_cast<int>(std::floor(std::log2(32766.0 / extent)));
    if (frac > 60 || frac < -60) fail("mesh", "extent " + num(extent) + " outside what any fixed-point scale can hold");
    FixedScene& f = out->fixed;
    f.length_frac = static_cast<int8_t>(frac);
    const int mfrac = frac + kMeshFineBits;

    // Camera.
    const double t = std::tan(s.camera.yfov / 2);
    if (!(s.camera.yfov > 1e-4 && s.camera.yfov < 3.1)) fail("camera.yfov", num(s.camera.yfov) + " rad outside (1e-4, 3.1)");
    f.inv_tan_half_fov_q16 = static_cast<uint32_t>(std::lround(65536.0 / t));
    f.znear = to_lu(s.camera.znear, mfrac, "camera.znear");
    if (f.znear < 1) fail("camera.znear", num(s.camera.znear) + " is below one length unit at this scale");

    // Frames: only what the render needs, parents first.
    const std::vector<int> order = needed_nodes(s);
    if (order.size() > static_cast<size_t>(kMaxFrames))
        fail("nodes", std::to_string(order.size()) + " frames needed, the core holds " + std::to_string(kMaxFrames));
    out->frame_of_node.assign(s.nodes.size(), -1);
    for (size_t k = 0; k < order.size(); ++k) out->frame_of_node[order[k]] = static_cast<int>(k);
    f.frame_count = static_cast<uint16_t>(order.size());
    for (size_t k = 0; k < order.size(); ++k) {
        const Node& n = s.nodes[order[k]];
        f.frames[k].parent = static_cast<int16_t>(n.parent >= 0 ? out->frame_of_node[n.parent] : -1);
        try {
            f.frames[k].to_parent = to_fixed_transform(n.rotation, n.translation, frac);
        } catch (const ConvertError& e) {
            fail(node_name(s, order[k]), e.what());
        }
    }
    f.camera_frame = static_cast<int16_t>(out->frame_of_node[s.camera.node]);
    // A directional light: a point light 2^28 LU from the objects along the
    // direction it comes from, in a frame of its own at the root. L then
    // turns by at most (scene radius) / (2^28 LU) across the scene (5e-5 rad
    // for the bunny on its floor): below a tenth of a level.
    glm::dvec3 centre(0.0);  // of the objects' boxes: only a directional light needs it
    if (s.light.directional)
        for (const ObjectRef& o : objs) {
            glm::dvec3 lo(1e300), hi(-1e300);
            for (const glm::dvec3& p : o.mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
            centre += glm::dvec3(node_to_scene(s, o.node) * glm::dvec4((lo + hi) * 0.5, 1.0)) / static_cast<double>(count);
        }
    const glm::dvec3 light_world = light_position(s, centre, std::ldexp(1.0, 28 - frac));
    if (s.light.directional) {
        if (order.size() + 1 > static_cast<size_t>(kMaxFrames))
            fail("nodes", std::to_string(order.size() + 1) + " frames needed, the core holds " + std::to_string(kMaxFrames));
        const int k = f.frame_count++;
        f.frames[k].parent = -1;
        try {
            f.frames[k].to_parent = to_fixed_transform(glm::dquat(1, 0, 0, 0), light_world, frac);
        } catch (const ConvertError& e) {
            fail(node_name(s, s.light.node), e.what());
        }
        f.light_frame = static_cast<int16_t>(k);
    } else {
        f.light_frame = static_cast<int16_t>(out->frame_of_node[s.light.node]);
    }
    out->posed_frame = out->frame_of_node[posed_node(s)];

    out->meshes.reserve(count);  // never reallocated: the FixedMeshes point into them
    out->fixed_meshes.assign(count, FixedMesh{});
    out->arrays_of.assign(count, -1);
    uint32_t first_record = 0, triangles = 0;
    for (size_t k = 0; k < count; ++k) {
        FixedMesh& fm = out->fixed_meshes[k];
        const std::string el = object_name(s, objs[k], k, count);
        size_t j = 0;
        while (j < k && !same_arrays(objs[j], objs[k])) ++j;
        if (j < k) {  // the same mesh and material as object j: its arrays, its FixedMesh but for the frame
            check_frame(s, objs[k], el, frac, light_world);
            fm = out->fixed_meshes[j];
            out->arrays_of[k] = out->arrays_of[j];
        } else {
            out->arrays_of[k] = static_cast<int>(out->meshes.size());
            ConvertedMesh& cm = out->meshes.emplace_back();
            convert_mesh(s, objs[k], el, frac, light_world, cluster_triangles, cm, fm);
            fm.positions = cm.positions.data();
            fm.normals = cm.normals.data();
            fm.indices = cm.indices.data();
            fm.faces = cm.faces.data();
            fm.clusters = cm.clusters.data();
            fm.cluster_count = static_cast<uint16_t>(cm.clusters.size());
        }
        fm.frame = static_cast<int16_t>(out->frame_of_node[objs[k].node]);
        fm.first_record = first_record;
        first_record += fm.vertex_count;
        triangles += fm.triangle_count;
    }
    // The frame state numbers every object's clusters together in uint16.
    uint32_t entries = 0;
    for (const FixedMesh& fm : out->fixed_meshes) entries += row_entries(fm);
    if (entries > 65535)
        fail("scene", std::to_string(entries) + " clusters in " + std::to_string(count) +
                          " objects: the core holds 65535 in all");
    f.meshes = out->fixed_meshes.data();
    f.mesh_count = static_cast<uint8_t>(count);
    f.vertex_count = first_record;
    f.triangle_count = triangles;
    return out;
}

}  // namespace qr::host
