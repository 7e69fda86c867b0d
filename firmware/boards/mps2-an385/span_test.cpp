// The Cortex-M0's assembly span loop (firmware/src/span_armv6m.h: each span's
// start from the barycentrics, then its pixels) against run_spans' C++ (Bary,
// plane_at, the pixel loop and store of traverse.h), run on the device (QEMU
// mps2-an385, M0 build): random triangles' spans whose depth passes and fails
// and whose levels run below 0 and above 255 on every channel, the clamps the
// bunny's frames never reach (its levels stay within 18..182). Both draw into
// copies of the same buffers; the depth and colour buffers, the hidden and
// the counted fragments must be equal, and every clamp must have been taken.
// Then the Phong mode's unit diffuse loop (unit_diffuse_spans) against
// PhongFrag<2>::shade and the same store, on random spans of normals and
// light vectors inside the program's range (lengths in [0.59, 1.3]), lit and
// unlit, whose levels again reach every clamp. Prints one line for each;
// the exit status is 0 when all is equal.
#include <stdint.h>

#include "semihost.h"
#include "shaders_cpp/phong.h"  // PhongFrag<2>, the unit diffuse program
#include "shaders_cpp/shader.h"  // what traverse.h's fragment programs see
#include "span_armv6m.h"
#include "text.h"
#include "xorshift.h"
#include "traverse.h"

#if !defined(QR_SPAN_ARMV6M)
#error "span_test checks the ARMv6-M loop: build it for the Cortex-M0 (RGB565, 16-bit depth)"
#endif

