// The assembly span walker (firmware/src/walk_thumb.h: a whole
// triangle inside its box, and the halves between vertex rows) against the
// C++ walker it replaces (traverse.h's walk with Walker::half_inside_cpp),
// run on the device (QEMU mps2-an385, M0 and M3 builds): random small triangles set
// up as the pipeline sets them up (setup_triangle), inside the target and cut
// by its edges (clipped boxes), with corners on rows of pixel centres (vertex
// rows) and on pixel centres, flat tops and bottoms, slivers, one-row and
// 31-row boxes. Both walkers' spans must be equal, in order, and both equal
// to the full test of every pixel centre of the box (E_k >= 0 for the three
// edges); every one of the four forms of a half (each boundary inward or
// outward), a half of one row and of many, and the whole-triangle path, the
// vertex rows' and the clipped boxes' must have been taken.
// Prints one line; the exit status is 0 when all is equal.
#include <stdint.h>

#include "semihost.h"
#include "shaders_cpp/shader.h"  // what traverse.h's fragment programs see
#include "text.h"
#include "xorshift.h"
#include "traverse.h"
#include "walk_thumb.h"

#if !defined(QR_WALK_THUMB)
#error "walk_test checks the Thumb walker: build it for the Cortex-M0 or M3"
#endif

namespace {

using qr::raster::Corner;
using qr::raster::kOne;
using qr::raster::Setup;
using qr::raster::SpanStart;
using qr::raster::Walker;

Xorshift32 next{0x2545F491u};
int32_t below(uint32_t n) { return static_cast<int32_t>(next() % n); }

constexpr int kW = 48, kH = 40;  // the target: rows [0, kH), kW pixels wide
constexpr int kRows = qr::raster::kWalkRows;

// The C++ walker: the same rows, each half by half_inside_cpp; counts the
// halves' forms (ey of the left and right edges > 0) and lengths.
uint32_t g_forms[4], g_one_row, g_many_rows;
struct CppWalker : Walker {
    void half_inside(int y0, int y1, int el, int er) {
        if (y0 <= y1) {
            ++g_forms[(setup->ey[el] > 0 ? 2 : 0) + (setup->ey[er] > 0 ? 1 : 0)];
            ++(y0 == y1 ? g_one_row : g_many_rows);
        }
        half_inside_cpp(y0, y1, el, er);
    }
};

// Every row's span by testing every pixel centre of the box.
int full_test(const Setup& s, SpanStart* out) {
    int n = 0;
    for (int y = s.py0; y <= s.py1; ++y) {
        int xl = 1 << 30, xr = -1;
        for (int x = s.px0; x <= s.px1; ++x) {
            bool in = true;
            for (int k = 0; k < 3; ++k) in = in && s.e[k] + (x - s.px0) * s.ex[k] + (y - s.py0) * s.ey[k] >= 0;
            if (in) xl = x < xl ? x : xl, xr = x;
        }
        if (xr >= 0) out[n++] = SpanStart{y, xl, xr};
    }
    return n;
}

bool same(const SpanStart* a, int na, const SpanStart* b, int nb) {
    if (na != nb) return false;
    for (int i = 0; i < na; ++i)
        if (a[i].y != b[i].y || a[i].x0 != b[i].x0 || a[i].x1 != b[i].x1) return false;
    return true;
}

// A coordinate in sub-pixels near `centre` pixels (within `reach`): 1 in 4
// on a pixel centre (a vertex row for y), 1 in 8 on a pixel edge.
int32_t coord(int32_t centre, int32_t reach) {
    const int32_t v = centre * kOne + below(2u * static_cast<uint32_t>(reach) * kOne + 1) - reach * kOne;
    const uint32_t r = next() & 7;
    return r < 2 ? (v & ~(kOne - 1)) + kOne / 2 : r == 2 ? (v & ~(kOne - 1)) : v;
}

}  // namespace

int main() {
    constexpr int kTriangles = 40000;
    uint32_t walked = 0, whole = 0, vertex_rows = 0, clipped = 0, spans = 0, differ = 0, wrong = 0;
    for (int tri = 0; tri < kTriangles; ++tri) {
        // Centres over the target and a little past its edges; sizes from a
        // pixel to the walker's 32 rows; 1 in 8 a flat top or bottom.
        const int32_t cx = below(kW + 16) - 8, cy = below(kH + 16) - 8;
        const int32_t reach = 1 + below((next() & 3) == 0 ? 16 : 5);
        Corner c[3];
        for (int k = 0; k < 3; ++k) c[k] = Corner{coord(cx, reach), coord(cy, reach), 0};
        if ((next() & 7) == 0) c[next() % 3].y = c[(next() & 1) ? 1 : 2].y;
        Setup s{};
        if (!qr::raster::setup_triangle(c, 0, kH - 1, kW, s)) {
            const Corner t = c[1];
            c[1] = c[2], c[2] = t;  // the other winding
            if (!qr::raster::setup_triangle(c, 0, kH - 1, kW, s)) continue;
        }
        if (s.wide || s.py1 - s.py0 >= kRows) continue;
        ++walked;
        bool on_row = false;
        for (int k = 0; k < 3; ++k) on_row = on_row || ((c[k].y - kOne / 2) & (kOne - 1)) == 0;
        ++(s.clipped_box ? clipped : on_row ? vertex_rows : whole);

        SpanStart a[kRows], b[kRows], f[kRows];
        Walker wa{&s, a};
        qr::raster::find_spans(wa, c, s.clipped_box);  // traverse's: the assembly where it applies
        CppWalker wb{{&s, b}};
        qr::raster::walk(wb, c, s.clipped_box);
        const int na = static_cast<int>(wa.o - a), nb = static_cast<int>(wb.o - b), nf = full_test(s, f);
        differ += same(a, na, b, nb) ? 0 : 1;
        wrong += same(b, nb, f, nf) ? 0 : 1;
        spans += static_cast<uint32_t>(na);
    }
    bool reached = whole > 0 && vertex_rows > 0 && clipped > 0 && g_one_row > 0 && g_many_rows > 0;
    for (int k = 0; k < 4; ++k) reached = reached && g_forms[k] > 0;
    const bool ok = differ == 0 && wrong == 0 && reached;
    Text t;
    t << "walk: " << walked << " triangles (" << whole << " whole, " << vertex_rows << " with vertex rows, " << clipped
      << " clipped), " << spans << " spans; halves in/in " << g_forms[0] << ", in/out " << g_forms[1] << ", out/in "
      << g_forms[2] << ", out/out " << g_forms[3] << ", one row " << g_one_row << ", more " << g_many_rows
      << (ok ? ": all equal\n" : ": ");
    if (differ) t << differ << " triangles differ from the C++ walker\n";
    else if (wrong) t << wrong << " triangles' C++ spans differ from the full test\n";
    else if (!ok) t << "a case was not reached\n";
    semihost::write0(t.c_str());
    semihost::exit(ok ? 0 : 1);
}
