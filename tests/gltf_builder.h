// Builds small glTF 2.0 files (.gltf with an external or data: buffer, .glb)
// for the loader and bad-input tests.
#pragma once
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "gltf_scene.h"
#include "scene.h"

namespace qr::test {

namespace fs = std::filesystem;
using json = nlohmann::json;

constexpr int kByte = 5120, kUByte = 5121, kShort = 5122, kUShort = 5123, kUInt = 5125, kFloat = 5126;
const double kS = std::sqrt(0.5);  // sin and cos of 45 degrees

// ------------------------------------------------------------ building files

inline std::string base64(const std::vector<unsigned char>& d) {
    static const char* abc = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (size_t i = 0; i < d.size(); i += 3) {
        const uint32_t n = uint32_t{d[i]} << 16 | (i + 1 < d.size() ? uint32_t{d[i + 1]} << 8 : 0) |
                           (i + 2 < d.size() ? uint32_t{d[i + 2]} : 0);
        out += abc[n >> 18 & 63];
        out += abc[n >> 12 & 63];
        out += i + 1 < d.size() ? abc[n >> 6 & 63] : '=';
        out += i + 2 < d.size() ? abc[n & 63] : '=';
    }
    return out;
}

inline void put32(std::vector<unsigned char>& out, uint32_t v) {
    for (int b = 0; b < 4; ++b) out.push_back(static_cast<unsigned char>(v >> (8 * b)));
}

inline void write_bytes(const fs::path& p, const std::vector<unsigned char>& bytes) {
    std::ofstream(p, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

inline void write_text(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// A glTF document plus its single binary buffer.
struct Gltf {
    json doc = {{"asset", {{"version", "2.0"}}},
                {"scene", 0},
                {"scenes", json::array({json{{"nodes", json::array({0})}}})},
                {"nodes", json::array()},
                {"meshes", json::array()},
                {"accessors", json::array()},
                {"bufferViews", json::array()}};
    std::vector<unsigned char> bin;

    int view(const void* data, size_t bytes, size_t stride = 0) {
        while (bin.size() % 4) bin.push_back(0);
        json v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes}};
        if (stride) v["byteStride"] = stride;
        const auto* p = static_cast<const unsigned char*>(data);
        bin.insert(bin.end(), p, p + bytes);
        doc["bufferViews"].push_back(v);
        return static_cast<int>(doc["bufferViews"].size()) - 1;
    }
    int accessor(int view, int component, const char* type, size_t count, size_t offset = 0) {
        doc["accessors"].push_back({{"bufferView", view},
                                    {"componentType", component},
                                    {"type", type},
                                    {"count", count},
                                    {"byteOffset", offset}});
        return static_cast<int>(doc["accessors"].size()) - 1;
    }
    int vec3(const std::vector<float>& xyz) {
        return accessor(view(xyz.data(), xyz.size() * sizeof(float)), kFloat, "VEC3", xyz.size() / 3);
    }
    template <class T>
    int indices(const std::vector<T>& v, int component) {
        return accessor(view(v.data(), v.size() * sizeof(T)), component, "SCALAR", v.size());
    }
    int node(const json& n) {
        doc["nodes"].push_back(n);
        return static_cast<int>(doc["nodes"].size()) - 1;
    }
    int mesh(const json& primitives, const std::string& name = "mesh") {
        doc["meshes"].push_back({{"name", name}, {"primitives", primitives}});
        return static_cast<int>(doc["meshes"].size()) - 1;
    }
    void light(const json& l) {
        doc["extensionsUsed"] = json::array({"KHR_lights_punctual"});
        doc["extensions"]["KHR_lights_punctual"]["lights"].push_back(l);
    }
    json buffer(const std::string& uri) const { return {{"uri", uri}, {"byteLength", bin.size()}}; }

    // .gltf with the buffer as an external file next to it.
    std::string write(const fs::path& path) {
        doc["buffers"] = json::array({buffer(path.stem().string() + ".bin")});
        write_bytes(fs::path(path).replace_extension(".bin"), bin);
        write_text(path, doc.dump(2));
        return path.string();
    }
    // .gltf with the buffer as a data: URI.
    std::string write_embedded(const fs::path& path) {
        doc["buffers"] = json::array({buffer("data:application/octet-stream;base64," + base64(bin))});
        write_text(path, doc.dump());
        return path.string();
    }
    std::vector<unsigned char> glb() {
        doc["buffers"] = json::array({json{{"byteLength", bin.size()}}});
        std::string text = doc.dump();
        while (text.size() % 4) text += ' ';
        std::vector<unsigned char> chunk = bin;
        while (chunk.size() % 4) chunk.push_back(0);
        std::vector<unsigned char> out;
        put32(out, 0x46546C67);
        put32(out, 2);
        put32(out, static_cast<uint32_t>(12 + 8 + text.size() + 8 + chunk.size()));
        put32(out, static_cast<uint32_t>(text.size()));
        put32(out, 0x4E4F534A);
        out.insert(out.end(), text.begin(), text.end());
        put32(out, static_cast<uint32_t>(chunk.size()));
        put32(out, 0x004E4942);
        out.insert(out.end(), chunk.begin(), chunk.end());
        return out;
    }
};

inline json primitive(int position, int indices = -1, int mode = 4) {
    json p = {{"attributes", {{"POSITION", position}}}, {"mode", mode}};
    if (indices >= 0) p["indices"] = indices;
    return p;
}

// Root "scene" -> "tri" with one triangle in the z = 0 plane.
inline Gltf triangle_scene() {
    Gltf g;
    const int pos = g.vec3({0, 0, 0, 1, 0, 0, 0, 1, 0});
    g.mesh(json::array({primitive(pos, g.indices<uint16_t>({0, 1, 2}, kUShort))}), "tri");
    g.node({{"name", "scene"}, {"children", {1}}});
    g.node({{"name", "tri"}, {"mesh", 0}});
    return g;
}

// ------------------------------------------------------------ checks

inline bool has_notice(const qr::host::Scene& s, const std::string& text) {
    return std::find(s.notices.begin(), s.notices.end(), text) != s.notices.end();
}

inline std::string all_notices(const qr::host::Scene& s) {
    std::string out;
    for (const auto& n : s.notices) out += "\n  " + n;
    return out;
}

// The SceneError message of loading a file (checked to be one line), or a
// marker when it loads.
inline std::string load_error(const std::string& path) {
    try {
        qr::host::load_gltf_scene(path);
    } catch (const qr::host::SceneError& e) {
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
        return e.what();
    }
    return "(loaded without error)";
}

}  // namespace qr::test
