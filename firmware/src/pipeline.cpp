// One frame, stage by stage: uniforms from the scene graph (frame.h), the
// vertex stage (vertex.h) into the caller's workspace, for each triangle the
// clip test (clip.h, rare), setup (setup.h), the shader's choice of fragment
// program and its varyings, and the traversal (traverse.h) that shades and
// stores the pixels.
#include "qraster/pipeline.h"

#include "frame_state.h"
#include "kept.h"
#include "pixel_queue.h"
#include "qraster/clip.h"
#include "setup.h"
#include "shaders_cpp/diffuse.h"
#include "shaders_cpp/gouraud.h"
#include "shaders_cpp/phong.h"
#include "traverse.h"
#include "vertex.h"
#include "workspace.h"

namespace qr {

namespace {

using vertex::Record;

template <int V>
struct Int {};

// Shader::kLazyAttributes, false where it is not declared.
template <class S, class = void>
struct LazyAttributes {
    static constexpr bool value = false;
};
template <class S>
struct LazyAttributes<S, decltype(void(S::kLazyAttributes))> {
    static constexpr bool value = S::kLazyAttributes;
};

// A set-up triangle in the pixel core's ring (pixel_queue.h): all that
// traverse<F> reads, copied (the producer's own copies change: a kept
// triangle is clipped to the next strip's rows in place).
template <class F, class P>
struct QueuedTriangle {
    pixel_queue::Header h;
    Target* target;
    const Uniforms* u;
    raster::Setup s;
    raster::Corner c[3];
    raster::Plane depth;
    typename F::Const k;
    P planes[F::kVaryings > 0 ? F::kVaryings : 1];

    static void draw(uint8_t* entry, PixelQueue& q) {
        const QueuedTriangle& e = *reinterpret_cast<const QueuedTriangle*>(entry);
        RenderStats st;  // traverse adds to these two only
        st.fragments = 0, st.shaded = 0;
        raster::traverse<F>(e.s, e.c, e.depth, e.planes, e.k, *e.u, *e.target, st);
        q.fragments += st.fragments, q.shaded += st.shaded;
    }
};

// A triangle set up in the ring's entry itself (FrameJob::triangle_in_slot),
// or a copy of a kept one: drawn by its fragment program (Kept::variant).
template <class Shader>
struct QueuedKept {
    pixel_queue::Header h;
    Target* target;
    const Uniforms* u;
    Kept<Shader> k;

    static void draw(uint8_t* entry, PixelQueue& q) {
        const QueuedKept& e = *reinterpret_cast<const QueuedKept*>(entry);
        RenderStats st;  // traverse adds to these two only
        st.fragments = 0, st.shaded = 0;
        e.draw_variant(st, Int<0>());
        q.fragments += st.fragments, q.shaded += st.shaded;
    }
    template <int V>
    void draw_variant(RenderStats& st, Int<V>) const {
        if constexpr (V < Shader::kVariants) {
            if (k.variant != V) return draw_variant(st, Int<V + 1>());
            using F = typename Shader::template Frag<V>;
            if constexpr (F::kPrecise)
                raster::traverse<F>(k.s, k.c, k.depth, k.v.precise, k.tri.template const_of<V>(), *u, *target, st);
            else
                raster::traverse<F>(k.s, k.c, k.depth, k.v.plane, k.tri.template const_of<V>(), *u, *target, st);
        }
    }
};

template <class Shader>
struct QueuedSetup;

template <class Shader>
struct FrameJob {
    using S = Slot<Shader>;
    const FixedMesh& mesh;  // the record of its vertex i is mesh.first_record + i
    const vertex::View& view;
    const Uniforms& u;
    Target& target;
    RenderStats& st;
    uint8_t* mem;
    uint32_t capacity;  // slots
    bool cache;         // fewer slots than vertices: direct-mapped, tagged
    int rows_lo, rows_hi;
    // The screen rows (sub-pixels) of the vertices of the triangles this
    // cluster may draw, and whether they bound it (no triangle was clipped).
    // Kept only for a strip (a whole frame has no later strips to tell).
    int32_t y_lo = INT32_MAX, y_hi = INT32_MIN;
    bool y_bounds = true, track_rows = false;
    // The rows of the triangle being drawn (RecordArea::triangle_rows), or
    // null: what this strip finds of it, for the later strips.
    int16_t* rows_of = nullptr;
    bool rows_known = false;  // rows_of holds them (not kRowsUnknown)
    // The triangles kept between strips (kept.h), or null: the ring of
    // entries, each triangle's entry, the ring's next. keep_tag: the tag of
    // the triangle being drawn if it may be kept, else 0.
    Kept<Shader>* kept = nullptr;
    uint8_t* kept_of = nullptr;
    uint8_t* kept_next = nullptr;
    uint32_t keep_tag = 0;
    uint32_t triangles_before = 0;  // the earlier objects' triangles (triangle numbers over all objects)
#if QR_PIXEL_QUEUE
    PixelQueue* pixels = nullptr;  // the pixel core's ring, or null: this core draws the pixels
    QueuedKept<Shader>* in_slot = nullptr;  // the ring's entry the triangle being drawn is set up in
#else
    static constexpr PixelQueue* pixels = nullptr;  // (firmware/CMakeLists.txt: QR_PIXEL_QUEUE)
#endif
    // The cache slot of record id: id mod capacity, a mask for a power of two
    // (ARMv6-M has no divider: a modulo there is a call of libgcc's __udivsi3).
    uint32_t mask = (capacity & (capacity - 1)) == 0 ? capacity - 1 : 0;
    uint32_t slot_of(uint32_t id) const { return mask || capacity == 1 ? id & mask : id % capacity; }