namespace {

using qr::raster::kDepthStep;

Xorshift32 next{0x9E3779B9u};

constexpr int kW = 64, kH = 8;                    // the target: kH rows of kW pixels
constexpr int32_t kColourOffset = 2 * kW * kH;    // the colour buffer after the depth buffer, in bytes
uint16_t g_a[2 * kW * kH], g_b[2 * kW * kH];      // depth buffer, then colour buffer

// run_spans' loop for one span (traverse.h), with its store; counts the
// shaded pixels' levels below 0 and above 255 per channel.
uint32_t reference(uint16_t* depth, int n, uint32_t z, uint32_t dz, const uint32_t c0[3], const uint32_t dc[3],
                   uint32_t low[3], uint32_t high[3]) {
    uint32_t hidden = 0, c[3] = {c0[0], c0[1], c0[2]};
    for (int i = 0; i < n; ++i) {
        const uint32_t zz = z >> kDepthStep;
        if (zz < depth[i]) {
            depth[i] = static_cast<uint16_t>(zz);
            const int32_t rgb[3] = {static_cast<int32_t>(c[0]) >> 16, static_cast<int32_t>(c[1]) >> 16,
                                    static_cast<int32_t>(c[2]) >> 16};
            for (int k = 0; k < 3; ++k) low[k] += rgb[k] < 0, high[k] += rgb[k] > 255;
            depth[i + kColourOffset / 2] = qr::raster::store(rgb, 0, 0);
        } else {
            ++hidden;
        }
        z += dz;
        for (int k = 0; k < 3; ++k) c[k] += dc[k];
    }
    return hidden;
}

// A level's Q16 value: mostly in range, often past either end.
uint32_t level() {
    const uint32_t r = next();
    const int32_t v = static_cast<int32_t>(r % (400u << 16)) - (72 << 16);  // [-72, 328) levels
    return static_cast<uint32_t>((r >> 28) == 0 ? static_cast<int32_t>(next()) : v);  // 1 in 16: any int32
}
uint32_t step() {
    const uint32_t r = next();
    return (r & 3) == 0 ? 0 : static_cast<uint32_t>(static_cast<int32_t>(next() % (24u << 16)) - (12 << 16));
}
int32_t small(uint32_t bits) { return static_cast<int32_t>(next() % (2u << bits)) - (1 << bits); }  // (-2^bits, 2^bits)

// A unit diffuse span's start: a vector's three components (Q14 << 14, plus
// a fraction) with |x|^2 in [0.45, 1.5] 2^28, so that the start's offset
// (below 2^23 a component: row_shift >= 8) and 64 steps (below 2^16 each)
// keep |x| inside [0.59, 1.3], where inv_length's seeds apply.
void unit_vector(qr::raster::Plane* p) {
    for (;;) {
        int32_t c[3];
        uint32_t q = 0;
        for (int j = 0; j < 3; ++j) c[j] = small(14), q += static_cast<uint32_t>(c[j] * c[j]);
        if (q < (9u << 24) / 20 * 16 || q > (3u << 27)) continue;
        for (int j = 0; j < 3; ++j) {
            p[j].base = c[j] * (1 << 14) + static_cast<int32_t>(next() & 0x3FFF);
            p[j].d1 = small(13), p[j].d2 = small(13), p[j].row_shift = 8 + static_cast<int32_t>(next() % 8);
            p[j].gx = static_cast<uint32_t>(small(16));
        }
        return;
    }
}

// unit_diffuse_spans against PhongFrag<2>'s C++ (shade, then store): true when all is equal.
bool unit_diffuse(Text& t) {
    using qr::raster::Bary;
    using qr::raster::Plane;
    using qr::raster::SpanStart;
    constexpr int kTriangles = 1500;
    uint32_t spans = 0, pixels = 0, hidden = 0, lit = 0, low[3] = {0, 0, 0}, high[3] = {0, 0, 0}, mismatches = 0;
    qr::Uniforms u{};
    const qr::PhongFrag<2>::Const k{};
    for (int tri = 0; tri < kTriangles; ++tri) {
        for (int i = 0; i < 2 * kW * kH; ++i) g_a[i] = g_b[i] = static_cast<uint16_t>(next());
        // A material whose levels run past both ends: ambient in [-72, 328)
        // levels, diffuse up to 300 levels at n_cos = 1 (its product below 2^31).
        qr::MaterialLevels& m = u.material;
        m.diffuse_shift = static_cast<int>(next() % 7);
        for (int c = 0; c < 3; ++c) {
            m.ambient[c] = static_cast<int32_t>(next() % (400u << 16)) - (72 << 16);
            m.diffuse[c] = static_cast<int32_t>(next() % 301u) << (2 + m.diffuse_shift);
        }
        Bary b{};
        b.e2 = static_cast<int32_t>(next()), b.e0 = static_cast<int32_t>(next());
        b.ex2 = small(20), b.ey2 = small(20), b.ex0 = small(20), b.ey0 = small(20);
        b.shift = 16, b.inv = next() & 0xFFFF;
        Plane dp, p[6];  // the depth, then N and L
        dp.base = static_cast<int32_t>(next() >> 2);  // z >> 14 below 2^16: about half the pixels pass
        dp.d1 = small(13), dp.d2 = small(13), dp.row_shift = static_cast<int32_t>(next() % 16);
        dp.gx = (next() & 1) ? next() >> 12 : 0u - (next() >> 12);
        unit_vector(p), unit_vector(p + 3);
        SpanStart sp[kH];
        const int n = 1 + static_cast<int>(next() % kH);
        uint32_t want_hidden = 0, want_fragments = 0;
        for (int r = 0; r < n; ++r) {
            const int32_t x0 = static_cast<int32_t>(next() % kW), x1 = x0 + static_cast<int32_t>(next() % (kW - x0));
            sp[r] = SpanStart{r, x0, x1};
            const int32_t l1 = b.l1(x0, r), l2 = b.l2(x0, r);
            uint32_t v[6];
            for (int j = 0; j < 6; ++j) v[j] = qr::raster::plane_at(p[j], l1, l2);
            uint32_t z = qr::raster::plane_at(dp, l1, l2);
            uint16_t* depth = g_a + r * kW + x0;
            for (int i = 0; i <= x1 - x0; ++i) {
                const uint32_t zz = z >> kDepthStep;
                if (zz < depth[i]) {
                    depth[i] = static_cast<uint16_t>(zz);
                    int32_t rgb[3];
                    qr::PhongFrag<2>::shade(u, k, v, rgb);
                    for (int c = 0; c < 3; ++c) low[c] += rgb[c] < 0, high[c] += rgb[c] > 255;
                    lit += rgb[0] != (m.ambient[0] >> 16);
                    depth[i + kColourOffset / 2] = qr::raster::store(rgb, 0, 0);
                } else {
                    ++want_hidden;
                }
                z += dp.gx;
                for (int j = 0; j < 6; ++j) v[j] += p[j].gx;
            }
            want_fragments += static_cast<uint32_t>(x1 - x0 + 1);
        }
        qr::raster::UnitDiffuseJob job{{sp, n, &b, &dp, p, reinterpret_cast<uint8_t*>(g_b), 2 * kW, kColourOffset, 0, 7,
                                        qr::kRgb565Tables.to5, qr::kRgb565Tables.to6},
                                       qr::PhongFrag<2>::kUnitDiffuseSeeds,
                                       &u.material};
        qr::raster::unit_diffuse_spans(&job);
        bool same = job.level.hidden == want_hidden && job.level.fragments == 7 + want_fragments;
        for (int i = 0; i < 2 * kW * kH; ++i) same = same && g_a[i] == g_b[i];
        mismatches += same ? 0 : 1;
        spans += static_cast<uint32_t>(n), pixels += want_fragments, hidden += want_hidden;
    }
    bool clamps = lit > 0;
    for (int ch = 0; ch < 3; ++ch) clamps = clamps && low[ch] > 0 && high[ch] > 0;
    t << "unit_diffuse_spans: " << kTriangles << " triangles, " << spans << " spans, " << pixels << " pixels, "
      << hidden << " hidden, " << lit << " lit; shaded below 0 " << low[0] << "/" << low[1] << "/" << low[2]
      << ", above 255 " << high[0] << "/" << high[1] << "/" << high[2] << (mismatches == 0 && clamps ? ": all equal\n" : ": ");
    if (mismatches) t << mismatches << " triangles differ\n";
    else if (!clamps) t << "a clamp was not reached\n";
    return mismatches == 0 && clamps;
}

}  // namespace

