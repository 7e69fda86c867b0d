// One frame: uniforms from the scene graph, vertex stage, clipping, setup and
// rasterization (raster.h) for each shader of shaders_cpp/.
#include "qraster/pipeline.h"

#include "qraster/clip.h"
#include "qraster/raster.h"
#include "shaders_cpp/diffuse.h"
#include "shaders_cpp/gouraud.h"
#include "shaders_cpp/phong.h"

namespace qr {

namespace {

using raster::ScreenVertex;

// Per-frame constants of the camera and the depth mapping.
// Object (MU) to camera space (CU = MU) for the vertex stage: int32 in,
// int32 out, one 64-bit product per matrix entry.
struct VertexTransform {
    q30_t m[3][3];
    int32_t t[3];

    Vec3i apply(Vec3i p) const {
        int32_t r[3];
        for (int i = 0; i < 3; ++i) {
            const int64_t s = static_cast<int64_t>(m[i][0]) * p.x + static_cast<int64_t>(m[i][1]) * p.y +
                              static_cast<int64_t>(m[i][2]) * p.z;
            r[i] = static_cast<int32_t>(clamp_i64(rshift_round64(s, kQ30) + t[i], INT32_MIN, INT32_MAX));
        }
        return {r[0], r[1], r[2]};
    }
};

int32_t saturate32(int64_t v) { return static_cast<int32_t>(clamp_i64(v, INT32_MIN, INT32_MAX)); }

// A point of the object frame (MU) in LU, the unit of the shaders' uniforms.
Vec3i to_lu(Vec3l p) {
    return {saturate32(rshift_round64(p.x, kMeshFineBits)), saturate32(rshift_round64(p.y, kMeshFineBits)),
            saturate32(rshift_round64(p.z, kMeshFineBits))};
}

struct View {
    VertexTransform object_to_camera;
    int64_t f_q16;             // focal length in pixels, Q16
    int64_t cx_q16, cy_q16;    // screen centre, Q16 pixels
    int32_t znear;             // CU
    int64_t depth_near, depth_far;  // CU: the mesh's bounding sphere in depth
    int64_t depth_k;           // kDepthMax * far / (far - near), Q0 (clamped)
    ClipPlanes planes;
    int width, height;
};

View make_view(const FixedScene& s, const SceneGraph& g, const Target& t) {
    View v{};
    const RigidTransform o2c = frame_to_frame(g.frame[s.mesh_frame], g.frame[s.camera_frame]);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) v.object_to_camera.m[i][j] = o2c.rotation.m[i][j];
    v.object_to_camera.t[0] = saturate32(o2c.translation.x);
    v.object_to_camera.t[1] = saturate32(o2c.translation.y);
    v.object_to_camera.t[2] = saturate32(o2c.translation.z);
    v.width = t.width;
    v.height = t.height;
    v.f_q16 = (static_cast<int64_t>(t.height) * s.inv_tan_half_fov_q16) / 2;
    v.cx_q16 = static_cast<int64_t>(t.width) << 15;
    v.cy_q16 = static_cast<int64_t>(t.height) << 15;
    v.znear = s.znear;
    const Vec3i c = v.object_to_camera.apply(s.bound_centre);
    const int64_t wc = -static_cast<int64_t>(c.z);
    v.depth_near = wc - s.bound_radius > s.znear ? wc - s.bound_radius : s.znear;
    v.depth_far = wc + s.bound_radius > v.depth_near + 1 ? wc + s.bound_radius : v.depth_near + 1;
    const int64_t k = (static_cast<int64_t>(kDepthMax) * v.depth_far) / (v.depth_far - v.depth_near);
    v.depth_k = k > (int64_t{1} << 38) ? (int64_t{1} << 38) : k;
    // Clip planes d = a x + b y + c w >= 0 (Q16 pixels * CU; near in CU).
    // Only their signs and ratios matter, so a narrow field of view (a long
    // focal length) scales all coefficients down until a * x fits 64 bits
    // for any int32 x: f < 2^31 keeps |d| < 2^63.
    int sh = 0;
    while ((v.f_q16 >> sh) >= (int64_t{1} << 31)) ++sh;
    const int64_t f = v.f_q16 >> sh, gb = (static_cast<int64_t>(kGuardBand) << 16) >> sh;
    const int64_t cx = v.cx_q16 >> sh, cy = v.cy_q16 >> sh;
    const int64_t w16 = (static_cast<int64_t>(t.width) << 16) >> sh, h16 = (static_cast<int64_t>(t.height) << 16) >> sh;
    ClipPlanes& p = v.planes;
    p.a[0] = 0, p.b[0] = 0, p.c[0] = 1;              // w >= znear: handled via c and the offset below
    p.a[1] = f, p.b[1] = 0, p.c[1] = cx + gb;        // X >= -guard
    p.a[2] = -f, p.b[2] = 0, p.c[2] = w16 - cx + gb;  // X <= width + guard
    p.a[3] = 0, p.b[3] = -f, p.c[3] = cy + gb;       // Y >= -guard
    p.a[4] = 0, p.b[4] = f, p.c[4] = h16 - cy + gb;   // Y <= height + guard
    return v;
}

// The near plane is w - znear >= 0; ClipPlanes has no constant term, so the
// clipper sees vertices with w shifted by znear (restored after clipping).
void shift_w(ClipVertex* v, int n, int32_t dw) {
    for (int i = 0; i < n; ++i) v[i].w += dw;
}

// The clip planes a vertex is outside of: bit 0 the near plane, bits 1-4
// the guard band (the same planes as View::planes, with their zero terms dropped).
uint32_t vertex_outcode(const View& view, int32_t x, int32_t y, int32_t w) {
    const ClipPlanes& p = view.planes;
    const int64_t fx = p.a[1] * x, fy = p.b[4] * y;
    uint32_t code = w < view.znear ? 1u : 0u;
    code |= (fx + p.c[1] * w < 0) ? 2u : 0u;
    code |= (p.c[2] * w - fx < 0) ? 4u : 0u;
    code |= (p.c[3] * w - fy < 0) ? 8u : 0u;
    code |= (fy + p.c[4] * w < 0) ? 16u : 0u;
    return code;
}

ScreenVertex project(const View& view, int32_t x, int32_t y, int32_t w) {
    ScreenVertex s{};
    s.rw = recip(static_cast<uint64_t>(w));
    // x_s = W/2 + f x / w, y_s = H/2 - f y / w, from Q16 pixels to sub-pixels.
    s.x = static_cast<int32_t>(mul_recip(view.cx_q16 * w + view.f_q16 * x, s.rw, 16 - kSubpixelBits));
    s.y = static_cast<int32_t>(mul_recip(view.cy_q16 * w - view.f_q16 * y, s.rw, 16 - kSubpixelBits));
    s.w = w;
    // Depth is affine in 1/w: kDepthMax * far (w - near) / (w (far - near)), clamped.
    const int64_t a_q30 = mul_recip((static_cast<int64_t>(w) - view.depth_near) * (int64_t{1} << 30), s.rw);
    int64_t z = ((a_q30 >> 6) * view.depth_k) >> 24;
    z = clamp_i64(z, 0, kDepthMax - 1);  // kDepthMax is the cleared value
    s.depth = static_cast<uint32_t>(z) << raster::kDepthShift;
    return s;
}

template <typename Shader>
struct Frame3 {
    const FixedScene& scene;
    const View& view;
    const Uniforms& u;
    Target& target;
    Workspace& work;
    RenderStats& st;