    S& slot(uint32_t k) { return *reinterpret_cast<S*>(mem + k * slot_bytes<Shader>(cache)); }
    S& full_slot(uint32_t k) { return reinterpret_cast<S*>(mem)[k]; }  // no cache: the stride is sizeof(S)
    uint32_t& tag(uint32_t k) { return *reinterpret_cast<uint32_t*>(mem + k * slot_bytes<Shader>(true) + sizeof(S)); }

    void project(uint16_t i, Record& r) {
        QR_PROFILE(kStageVertex);
        vertex::transform_project(view, mesh.positions[i], r);
    }

    // With a slot per vertex: projected when a triangle first needs it.
    S& fetch_full(uint16_t i) {
        S& s = full_slot(mesh.first_record + i);
        if (!(s.r.rw_shift_state & vertex::kProjected)) project(i, s.r);
        return s;
    }

    S& fetch(uint16_t i) {
        const uint32_t id = mesh.first_record + i;  // tags: records are numbered over all objects
        const uint32_t k = slot_of(id);
        S& s = slot(k);
        if (tag(k) != id || !(s.r.rw_shift_state & vertex::kProjected)) {
            tag(k) = id;
            project(i, s.r);
        }
        return s;
    }

    void light(uint16_t i, S& s) {
        if (!(s.r.rw_shift_state & vertex::kLit)) light_vertex(i, s);
    }
    // Out of line, as GCC would leave it but for the size of its callers: where
    // it inlines this into triangle, phong's shader_in there costs more (M3
    // phong frame 6: shader_in 92 k -> 139 k instructions, mcu-profile).
    __attribute__((noinline)) void light_vertex(uint16_t i, S& s) {
        QR_PROFILE(kStageVertex);
        const Vec3s& n = mesh.normals[i];  // by component: a 6-byte copy is a memcpy call on ARMv6-M
        Shader::vertex(u, VertexIn{mesh.positions[i], Vec3s{n.x, n.y, n.z}}, s.data());
        s.r.rw_shift_state = static_cast<uint8_t>(s.r.rw_shift_state | vertex::kLit);
    }

    void triangle(const uint16_t* idx, const FacePlane* face) {
        // A cache holding every vertex cannot evict: point into it. A smaller
        // one may evict an entry while fetching the next, so copy out.
        S copy[3];
        S* v[3];
        if (!cache) {
            v[0] = &fetch_full(idx[0]), v[1] = &fetch_full(idx[1]), v[2] = &fetch_full(idx[2]);
        } else {
            copy[0] = fetch(idx[0]), copy[1] = fetch(idx[1]), copy[2] = fetch(idx[2]);
            v[0] = &copy[0], v[1] = &copy[1], v[2] = &copy[2];
        }
        QR_PROFILE(kStageSetup);
        const uint8_t oc0 = v[0]->r.outcode, oc1 = v[1]->r.outcode, oc2 = v[2]->r.outcode;
        if (oc0 & oc1 & oc2) {  // all outside one plane
            if (rows_of) rows_of[0] = kRowsNone[0], rows_of[1] = kRowsNone[1];
            return;
        }
        if (oc0 | oc1 | oc2) {
            y_bounds = false;
            clip(idx, v);
            return;
        }
        if (track_rows && rows_known) {
            // An earlier strip found its rows (and these reach this strip).
            if (keep_tag && rows_of[1] >= rows_hi) return triangle_to_keep(idx, v, face, *take_kept());
        } else if (track_rows) {
            const int32_t y0 = v[0]->r.y, y1 = v[1]->r.y, y2 = v[2]->r.y;
            const int32_t lo = y0 < y1 ? (y0 < y2 ? y0 : y2) : (y1 < y2 ? y1 : y2);
            const int32_t hi = y0 > y1 ? (y0 > y2 ? y0 : y2) : (y1 > y2 ? y1 : y2);
            y_lo = lo < y_lo ? lo : y_lo;
            y_hi = hi > y_hi ? hi : y_hi;
            // A strip the triangle's rows of pixel centres miss: what setup
            // would find (an empty box), before any of its work.
            const int32_t first = (lo - vertex::kHalf + vertex::kOne - 1) >> kSubpixelBits;
            const int32_t last = (hi - vertex::kHalf) >> kSubpixelBits;
            static_assert(kMaxTargetSize + kGuardBand < INT16_MAX, "an unclipped triangle's rows fit int16");
            if (rows_of) rows_of[0] = static_cast<int16_t>(first), rows_of[1] = static_cast<int16_t>(last);
            if (last < rows_lo || first >= rows_hi) {
                ++st.culled;
                return;
            }
            // Kept for the next strip down if its box reaches into it (strips
            // drawn top down, as a panel scans; in any other order nothing
            // kept is used, and the frame is the same).
            if (keep_tag && last >= rows_hi) return triangle_to_keep(idx, v, face, *take_kept());
        }
        if (pixels) return triangle_in_slot(idx, v, face);
        raster::Corner c[3];
        raster::Setup s;
        corners_of(v, c);
        if (!raster::setup_triangle(c, rows_lo, rows_hi, target.width, s)) {
            ++st.culled;
            return;
        }
        ++st.rasterized;
        int32_t buf[3][kMaxAttributes];
        TriangleIn t;
        shader_in(idx, v, face, buf, t);
        draw<false>(s, c, t, nullptr);
    }