int main() {
    using qr::raster::Bary;
    using qr::raster::Plane;
    using qr::raster::SpanStart;
    constexpr int kTriangles = 1500;
    uint32_t spans = 0, pixels = 0, hidden = 0, low[3] = {0, 0, 0}, high[3] = {0, 0, 0}, mismatches = 0;
    for (int tri = 0; tri < kTriangles; ++tri) {
        for (int i = 0; i < 2 * kW * kH; ++i) g_a[i] = g_b[i] = static_cast<uint16_t>(next());
        // The barycentrics and planes within run_spans' ranges: (E >> shift) and
        // inv below 2^16, |d| below 2^14, so l d fits as in setup.h.
        Bary b{};
        b.e2 = static_cast<int32_t>(next()), b.e0 = static_cast<int32_t>(next());
        b.ex2 = small(20), b.ey2 = small(20), b.ex0 = small(20), b.ey0 = small(20);
        b.shift = 16, b.inv = next() & 0xFFFF;
        Plane p[4];  // depth, then the levels
        for (int k = 0; k < 4; ++k) {
            p[k].base = static_cast<int32_t>(k == 0 ? next() : level());
            p[k].d1 = small(13), p[k].d2 = small(13), p[k].row_shift = static_cast<int32_t>(next() % 16);
            p[k].gx = k == 0 ? ((next() & 1) ? next() >> 12 : 0u - (next() >> 12)) : step();
        }
        SpanStart sp[kH];
        const int n = 1 + static_cast<int>(next() % kH);
        uint32_t want_hidden = 0, want_fragments = 0;
        for (int k = 0; k < n; ++k) {
            const int32_t x0 = static_cast<int32_t>(next() % kW), x1 = x0 + static_cast<int32_t>(next() % (kW - x0));
            sp[k] = SpanStart{k, x0, x1};
            const int32_t l1 = b.l1(x0, k), l2 = b.l2(x0, k);
            const uint32_t c[3] = {qr::raster::plane_at(p[1], l1, l2), qr::raster::plane_at(p[2], l1, l2),
                                   qr::raster::plane_at(p[3], l1, l2)};
            const uint32_t dc[3] = {p[1].gx, p[2].gx, p[3].gx};
            want_hidden += reference(g_a + k * kW + x0, x1 - x0 + 1, qr::raster::plane_at(p[0], l1, l2), p[0].gx, c, dc,
                                     low, high);
            want_fragments += static_cast<uint32_t>(x1 - x0 + 1);
        }
        qr::raster::LevelJob job{sp, n, &b, &p[0], &p[1], reinterpret_cast<uint8_t*>(g_b), 2 * kW, kColourOffset, 0, 7,
                                 qr::kRgb565Tables.to5, qr::kRgb565Tables.to6};
        qr::raster::level_spans(&job);
        bool same = job.hidden == want_hidden && job.fragments == 7 + want_fragments;
        for (int i = 0; i < 2 * kW * kH; ++i) same = same && g_a[i] == g_b[i];
        mismatches += same ? 0 : 1;
        spans += static_cast<uint32_t>(n), pixels += want_fragments, hidden += want_hidden;
    }
    bool clamps = true;
    for (int ch = 0; ch < 3; ++ch) clamps = clamps && low[ch] > 0 && high[ch] > 0;
    Text t;
    t << "level_spans: " << kTriangles << " triangles, " << spans << " spans, " << pixels << " pixels, " << hidden
      << " hidden; shaded below 0 " << low[0] << "/" << low[1] << "/" << low[2] << ", above 255 " << high[0] << "/"
      << high[1] << "/" << high[2] << (mismatches == 0 && clamps ? ": all equal\n" : ": ");
    if (mismatches) t << mismatches << " triangles differ\n";
    else if (!clamps) t << "a clamp was not reached\n";
    semihost::write0(t.c_str());
    Text t2;
    const bool diffuse_ok = unit_diffuse(t2);
    semihost::write0(t2.c_str());
    semihost::exit(mismatches == 0 && clamps && diffuse_ok ? 0 : 1);
}
