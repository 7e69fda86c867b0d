// Triangle setup (setup.h): cull, box, edges, barycentric normalisation.
#include "setup.h"

namespace qr {
namespace raster {

bool setup_triangle(const Corner c[3], int rows_lo, int rows_hi, int width, Setup& s) {
    const int32_t x0 = c[0].x, y0 = c[0].y;
    const int32_t dx1 = c[1].x - x0, dy1 = c[1].y - y0;
    const int32_t dx2 = c[2].x - x0, dy2 = c[2].y - y0;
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
    const uint32_t bw = static_cast<uint32_t>(maxx - minx), bh = static_cast<uint32_t>(maxy - miny);
    // Object-space CCW fronts, given as (0, 2, 1), run counter-clockwise in
    // y-down screen space: area2 > 0.
    // Exact in 32 bits when the box is below 2^14 sub-pixels (64 pixels) both
    // ways (the bunny's case): every |delta| below 2^14, |products| below 2^28.
    // (The box first, for this test: the four deltas' own test took 13
    // instructions a triangle on the M0, 9 on the M3, mcu-profile, the gouraud
    // frame of pose 0.)
    int64_t area2;
    if ((bw | bh) < (1u << 14)) {
        const int32_t a = dx1 * dy2 - dx2 * dy1;
        if (a <= 0) return false;  // a back face or no area
        area2 = a;
    } else {
        area2 = static_cast<int64_t>(dx1) * dy2 - static_cast<int64_t>(dx2) * dy1;
        if (area2 <= 0) return false;
    }
    // (s is undefined after a false return: stored as soon as known.)
    s.area2 = area2;
    s.x0 = x0, s.y0 = y0;
    // int32 edge functions while |E| <= 2 bw bh + the steps across the box stay below 2^30.
    s.wide = (bw | bh) >= (1u << 14) &&
             !(2 * static_cast<int64_t>(bw) * bh + 2 * (static_cast<int64_t>(bw) + bh) * kOne < (int64_t{1} << 30));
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

    // Edge k -> k+1: E = dx (Py - Yk) - dy (Px - Xk); inside is E >= 0 after the bias.
    // Edges 0 (vertex 0 to 1) and 2 (2 to 0) both pass through vertex 0:
    // E0 = dx1 (Py - y0) - dy1 (Px - x0), E2 = dy2 (Px - x0) - dx2 (Py - y0).
    // The three sum to area2 everywhere: E1 = area2 - E0 - E2. All modulo
    // 2^32, exact at (px0, py0) for a small triangle (a wide one's traverse
    // finds them from the corners).
    const uint32_t qx = static_cast<uint32_t>(kHalf - x0), qy = static_cast<uint32_t>(kHalf - y0);  // pixel (0, 0)'s centre
    const uint32_t Qx = qx + static_cast<uint32_t>(px0 * kOne), Qy = qy + static_cast<uint32_t>(py0 * kOne);  // (px0, py0)'s
    const uint32_t ux1 = static_cast<uint32_t>(dx1), uy1 = static_cast<uint32_t>(dy1);
    const uint32_t ux2 = static_cast<uint32_t>(dx2), uy2 = static_cast<uint32_t>(dy2);
    const uint32_t e0 = ux1 * Qy - uy1 * Qx, e2 = uy2 * Qx - ux2 * Qy;
    const uint32_t e1 = static_cast<uint32_t>(area2) - e0 - e2;
    // The bias, 1 where the edge is not top-left: as a branch on dy (rarely 0);
    // with a form without branches (the sign of 2 dy - (dx > 0)) setup_triangle
    // took 7 k more instructions on the M3, 14 k on the M0, in the gouraud
    // frame of pose 0.
    auto biased = [](uint32_t e, int32_t dx, int32_t dy) {
        return static_cast<int32_t>(e - (is_top_left(dx, dy) ? 0u : 1u));
    };
    s.e[0] = biased(e0, dx1, dy1);
    s.e[1] = biased(e1, dx2 - dx1, dy2 - dy1);
    s.e[2] = biased(e2, -dx2, -dy2);
    const int32_t ex0 = -dy1 * kOne, ex2 = dy2 * kOne, ey0 = dx1 * kOne, ey2 = -dx2 * kOne;
    s.ex[0] = ex0, s.ex[1] = (dy1 - dy2) * kOne, s.ex[2] = ex2;
    s.ey[0] = ey0, s.ey[1] = (dx2 - dx1) * kOne, s.ey[2] = ey2;
    // Bary's edge values at pixel (0, 0), before the bias: traverse's spans
    // read them here (a Bary built from e and the bias for each traversal
    // took 31 instructions a triangle on the M3, 47 on the M0).
    Bary& bary = s.bary;
    bary.e2 = static_cast<int32_t>(uy2 * qx - ux2 * qy), bary.ex2 = ex2, bary.ey2 = ey2;
    bary.e0 = static_cast<int32_t>(ux1 * qy - uy1 * qx), bary.ex0 = ex0, bary.ey0 = ey0;
    bary.px0 = px0, bary.py0 = py0;

    // l = (E + bias) / area2 as Q15: ((E + bias) >> l_shift) * l_inv >> 15,
    // with area2 >> l_shift below 2^15 and l_inv = 2^30 / (area2 >> l_shift).
    const uint32_t ahi = static_cast<uint32_t>(static_cast<uint64_t>(area2) >> 32), alo = static_cast<uint32_t>(area2);
    const int alen = ahi ? 64 - clz32(ahi) : 32 - clz32(alo);
    const int l_shift = alen > 15 ? alen - 15 : 0;
    // recip_q30(area2 >> l_shift) from what is known: area2 >> l_shift has
    // alen - l_shift bits, so `ua` normalises it into [2^14, 2^15), and the
    // reciprocal there, y, has 16 bits: no count of leading zeros of either.
    // (A 32-bit shift when area2 fits 32 bits: l_shift <= 17 then.)
    const int ua = 15 - (alen - l_shift);
    const uint32_t a15 = ahi ? static_cast<uint32_t>(area2 >> l_shift) : alo >> l_shift;
    const uint32_t y = recip_q30_norm(a15 << ua);
    const uint32_t li = y << ua;
    bary.shift = l_shift, bary.inv = li;
    // dl1/dx = ex[2] / area2 = ex[2] l_inv 2^-(30 + l_shift), likewise dl2/dx
    // with ex[0]: both as 14-bit mantissas with one exponent.
    const int32_t n1 = ex2, n2 = ex0;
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
    s.a_exp = up + 13 + l_shift - ua;
    return true;
}

}  // namespace raster
}  // namespace qr
