// One streaming pass over a glTF file's JSON before tinygltf parses it:
// what could crash tinygltf or make it use more memory than the resource
// contract (README) allows is refused here, and the buffers, whose URIs and
// sizes the loader checks before tinygltf opens anything, are kept, with the
// extensions the file requires (refused before tinygltf reads what they change).
#pragma once
#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace qr::host {

// tinygltf converts extras and extensions recursively (about half a KiB of
// stack per level); glTF itself nests about ten levels.
constexpr int kMaxJsonDepth = 128;

// The JSON as tinygltf holds it while it loads (its DOM and its Model) plus
// the loader's own copy of the scene graph, estimated from the element counts
// and the types' sizes (json_precheck.cpp); see the resource contract.
constexpr std::uint64_t kMaxJsonLoadBytes = std::uint64_t{160} << 20;

// A refusal: the element (a JSON path, "JSON" for the text as a whole) and the problem.
struct JsonRefusal {
    std::string element, problem;
};

struct JsonFacts {
    // The top-level "buffers" value as parsed (null if absent); data: URIs
    // are cut to their "data:" scheme, nothing here reads their payload.
    nlohmann::json buffers;
    // The top-level "extensionsRequired" value as parsed (null if absent).
    nlohmann::json extensions_required;
    // asset.version and asset.minVersion when they are strings ("" if not).
    std::string version, min_version;
    // glTF 1.0 properties in the file, the first few ("nodes[1].meshes",
    // "materials[0].technique", "materials[0].values"): glTF 2.0 has none of
    // them, tinygltf ignores them, so a file that mixes the two versions
    // loses what they say.
    std::vector<std::string> gltf1_properties;
    std::uint64_t load_bytes = 0;  // the estimate checked against kMaxJsonLoadBytes
    int depth = 0;                 // the deepest nesting
};

// Throws JsonRefusal for malformed JSON (nlohmann's message, the same tinygltf
// would give), nesting deeper than kMaxJsonDepth and an estimate above
// kMaxJsonLoadBytes. Memory: the buffers and a stack as deep as the nesting.
JsonFacts precheck_json(const char* text, std::size_t size);

}  // namespace qr::host