    VertexCacheEntry& vertex(uint16_t index) {
        VertexCacheEntry& e = work.entries[index < work.capacity ? index : index % work.capacity];
        if (e.valid && e.index == index) return e;
        QR_PROFILE(kStageVertex);
        const VertexIn in{scene.positions[index], scene.normals[index]};
        const Vec3i p = view.object_to_camera.apply(in.position);
        e.index = index;
        e.valid = 1;
        e.cx = p.x;
        e.cy = p.y;
        e.w = -p.z;
        Shader::vertex(u, in, e.varying);
        e.outcode = static_cast<uint8_t>(vertex_outcode(view, e.cx, e.cy, e.w));
        if (e.outcode == 0) {
            const ScreenVertex s = project(view, e.cx, e.cy, e.w);
            e.x = s.x;
            e.y = s.y;
            e.depth = s.depth;
            e.rw = s.rw;
        }
        return e;
    }

    void triangle(uint16_t i0, uint16_t i1, uint16_t i2) {
        ++st.triangles;
        // A cache holding every vertex cannot evict: point into it. A smaller
        // one may evict an entry while fetching the next, so copy out.
        VertexCacheEntry copy[3];
        const VertexCacheEntry* v[3];
        if (work.capacity >= scene.vertex_count) {
            v[0] = &vertex(i0), v[1] = &vertex(i1), v[2] = &vertex(i2);
        } else {
            copy[0] = vertex(i0), copy[1] = vertex(i1), copy[2] = vertex(i2);
            v[0] = &copy[0], v[1] = &copy[1], v[2] = &copy[2];
        }
        QR_PROFILE(kStageSetup);
        if (v[0]->outcode & v[1]->outcode & v[2]->outcode) return;  // all outside one plane
        if ((v[0]->outcode | v[1]->outcode | v[2]->outcode) == 0) {
            ScreenVertex s[3];
            for (int k = 0; k < 3; ++k) s[k] = {v[k]->x, v[k]->y, v[k]->w, v[k]->rw, v[k]->depth, v[k]->varying};
            setup(s);
            return;
        }
        ++st.clipped;
        ClipVertex in[3], out[kClipMaxVertices];
        for (int k = 0; k < 3; ++k) {
            in[k].x = v[k]->cx, in[k].y = v[k]->cy, in[k].w = v[k]->w;
            for (int j = 0; j < Shader::kVaryings; ++j) in[k].varying[j] = v[k]->varying[j];
        }
        const uint32_t mask = v[0]->outcode | v[1]->outcode | v[2]->outcode;
        int n = 0;
        if (mask & 1u) {  // near plane first, on w - znear
            shift_w(in, 3, -view.znear);
            n = clip_triangle(view.planes, 1u, in, Shader::kVaryings, out);
            shift_w(out, n, view.znear);
        } else {
            for (int k = 0; k < 3; ++k) out[k] = in[k];
            n = 3;
        }
        if (n >= 3 && (mask & ~1u)) {
            // Guard planes on each fan triangle of the near-clipped polygon.
            ClipVertex poly[kClipMaxVertices];
            for (int k = 0; k < n; ++k) poly[k] = out[k];
            const int np = n;
            for (int k = 1; k + 1 < np; ++k) {
                const ClipVertex tri[3] = {poly[0], poly[k], poly[k + 1]};
                ClipVertex g[kClipMaxVertices];
                const int m = clip_triangle(view.planes, mask & ~1u, tri, Shader::kVaryings, g);
                draw_polygon(g, m);
            }
            return;
        }
        draw_polygon(out, n);
    }

