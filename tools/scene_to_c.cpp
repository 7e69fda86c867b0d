// scene_to_c: a glTF scene as C++ const data for the firmware (everything in flash).
//
//   scene_to_c SCENE.gltf -o OUT.cpp [--size WxH] [--pose X,Y,Z]... [--cache-slots N]
//              [--cluster-triangles N]
//
// Loads the scene with the host loader, converts it with convert_scene (the
// same conversion the host simulator renders), and writes OUT.cpp plus OUT.h
// (same stem) declaring, in namespace qr_scene:
//   kScene                 the FixedScene: per mesh (kMeshCount) positions,
//                          normals, indices, pow table and material, and the
//                          frames, as const arrays
//   kMeshPoses[kPoseCount] frame kPosedFrame's to_parent for each --pose (the
//                          mesh node's, or --node's in the host CLI)
//                          (rotate X,Y,Z degrees, as `qraster render --rotate`:
//                          apply_pose + to_fixed_transform), pose 0 first
//   kPoseNames             the --pose texts
//   kWidth, kHeight        the render size (default 240x240)
//   kVertexCount, kTriangleCount
//   kWorkspaceBytes, kStripWorkspaceBytes   a record per vertex in the mode
//                          that needs most; and each triangle's rows, for strips
//   kCacheSlots, kCacheWorkspaceBytes   with --cache-slots N (1..65535): the
//                          frame state and a direct-mapped cache of N vertex
//                          records in the mode that needs most (the static
//                          workspace of a small-RAM board, sized at build time)
// --cluster-triangles N (1..4096, default QR_CLUSTER_TRIANGLES): the most
// triangles per cluster, for a strip build whose vertex cache favours smaller
// ones (the image is the same).
// Without --pose the table holds the scene's own pose (0,0,0).
// Both files are written as "<file>.tmp" and renamed into place; any problem
// is reported on one line naming the file, and nothing is left behind.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "convert.h"
#include "gltf_scene.h"
#include "qraster/pipeline.h"
#include "simulate.h"

namespace {

using namespace qr::host;

struct Failure : std::runtime_error {
    using std::runtime_error::runtime_error;
};

const char* kUsage =
    "usage: scene_to_c SCENE.gltf -o OUT.cpp [--size WxH] [--pose X,Y,Z]... [--cache-slots N] [--cluster-triangles N]";

struct Options {
    std::string scene, out_cpp, out_h;
    int width = 240, height = 240;
    long cache_slots = 0;  // 0: no cache sizes in the header
    std::vector<std::string> pose_names;
    std::vector<glm::dvec3> poses;
    int cluster_triangles = QR_CLUSTER_TRIANGLES;
};

Options parse(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) throw Failure(a + ": missing value (" + kUsage + ")");
            return argv[++i];
        };
        // The option's value as a whole number in lo..hi.
        auto whole = [&](long lo, long hi) {
            const std::string v = value();
            char* end = nullptr;
            const long n = std::strtol(v.c_str(), &end, 10);
            if (v.empty() || *end || n < lo || n > hi)
                throw Failure(a + ": expected a whole number in " + std::to_string(lo) + ".." + std::to_string(hi) +
                              ", got '" + v + "'");
            return n;
        };
        if (a == "-o" || a == "--out") {
            o.out_cpp = value();
        } else if (a == "--size") {
            const std::string v = value();
            long w, h;
            char tail;
            if (std::sscanf(v.c_str(), "%ldx%ld%c", &w, &h, &tail) != 2 || w < 1 || h < 1 || w > qr::kMaxTargetSize ||
                h > qr::kMaxTargetSize)
                throw Failure("--size: expected WxH within 1x1 .. 2048x2048, got '" + v + "'");
            o.width = static_cast<int>(w), o.height = static_cast<int>(h);
        } else if (a == "--cache-slots") {
            o.cache_slots = whole(1, 65535);
        } else if (a == "--cluster-triangles") {
            o.cluster_triangles = static_cast<int>(whole(1, 4096));
        } else if (a == "--pose") {
            const std::string v = value();
            double x, y, z;
            char tail;
            if (std::sscanf(v.c_str(), "%lf,%lf,%lf%c", &x, &y, &z, &tail) != 3 || !std::isfinite(x + y + z))
                throw Failure("--pose: expected X,Y,Z (degrees), got '" + v + "'");
            o.pose_names.push_back(v);
            o.poses.push_back({x, y, z});
        } else if (!a.empty() && a[0] != '-' && o.scene.empty()) {
            o.scene = a;
        } else {
            throw Failure("unknown argument '" + a + "' (" + kUsage + ")");
        }
    }
    if (o.scene.empty()) throw Failure(std::string("missing SCENE (") + kUsage + ")");
    if (o.out_cpp.size() < 5 || o.out_cpp.compare(o.out_cpp.size() - 4, 4, ".cpp") != 0)
        throw Failure("-o: expected a path ending in .cpp, got '" + o.out_cpp + "'");
    o.out_h = o.out_cpp.substr(0, o.out_cpp.size() - 4) + ".h";
    if (o.poses.empty()) o.pose_names.push_back("0,0,0"), o.poses.push_back({0, 0, 0});
    return o;
}

