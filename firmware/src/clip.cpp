#include "qraster/clip.h"

namespace qr {
namespace {

int64_t distance(const ClipPlanes& p, int i, const ClipVertex& v) {
    return p.a[i] * v.x + p.b[i] * v.y + p.c[i] * v.w;
}

bool before(const ClipVertex& p, const ClipVertex& q) {
    if (p.x != q.x) return p.x < q.x;
    if (p.y != q.y) return p.y < q.y;
    return p.w < q.w;
}

int32_t lerp(int32_t a, int32_t b, int64_t t_q30) {
    return static_cast<int32_t>(a + (((static_cast<int64_t>(b) - a) * t_q30 + (int64_t{1} << 29)) >> 30));
}

// The point where the edge p-q crosses plane i (p and q on opposite sides).
ClipVertex intersect(const ClipPlanes& planes, int i, const ClipVertex& p0, const ClipVertex& q0, int varyings) {
    const bool swap = before(q0, p0);
    const ClipVertex& p = swap ? q0 : p0;
    const ClipVertex& q = swap ? p0 : q0;
    int64_t dp = distance(planes, i, p), dq = distance(planes, i, q);
    // t = dp / (dp - dq) in Q30; scale both distances down so the division fits.
    while (dp > (int64_t{1} << 31) || dp < -(int64_t{1} << 31) || dq > (int64_t{1} << 31) || dq < -(int64_t{1} << 31)) {
        dp /= 2;
        dq /= 2;
    }
    const int64_t den = dp - dq;
    const int64_t t = den == 0 ? 0 : (dp * (int64_t{1} << 30)) / den;
    ClipVertex r;
    r.x = lerp(p.x, q.x, t);
    r.y = lerp(p.y, q.y, t);
    r.w = lerp(p.w, q.w, t);
    for (int k = 0; k < varyings; ++k) r.varying[k] = lerp(p.varying[k], q.varying[k], t);
    return r;
}

}  // namespace

uint32_t outcode(const ClipPlanes& planes, const ClipVertex& v) {
    uint32_t code = 0;
    for (int i = 0; i < kClipPlanes; ++i)
        if (distance(planes, i, v) < 0) code |= 1u << i;
    return code;
}

int clip_triangle(const ClipPlanes& planes, uint32_t mask, const ClipVertex in[3], int varyings,
                  ClipVertex out[kClipMaxVertices]) {
    ClipVertex buf[2][kClipMaxVertices];
    int n = 3;
    for (int k = 0; k < 3; ++k) buf[0][k] = in[k];
    int cur = 0;
    for (int i = 0; i < kClipPlanes; ++i) {
        if (!(mask & (1u << i))) continue;
        const ClipVertex* src = buf[cur];
        ClipVertex* dst = buf[cur ^ 1];
        int m = 0;
        for (int k = 0; k < n; ++k) {
            const ClipVertex& a = src[k];
            const ClipVertex& b = src[(k + 1) % n];
            const bool a_in = distance(planes, i, a) >= 0, b_in = distance(planes, i, b) >= 0;
            if (a_in) dst[m++] = a;
            if (a_in != b_in) dst[m++] = intersect(planes, i, a, b, varyings);
        }
        n = m;
        cur ^= 1;
        if (n < 3) return 0;
    }
    for (int k = 0; k < n; ++k) out[k] = buf[cur][k];
    return n;
}

}  // namespace qr