    void draw_polygon(const ClipVertex* p, int n) {
        if (n < 3) return;
        ScreenVertex s[kClipMaxVertices];
        for (int k = 0; k < n; ++k) {
            const int32_t w = p[k].w > 0 ? p[k].w : 1;
            s[k] = project(view, p[k].x, p[k].y, w);
            s[k].varying = p[k].varying;
        }
        for (int k = 1; k + 1 < n; ++k) {
            ScreenVertex t[3] = {s[0], s[k], s[k + 1]};
            setup(t);
        }
    }

    // Per-triangle: cull, bounding box, edges, planes, perspective steps.
    void setup(ScreenVertex* s) {
        int64_t area2 = static_cast<int64_t>(s[1].x - s[0].x) * (s[2].y - s[0].y) -
                        static_cast<int64_t>(s[2].x - s[0].x) * (s[1].y - s[0].y);
        // Object-space CCW fronts are clockwise in y-down screen space: area2 < 0.
        if (area2 >= 0) {
            ++st.culled;
            return;
        }
        const ScreenVertex tmp = s[1];
        s[1] = s[2];
        s[2] = tmp;
        area2 = -area2;
        int32_t minx = s[0].x, maxx = s[0].x, miny = s[0].y, maxy = s[0].y;
        for (int k = 1; k < 3; ++k) {
            minx = s[k].x < minx ? s[k].x : minx, maxx = s[k].x > maxx ? s[k].x : maxx;
            miny = s[k].y < miny ? s[k].y : miny, maxy = s[k].y > maxy ? s[k].y : maxy;
        }
        int px0 = (minx - raster::kHalf + raster::kOne - 1) >> kSubpixelBits;
        int px1 = (maxx - raster::kHalf) >> kSubpixelBits;
        int py0 = (miny - raster::kHalf + raster::kOne - 1) >> kSubpixelBits;
        int py1 = (maxy - raster::kHalf) >> kSubpixelBits;
        px0 = px0 < 0 ? 0 : px0, py0 = py0 < 0 ? 0 : py0;
        px1 = px1 >= view.width ? view.width - 1 : px1, py1 = py1 >= view.height ? view.height - 1 : py1;
        if (px0 > px1 || py0 > py1) {
            ++st.culled;
            return;
        }
        ++st.rasterized;
        const int64_t bw = static_cast<int64_t>(maxx) - minx, bh = static_cast<int64_t>(maxy) - miny;
        if (2 * bw * bh + 2 * (bw + bh) * raster::kOne < (int64_t{1} << 30))
            rasterize<int32_t>(s, area2, px0, px1, py0, py1);
        else
            rasterize<int64_t>(s, area2, px0, px1, py0, py1);
    }