// Text of the generated files.
struct Out {
    std::string s;
    Out& operator<<(const std::string& t) { return s += t, *this; }
    Out& operator<<(const char* t) { return s += t, *this; }
    Out& operator<<(long long v) { return s += std::to_string(v), *this; }
};

template <typename V>
std::string vec3(const V& v) {
    return "{" + std::to_string(static_cast<long long>(v.x)) + ", " + std::to_string(static_cast<long long>(v.y)) + ", " +
           std::to_string(static_cast<long long>(v.z)) + "}";
}

std::string transform(const qr::RigidTransform& t) {
    std::string r = "rigid(";
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r += std::to_string(static_cast<long long>(t.rotation.m[i][j])) + ", ";
    return r + std::to_string(static_cast<long long>(t.translation.x)) + ", " +
           std::to_string(static_cast<long long>(t.translation.y)) + ", " +
           std::to_string(static_cast<long long>(t.translation.z)) + ")";
}

bool same(const qr::RigidTransform& a, const qr::RigidTransform& b) {
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (a.rotation.m[i][j] != b.rotation.m[i][j]) return false;
    return a.translation.x == b.translation.x && a.translation.y == b.translation.y && a.translation.z == b.translation.z;
}

template <typename V>
bool same_vec3s(const std::vector<V>& a, const std::vector<V>& b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
        if (a[i].x != b[i].x || a[i].y != b[i].y || a[i].z != b[i].z) return false;
    return true;
}

template <typename T, typename F>
void array(Out& o, const char* type, const char* name, const std::vector<T>& v, F item, size_t per_line) {
    o << "constexpr " << type << " " << name << "[" << static_cast<long long>(v.size()) << "] = {\n";
    for (size_t i = 0; i < v.size(); ++i) {
        o << (i % per_line == 0 ? "    " : " ") << item(v[i]) << ",";
        if (i % per_line == per_line - 1 || i + 1 == v.size()) o << "\n";
    }
    o << "};\n";
}

std::string cache_sizes(const Options& o, const ConvertedScene& c) {
    if (!o.cache_slots) return "";
    const auto slots = static_cast<uint16_t>(o.cache_slots);
    uint32_t most = 0;
    for (qr::Shading m : {qr::Shading::diffuse, qr::Shading::gouraud, qr::Shading::phong}) {
        const uint32_t b = qr::workspace_cache_bytes(c.fixed, slots, m);
        most = b > most ? b : most;
    }
    Out h;
    h << "// The frame state and a cache of kCacheSlots vertex records in the mode that needs most\n"
      << "// (qr::workspace_cache_bytes on the host; a 32-bit target needs at most this)\n"
      << "constexpr uint16_t kCacheSlots = " << static_cast<long long>(slots) << ";\n"
      << "constexpr uint32_t kCacheWorkspaceBytes = " << static_cast<long long>(most) << ";\n";
    return h.s;
}