    // The rest of triangle() for one that is kept: set up in its entry, the
    // rest made there (out of line: the whole frame's code stays as it was).
    __attribute__((noinline)) void triangle_to_keep(const uint16_t* idx, S* const v[3], const FacePlane* face,
                                                    Kept<Shader>& keep) {
        corners_of(v, keep.c);
        if (!raster::setup_triangle(keep.c, rows_lo, rows_hi, target.width, keep.s)) {
            ++st.culled;
            return;  // (the entry stays empty)
        }
        ++st.rasterized;
        int32_t buf[3][kMaxAttributes];
        TriangleIn t;
        shader_in(idx, v, face, buf, t);
        draw<true>(keep.s, keep.c, t, &keep);
    }

    // With the pixel core: the triangle set up in the ring's next entry (no
    // copy of it), put there for the pixel core by pixels_of.
    // With every record (no cache: the records the entry points at stay as
    // they are until the frame ends) and fewer than half the ring's entries
    // waiting, the pixel core also does the shader's triangle setup and the
    // planes (QueuedSetup); else the entry is the triangle set up here. On
    // the Pico (tools/pico/run.mjs, gouraud, pose 0) the pixel core drawing
    // only took 5,309,059 cycles a frame, also setting every triangle up
    // 5,965,638 (it fell behind), this split 5,201,027.
    __attribute__((noinline)) void triangle_in_slot(const uint16_t* idx, S* const v[3], const FacePlane* face) {
#if QR_PIXEL_QUEUE
        if (!cache && pixel_queue::waiting(*pixels) < PixelQueue::kSlots / 2) {
            using Q = QueuedSetup<Shader>;
            static_assert(sizeof(Q) <= PixelQueue::kSlotBytes, "PixelQueue::kSlotBytes holds the largest triangle");
            Q& e = *reinterpret_cast<Q*>(pixel_queue::next_free(*pixels));
            corners_of(v, e.k.c);
            if (!raster::setup_triangle(e.k.c, rows_lo, rows_hi, target.width, e.k.s)) {
                ++st.culled;
                return;  // (the entry is not put)
            }
            ++st.rasterized;
            shader_in(idx, v, face, e.buf, e.t);
            e.h.draw = &Q::draw, e.target = &target, e.u = &u, e.mesh = &mesh, e.view = &view;
            e.rows_lo = rows_lo, e.rows_hi = rows_hi;
            pixel_queue::put(*pixels);
            return;
        }
        in_slot = reinterpret_cast<QueuedKept<Shader>*>(pixel_queue::next_free(*pixels));
        triangle_to_keep(idx, v, face, in_slot->k);  // (culled: the entry is not put)
        in_slot = nullptr;
#else
        (void)idx, (void)v, (void)face;
#endif
    }

    // The rasterizer's corners (kWinding) of the records.
    static void corners_of(S* const v[3], raster::Corner c[3]) {
        using raster::kWinding;
        for (int k = 0; k < 3; ++k) c[k] = {v[kWinding[k]]->r.x, v[kWinding[k]]->r.y, v[kWinding[k]]->r.depth};
    }

