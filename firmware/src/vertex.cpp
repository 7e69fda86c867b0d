// Per-frame constants of the vertex stage (vertex.h): 64-bit arithmetic is
// fine here, it runs once a frame.
#include "vertex.h"

namespace qr {
namespace vertex {
namespace {

int32_t saturate32(int64_t v) { return static_cast<int32_t>(clamp_i64(v, INT32_MIN, INT32_MAX)); }

Mantissa mantissa_of(uint64_t v) {  // v > 0
    const int lead = 63 - clz64(v);
    const uint32_t m = static_cast<uint32_t>(lead >= 31 ? v >> (lead - 31) : v << (31 - lead));
    return {m, lead - 31};
}

}  // namespace

void set_transform(const RigidTransform& o2c, TransformHalves& t) {
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            const int32_t r = o2c.rotation.m[i][j];
            const int32_t rh = static_cast<int32_t>((static_cast<int64_t>(r) + (1 << 14)) >> 15);
            t.rh[i][j] = rh;
            t.rl[i][j] = r - rh * (1 << 15);
        }
    t.t[0] = saturate32(o2c.translation.x);
    t.t[1] = saturate32(o2c.translation.y);
    t.t[2] = saturate32(o2c.translation.z);
}

void set_transform(const RigidTransform& o2c, TransformWide& t) {
    TransformHalves h;
    set_transform(o2c, h);
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            t.r[i][j] = h.rh[i][j] * (1 << 15) + h.rl[i][j];
            t.rh7[i][j] = h.rh[i][j] * (1 << 7);
        }
        t.base[i] = static_cast<int64_t>(h.t[i]) * (1 << 22) + (1 << 21);
    }
}

DepthRange depth_range(const FixedScene& s, const SceneGraph& g) {
    int64_t near = INT64_MAX, far = INT64_MIN;
    for (uint8_t k = 0; k < s.mesh_count; ++k) {
        const FixedMesh& m = s.meshes[k];
        Transform t{};
        set_transform(frame_to_frame(g.frame[m.frame], g.frame[s.camera_frame]), t);
        const int64_t wc = -static_cast<int64_t>(t.apply(m.bound_centre).z);
        near = wc - m.bound_radius < near ? wc - m.bound_radius : near;
        far = wc + m.bound_radius > far ? wc + m.bound_radius : far;
    }
    near = near > s.znear ? near : s.znear;
    far = far > near + 1 ? far : near + 1;
    return {near, far};
}

View make_view(const FixedScene& s, const FixedMesh& m, const SceneGraph& g, const DepthRange& depth, int width,
               int height) {
    View v{};
    set_transform(frame_to_frame(g.frame[m.frame], g.frame[s.camera_frame]), v.object_to_camera);
    v.width = width;
    v.height = height;
    const int64_t f_q16 = (static_cast<int64_t>(height) * s.inv_tan_half_fov_q16) / 2;  // pixels, Q16
    v.f_q16 = f_q16;
    v.focal = mantissa_of(static_cast<uint64_t>(f_q16 > 0 ? f_q16 : 1));
    v.focal.e -= 16 - kSubpixelBits;  // Q16 pixels -> sub-pixels
    v.cx = width * kHalf;
    v.cy = height * kHalf;
    v.znear = s.znear;

    // Depth: 1/w mapped onto the depth range of every object's bounding sphere.
    const int64_t near = depth.near, far = depth.far;
    const Vec3i c = v.object_to_camera.apply(m.bound_centre);
    const int64_t wc = -static_cast<int64_t>(c.z);
    v.depth_near = saturate32(near);
    int64_t k = (static_cast<int64_t>(kDepthMax) * far) / (far - near);
    k = k > (int64_t{1} << 38) ? (int64_t{1} << 38) : k;
    v.depth_k = mantissa_of(static_cast<uint64_t>(k));

    // The guard band, in sub-pixels and as camera-space planes for the clipper.
    const int64_t gb = static_cast<int64_t>(kGuardBand) * kOne;
    v.guard_lo_x = saturate32(-gb);
    v.guard_hi_x = saturate32(static_cast<int64_t>(width) * kOne + gb);
    v.guard_lo_y = v.guard_lo_x;
    v.guard_hi_y = saturate32(static_cast<int64_t>(height) * kOne + gb);
    // Planes d = a x + b y + c w >= 0 (Q16 pixels * CU). Only their signs and
    // ratios matter, so a long focal length scales all coefficients down until
    // a * x fits 64 bits for any int32 x.
    int sh = 0;
    while ((f_q16 >> sh) >= (int64_t{1} << 31)) ++sh;
    const int64_t f = f_q16 >> sh, gbq = (static_cast<int64_t>(kGuardBand) << 16) >> sh;
    const int64_t cxq = (static_cast<int64_t>(width) << 15) >> sh, cyq = (static_cast<int64_t>(height) << 15) >> sh;
    const int64_t w16 = (static_cast<int64_t>(width) << 16) >> sh, h16 = (static_cast<int64_t>(height) << 16) >> sh;
    ClipPlanes& p = v.planes;
    p.a[0] = 0, p.b[0] = 0, p.c[0] = 1;                 // w >= znear (the clipper shifts w by znear)
    p.a[1] = f, p.b[1] = 0, p.c[1] = cxq + gbq;         // X >= -guard
    p.a[2] = -f, p.b[2] = 0, p.c[2] = w16 - cxq + gbq;  // X <= width + guard
    p.a[3] = 0, p.b[3] = -f, p.c[3] = cyq + gbq;        // Y >= -guard
    p.a[4] = 0, p.b[4] = f, p.c[4] = h16 - cyq + gbq;   // Y <= height + guard

    // Outcodes can be skipped when the whole bounding sphere is beyond znear
    // and inside the guard band: (|c| + r) / (w_c - r) <= (half size + guard) / f.
    const int64_t r = m.bound_radius + 2;  // + rounding of the transform
    const int64_t wmin = wc - r;
    v.outcodes = true;
    if (wmin >= s.znear && f_q16 > 0) {
        const int64_t ax = (c.x < 0 ? -static_cast<int64_t>(c.x) : c.x) + r;
        const int64_t ay = (c.y < 0 ? -static_cast<int64_t>(c.y) : c.y) + r;
        // Tangent limits as Q16: (half + guard - 1) px / f (one pixel of margin for the rounding).
        const int64_t gx = ((static_cast<int64_t>(width / 2 + kGuardBand - 1)) << 32) / f_q16;
        const int64_t gy = ((static_cast<int64_t>(height / 2 + kGuardBand - 1)) << 32) / f_q16;
        const bool inside_x = gx >= (int64_t{1} << 31) || ax * 65536 <= gx * wmin;
        const bool inside_y = gy >= (int64_t{1} << 31) || ay * 65536 <= gy * wmin;
        v.outcodes = !(inside_x && inside_y);
    }
    return v;
}

}  // namespace vertex
}  // namespace qr