std::string header(const Options& o, const ConvertedScene& c) {
    Out h;
    h << "// Generated by tools/scene_to_c from " << o.scene << ": do not edit.\n"
      << "#pragma once\n#include <stdint.h>\n\n#include \"qraster/frame.h\"\n#include \"qraster/scene.h\"\n\n"
      << "namespace qr_scene {\n"
      << "constexpr int kWidth = " << o.width << ", kHeight = " << o.height << ";\n"
      << "constexpr uint32_t kVertexCount = " << static_cast<long long>(c.fixed.vertex_count) << ";\n"
      << "constexpr uint32_t kTriangleCount = " << static_cast<long long>(c.fixed.triangle_count) << ";\n"
      << "constexpr int kMeshCount = " << static_cast<long long>(c.fixed.mesh_count) << ";\n"
      << "constexpr int kPosedFrame = " << static_cast<long long>(c.posed_frame) << ";  // the frame kMeshPoses replace\n"
      << "// The frame state and vertex records for every vertex in the mode that needs most (qr::workspace_bytes_all_modes\n"
      << "// on the host: a 32-bit target, whose frame state holds 4-byte pointers, needs at most this)\n"
      << "constexpr uint32_t kWorkspaceBytes = " << static_cast<long long>(qr::workspace_bytes_all_modes(c.fixed)) << ";\n"
      << "// The same and each triangle's rows, for strips (qr::workspace_strip_bytes_all_modes)\n"
      << "constexpr uint32_t kStripWorkspaceBytes = " << static_cast<long long>(qr::workspace_strip_bytes_all_modes(c.fixed))
      << ";\n"
      << cache_sizes(o, c)
      << "constexpr int kPoseCount = " << static_cast<long long>(o.poses.size()) << ";\n"
      << "extern const qr::FixedScene kScene;\n"
      << "extern const qr::RigidTransform kMeshPoses[kPoseCount];  // frame kPosedFrame's to_parent\n"
      << "extern const char* const kPoseNames[kPoseCount];         // rotate X,Y,Z degrees\n"
      << "}  // namespace qr_scene\n";
    return h.s;
}

// The scene against the limits of the build that compiles it (qraster/config.h:
// scene_to_c runs in the host build, whose limits are larger than a board's):
// over them, the file is one #error naming the scene, its count and the limit.
std::string limits_check(const Options& o, const qr::FixedScene& f) {
    std::string name;
    for (char ch : o.scene) {
        if (ch == '"' || ch == '\\') name += '\\';
        name += ch == '\n' ? ' ' : ch;
    }
    const std::string objects = std::to_string(f.mesh_count), frames = std::to_string(f.frame_count);
    Out s;
    s << "// The limits of the core this file is compiled with (qraster/config.h).\n"
      << "#if QR_MAX_OBJECTS < " << objects << "\n"
      << "#error \"" << name << ": " << objects
      << " objects, more than this build's core draws (QR_MAX_OBJECTS in qraster/config.h)\"\n"
      << "#elif QR_MAX_FRAMES < " << frames << "\n"
      << "#error \"" << name << ": " << frames
      << " frames, more than this build's core holds (QR_MAX_FRAMES in qraster/config.h)\"\n"
      << "#else\n\n";
    return s.s;
}

