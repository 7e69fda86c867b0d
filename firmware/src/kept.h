// Between strips: a triangle across a strip border, set up in the strip that
// first draws it and kept in the workspace for the next, where RAM allows
// (workspace_strip_bytes). Without it every strip a triangle reaches sets it
// up again: 30 strips of 8 rows set up 2,453 triangles for the whole frame's
// 1,557, and each setup after the first repeats the same fetch, setup,
// shader triangle state and planes. The next strip takes those from here,
// clips the box to its own rows (setup.h, clip_rows) and traverses: the same
// values as a setup there, so the same pixels.
#pragma once
#include <stdint.h>

#include "qraster/config.h"
#include "setup.h"
#include "shaders_cpp/shader.h"

namespace qr {

// The most varyings of the shader's fragment programs.
template <class Shader, int V = 0>
constexpr int most_varyings() {
    if constexpr (V == Shader::kVariants) {
        return 1;
    } else {
        constexpr int n = Shader::template Frag<V>::kVaryings, rest = most_varyings<Shader, V + 1>();
        return n > rest ? n : rest;
    }
}

template <class Shader>
struct Kept {
    static constexpr int kPlanes = most_varyings<Shader>();
    uint32_t tag;     // 1 + the triangle's number over all objects; 0: empty
    int32_t variant;  // the shader's fragment program
    raster::Setup s;  // as set up for the strip that kept it
    raster::Corner c[3];
    raster::Plane depth;
    typename Shader::Triangle tri;  // the programs' constants
    union {
        raster::Plane plane[kPlanes];
        raster::PrecisePlane precise[kPlanes];  // start at (s.px0, s.py0)
    } v;
};

// Entries, a ring: a strip keeps each triangle in the entry after the last
// one kept, and notes it in the triangle's byte (RecordArea::kept_of), so an
// entry lasts for the next kKeptSlots triangles kept: the next strip's, as
// long as two strips keep no more than that. A power of two up to 256.
constexpr uint32_t kKeptSlots = QR_KEPT_TRIANGLES;
static_assert(kKeptSlots > 1 && kKeptSlots <= 256 && (kKeptSlots & (kKeptSlots - 1)) == 0,
              "QR_KEPT_TRIANGLES: a power of two up to 256");

}  // namespace qr
