#include "qraster/frame.h"

#include "qraster/scene.h"

namespace qr {
namespace {

// (r * v) >> 30 for a Q2.30 row and |v| < 2^46, rounded, without overflow:
// the row entry is split in two 15-bit halves.
int64_t row_apply(const q30_t r[3], Vec3l v) {
    int64_t hi = 0, lo = 0;
    const int64_t c[3] = {v.x, v.y, v.z};
    for (int k = 0; k < 3; ++k) {
        const int64_t rh = r[k] >> 15, rl = r[k] & 0x7FFF;  // r = rh * 2^15 + rl
        hi += rh * c[k];
        lo += rl * c[k];
    }
    return rshift_round64(hi + (lo >> 15), 15);
}

}  // namespace

RigidTransform identity_transform() {
    RigidTransform t{};
    for (int i = 0; i < 3; ++i) t.rotation.m[i][i] = 1 << kQ30;
    return t;
}

Vec3l apply_direction(const RigidTransform& t, Vec3l d) {
    const auto& m = t.rotation.m;
    return {row_apply(m[0], d), row_apply(m[1], d), row_apply(m[2], d)};
}

Vec3l apply_point(const RigidTransform& t, Vec3l p) {
    const Vec3l r = apply_direction(t, p);
    return {r.x + t.translation.x, r.y + t.translation.y, r.z + t.translation.z};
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
    const Vec3l back = apply_direction(r, t.translation);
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