std::string source(const Options& o, const ConvertedScene& c, const std::vector<qr::RigidTransform>& poses) {
    const qr::FixedScene& f = c.fixed;
    const std::string stem = o.out_h.substr(o.out_h.find_last_of('/') + 1);
    Out s;
    s << "// Generated by tools/scene_to_c from " << o.scene << ": do not edit.\n"
      << "// Everything is constexpr, so it is constant-initialised into .rodata (flash).\n"
      << "#include \"" << stem << "\"\n\n"
      << limits_check(o, f)
      << "#include <type_traits>\n\nnamespace qr_scene {\nnamespace {\n\n"
      << "// Element types follow the core's FixedMesh, whatever they are.\n"
      << "template <typename P> using Elem = std::remove_cv_t<std::remove_pointer_t<P>>;\n"
      << "using Position = Elem<decltype(qr::FixedMesh::positions)>;\n"
      << "using Normal = Elem<decltype(qr::FixedMesh::normals)>;\n"
      << "using Index = Elem<decltype(qr::FixedMesh::indices)>;\n"
      << "using Face = Elem<decltype(qr::FixedMesh::faces)>;\n"
      << "using ClusterT = Elem<decltype(qr::FixedMesh::clusters)>;\n"
      << "using PowValue = Elem<decltype(qr::PowTable::value)>;\n\n"
      << "constexpr qr::RigidTransform rigid(qr::q30_t m00, qr::q30_t m01, qr::q30_t m02, qr::q30_t m10, qr::q30_t m11,\n"
      << "                                   qr::q30_t m12, qr::q30_t m20, qr::q30_t m21, qr::q30_t m22, int32_t tx,\n"
      << "                                   int32_t ty, int32_t tz) {\n"
      << "    qr::RigidTransform t{};\n"
      << "    const qr::q30_t m[9] = {m00, m01, m02, m10, m11, m12, m20, m21, m22};\n"
      << "    for (int i = 0; i < 9; ++i) t.rotation.m[i / 3][i % 3] = m[i];\n"
      << "    t.translation.x = tx, t.translation.y = ty, t.translation.z = tz;\n"
      << "    return t;\n}\n\n";
    // The arrays once each (objects of one mesh and material share them) ...
    for (size_t k = 0; k < c.meshes.size(); ++k) {
        const ConvertedMesh& cm = c.meshes[k];
        const std::string n = std::to_string(k);
        auto name = [&](const char* base) { return std::string(base) + n; };
        s << "// Arrays " << static_cast<long long>(k) << "\n";
        array(s, "Position", name("kPositions").c_str(), cm.positions, [](const auto& v) { return vec3(v); }, 4);
        array(s, "Normal", name("kNormals").c_str(), cm.normals, [](const auto& v) { return vec3(v); }, 4);
        array(s, "Index", name("kIndices").c_str(), cm.indices, [](uint16_t v) { return std::to_string(v); }, 18);
        array(s, "Face", name("kFaces").c_str(), cm.faces, [](const qr::FacePlane& p) {
            return "{{" + std::to_string(p.n[0]) + ", " + std::to_string(p.n[1]) + ", " + std::to_string(p.n[2]) + "}, " +
                   std::to_string(p.normal_chord) + ", " + std::to_string(p.d) + "}";
        }, 3);
        array(s, "ClusterT", name("kClusters").c_str(), cm.clusters, [](const qr::Cluster& q) {
            return "{" + std::to_string(q.first) + ", " + std::to_string(q.count) + ", " + vec3(q.centre) + ", " +
                   std::to_string(q.radius) + ", {" + std::to_string(q.axis[0]) + ", " + std::to_string(q.axis[1]) + ", " +
                   std::to_string(q.axis[2]) + "}, " + std::to_string(q.cutoff) + "}";
        }, 2);
        array(s, "PowValue", name("kPowValues").c_str(), cm.pow.values, [](uint32_t v) { return std::to_string(v); }, 8);
        s << "\n";
    }
    // ... and each object.
    for (size_t k = 0; k < c.fixed_meshes.size(); ++k) {
        const qr::FixedMesh& fm = f.meshes[k];
        const qr::FixedMaterial& m = fm.material;
        const std::string n = std::to_string(c.arrays_of[k]);
        s << "constexpr qr::FixedMesh make_mesh" << std::to_string(k) << "() {\n    qr::FixedMesh s{};\n"
          << "    s.vertex_count = " << static_cast<long long>(fm.vertex_count) << ";\n"
          << "    s.triangle_count = " << static_cast<long long>(fm.triangle_count) << ";\n"
          << "    s.positions = kPositions" << n << ";\n    s.normals = kNormals" << n << ";\n    s.indices = kIndices" << n
          << ";\n    s.faces = kFaces" << n << ";\n"
          << "    s.clusters = kClusters" << n << ";\n    s.cluster_count = " << static_cast<long long>(fm.cluster_count)
          << ";\n";
        for (int ch = 0; ch < 3; ++ch) {
            const std::string q = "[" + std::to_string(ch) + "] = ";
            s << "    s.material.ambient" << q << static_cast<long long>(m.ambient[ch]) << ";\n"
              << "    s.material.diffuse" << q << static_cast<long long>(m.diffuse[ch]) << ";\n"
              << "    s.material.specular" << q << static_cast<long long>(m.specular[ch]) << ";\n";
        }
        s << "    s.material.pow.value = kPowValues" << n << ";\n"
          << "    s.material.pow.count = " << static_cast<long long>(m.pow.count) << ";\n"
          << "    s.material.pow.step_shift = " << static_cast<long long>(m.pow.step_shift) << ";\n"
          << "    s.material.pow.exponent = " << static_cast<long long>(m.pow.exponent) << ";\n"
          << "    s.material.specular_behind = " << static_cast<long long>(m.specular_behind) << ";\n"
          << "    s.bound_centre.x = " << static_cast<long long>(fm.bound_centre.x) << ", s.bound_centre.y = "
          << static_cast<long long>(fm.bound_centre.y) << ", s.bound_centre.z = "
          << static_cast<long long>(fm.bound_centre.z) << ";\n"
          << "    s.bound_radius = " << static_cast<long long>(fm.bound_radius) << ";\n"
          << "    s.max_edge = " << static_cast<long long>(fm.max_edge) << ";\n"
          << "    s.frame = " << static_cast<long long>(fm.frame) << ";\n"
          << "    s.first_record = " << static_cast<long long>(fm.first_record) << ";\n"
          << "    return s;\n}\n\n";
    }
    s << "constexpr qr::FixedMesh kMeshes[" << static_cast<long long>(c.fixed_meshes.size()) << "] = {";
    for (size_t k = 0; k < c.fixed_meshes.size(); ++k) s << (k ? ", " : "") << "make_mesh" << std::to_string(k) << "()";
    s << "};\n\n";
    s << "constexpr qr::FixedScene make_scene() {\n    qr::FixedScene s{};\n"
      << "    s.length_frac = " << static_cast<long long>(f.length_frac) << ";\n"
      << "    s.meshes = kMeshes;\n    s.mesh_count = " << static_cast<long long>(f.mesh_count) << ";\n"
      << "    s.vertex_count = kVertexCount;\n    s.triangle_count = kTriangleCount;\n"
      << "    s.inv_tan_half_fov_q16 = " << static_cast<long long>(f.inv_tan_half_fov_q16) << "u;\n"
      << "    s.znear = " << static_cast<long long>(f.znear) << ";\n"
      << "    s.frame_count = " << static_cast<long long>(f.frame_count) << ";\n"
      << "    s.camera_frame = " << static_cast<long long>(f.camera_frame)
      << ", s.light_frame = " << static_cast<long long>(f.light_frame) << ";\n";
    for (int k = 0; k < f.frame_count; ++k)
        s << "    s.frames[" << static_cast<long long>(k) << "].parent = " << static_cast<long long>(f.frames[k].parent)
          << ";\n    s.frames[" << static_cast<long long>(k) << "].to_parent = " << transform(f.frames[k].to_parent) << ";\n";
    s << "    return s;\n}\n\n}  // namespace\n\n"
      << "constexpr qr::FixedScene kScene = make_scene();\n\n"
      << "constexpr qr::RigidTransform kMeshPoses[kPoseCount] = {\n";
    for (const auto& p : poses) s << "    " << transform(p) << ",\n";
    s << "};\n\nconstexpr const char* kPoseNames[kPoseCount] = {";
    for (size_t k = 0; k < o.pose_names.size(); ++k) s << (k ? ", " : "") << "\"" << o.pose_names[k] << "\"";
    s << "};\n\n}  // namespace qr_scene\n\n#endif  // within the limits\n";
    return s.s;
}

