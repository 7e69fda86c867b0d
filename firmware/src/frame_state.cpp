// begin_frame (pipeline.h): the per-frame state every strip of the frame
// reads (frame_state.h). Runs once a frame, so 64-bit arithmetic is fine.
#include "frame_state.h"

#include "shaders_cpp/lighting.h"
#include "kept.h"
#include "workspace.h"

namespace qr {

namespace {
int16_t clamp_row(int64_t v, int height) { return static_cast<int16_t>(v < 0 ? 0 : (v > height ? height : v)); }
}  // namespace

void sphere_rows(const vertex::View& v, Vec3i c, int32_t r, int16_t out[2]) {
    const int64_t w = -static_cast<int64_t>(c.z), rr = static_cast<int64_t>(r) + 4;  // + the transform's rounding
    out[0] = 0, out[1] = static_cast<int16_t>(v.height - 1);
    if (w - rr < v.znear) return;  // reaches the near plane: every row
    // Screen y = height/2 - f y / w. Over the sphere's box, y / w is largest
    // at (y_c + r) / (w -+ r) and smallest at (y_c - r) / (w +- r), the sign
    // of the numerator choosing the denominator; as Q16 tangents, clamped
    // far beyond any screen.
    const int64_t top = c.y + rr, bottom = c.y - rr;
    // y 2^16 / d (d > 0), clamped. A 64-bit division is a libgcc call of ~250
    // instructions on ARMv6-M, two a cluster (0.3 M of the micro:bit's
    // frame), so where y and d cut to y's top 15 bits leave d 14 bits or more
    // (|tangent| <= 2) one 32-bit division: relative error below 2^-13, so
    // under f |tangent| 2^-13 <= 1024 * 2^-13 = 1/8 pixel, inside the 2 rows
    // of margin below. Else (a tangent past 2, or d below 2^14) exact.
    auto tangent = [](int64_t y, int64_t d) {
        constexpr int64_t kMax = int64_t{1} << 30;
        const uint64_t m = static_cast<uint64_t>(y < 0 ? -y : y);
        const int len = m >> 32 ? 64 - clz32(static_cast<uint32_t>(m >> 32)) : (m ? 32 - clz32(static_cast<uint32_t>(m)) : 0);
        const int k = len > 15 ? len - 15 : 0;
        const int64_t dk = d >> k;
        const int64_t t = dk >= (1 << 14)
                              ? static_cast<int32_t>((y >> k) * 65536) / static_cast<int32_t>(dk < INT32_MAX ? dk : INT32_MAX)
                              : (y * 65536) / d;  // |y| < 2^33, so y 2^16 fits
        return t > kMax ? kMax : (t < -kMax ? -kMax : t);
    };
    const int64_t t_top = tangent(top, top >= 0 ? w - rr : w + rr);
    const int64_t t_bottom = tangent(bottom, bottom >= 0 ? w + rr : w - rr);
    int s = 0;
    while ((v.f_q16 >> s) >= (int64_t{1} << 31)) ++s;
    const int64_t f = v.f_q16 >> s;
    auto pixels = [&](int64_t t) { return (f * t) >> (32 - s); };  // f t in pixels
    const int64_t half = v.height / 2;
    const int64_t first = half - pixels(t_top) - 2, last = half - pixels(t_bottom) + 2;
    if (last < 0 || first >= v.height) {
        out[0] = 1, out[1] = 0;
        return;
    }
    out[0] = clamp_row(first, v.height);
    out[1] = clamp_row(last, v.height);
}

bool facing_away(const Cluster& k, Vec3l eye) {
    if (k.cutoff >= (1u << 14)) return false;
    // d = centre - eye, scaled so its components and 2r stay below 2^15;
    // every face looks away when a.d - 2r >= cutoff |d| (2r: the sphere
    // moves both a.d and |d|; + 2 for the scaling's rounding).
    const int64_t d[3] = {k.centre.x - eye.x, k.centre.y - eye.y, k.centre.z - eye.z};
    uint64_t m = 2 * static_cast<uint64_t>(k.radius);
    for (int a = 0; a < 3; ++a) m |= static_cast<uint64_t>(d[a] < 0 ? -d[a] : d[a]);
    const int s = m >> 15 ? 64 - clz64(m) - 15 : 0;
    // |v| < 2^15: dd < 3 2^30 and |ad| < 3 2^29 in 32 bits (64-bit products
    // are libgcc calls on ARMv6-M).
    uint32_t dd = 0;
    int32_t ad = 0;
    for (int a = 0; a < 3; ++a) {
        const int32_t v = static_cast<int32_t>(d[a] >> s);
        dd += static_cast<uint32_t>(v * v);
        ad += v * k.axis[a];  // Q14
    }
    const int64_t lhs = static_cast<int64_t>(ad) - ((((2 * static_cast<int64_t>(k.radius)) >> s) + 2) << 14);
    if (lhs <= 0) return false;
    // lhs <= ad < 2^31 and cutoff^2 < 2^28: both sides are 32x32-bit products.
    const uint32_t l = static_cast<uint32_t>(lhs);
    return umul_wide(l, l) > umul_wide(k.cutoff * k.cutoff, dd);
}

bool begin_frame(const FixedScene& scene, const SceneGraph& graph, Shading shading, int width, int height,
                 Workspace& work) {
    return start_frame(scene, graph, shading, width, height, work, true);
}

bool start_frame(const FixedScene& scene, const SceneGraph& graph, Shading shading, int width, int height,
                 Workspace& work, bool cluster_rows) {
    if (width < 1 || height < 1 || width > kMaxTargetSize || height > kMaxTargetSize) return false;
    if (scene.mesh_count < 1 || scene.mesh_count > kMaxMeshes) return false;
    const uint32_t entries = row_entries(scene);
    if (entries > 0xFFFFu) return false;  // FrameState::row_entries and ObjectState's are uint16
    const uint32_t head = frame_state_bytes(scene.mesh_count, entries);
    if (work.bytes < head + record_bytes(shading, true) && work.bytes < workspace_bytes(scene, shading)) return false;
    QR_PROFILE(kStageFrame);
    FrameState& fs = *static_cast<FrameState*>(work.memory);
    fs.magic = 0;
    fs.shading = shading;
    fs.objects = scene.mesh_count;
    fs.width = static_cast<int16_t>(width), fs.height = static_cast<int16_t>(height);
    fs.row_entries = static_cast<uint16_t>(entries);
    int16_t* rows = fs.rows();
    uint16_t entry = 0;
    // With the triangles' rows (strips where RAM allows) the first strip to
    // look at a cluster finds its rows from its vertices, and no triangle is
    // looked at again unless a strip reaches it: every cluster starts with
    // every row, and its sphere (two divisions, 0.07 M of the M0's frame)
    // would skip nothing (a cluster facing away is culled in the first strip,
    // skipped in the rest). (A cache smaller than the mesh does need it: a
    // cluster looked at early would have its vertices transformed again.)
    const RecordArea a = record_area(scene, shading, work);
    const bool triangle_rows = cluster_rows && a.triangle_rows;
    const bool spheres = cluster_rows && !triangle_rows;
    const vertex::DepthRange depth = vertex::depth_range(scene, graph);
    auto to_lu = [](int64_t v) {
        return static_cast<int32_t>(clamp_i64(rshift_round64(v, kMeshFineBits), INT32_MIN, INT32_MAX));
    };
    for (uint8_t m = 0; m < scene.mesh_count; ++m) {
        const FixedMesh& mesh = scene.meshes[m];
        ObjectState& os = fs.object(m);
        os.first_row_entry = entry;
        os.clusters = row_entries(mesh);
        os.view = vertex::make_view(scene, mesh, graph, depth, width, height);
        const Frame& object = graph.frame[mesh.frame];
        Uniforms& u = os.u;
        const Vec3l light = express_point(graph.frame[scene.light_frame], object, {0, 0, 0});
        const Vec3l eye = express_point(graph.frame[scene.camera_frame], object, {0, 0, 0});  // MU
        u.light_in_object = {to_lu(light.x), to_lu(light.y), to_lu(light.z)};
        u.eye_in_object = {to_lu(eye.x), to_lu(eye.y), to_lu(eye.z)};
        u.material = material_levels(mesh.material);
        u.mesh = &mesh;
        u.light_field = vector_field(mesh, u.light_in_object);
        u.eye_field = vector_field(mesh, u.eye_in_object);
        os.faces = FaceTest(mesh, u.eye_in_object);
        int16_t* r = rows + 2 * entry;
        if (mesh.clusters) {
            for (uint16_t k = 0; k < mesh.cluster_count; ++k) {
                if (spheres)
                    sphere_rows(os.view, os.view.object_to_camera.apply(mesh.clusters[k].centre), mesh.clusters[k].radius,
                                r + 2 * k);
                else
                    r[2 * k] = 0, r[2 * k + 1] = static_cast<int16_t>(height - 1);
                if (facing_away(mesh.clusters[k], eye)) r[2 * k] = static_cast<int16_t>(r[2 * k] | kFacingAway);
            }
        } else if (spheres) {
            sphere_rows(os.view, os.view.object_to_camera.apply(mesh.bound_centre), mesh.bound_radius, r);
        } else {
            r[0] = 0, r[1] = static_cast<int16_t>(height - 1);
        }
        entry = static_cast<uint16_t>(entry + os.clusters);
    }
    // Nothing projected yet: clear every record's state byte.
    for (uint32_t k = 0; k < a.capacity; ++k) reinterpret_cast<vertex::Record*>(a.memory + k * a.stride)->rw_shift_state = 0;
    // No triangle looked at yet (strips only: a whole frame has no later strip to tell).
    fs.triangle_rows = triangle_rows;
    if (fs.triangle_rows) {
        // Both rows of a triangle as one word (the rows start 4-byte aligned, after the records).
        typedef uint32_t __attribute__((may_alias)) word;
        uint16_t unknown[2];
        unknown[0] = static_cast<uint16_t>(kRowsUnknown[0]), unknown[1] = static_cast<uint16_t>(kRowsUnknown[1]);
        uint32_t both;
        __builtin_memcpy(&both, unknown, 4);
        word* const rows = reinterpret_cast<word*>(a.triangle_rows);
        for (uint32_t k = 0; k < scene.triangle_count; ++k) rows[k] = both;
        // (kept_of needs no clearing: an entry is the triangle's only if its
        // tag says so, and every tag is cleared here.)
        const uint32_t stride = kept_stride(shading);  // nothing kept (kept.h: a tag of 0)
        for (uint32_t k = 0; k < kKeptSlots; ++k) *reinterpret_cast<uint32_t*>(a.kept + k * stride) = 0;
        fs.kept_next = 0;
    }
    fs.magic = kFrameReady;
    QR_PROFILE(kStageFrame);
    return true;
}

}  // namespace qr
