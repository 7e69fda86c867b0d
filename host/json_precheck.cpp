// The streaming pre-check of a glTF file's JSON (json_precheck.h).
//
// nlohmann's SAX parser keeps its own state in a vector, so any nesting is
// read here without recursion; what tinygltf would do with the text is
// estimated as it streams past: each value's DOM node, the tinygltf struct
// of each entry of a glTF array, a tinygltf::Value per value inside extras
// and extensions, and the loader's own per-node data. The estimate only adds
// sizes of types (no heap contents: strings and numbers come from the text,
// whose multiple the contract allows separately).
#include "json_precheck.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "scene.h"

namespace qr::host {
namespace {

using json = nlohmann::json;
using u64 = std::uint64_t;

// ---------------------------------------------------------------- what a value costs once loaded (bytes)

constexpr u64 kHeap = 16;                    // glibc malloc's overhead per block
constexpr u64 kTreeNode = 4 * sizeof(void*);  // a std::map node's links and colour
// A std::vector grows to at most twice its size; while it grows both blocks
// are alive, the new one touched (resident) only as far as it is filled.
constexpr u64 kGrowth = 2;
// nlohmann's DOM: an array element inline in a std::vector, an object
// member in a std::map node; a container's map or vector and a string's
// std::string are blocks of their own (a string's characters come from the
// text, like a key's).
constexpr u64 kDomElement = kGrowth * sizeof(json);
constexpr u64 kDomMember = sizeof(std::pair<const std::string, json>) + kTreeNode + kHeap;
constexpr u64 kDomContainer = std::max(sizeof(json::object_t), sizeof(json::array_t)) + kHeap;
// Each copy of a string has a block of its own (the DOM's, tinygltf's).
constexpr u64 kString = sizeof(std::string) + 3 * kHeap;
// tinygltf::Value of extras and extensions: arrays reserved, objects in a std::map.
constexpr u64 kExtraElement = sizeof(tinygltf::Value);
constexpr u64 kExtraMember = sizeof(std::pair<const std::string, tinygltf::Value>) + kTreeNode + kHeap;
// A number of an array that tinygltf reads lands in a std::vector.
constexpr u64 kArrayNumber = kGrowth * sizeof(double);
// The loader per node: its Scene node (a growing vector), the index maps
// and marks of the walk (gltf_scene.cpp) and of the conversion (convert.cpp),
// the walk's stack.
constexpr u64 kHostNode = kGrowth * sizeof(Node) + 4 * sizeof(int) + sizeof(std::pair<int, int>) + 1;
// Allocator rounding and temporaries: measured within a tenth of the sum
// above for files made of one kind of value each (nodes, materials, numbers
// in extras, strings, ...); the estimate adds an eighth.
constexpr u64 margin(u64 bytes) { return bytes + bytes / 8; }

struct EntryCost {
    const char* where;  // the array, as a schema path
    u64 bytes;          // what each of its entries adds
};

const EntryCost kEntries[] = {
    {"accessors", kGrowth * sizeof(tinygltf::Accessor)},
    {"animations", kGrowth * sizeof(tinygltf::Animation)},
    {"animations[].channels", kGrowth * sizeof(tinygltf::AnimationChannel)},
    {"animations[].samplers", kGrowth * sizeof(tinygltf::AnimationSampler)},
    {"buffers", kGrowth * sizeof(tinygltf::Buffer)},
    {"bufferViews", kGrowth * sizeof(tinygltf::BufferView)},
    {"cameras", kGrowth * sizeof(tinygltf::Camera)},
    {"extensions.KHR_lights_punctual.lights", kGrowth * sizeof(tinygltf::Light)},
    {"images", kGrowth * sizeof(tinygltf::Image)},
    {"materials", kGrowth * sizeof(tinygltf::Material)},
    {"meshes", kGrowth * sizeof(tinygltf::Mesh)},
    {"meshes[].primitives", kGrowth * sizeof(tinygltf::Primitive)},
    {"nodes", kGrowth * sizeof(tinygltf::Node) + kHostNode},
    {"samplers", kGrowth * sizeof(tinygltf::Sampler)},
    {"scenes", kGrowth * sizeof(tinygltf::Scene)},
    {"skins", kGrowth * sizeof(tinygltf::Skin)},
    {"textures", kGrowth * sizeof(tinygltf::Texture)},
};

// The deepest glTF array above is at this nesting level.
constexpr size_t kSchemaDepth = 4;

u64 entry_cost(const std::string& where) {
    for (const EntryCost& e : kEntries)
        if (where == e.where) return e.bytes;
    return 0;
}

std::string mib(u64 bytes) { return std::to_string((bytes + (u64{1} << 20) - 1) >> 20) + " MiB"; }

// ---------------------------------------------------------------- the SAX handler

class Precheck {
public:
    bool null() { return scalar(json()); }
    bool boolean(bool v) { return scalar(json(v)); }
    bool number_integer(json::number_integer_t v) { return scalar(json(v)); }
    bool number_unsigned(json::number_unsigned_t v) { return scalar(json(v)); }
    bool number_float(json::number_float_t v, const json::string_t&) { return scalar(json(v)); }
    bool binary(json::binary_t&) { return scalar(json()); }  // only binary formats have these
    bool string(json::string_t& v) {
        if (levels_.size() == 2 && !levels_[0].array && levels_[0].key == "asset")  // version, minVersion (cut)
            return scalar(json(v.substr(0, 64)), true);
        if (!capturing()) return scalar(json(), true);
        return scalar(v.rfind("data:", 0) == 0 ? json("data:") : json(std::move(v)), true);
    }
    bool start_object(std::size_t) { return open(false); }
    bool start_array(std::size_t) { return open(true); }
    bool key(json::string_t& k) {
        if (beyond_ == 0) levels_.back().key = std::move(k);
        return true;
    }
    bool end_object() { return close(); }
    bool end_array() { return close(); }
    bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) {
        error_ = e.what();
        return false;
    }