// Writes every file as "<path>.tmp" first, then renames them all into place:
// on any failure no tmp file is left and no target file is touched.
void write_atomically(const std::vector<std::pair<std::string, std::string>>& files) {
    auto remove_tmps = [&]() {
        for (const auto& f : files) std::remove((f.first + ".tmp").c_str());
    };
    for (const auto& [path, text] : files) {
        const std::string tmp = path + ".tmp";
        FILE* f = std::fopen(tmp.c_str(), "wb");
        if (!f) {
            const int e = errno;
            remove_tmps();
            throw Failure(path + ": cannot create " + tmp + " (" + std::strerror(e) + ")");
        }
        const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
        const int e = errno;
        if (std::fclose(f) != 0 || !ok) {
            remove_tmps();
            throw Failure(path + ": write error (" + std::strerror(ok ? errno : e) + ")");
        }
    }
    for (const auto& f : files)
        if (std::rename((f.first + ".tmp").c_str(), f.first.c_str()) != 0) {
            const int e = errno;
            remove_tmps();
            throw Failure(f.first + ": cannot rename " + f.first + ".tmp (" + std::strerror(e) + ")");
        }
}

std::unique_ptr<ConvertedScene> convert(const Options& o, const Scene& s) {
    try {
        return convert_scene(s, o.cluster_triangles);
    } catch (const ConvertError& e) {
        throw Failure(o.scene + ": " + e.what());
    }
}