    // What the shader's triangle setup reads, its corners lit first (only
    // the vertices of triangles that are drawn are lit); buf holds the
    // attributes t points at.
    __attribute__((always_inline)) void shader_in(const uint16_t* idx, S* const v[3], const FacePlane* face,
                                                  int32_t buf[3][kMaxAttributes], TriangleIn& t) {
        using raster::kWinding;
        const int32_t* attr[3];
        for (int k = 0; k < 3; ++k) {
            if (!cache) light(idx[k], *v[k]);
            else light_copy(idx[k], *v[k]);
            if constexpr (LazyAttributes<Shader>::value) attr[k] = nullptr, (void)buf;
            else attr[k] = Shader::attributes(u, idx[k], v[k]->data(), buf[k]);
        }
        QR_PROFILE(kStageSetup);
        for (int k = 0; k < 3; ++k) {
            const Record& r = v[kWinding[k]]->r;
            t.attr[k] = attr[kWinding[k]];
            t.index[k] = idx[kWinding[k]];
            t.w[k] = r.w;
            t.rw[k] = r.rw;
            t.rw_shift[k] = vertex::rw_shift(r);
            t.data[k] = reinterpret_cast<const int32_t*>(&v[kWinding[k]]->data());
        }
        t.clipped = false;
        t.face = face;
    }

    // The triangles [first, first + count) of the mesh: those facing away
    // skipped by the object-space test, the rest drawn. With kRows, each
    // triangle's rows (rows + 2 i) found by an earlier strip skip it here
    // before any of that, and what this strip finds is kept there.
    template <bool kFaces, bool kRows>
    __attribute__((always_inline)) void triangles(const FaceTest& faces, uint32_t first, uint32_t count, int16_t* rows) {
        uint32_t skipped = 0;
        const int lo = rows_lo, hi = rows_hi;  // in registers (the stores below may alias members)
        for (uint32_t i = first; i < first + count; ++i) {
            if constexpr (kRows) {
                int16_t* const r = rows + 2 * i;
                if (r[1] < lo || r[0] >= hi) {
                    ++skipped;
                    continue;
                }
                rows_of = r;
                rows_known = r[0] != kRowsUnknown[0];
                // Set up by an earlier strip and kept: drawn from what it kept.
                const uint32_t n = triangles_before + i;
                Kept<Shader>& k = kept[kept_of[n] & (kKeptSlots - 1)];  // (any byte: the tag decides)
                if (k.tag == n + 1) {
                    draw_kept(k);
                    continue;
                }
                keep_tag = n + 1;
            }
            if constexpr (kFaces) {
                // (Known rows: it passed the test in an earlier strip.)
                if (!(kRows && rows_known) && faces.back(mesh.faces[i])) {
                    if constexpr (kRows) rows_of[0] = kRowsNone[0], rows_of[1] = kRowsNone[1];
                    ++st.culled;
                    continue;
                }
            }
            triangle(mesh.indices + 3 * i, kFaces ? mesh.faces + i : nullptr);
        }
        st.skipped += skipped;
        (void)rows;
    }

    // The copy of a cache entry is lit; so is the entry, if it still holds the vertex.
    void light_copy(uint16_t i, S& s) {
        if (s.r.rw_shift_state & vertex::kLit) return;
        light(i, s);
        const uint32_t id = mesh.first_record + i;
        const uint32_t k = slot_of(id);
        if (tag(k) == id) slot(k) = s;
    }

    // kKeep: s and c are keep's, and the rest goes there too.
    template <bool kKeep>
    void draw(const raster::Setup& s, const raster::Corner c[3], const TriangleIn& t, Kept<Shader>* keep) {
        Corners corners;
        typename Shader::Triangle local;
        typename Shader::Triangle& tri = kKeep ? keep->tri : local;
        const int variant = tri.setup(u, t, corners);
        count_variant(variant);
        constexpr uint32_t kHalfDepth = 1u << (raster::kDepthStep - 1);
        const int32_t z[3][1] = {{static_cast<int32_t>((c[0].depth << raster::kDepthStep) + kHalfDepth)},
                                 {static_cast<int32_t>((c[1].depth << raster::kDepthStep) + kHalfDepth)},
                                 {static_cast<int32_t>((c[2].depth << raster::kDepthStep) + kHalfDepth)}};
        raster::Plane depth_plane;
        raster::Plane& depth = kKeep ? keep->depth : depth_plane;
        const int32_t* zc[3] = {z[0], z[1], z[2]};
        raster::make_planes<1>(s, zc, 0, &depth);
        if constexpr (kKeep) keep->tag = keep_tag, keep->variant = variant;
        dispatch<kKeep>(s, c, depth, corners, tri, variant, Int<0>(), keep);
    }

    // The ring's next entry for the triangle being drawn, emptied (kept.h).
    __attribute__((noinline)) Kept<Shader>* take_kept() {
        const uint32_t slot = *kept_next;
        *kept_next = static_cast<uint8_t>((slot + 1) & (kKeptSlots - 1));
        kept_of[keep_tag - 1] = static_cast<uint8_t>(slot);
        kept[slot].tag = 0;
        return &kept[slot];
    }