    JsonFacts finish() {
        if (!error_.empty()) throw JsonRefusal{"JSON", error_};
        if (facts_.depth > kMaxJsonDepth)
            throw JsonRefusal{deep_at_, "nested " + std::to_string(facts_.depth) + " levels deep, the limit is " +
                                            std::to_string(kMaxJsonDepth)};
        facts_.load_bytes = margin(facts_.load_bytes);
        if (facts_.load_bytes > kMaxJsonLoadBytes) {
            next_top();
            const std::string count = biggest_.entries ? std::to_string(biggest_.entries) + " entries: "
                                      : biggest_.values ? std::to_string(biggest_.values) + " values: "
                                                        : "";
            throw JsonRefusal{biggest_.key.empty() ? "JSON" : biggest_.key,
                              count + "loading this JSON would take about " + mib(facts_.load_bytes) +
                                  ", the limit is " + mib(kMaxJsonLoadBytes)};
        }
        return std::move(facts_);
    }

private:
    struct Level {
        bool array = false;
        bool extra = false;    // inside extras or extensions: tinygltf::Value
        bool capture = false;  // inside the top-level "buffers" or "extensionsRequired": kept
        u64 entry = 0;         // what each element adds (an array of glTF objects)
        std::string where;     // schema path, e.g. "meshes[].primitives" (first levels only)
        std::string key;       // objects: the current member
        size_t count = 0;      // arrays: elements so far
    };
    struct Top {  // a member of the root object, for naming what is too big
        std::string key;
        u64 bytes = 0;
        size_t entries = 0, values = 0;
    };

    void next_top() {
        if (top_.bytes > biggest_.bytes) biggest_ = std::move(top_);
        top_ = Top{};
    }

    bool capturing() const {
        if (levels_.size() == 1)
            return !levels_[0].array && (levels_[0].key == "buffers" || levels_[0].key == "extensionsRequired");
        return levels_.size() > 1 && levels_.back().capture;
    }

    // The path of the value about to start, its first three steps.
    std::string element() const {
        std::string out;
        for (size_t i = 0; i < levels_.size() && i < 3; ++i) {
            const Level& l = levels_[i];
            out += l.array ? "[" + std::to_string(l.count - 1) + "]" : (out.empty() ? "" : ".") + l.key;
        }
        return out.empty() ? "JSON" : out;
    }

