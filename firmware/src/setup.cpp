// Triangle setup (setup.h): cull, box, edges, barycentric normalisation.
#include "setup.h"

namespace qr {
namespace raster {

bool setup_triangle(const Corner c[3], int rows_lo, int rows_hi, int width, Setup& s) {
    const int32_t dx1 = c[1].x - c[0].x, dy1 = c[1].y - c[0].y;
    const int32_t dx2 = c[2].x - c[0].x, dy2 = c[2].y - c[0].y;
    // Object-space CCW fronts, given as (0, 2, 1), run counter-clockwise in
    // y-down screen space: area2 > 0.
    // Exact in 32 bits when every delta is below 2^15 (the bunny's case).
    // (d + 2^14) < 2^15 for each: every delta in [-2^14, 2^14), 64 pixels.
    const uint32_t span = static_cast<uint32_t>(dx1 + 16384) | static_cast<uint32_t>(dy1 + 16384) |
                          static_cast<uint32_t>(dx2 + 16384) | static_cast<uint32_t>(dy2 + 16384);
    int64_t area2;
    if ((span >> 15) == 0) {
        const int32_t a = dx1 * dy2 - dx2 * dy1;  // |products| <= 2^28
        if (a <= 0) return false;                  // a back face or no area
        area2 = a;
    } else {
        area2 = static_cast<int64_t>(dx1) * dy2 - static_cast<int64_t>(dx2) * dy1;
        if (area2 <= 0) return false;
    }

    // The box: the least and greatest of three in at most three comparisons.
    int32_t minx, maxx, miny, maxy;
    if (c[0].x < c[1].x) minx = c[0].x, maxx = c[1].x;
    else minx = c[1].x, maxx = c[0].x;
    if (c[2].x < minx) minx = c[2].x;
    else if (c[2].x > maxx) maxx = c[2].x;
    if (c[0].y < c[1].y) miny = c[0].y, maxy = c[1].y;
    else miny = c[1].y, maxy = c[0].y;
    if (c[2].y < miny) miny = c[2].y;
    else if (c[2].y > maxy) maxy = c[2].y;
    // Pixel centres (i + 1/2) inside the box, clipped to the target's rows and width.
    int px0 = (minx - kHalf + kOne - 1) >> kSubpixelBits;
    int px1 = (maxx - kHalf) >> kSubpixelBits;
    int py0 = (miny - kHalf + kOne - 1) >> kSubpixelBits;
    int py1 = (maxy - kHalf) >> kSubpixelBits;
    s.row_first = py0, s.row_last = py1;
    s.clipped_box = px0 < 0 || px1 >= width;
    px0 = px0 < 0 ? 0 : px0, px1 = px1 >= width ? width - 1 : px1;
    py0 = py0 < rows_lo ? rows_lo : py0, py1 = py1 >= rows_hi ? rows_hi - 1 : py1;
    if (px0 > px1 || py0 > py1) return false;
    s.px0 = px0, s.px1 = px1, s.py0 = py0, s.py1 = py1;
    s.area2 = area2;
    s.x0 = c[0].x, s.y0 = c[0].y;

    // int32 edge functions while |E| <= 2 bw bh + the steps across the box stay below 2^30.
    const uint32_t bw = static_cast<uint32_t>(maxx - minx), bh = static_cast<uint32_t>(maxy - miny);
    s.wide = (bw | bh) >= (1u << 14) &&
             !(2 * static_cast<int64_t>(bw) * bh + 2 * (static_cast<int64_t>(bw) + bh) * kOne < (int64_t{1} << 30));
    const int32_t cx = px0 * kOne + kHalf, cy = py0 * kOne + kHalf;
    // Edge k -> k+1: E = dx (Py - Yk) - dy (Px - Xk); inside is E >= 0 after the bias.
    for (int k = 0; k < 3; ++k) {
        const Corner& a = c[k];
        const Corner& b = c[k == 2 ? 0 : k + 1];
        const int32_t dx = b.x - a.x, dy = b.y - a.y;
        s.bias[k] = is_top_left(dx, dy) ? 0 : 1;
        s.ex[k] = -dy * kOne;
        s.ey[k] = dx * kOne;
        if (s.wide)
            s.e64[k] = static_cast<int64_t>(dx) * (cy - a.y) - static_cast<int64_t>(dy) * (cx - a.x) - s.bias[k];
        else
            s.e[k] = dx * (cy - a.y) - dy * (cx - a.x) - s.bias[k];
    }

    // l = (E + bias) / area2 as Q15: ((E + bias) >> l_shift) * l_inv >> 15,
    // with area2 >> l_shift below 2^15 and l_inv = 2^30 / (area2 >> l_shift).
    const uint32_t ahi = static_cast<uint32_t>(static_cast<uint64_t>(area2) >> 32), alo = static_cast<uint32_t>(area2);
    const int alen = ahi ? 64 - clz32(ahi) : 32 - clz32(alo);
    s.l_shift = alen > 15 ? alen - 15 : 0;
    // recip_q30(area2 >> l_shift) from what is known: area2 >> l_shift has
    // alen - l_shift bits, so `ua` normalises it into [2^14, 2^15), and the
    // reciprocal there, y, has 16 bits: no count of leading zeros of either.
    // (A 32-bit shift when area2 fits 32 bits: l_shift <= 17 then.)
    const int ua = 15 - (alen - s.l_shift);
    const uint32_t a15 = ahi ? static_cast<uint32_t>(area2 >> s.l_shift) : alo >> s.l_shift;
    const uint32_t y = recip_q30_norm(a15 << ua);
    const uint32_t li = y << ua;
    s.l_inv = li;
    // dl1/dx = ex[2] / area2 = ex[2] l_inv 2^-(30 + l_shift), likewise dl2/dx
    // with ex[0]: both as 14-bit mantissas with one exponent.
    const int32_t n1 = s.ex[2], n2 = s.ex[0];
    const uint32_t m = static_cast<uint32_t>(n1 < 0 ? -n1 : n1) | static_cast<uint32_t>(n2 < 0 ? -n2 : n2);
    if (m == 0) {
        s.a1 = s.a2 = 0;
        s.a_exp = 0;
        return true;
    }
    const int up = clz32(m) - 17;  // |n << up| < 2^15
    // li >> ua = y < 2^16 (li's top 16 bits)
    const int32_t p1 = (up >= 0 ? n1 * (1 << up) : n1 >> -up) * static_cast<int32_t>(y);  // |p| < 2^31
    const int32_t p2 = (up >= 0 ? n2 * (1 << up) : n2 >> -up) * static_cast<int32_t>(y);
    // n / area2 = p 2^(ua - up - 30 - l_shift); keep 14 bits: a = p >> 17.
    s.a1 = p1 >> 17;
    s.a2 = p2 >> 17;
    s.a_exp = up + 13 + s.l_shift - ua;
    return true;
}

}  // namespace raster
}  // namespace qr