    __attribute__((always_inline)) void count_variant(int variant) {
        const int slot = Shader::stats_slot(variant);
        ++st.variant[slot < 4 ? slot : 3];
    }

    // A kept triangle in this strip: its box clipped to the strip's rows, the
    // rest as the strip that kept it set it up.
    // (In place: the entry is the triangle as set up for this strip after it.)
    __attribute__((noinline)) void draw_kept(Kept<Shader>& k) {
        const int py0 = k.s.py0;
        if (!raster::clip_rows(k.s, rows_lo, rows_hi)) {
            ++st.culled;
            return;
        }
        ++st.rasterized, ++st.kept;
        count_variant(k.variant);
        traverse_kept(k, static_cast<uint32_t>(k.s.py0 - py0), Int<0>());
    }

    template <int V>
    void traverse_kept(Kept<Shader>& k, uint32_t dy, Int<V>) {
        if constexpr (V < Shader::kVariants) {
            if (k.variant != V) return traverse_kept(k, dy, Int<V + 1>());
            using F = typename Shader::template Frag<V>;
            QR_PROFILE(kStagePixel);
            if constexpr (F::kPrecise) {
                // Their starts move with the box's first row (setup.h: PrecisePlane).
                for (int j = 0; j < F::kVaryings; ++j) k.v.precise[j].start += dy * k.v.precise[j].gy;
                pixels_of<F>(k.s, k.c, k.depth, k.v.precise, const_of<V>(k.tri), &k);
            } else {
                (void)dy;
                pixels_of<F>(k.s, k.c, k.depth, k.v.plane, const_of<V>(k.tri), &k);
            }
            QR_PROFILE(kStageSetup);
        }
    }

    // Stage 4 for a set-up triangle: here, or on the pixel core.
    // `whole`: the Kept the pieces are in, if they are (kept.h, or the ring's entry).
    template <class F, class P>
    void pixels_of(const raster::Setup& s, const raster::Corner* c, const raster::Plane& depth, const P* planes,
                   const typename F::Const& k, const Kept<Shader>* whole) {
        if (!pixels) return raster::traverse<F>(s, c, depth, planes, k, u, target, st);
#if QR_PIXEL_QUEUE
        if (whole) {
            // Set up in the ring's entry, or kept: copied into the next entry.
            using K = QueuedKept<Shader>;
            static_assert(sizeof(K) <= PixelQueue::kSlotBytes, "PixelQueue::kSlotBytes holds the largest triangle");
            K& e = in_slot && whole == &in_slot->k ? *in_slot : *reinterpret_cast<K*>(pixel_queue::next_free(*pixels));
            if (whole != &e.k) e.k = *whole;
            e.h.draw = &K::draw, e.target = &target, e.u = &u;
            pixel_queue::put(*pixels);
            return;
        }
#endif
        // A clipped triangle's fan (draw_polygon): its pieces copied.
        using E = QueuedTriangle<F, P>;
        static_assert(sizeof(E) <= PixelQueue::kSlotBytes, "PixelQueue::kSlotBytes holds the largest triangle");
        static_assert(alignof(E) <= 8, "the ring's entries are 8-byte aligned");
        E& e = *reinterpret_cast<E*>(pixel_queue::next_free(*pixels));
        e.h.draw = &E::draw, e.target = &target, e.u = &u;
        e.s = s;
        for (int j = 0; j < 3; ++j) e.c[j] = c[j];
        e.depth = depth;
        e.k = k;
        for (int j = 0; j < F::kVaryings; ++j) e.planes[j] = planes[j];
        pixel_queue::put(*pixels);
    }

    template <bool kKeep, int V>
    void dispatch(const raster::Setup& s, const raster::Corner* c, const raster::Plane& depth, const Corners& corners,
                  const typename Shader::Triangle& tri, int variant, Int<V>, Kept<Shader>* keep) {
        if constexpr (V < Shader::kVariants) {
            if (variant != V) return dispatch<kKeep>(s, c, depth, corners, tri, variant, Int<V + 1>(), keep);
            using F = typename Shader::template Frag<V>;
            static_assert(F::kVaryings <= Kept<Shader>::kPlanes, "Kept holds the most planes of a program");
            if constexpr (F::kPrecise) {
                raster::PrecisePlane local[F::kVaryings > 0 ? F::kVaryings : 1];
                raster::PrecisePlane* const planes = kKeep ? keep->v.precise : local;
                for (int j = 0; j < F::kVaryings; ++j)
                    planes[j] = raster::make_precise_plane(s, corners.v[0][j], corners.v[1][j], corners.v[2][j]);
                QR_PROFILE(kStagePixel);
                pixels_of<F>(s, c, depth, planes, const_of<V>(tri), kKeep ? keep : nullptr);
            } else {
                raster::Plane local[F::kVaryings > 0 ? F::kVaryings : 1];
                raster::Plane* const planes = kKeep ? keep->v.plane : local;
                plane_groups<F>(s, corners, planes, Int<0>());
                QR_PROFILE(kStagePixel);
                pixels_of<F>(s, c, depth, planes, const_of<V>(tri), kKeep ? keep : nullptr);
            }
            QR_PROFILE(kStageSetup);
        }
    }