    template <typename EdgeT>
    void rasterize(const ScreenVertex* s, int64_t area2, int px0, int px1, int py0, int py1) {
        raster::Rasterizer<Shader, EdgeT> r;
        r.px0 = px0, r.px1 = px1, r.py0 = py0, r.py1 = py1;
        const int64_t cx = static_cast<int64_t>(px0) * raster::kOne + raster::kHalf;
        const int64_t cy = static_cast<int64_t>(py0) * raster::kOne + raster::kHalf;
        // Edge i -> j: E = dx (Py - Yi) - dy (Px - Xi); inside is E >= 0 after the bias.
        EdgeT* e[3] = {&r.e0, &r.e1, &r.e2};
        EdgeT* edx[3] = {&r.e0dx, &r.e1dx, &r.e2dx};
        EdgeT* edy[3] = {&r.e0dy, &r.e1dy, &r.e2dy};
        for (int k = 0; k < 3; ++k) {
            const ScreenVertex& a = s[k];
            const ScreenVertex& b = s[(k + 1) % 3];
            const int32_t dx = b.x - a.x, dy = b.y - a.y;
            const int64_t val = static_cast<int64_t>(dx) * (cy - a.y) - static_cast<int64_t>(dy) * (cx - a.x);
            *e[k] = static_cast<EdgeT>(val - (raster::is_top_left(dx, dy) ? 0 : 1));
            *edx[k] = static_cast<EdgeT>(-static_cast<int64_t>(dy) * raster::kOne);
            *edy[k] = static_cast<EdgeT>(static_cast<int64_t>(dx) * raster::kOne);
        }
        // Barycentric numerators of v1 (edge 2->0) and v2 (edge 0->1), their per-pixel steps.
        raster::PlaneSetup ps;
        ps.area2 = area2;
        ps.inv_area2 = recip(static_cast<uint64_t>(area2));
        ps.a20 = -static_cast<int64_t>(s[0].y - s[2].y) * raster::kOne;
        ps.b20 = static_cast<int64_t>(s[0].x - s[2].x) * raster::kOne;
        ps.a01 = -static_cast<int64_t>(s[1].y - s[0].y) * raster::kOne;
        ps.b01 = static_cast<int64_t>(s[1].x - s[0].x) * raster::kOne;
        ps.dx0 = cx - s[0].x;
        ps.dy0 = cy - s[0].y;
        r.depth = raster::make_plane(ps, s[0].depth, s[1].depth, s[2].depth);
        varyings(s, ps, r);
        r.draw(target, u, st);
    }

