// The vertex stage's records in the caller's workspace (pipeline.h): one slot
// per vertex, the record of vertex.h followed by the shader's vertex data;
// in a cache smaller than the mesh, also the index of the vertex it holds.
#pragma once
#include <stdint.h>

#include "qraster/pipeline.h"
#include "vertex.h"

namespace qr {

template <class Shader, bool kEmpty = __is_empty(typename Shader::VertexData)>
struct Slot {
    vertex::Record r;
    typename Shader::VertexData d;
    typename Shader::VertexData& data() { return d; }
};
template <class Shader>
struct Slot<Shader, true> {  // a shader whose vertex program leaves nothing
    vertex::Record r;
    typename Shader::VertexData& data() {
        static typename Shader::VertexData none;
        return none;
    }
};

template <class Shader>
constexpr uint32_t slot_bytes(bool cache) {
    return static_cast<uint32_t>(sizeof(Slot<Shader>)) + (cache ? 4u : 0u);
}

uint32_t record_bytes(Shading s, bool cache);

// Where a frame's vertex records sit in the workspace: after the frame state
// (frame_state.h), a slot per vertex, or a direct-mapped cache of `capacity`
// tagged slots when fewer fit. begin_frame clears them, render_rows uses them.
// With room for a record per vertex and the strips' extras as well
// (workspace_strip_bytes): triangle_rows, the triangles' rows (two int16 per
// triangle, numbered over all objects); kept_of, each triangle's entry of
// the triangles kept between strips; kept, those (kept.h: kKeptSlots of
// Kept<Shader>). Else all three are null.
struct RecordArea {
    uint8_t* memory;
    bool cache;
    uint32_t stride, capacity;
    int16_t* triangle_rows;
    uint8_t* kept_of;
    uint8_t* kept;
};
// The rows and the entry of each triangle: 5 B a triangle, 8-byte aligned.
constexpr uint32_t triangle_rows_bytes(uint32_t triangles) { return (5u * triangles + 7u) & ~7u; }
uint32_t kept_stride(Shading s);  // sizeof(Kept<the mode's shader>)
uint32_t kept_bytes(Shading s);
RecordArea record_area(const FixedScene& scene, Shading shading, const Workspace& work);

}  // namespace qr