    // make_planes for the fragment program's groups G on.
    template <class F, int G>
    static void plane_groups(const raster::Setup& s, const Corners& corners, raster::Plane* planes, Int<G>) {
        if constexpr (G < F::kGroups) {
            constexpr int first = group_first<F>(G);
            raster::make_planes<F::kGroupSize[G]>(s, corners.v, first, planes + first);
            plane_groups<F>(s, corners, planes, Int<G + 1>());
        }
    }
    template <class F>
    static constexpr int group_first(int g) {
        int first = 0;
        for (int k = 0; k < g; ++k) first += F::kGroupSize[k];
        return first;
    }

    template <int V>
    static const typename Shader::template Frag<V>::Const& const_of(const typename Shader::Triangle& tri) {
        return tri.template const_of<V>();
    }

    // The near plane and the guard band (rare): clip in camera space, project
    // the polygon's corners and draw its fan.
    void clip(const uint16_t* idx, S* const v[3]) {
        ++st.clipped;
        ClipVertex in[3], out[kClipMaxVertices];
        for (int k = 0; k < 3; ++k) {
            const Vec3i p = view.object_to_camera.apply(mesh.positions[idx[k]]);
            in[k].x = p.x, in[k].y = p.y, in[k].w = -p.z;
            if (!cache) light(idx[k], *v[k]);
            else light_copy(idx[k], *v[k]);
            const int32_t* a = Shader::attributes(u, idx[k], v[k]->data(), in[k].varying);
            for (int j = 0; j < Shader::kAttributes; ++j) in[k].varying[j] = a[j];
        }
        const uint32_t mask = v[0]->r.outcode | v[1]->r.outcode | v[2]->r.outcode;
        int n = 0;
        if (mask & 1u) {  // near plane first, on w - znear (ClipPlanes has no constant term)
            for (int k = 0; k < 3; ++k) in[k].w -= view.znear;
            n = clip_triangle(view.planes, 1u, in, Shader::kAttributes, out);
            for (int k = 0; k < n; ++k) out[k].w += view.znear;
        } else {
            for (int k = 0; k < 3; ++k) out[k] = in[k];
            n = 3;
        }
        if (n >= 3 && (mask & ~1u)) {
            // Guard planes on each fan triangle of the near-clipped polygon.
            ClipVertex poly[kClipMaxVertices];
            for (int k = 0; k < n; ++k) poly[k] = out[k];
            for (int k = 1; k + 1 < n; ++k) {
                const ClipVertex tri[3] = {poly[0], poly[k], poly[k + 1]};
                ClipVertex g[kClipMaxVertices];
                const int m = clip_triangle(view.planes, mask & ~1u, tri, Shader::kAttributes, g);
                draw_polygon(g, m);
            }
            return;
        }
        draw_polygon(out, n);
    }

    void draw_polygon(const ClipVertex* p, int n) {
        if (n < 3) return;
        Record r[kClipMaxVertices];
        for (int k = 0; k < n; ++k) vertex::project(view, Vec3i{p[k].x, p[k].y, -(p[k].w > 0 ? p[k].w : 1)}, r[k]);
        for (int k = 1; k + 1 < n; ++k) {
            const int order[3] = {0, k + 1, k};  // the fan triangle (0, k, k + 1) in kWinding
            raster::Corner c[3];
            for (int j = 0; j < 3; ++j) c[j] = {r[order[j]].x, r[order[j]].y, r[order[j]].depth};
            raster::Setup s;
            if (!raster::setup_triangle(c, rows_lo, rows_hi, target.width, s)) {
                ++st.culled;
                continue;
            }
            ++st.rasterized;
            TriangleIn t;
            for (int j = 0; j < 3; ++j) {
                t.attr[j] = p[order[j]].varying;
                t.index[j] = 0;  // not a mesh corner: its attributes are the clipper's
                t.w[j] = r[order[j]].w;
                t.rw[j] = r[order[j]].rw;
                t.rw_shift[j] = vertex::rw_shift(r[order[j]]);
            }
            t.clipped = true;
            t.data[0] = t.data[1] = t.data[2] = nullptr;
            t.face = nullptr;
            draw<false>(s, c, t, nullptr);
        }
    }
};

// A triangle set up (Setup, corners) with what the shader's triangle setup
// reads (TriangleIn: the records it points at stay until the frame ends):
// the pixel core does the rest as FrameJob::draw does, into the entry.
template <class Shader>
struct QueuedSetup {
    pixel_queue::Header h;
    Target* target;
    const Uniforms* u;
    const FixedMesh* mesh;
    const vertex::View* view;
    int rows_lo, rows_hi;
    TriangleIn t;
    int32_t buf[3][kMaxAttributes];  // attributes t points at, if the shader writes them
    Kept<Shader> k;