int run(const Options& o) {
    const Scene scene = load_gltf_scene(o.scene);  // SceneError: "<path>: <element>: <problem>"
    const auto base = convert(o, scene);
    const int mesh = base->posed_frame;
    std::vector<qr::RigidTransform> poses;
    for (size_t k = 0; k < o.poses.size(); ++k) {
        Scene posed = scene;
        Pose p;
        p.rotate_deg = o.poses[k];
        apply_pose(posed, p);
        const Node& node = posed.nodes[posed_node(posed)];
        const qr::RigidTransform t = to_fixed_transform(node.rotation, node.translation, base->fixed.length_frac);
        // What the host simulator renders for this pose must be kScene with
        // only the posed frame replaced: check it here rather than assume it.
        const auto c = convert(o, posed);
        bool ok = c->fixed.length_frac == base->fixed.length_frac && c->meshes.size() == base->meshes.size() &&
                  c->arrays_of == base->arrays_of &&
                  c->posed_frame == mesh && c->fixed.frame_count == base->fixed.frame_count &&
                  same(c->fixed.frames[mesh].to_parent, t);
        for (size_t m = 0; ok && m < base->meshes.size(); ++m) {
            const ConvertedMesh &a = c->meshes[m], &b = base->meshes[m];
            ok = same_vec3s(a.positions, b.positions) && same_vec3s(a.normals, b.normals) && a.indices == b.indices &&
                 a.pow.values == b.pow.values;
        }
        for (size_t m = 0; ok && m < base->fixed_meshes.size(); ++m) ok = c->fixed.meshes[m].frame == base->fixed.meshes[m].frame;
        for (int i = 0; ok && i < base->fixed.frame_count; ++i)
            ok = c->fixed.frames[i].parent == base->fixed.frames[i].parent &&
                 (i == mesh || same(c->fixed.frames[i].to_parent, base->fixed.frames[i].to_parent));
        if (!ok) throw Failure(o.scene + ": pose " + o.pose_names[k] + " changes more than the posed frame");
        poses.push_back(t);
    }
    write_atomically({{o.out_h, header(o, *base)}, {o.out_cpp, source(o, *base, poses)}});
    std::printf("scene_to_c: %s -> %s (+ .h): %u vertices, %u triangles, %zu pose(s), %dx%d\n", o.scene.c_str(),
                o.out_cpp.c_str(), base->fixed.vertex_count, base->fixed.triangle_count, poses.size(), o.width, o.height);
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        return run(parse(argc, argv));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "scene_to_c: %s\n", e.what());
        return 1;
    }
}
