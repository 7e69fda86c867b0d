#include "qraster/frame.h"

#include "qraster/scene.h"

namespace qr {
namespace {

int32_t saturate32(int64_t v) {
    return static_cast<int32_t>(clamp_i64(v, INT32_MIN, INT32_MAX));
}

int64_t row_dot(const q30_t r[3], Vec3i v) {
    return static_cast<int64_t>(r[0]) * v.x + static_cast<int64_t>(r[1]) * v.y + static_cast<int64_t>(r[2]) * v.z;
}

}  // namespace

RigidTransform identity_transform() {
    RigidTransform t{};
    for (int i = 0; i < 3; ++i) t.rotation.m[i][i] = 1 << kQ30;
    return t;
}

Vec3i apply_direction(const RigidTransform& t, Vec3i d) {
    const auto& m = t.rotation.m;
    return {saturate32(rshift_round64(row_dot(m[0], d), kQ30)), saturate32(rshift_round64(row_dot(m[1], d), kQ30)),
            saturate32(rshift_round64(row_dot(m[2], d), kQ30))};
}

Vec3i apply_point(const RigidTransform& t, Vec3i p) {
    const auto& m = t.rotation.m;
    const Vec3i& o = t.translation;
    return {saturate32(rshift_round64(row_dot(m[0], p), kQ30) + o.x),
            saturate32(rshift_round64(row_dot(m[1], p), kQ30) + o.y),
            saturate32(rshift_round64(row_dot(m[2], p), kQ30) + o.z)};
}

RigidTransform compose(const RigidTransform& outer, const RigidTransform& inner) {
    RigidTransform r{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            int64_t s = 0;
            for (int k = 0; k < 3; ++k) s += static_cast<int64_t>(outer.rotation.m[i][k]) * inner.rotation.m[k][j];
            r.rotation.m[i][j] = static_cast<q30_t>(rshift_round64(s, kQ30));
        }
    r.translation = apply_point(outer, inner.translation);
    return r;
}

RigidTransform inverse(const RigidTransform& t) {
    RigidTransform r{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r.rotation.m[i][j] = t.rotation.m[j][i];
    const Vec3i back = apply_direction(r, t.translation);
    r.translation = {-back.x, -back.y, -back.z};
    return r;
}

RigidTransform Frame::to_scene() const {
    RigidTransform t = to_parent;
    for (const Frame* f = parent; f; f = f->parent) t = compose(f->to_parent, t);
    return t;
}

RigidTransform frame_to_frame(const Frame& from, const Frame& to) {
    return compose(inverse(to.to_scene()), from.to_scene());
}

void init_scene_graph(const FixedScene& scene, SceneGraph* graph) {
    graph->count = scene.frame_count;
    for (int i = 0; i < scene.frame_count; ++i) {
        const int p = scene.frames[i].parent;
        graph->frame[i].parent = p >= 0 ? &graph->frame[p] : nullptr;
        graph->frame[i].to_parent = scene.frames[i].to_parent;
    }
}

}  // namespace qr