    static void draw(uint8_t* entry, PixelQueue& q) {
        QueuedSetup& e = *reinterpret_cast<QueuedSetup*>(entry);
        RenderStats st;  // what draw adds to
        st.fragments = 0, st.shaded = 0;
        for (uint32_t& n : st.variant) n = 0;
        FrameJob<Shader> job{*e.mesh, *e.view, *e.u, *e.target, st, nullptr, 0, false, e.rows_lo, e.rows_hi};
        job.template draw<true>(e.k.s, e.k.c, e.t, &e.k);
        q.fragments += st.fragments, q.shaded += st.shaded;
        for (int i = 0; i < 4; ++i) q.variant[i] += st.variant[i];
    }
};

// Narrows a cluster's rows to those of pixel centres between sub-pixel rows
// y_lo and y_hi, one row of margin each side (y_lo > y_hi: no triangle).
inline void tighten_rows(int16_t r[2], int32_t y_lo, int32_t y_hi) {
    int32_t first = r[0], last = r[1];  // not facing away: no flag
    if (y_lo <= y_hi) {
        const int32_t lo = (y_lo >> kSubpixelBits) - 1, hi = (y_hi >> kSubpixelBits) + 1;
        first = lo > first ? lo : first;
        last = hi < last ? hi : last;
    }
    if (y_lo > y_hi || first > last) first = 1, last = 0;
    r[0] = static_cast<int16_t>(first), r[1] = static_cast<int16_t>(last);
}

template <class Shader>
void render_with(const FixedScene& scene, FrameState& fs, Target& t, Workspace& w, RenderStats& st, PixelQueue* q) {
    const RecordArea a = record_area(scene, fs.shading, w);
    const int lo = t.row0, hi = t.row0 + target_rows(t);
    const bool track_rows = lo > 0 || hi < t.height;
    st.triangles = scene.triangle_count;
    uint32_t triangles_before = 0;  // the earlier objects' triangles, for triangle_rows
    for (uint8_t m = 0; m < scene.mesh_count; ++m) {
        const FixedMesh& mesh = scene.meshes[m];
        ObjectState& os = fs.object(m);
        FrameJob<Shader> f{mesh, os.view, os.u, t, st, a.memory, a.capacity, a.cache, lo, hi};
        f.track_rows = track_rows;
        int16_t* const tri_rows = fs.triangle_rows && track_rows ? a.triangle_rows + 2 * triangles_before : nullptr;
        f.kept = reinterpret_cast<Kept<Shader>*>(a.kept);
        f.kept_of = a.kept_of;
        f.kept_next = &fs.kept_next;
        f.triangles_before = triangles_before;
#if QR_PIXEL_QUEUE
        f.pixels = q;
#else
        (void)q;
#endif
        triangles_before += mesh.triangle_count;
        int16_t* rows = fs.rows() + 2 * os.first_row_entry;
        // The triangles of the clusters whose rows the strip misses are
        // skipped: those of the mesh it does not look at (a local count: the
        // cluster test is the loop a strip runs most).
        uint32_t looked = 0;
        for (uint16_t k = 0; k < os.clusters; ++k) {
            const int first_row = rows[2 * k] & kRowMask, last_row = rows[2 * k + 1];
            if (first_row >= hi || last_row < lo || first_row > last_row) continue;  // the strip misses the cluster's rows
            const uint32_t first = mesh.clusters ? mesh.clusters[k].first : 0;
            const uint32_t count = mesh.clusters ? mesh.clusters[k].count : mesh.triangle_count;
            looked += count;
            if (rows[2 * k] & kFacingAway) {
                st.culled += count;
                if (tri_rows) rows[2 * k] = 1, rows[2 * k + 1] = 0;  // and the later strips skip it
                continue;
            }
            f.y_lo = INT32_MAX, f.y_hi = INT32_MIN, f.y_bounds = true;
            if (tri_rows) {
                if (mesh.faces) f.template triangles<true, true>(os.faces, first, count, tri_rows);
                else f.template triangles<false, true>(os.faces, first, count, tri_rows);
            } else {
                if (mesh.faces) f.template triangles<true, false>(os.faces, first, count, nullptr);
                else f.template triangles<false, false>(os.faces, first, count, nullptr);
            }
            // Now the cluster's projected vertices bound its rows better than
            // its sphere: the next strips of the frame test against those (any
            // strip order: the rows only narrow to what the triangles can cover).
            // With the triangles' rows, only the first strip to look at the
            // cluster sees all its triangles (the later ones skip some): it
            // alone narrows the cluster's rows.
            if (f.track_rows && f.y_bounds && !(rows[2 * k] & kRowsKept)) tighten_rows(rows + 2 * k, f.y_lo, f.y_hi);
            if (tri_rows) rows[2 * k] = static_cast<int16_t>(rows[2 * k] | kRowsKept);
        }
        st.skipped += mesh.triangle_count - looked;
    }
}

}  // namespace

inline namespace QR_FORMAT_NAMESPACE {
void clear_target(Target& t, pixel_t background) {
    const int n = t.width * target_rows(t);
    if constexpr (sizeof(pixel_t) == 2 && sizeof(depth_t) == 2) {
        // Two pixels a word where both buffers are word-aligned (the static ones are).
        if (((reinterpret_cast<uintptr_t>(t.color) | reinterpret_cast<uintptr_t>(t.depth)) & 3) == 0) {
            uint16_t bg;
            __builtin_memcpy(&bg, &background, 2);
            const uint32_t c2 = bg * 0x10001u, d2 = static_cast<uint32_t>(kDepthMax) * 0x10001u;
            typedef uint32_t __attribute__((may_alias)) word;  // stores of words into half-word buffers
            word* const c = reinterpret_cast<word*>(t.color);
            word* const d = reinterpret_cast<word*>(t.depth);
            for (int i = 0; i < n / 2; ++i) c[i] = c2, d[i] = d2;
            if (n & 1) t.color[n - 1] = background, t.depth[n - 1] = static_cast<depth_t>(kDepthMax);
            return;
        }
    }
    for (int i = 0; i < n; ++i) t.color[i] = background;
    for (int i = 0; i < n; ++i) t.depth[i] = static_cast<depth_t>(kDepthMax);
}

bool render_rows(const FixedScene& scene, Target& target, Workspace& work, RenderStats* stats) {
    return render_rows(scene, target, work, stats, nullptr);
}

namespace {
// A clear in the ring (clear_target with a queue).
struct QueuedClear {
    pixel_queue::Header h;
    Target* target;
    pixel_t background;
    static void draw(uint8_t* entry, PixelQueue&) {
        QueuedClear& e = *reinterpret_cast<QueuedClear*>(entry);
        clear_target(*e.target, e.background);
    }
};
}  // namespace

void clear_target(Target& t, pixel_t background, PixelQueue& q) {
#if QR_PIXEL_QUEUE
    static_assert(sizeof(QueuedClear) <= PixelQueue::kSlotBytes, "a clear fits an entry");
    QueuedClear& e = *reinterpret_cast<QueuedClear*>(pixel_queue::next_free(q));
    e.h.draw = &QueuedClear::draw, e.target = &t, e.background = background;
    pixel_queue::put(q);
#else
    (void)q;
    clear_target(t, background);
#endif
}

bool render_rows(const FixedScene& scene, Target& target, Workspace& work, RenderStats* stats, PixelQueue* q) {
    FrameState& fs = *static_cast<FrameState*>(work.memory);
    if (fs.magic != kFrameReady || fs.objects != scene.mesh_count || target.width != fs.width ||
        target.height != fs.height ||
        target.row0 < 0 || target.row0 >= target.height || target.rows < 0 ||
        target.row0 + target_rows(target) > target.height)
        return false;
    QR_PROFILE(kStageFrame);
    RenderStats local{};
    RenderStats& st = stats ? *stats : local;
    st = RenderStats{};
    switch (fs.shading) {
        case Shading::diffuse: render_with<DiffuseShader>(scene, fs, target, work, st, q); break;
        case Shading::gouraud: render_with<GouraudShader>(scene, fs, target, work, st, q); break;
        case Shading::phong: render_with<PhongShader>(scene, fs, target, work, st, q); break;
    }
    if (q) pixel_queue::drain(*q, st);  // the strip's pixels are all drawn
    QR_PROFILE(kStageFrame);
    return true;
}

bool render(const FixedScene& scene, const SceneGraph& graph, Shading shading, Target& target, Workspace& work,
            RenderStats* stats) {
    if (target.row0 < 0 || target.row0 >= target.height || target.rows < 0 ||
        target.row0 + target_rows(target) > target.height)
        return false;
    return start_frame(scene, graph, shading, target.width, target.height, work, false) &&
           render_rows(scene, target, work, stats);
}
}  // namespace QR_FORMAT_NAMESPACE

}  // namespace qr