    // Accounts for a value starting at the current position; true if it
    // lands inside extras or extensions.
    bool account(bool container, bool string) {
        u64 c = (container ? kDomContainer : 0) + (string ? kString : 0);
        bool extra = false;
        if (levels_.empty()) {
            c += sizeof(json);
        } else {
            Level& p = levels_.back();
            if (p.array) ++p.count;
            extra = p.extra || (!p.array && (p.key == "extras" || p.key == "extensions"));
            c += p.array ? kDomElement + p.entry : kDomMember;
            c += extra ? (p.array ? kExtraElement : kExtraMember) : p.array && !container && !string ? kArrayNumber : 0;
        }
        facts_.load_bytes += c;
        if (levels_.size() == 3 && !levels_[0].array && levels_[1].array && !levels_[2].array) {
            const std::string &array = levels_[0].key, &key = levels_[2].key;
            if (((array == "nodes" && key == "meshes") || (array == "materials" && (key == "technique" || key == "values"))) &&
                facts_.gltf1_properties.size() < 4)
                facts_.gltf1_properties.push_back(array + "[" + std::to_string(levels_[1].count - 1) + "]." + key);
        }
        if (levels_.size() == 1 && !levels_[0].array) {
            next_top();
            top_.key = levels_[0].key;
        }
        if (levels_.size() >= 2) {
            top_.bytes += c;
            ++top_.values;
            top_.entries += levels_.size() == 2 && levels_[1].array;
        }
        return extra;
    }

    void keep(json value) {
        if (levels_.size() == 1) {
            json& top = levels_[0].key == "buffers" ? facts_.buffers : facts_.extensions_required;
            top = std::move(value);
            kept_.assign(1, &top);
            return;
        }
        json& parent = *kept_.back();
        json& slot = levels_.back().array ? (parent.push_back(std::move(value)), parent.back())
                                          : (parent[levels_.back().key] = std::move(value));
        kept_.push_back(&slot);
    }

    bool scalar(json value, bool string = false) {
        if (beyond_ > 0) return true;
        account(false, string);
        if (string && levels_.size() == 2 && !levels_[0].array && levels_[0].key == "asset" && !levels_[1].array) {
            if (levels_[1].key == "version") facts_.version = value.get<std::string>();
            if (levels_[1].key == "minVersion") facts_.min_version = value.get<std::string>();
        }
        if (capturing()) {
            keep(std::move(value));
            kept_.pop_back();
        }
        return true;
    }

    bool open(bool array) {
        // Past the limit only the depth is counted (the file is refused).
        if (levels_.size() == static_cast<size_t>(kMaxJsonDepth) || beyond_ > 0) {
            if (beyond_++ == 0 && deep_at_.empty()) deep_at_ = element();
            facts_.depth = std::max(facts_.depth, kMaxJsonDepth + beyond_);
            return true;
        }
        const bool capture = capturing();
        Level l;
        l.array = array;
        l.extra = account(true, false);
        l.capture = capture;
        if (levels_.size() < kSchemaDepth) {
            if (!levels_.empty()) {
                const Level& p = levels_.back();
                l.where = p.array ? p.where + "[]" : p.where + (p.where.empty() ? "" : ".") + p.key;
            }
            if (array) l.entry = entry_cost(l.where);
        }
        if (capture) keep(array ? json::array() : json::object());
        levels_.push_back(std::move(l));
        facts_.depth = std::max(facts_.depth, static_cast<int>(levels_.size()));
        return true;
    }

    bool close() {
        if (beyond_ > 0) return --beyond_, true;
        if (levels_.back().capture) kept_.pop_back();
        levels_.pop_back();
        return true;
    }

    std::vector<Level> levels_;
    std::vector<json*> kept_;  // the open containers of the kept buffers
    Top top_, biggest_;        // the root's current member, its biggest so far
    int beyond_ = 0;           // levels open past kMaxJsonDepth
    JsonFacts facts_;
    std::string error_, deep_at_;
};

}  // namespace

JsonFacts precheck_json(const char* text, std::size_t size) {
    Precheck p;
    json::sax_parse(text, text + size, &p);
    return p.finish();
}

}  // namespace qr::host