    template <typename R>
    void varyings(const ScreenVertex* s, const raster::PlaneSetup& ps, R& r) {
        constexpr int nv = Shader::kVaryings;
        int32_t a[3][nv];
        for (int k = 0; k < 3; ++k)
            for (int j = 0; j < nv; ++j) a[k][j] = s[k].varying[j];
        // Direction groups: one power-of-two scale per group and triangle, so
        // the largest component sits in [2^19, 2^20).
        for (int g = 0; g < Shader::kDirectionGroups; ++g) {
            int32_t m = 0;
            for (int k = 0; k < 3; ++k)
                for (int j = 3 * g; j < 3 * g + 3; ++j) {
                    const int32_t v = a[k][j] < 0 ? -a[k][j] : a[k][j];
                    m = v > m ? v : m;
                }
            if (m == 0) continue;
            const int lead = 31 - clz32(static_cast<uint32_t>(m));
            const int shift = 19 - lead;
            for (int k = 0; k < 3; ++k)
                for (int j = 3 * g; j < 3 * g + 3; ++j)
                    a[k][j] = shift >= 0 ? a[k][j] * (1 << shift) : rshift_round(a[k][j], -shift);
        }
        int32_t max_delta = 0;
        for (int j = 0; j < nv; ++j) {
            for (int k = 1; k < 3; ++k) {
                const int64_t d = static_cast<int64_t>(a[k][j]) - a[0][j];
                const int32_t ad = static_cast<int32_t>(d < 0 ? -d : d);
                max_delta = ad > max_delta ? ad : max_delta;
            }
        }
        int64_t wmin = s[0].w, wmax = s[0].w;
        for (int k = 1; k < 3; ++k) {
            wmin = s[k].w < wmin ? s[k].w : wmin;
            wmax = s[k].w > wmax ? s[k].w : wmax;
        }
        const int64_t tol = Shader::kDirectionGroups ? 4 : 16;  // varying units (see shader.h)
        int steps = raster::newton_steps(wmin, wmax, max_delta, tol);
        if (steps < 0) steps = 30;
        r.steps = steps;
        ++st.newton_steps[steps < 3 ? steps : 3];
        constexpr int G = raster::kGuardBits;
        if (steps == 0) {
            for (int j = 0; j < nv; ++j)
                r.var[j] = raster::make_plane(ps, static_cast<int64_t>(a[0][j]) * (1 << G),
                                              static_cast<int64_t>(a[1][j]) * (1 << G),
                                              static_cast<int64_t>(a[2][j]) * (1 << G));
            r.dplane = {0, 0, 0};
            r.r_frac = 0;
            return;
        }
        // q'_i = 2 w_min w_max / ((w_min + w_max) w_i), Q28.
        const int64_t h = mul_recip(wmin * (int64_t{1} << 29), recip(static_cast<uint64_t>(wmin + wmax)));
        int64_t d[3];
        for (int k = 0; k < 3; ++k) d[k] = mul_recip(h * wmax, s[k].rw);
        r.dplane = raster::make_plane(ps, d[0], d[1], d[2]);
        int64_t dlo = d[0], dhi = d[0];
        for (int k = 1; k < 3; ++k) dlo = d[k] < dlo ? d[k] : dlo, dhi = d[k] > dhi ? d[k] : dhi;
        constexpr int64_t kDTwo = int64_t{2} << raster::kDFrac;
        r.d_lo = static_cast<int32_t>(dlo < 1 ? 1 : dlo);
        r.d_hi = static_cast<int32_t>(dhi > kDTwo - 1 ? kDTwo - 1 : dhi);
        // r = 1/D <= (1 + rho) / 2 with rho = w_max / w_min; keep r below 2^31.
        const int64_t rmax = mul_recip(wmax + wmin, recip(static_cast<uint64_t>(2 * wmin))) + 1;
        int rf = 28;
        while (rf > 8 && (rmax << rf) >= (int64_t{1} << 30)) --rf;
        r.r_frac = rf;
        for (int j = 0; j < nv; ++j) {
            r.a0[j] = a[0][j];
            const int64_t n1 = (d[1] * (static_cast<int64_t>(a[1][j]) - a[0][j])) >> (raster::kDFrac - G);
            const int64_t n2 = (d[2] * (static_cast<int64_t>(a[2][j]) - a[0][j])) >> (raster::kDFrac - G);
            r.var[j] = raster::make_plane(ps, 0, n1, n2);
        }
    }
};

template <typename Shader>
void render_with(const FixedScene& scene, const View& view, const Uniforms& u, Target& t, Workspace& w,
                 RenderStats& st) {
    for (uint16_t i = 0; i < w.capacity; ++i) w.entries[i].valid = 0;
    Frame3<Shader> f{scene, view, u, t, w, st};
    for (uint32_t i = 0; i < scene.triangle_count; ++i) {
        const uint16_t* idx = scene.indices + 3 * i;
        f.triangle(idx[0], idx[1], idx[2]);
    }
}

}  // namespace

inline namespace QR_FORMAT_NAMESPACE {
void clear_target(Target& t, pixel_t background) {
    const int n = t.width * t.height;
    for (int i = 0; i < n; ++i) t.color[i] = background;
    for (int i = 0; i < n; ++i) t.depth[i] = static_cast<depth_t>(kDepthMax);
}

bool render(const FixedScene& scene, const SceneGraph& graph, Shading shading, Target& target, Workspace& work,
            RenderStats* stats) {
    if (target.width < 1 || target.height < 1 || target.width > kMaxTargetSize || target.height > kMaxTargetSize ||
        work.capacity == 0)
        return false;
    QR_PROFILE(kStageFrame);
    RenderStats local{};
    RenderStats& st = stats ? *stats : local;
    st = RenderStats{};
    const View view = make_view(scene, graph, target);
    const Frame& object = graph.frame[scene.mesh_frame];
    Uniforms u;
    u.light_in_object = to_lu(express_point(graph.frame[scene.light_frame], object, {0, 0, 0}));
    u.eye_in_object = to_lu(express_point(graph.frame[scene.camera_frame], object, {0, 0, 0}));
    u.material = &scene.material;
    switch (shading) {
        case Shading::diffuse: render_with<DiffuseShader>(scene, view, u, target, work, st); break;
        case Shading::gouraud: render_with<GouraudShader>(scene, view, u, target, work, st); break;
        case Shading::phong: render_with<PhongShader>(scene, view, u, target, work, st); break;
    }
    QR_PROFILE(kStageFrame);
    return true;
}
}  // namespace QR_FORMAT_NAMESPACE

}  // namespace qr
