// Workspace sizes per mode (workspace.h), independent of the pixel format.
#include "workspace.h"

#include "frame_state.h"
#include "kept.h"

#include "shaders_cpp/diffuse.h"
#include "shaders_cpp/gouraud.h"
#include "shaders_cpp/phong.h"

namespace qr {

uint32_t record_bytes(Shading s, bool cache) {
    switch (s) {
        case Shading::diffuse: return slot_bytes<DiffuseShader>(cache);
        case Shading::gouraud: return slot_bytes<GouraudShader>(cache);
        case Shading::phong: return slot_bytes<PhongShader>(cache);
    }
    return 0;
}

uint32_t kept_stride(Shading s) {
    switch (s) {
        case Shading::diffuse: return sizeof(Kept<DiffuseShader>);
        case Shading::gouraud: return sizeof(Kept<GouraudShader>);
        case Shading::phong: return sizeof(Kept<PhongShader>);
    }
    return 0;
}

uint32_t kept_bytes(Shading s) { return (kKeptSlots * kept_stride(s) + 7u) & ~7u; }

namespace {
// After `records` bytes of records: the triangles' rows and entries, then the
// kept triangles, 8-byte aligned. The offset of those.
uint32_t kept_offset(uint32_t records, uint32_t triangles) { return (records + triangle_rows_bytes(triangles) + 7u) & ~7u; }
}  // namespace

RecordArea record_area(const FixedScene& scene, Shading shading, const Workspace& work) {
    const uint32_t head = frame_state_bytes(scene), area = work.bytes - head;
    RecordArea a;
    a.memory = static_cast<uint8_t*>(work.memory) + head;
    a.cache = area / record_bytes(shading, false) < scene.vertex_count;
    a.stride = record_bytes(shading, a.cache);
    a.capacity = a.cache ? area / a.stride : scene.vertex_count;
    const uint32_t records = a.capacity * a.stride, kept = kept_offset(records, scene.triangle_count);
    const bool extras = !a.cache && area >= kept + kept_bytes(shading);
    static_assert(sizeof(Slot<DiffuseShader>) % 4 == 0 && sizeof(Slot<GouraudShader>) % 4 == 0 &&
                      sizeof(Slot<PhongShader>) % 4 == 0,
                  "the triangles' rows start 4-byte aligned (start_frame writes them a word a triangle)");
    a.triangle_rows = extras ? reinterpret_cast<int16_t*>(a.memory + records) : nullptr;
    a.kept_of = extras ? a.memory + records + 4 * scene.triangle_count : nullptr;
    a.kept = extras ? a.memory + kept : nullptr;
    return a;
}

uint32_t workspace_bytes(const FixedScene& scene, Shading shading) {
    return frame_state_bytes(scene) + static_cast<uint32_t>(scene.vertex_count) * record_bytes(shading, false);
}

uint32_t workspace_cache_bytes(const FixedScene& scene, uint16_t slots, Shading shading) {
    return frame_state_bytes(scene) + static_cast<uint32_t>(slots) * record_bytes(shading, true);
}

uint32_t workspace_strip_bytes(const FixedScene& scene, Shading shading) {
    const uint32_t records = static_cast<uint32_t>(scene.vertex_count) * record_bytes(shading, false);
    return frame_state_bytes(scene) + kept_offset(records, scene.triangle_count) + kept_bytes(shading);
}

namespace {
uint32_t most_of_modes(const FixedScene& scene, uint32_t (*bytes)(const FixedScene&, Shading)) {
    const Shading modes[3] = {Shading::diffuse, Shading::gouraud, Shading::phong};
    uint32_t m = 0;
    for (Shading s : modes) {
        const uint32_t b = bytes(scene, s);
        m = b > m ? b : m;
    }
    return m;
}
}  // namespace

uint32_t workspace_bytes_all_modes(const FixedScene& scene) { return most_of_modes(scene, workspace_bytes); }
uint32_t workspace_strip_bytes_all_modes(const FixedScene& scene) { return most_of_modes(scene, workspace_strip_bytes); }

}  // namespace qr
