// glTF 2.0 -> qr::host::Scene.
//
// tinygltf parses the JSON and loads the buffers; everything we then use
// (indices into arrays, byte ranges, values) is checked here again, because
// tinygltf 2.7 checks few of them. Before tinygltf sees the file we check what
// could make it read or allocate too much: the GLB container, declared buffer
// sizes and external buffer URIs; its file-system callbacks only open the
// buffer files checked here, so it never reads images or anything else.
//
// Debian's libtinygltf-dev ships the implementation compiled into
// libtinygltf.so (CMake target TinyGLTF::TinyGLTF), so this file does NOT
// define TINYGLTF_IMPLEMENTATION / STB_IMAGE_IMPLEMENTATION: doing so would
// define every tinygltf symbol a second time next to the shared library's.
// Images are never read nor decoded: the file-system callbacks hand tinygltf
// a placeholder for an image's file and the image loader callback ignores it.
#include "gltf_scene.h"

#include <tiny_gltf.h>

#include <glm/gtc/constants.hpp>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

#include "json_precheck.h"
#include "qraster/scene.h"

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__,
              "glTF buffers are little-endian; memcpy reads assume the host is too");

namespace qr::host {
namespace {

namespace fs = std::filesystem;
using tinygltf::Model;

// ---------------------------------------------------------------- messages

// Thrown inside the loader; load_gltf_scene adds the path.
struct Bad {
    std::string element, problem;
};

[[noreturn]] void fail(std::string element, std::string problem) { throw Bad{std::move(element), std::move(problem)}; }

template <class I>
std::string at(const std::string& array, I i) {
    return array + "[" + std::to_string(i) + "]";
}

// tinygltf's messages are several lines; ours must be one.
std::string one_line(const std::string& text) {
    std::istringstream in(text);
    std::string out, line;
    while (std::getline(in, line)) {
        while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
        if (line.empty()) continue;
        out += (out.empty() ? "" : "; ") + line;
    }
    return out;
}

size_t utf8_length(const std::string& s, size_t i) {
    const auto byte = [&](size_t k) { return static_cast<unsigned char>(s[k]); };
    const unsigned char c = byte(i);
    const size_t n = c >= 0xC2 && c <= 0xDF ? 2 : c >= 0xE0 && c <= 0xEF ? 3 : c >= 0xF0 && c <= 0xF4 ? 4 : 0;
    if (n == 0 || i + n > s.size()) return 0;
    for (size_t k = 1; k < n; ++k)
        if ((byte(i + k) & 0xC0) != 0x80) return 0;
    return n;
}

// Names and JSON excerpts come from the file: escape control characters and
// bytes that are not UTF-8, so a message cannot drive the terminal.
std::string printable(const std::string& s) {
    static const char* hex = "0123456789abcdef";
    std::string out;
    for (size_t i = 0; i < s.size();) {
        const auto c = static_cast<unsigned char>(s[i]);
        const size_t n = c >= 0x80 ? utf8_length(s, i) : (c >= 0x20 && c != 0x7F ? 1 : 0);
        if (n == 0) {
            out += std::string("\\x") + hex[c >> 4] + hex[c & 15];
            ++i;
        } else {
            out.append(s, i, n);
            i += n;
        }
    }
    return out;
}

std::string num(double v) {
    std::ostringstream o;
    o << v;
    return o.str();
}

std::string vec(glm::dvec3 v) { return "(" + num(v.x) + ", " + num(v.y) + ", " + num(v.z) + ")"; }

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

bool ends_with(const std::string& s, const std::string& end) {
    return s.size() >= end.size() && s.compare(s.size() - end.size(), end.size(), end) == 0;
}

std::string plural(size_t n, const std::string& word) {
    const std::string many = ends_with(word, "ex")   ? word.substr(0, word.size() - 2) + "ices"
                             : ends_with(word, "sh") ? word + "es"
                                                     : word + "s";
    return std::to_string(n) + " " + (n == 1 ? word : many);
}

std::string join(const std::vector<std::string>& parts, const std::string& sep) {
    std::string out;
    for (const auto& p : parts) out += (out.empty() ? "" : sep) + p;
    return out;
}

bool valid(int i, size_t n) { return i >= 0 && static_cast<size_t>(i) < n; }

bool finite(glm::dvec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

bool non_negative(glm::dvec3 v) { return finite(v) && v.x >= 0 && v.y >= 0 && v.z >= 0; }

// ---------------------------------------------------------------- files

// Room for the buffers as base64 data: URIs (4/3 of them) and 8 MiB of JSON.
// Loading a data: URI takes about 5.4 times its text at the peak (our copy
// of the file, the lexer's and the DOM's copies of the string, tinygltf's
// decoding): this keeps the largest file within the contract's 2 GiB.
constexpr std::uint64_t kMaxFileBytes = 4 * kMaxBufferBytes / 3 + (std::uint64_t{8} << 20);

bool read_bytes(const std::string& path, std::uint64_t limit, std::vector<unsigned char>& out, std::string& why) {
    std::error_code ec;
    if (!fs::exists(path, ec)) return why = "no such file", false;
    if (!fs::is_regular_file(path, ec)) return why = "not a regular file", false;
    const std::uintmax_t size = fs::file_size(path, ec);
    if (ec) return why = ec.message(), false;
    if (size > limit)
        return why = std::to_string(size) + " bytes exceeds the limit of " + std::to_string(limit) + " bytes", false;
    out.resize(size);
    std::ifstream in(path, std::ios::binary);
    if (!in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(size)))
        return why = "read error", false;
    return true;
}

std::string folder_of(const std::string& path) {
    const std::string dir = fs::path(path).parent_path().string();
    return dir.empty() ? "." : dir;
}

// ---------------------------------------------------------------- GLB container

constexpr std::uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr std::uint32_t kChunkJson = 0x4E4F534A;
constexpr std::uint32_t kChunkBin = 0x004E4942;

std::uint32_t le32(const unsigned char* p) {
    return std::uint32_t{p[0]} | std::uint32_t{p[1]} << 8 | std::uint32_t{p[2]} << 16 | std::uint32_t{p[3]} << 24;
}

bool is_glb(const std::vector<unsigned char>& b) { return b.size() >= 4 && le32(b.data()) == kGlbMagic; }

struct Glb {
    std::uint32_t json_size = 0;  // the JSON chunk starts at byte 20
    std::uint32_t length = 0;     // the declared total length (bytes after it are ignored)
};

void check_bin_chunk(const std::vector<unsigned char>& b, std::uint32_t pos, std::uint32_t length, Scene& s) {
    if (length - pos < 8)
        fail("GLB chunk 1", "truncated: " + std::to_string(length - pos) + " bytes, a chunk header needs 8");
    const std::uint32_t size = le32(&b[pos]), type = le32(&b[pos + 4]);
    if (type != kChunkBin) fail("GLB chunk 1", "the second chunk is not BIN");
    if (size > length - pos - 8)
        fail("GLB chunk 1", "bad chunk length " + std::to_string(size) + ": only " + std::to_string(length - pos - 8) +
                                " bytes follow its header");
    if (pos + 8 + size < length) s.notices.push_back("GLB: chunks after the BIN chunk ignored");
}

// tinygltf 2.7 does not check the BIN chunk's header against the file end, so
// the whole container is checked here first.
Glb check_glb(const std::vector<unsigned char>& b, Scene& s) {
    if (b.size() < 12) fail("GLB header", "truncated: " + std::to_string(b.size()) + " bytes, the header needs 12");
    const std::uint32_t version = le32(&b[4]), length = le32(&b[8]);
    if (version != 2) fail("GLB header", "version " + std::to_string(version) + " is not supported (only 2)");
    if (length > b.size())
        fail("GLB header", "truncated: the header declares " + std::to_string(length) + " bytes, the file has " +
                               std::to_string(b.size()));
    if (length < b.size())
        s.notices.push_back("GLB: " + plural(b.size() - length, "byte") + " after the declared length ignored");
    if (length < 20) fail("GLB chunk 0", "truncated: no room for the JSON chunk header");
    const std::uint32_t size = le32(&b[12]), type = le32(&b[16]);
    if (type != kChunkJson) fail("GLB chunk 0", "the first chunk is not JSON");
    if (size == 0 || size > length - 20)
        fail("GLB chunk 0", "bad chunk length " + std::to_string(size) + ": " + std::to_string(length - 20) +
                                " bytes follow its header");
    if (20 + size < length) check_bin_chunk(b, 20 + size, length, s);
    return Glb{size, length};
}

// ---------------------------------------------------------------- buffer URIs

// The only files tinygltf may open: canonical paths of the checked buffer URIs.
using Allowed = std::set<std::string>;

unsigned char from_hex(unsigned char c) {
    if (c >= '0' && c <= '9') return static_cast<unsigned char>(c - '0');
    if (c >= 'a' && c <= 'f') return static_cast<unsigned char>(c - 'a' + 10);
    if (c >= 'A' && c <= 'F') return static_cast<unsigned char>(c - 'A' + 10);
    return 0;
}

// Exactly tinygltf's (dlib's) decoding, so we check the name it will open.
std::string url_decode(const std::string& s) {
    std::string out;
    for (size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '+') {
            out += ' ';
        } else if (s[i] == '%' && s.size() > i + 2) {
            out += static_cast<char>(from_hex(static_cast<unsigned char>(s[i + 1])) << 4 |
                                     from_hex(static_cast<unsigned char>(s[i + 2])));
            i += 2;
        } else {
            out += s[i];
        }
    }
    return out;
}

bool has_dotdot(const std::string& name) {
    size_t start = 0;
    while (start <= name.size()) {
        const size_t end = std::min(name.find_first_of("/\\", start), name.size());
        if (name.compare(start, end - start, "..") == 0 && end - start == 2) return true;
        start = end + 1;
    }
    return false;
}

bool inside(const fs::path& p, const fs::path& root) {
    const auto [r, q] = std::mismatch(root.begin(), root.end(), p.begin(), p.end());
    return r == root.end() && q != p.end();
}

// Returns the checked file's canonical path ("" for a data: URI).
std::string check_uri(const std::string& uri, const std::string& element, const std::string& dir, Allowed& allowed) {
    if (uri.rfind("data:", 0) == 0) return "";
    const std::string name = url_decode(uri);
    if (name.empty()) fail(element, "empty uri");
    if (name[0] == '/' || name[0] == '\\' || name.find(':') != std::string::npos)
        fail(element, quoted(uri) +
                          " is an absolute path or has a URI scheme; only relative paths inside the "
                          "scene file's folder are read");
    if (has_dotdot(name))
        fail(element, quoted(uri) + " has a '..' component; only files inside the scene file's folder are read");
    std::error_code ec;
    const fs::path root = fs::weakly_canonical(dir, ec);
    const fs::path full = fs::weakly_canonical(fs::path(dir) / name, ec);
    if (ec || !inside(full, root))
        fail(element, quoted(uri) + " resolves outside the scene file's folder (symbolic link?)");
    allowed.insert(full.string());
    return full.string();
}

// The external file itself, so a missing, short or unreadable one is named
// by its buffer (tinygltf would report it without the element). tinygltf
// needs the file's size to equal byteLength.
void check_file(const std::string& full, const std::string& uri, const nlohmann::json& b, const std::string& element) {
    std::error_code ec;
    if (!fs::exists(full, ec)) fail(element, quoted(uri) + ": no such file");
    if (!fs::is_regular_file(full, ec)) fail(element, quoted(uri) + ": not a regular file");
    const std::uintmax_t size = fs::file_size(full, ec);
    if (ec) fail(element, quoted(uri) + ": " + ec.message());
    const auto len = b.find("byteLength");
    if (len != b.end() && len->is_number_unsigned() && len->get<std::uint64_t>() != size)
        fail(element, quoted(uri) + " has " + plural(size, "byte") + ", byteLength says " + len->dump());
    if (!std::ifstream(full, std::ios::binary)) fail(element, quoted(uri) + ": cannot be opened for reading");
}

void check_buffer(const nlohmann::json& b, const std::string& element, const std::string& dir, Allowed& allowed) {
    if (!b.is_object()) return;  // tinygltf reports malformed structure
    const auto len = b.find("byteLength");
    if (len != b.end() && len->is_number() && !(len->get<double>() <= static_cast<double>(kMaxBufferBytes)))
        fail(element + ".byteLength", len->dump() + " bytes exceeds the limit of 256 MiB");
    const auto uri = b.find("uri");
    if (uri == b.end() || !uri->is_string()) return;
    const std::string full = check_uri(uri->get<std::string>(), element + ".uri", dir, allowed);
    if (!full.empty()) check_file(full, uri->get<std::string>(), b, element + ".uri");
}

// What the extensions the loader does not support change, for the refusal.
const char* extension_meaning(const std::string& ext) {
    if (ext == "KHR_draco_mesh_compression") return "Draco-compressed meshes";
    if (ext == "EXT_meshopt_compression") return "meshoptimizer-compressed buffers";
    if (ext == "KHR_mesh_quantization") return "quantized vertex attributes";
    return nullptr;
}

// glTF 2.0 (3.12): a file must not be loaded by a loader that does not
// support every extension in extensionsRequired. Supported: KHR_lights_punctual.
void check_required_extensions(const nlohmann::json& required) {
    if (!required.is_array()) return;  // absent; tinygltf reports a malformed one
    std::vector<std::string> refused;
    for (const auto& e : required) {
        if (!e.is_string() || e.get<std::string>() == "KHR_lights_punctual") continue;
        const std::string& ext = e.get_ref<const std::string&>();
        const char* meaning = extension_meaning(ext);
        refused.push_back(meaning ? ext + " (" + meaning + ")" : ext);
    }
    if (refused.empty()) return;
    fail("extensionsRequired", join(refused, ", ") + (refused.size() == 1 ? " is" : " are") +
                                   " not supported, and glTF forbids loading a file without an extension it requires");
}

// The major and minor numbers of a glTF version "<major>.<minor>" ({-1, -1} if it is not one).
std::pair<int, int> version_of(const std::string& v) {
    const size_t dot = v.find('.');
    const auto digits = [](const std::string& d) {
        return !d.empty() && d.size() < 6 && d.find_first_not_of("0123456789") == std::string::npos;
    };
    if (dot == std::string::npos || !digits(v.substr(0, dot)) || !digits(v.substr(dot + 1))) return {-1, -1};
    return {std::stoi(v.substr(0, dot)), std::stoi(v.substr(dot + 1))};
}

// glTF 2.0 (asset): a file of another major version is another format
// (glTF 1.0 keeps its objects in dictionaries where 2.0 has arrays, which
// tinygltf would read as a file with nothing in it), and minVersion is the
// least version a loader must support to load it. This loader reads 2.0.
void check_version(const JsonFacts& f) {
    const std::string hint = "; convert it to glTF 2.0 (gltf-pipeline, for one, upgrades glTF 1.0 files)";
    if (!f.version.empty() && version_of(f.version).first != 2)
        fail("asset.version", quoted(f.version) + ": " +
                                  (version_of(f.version).first < 0 ? std::string("not a glTF version")
                                                                   : "glTF " + f.version + " is not supported, only glTF 2.0") +
                                  hint);
    if (!f.min_version.empty() && version_of(f.min_version) != std::pair<int, int>(2, 0))
        fail("asset.minVersion", quoted(f.min_version) + ": the file needs a loader of that glTF version; this one reads glTF 2.0");
}

// The JSON is streamed once here (json_precheck.h) and parsed once, by tinygltf.
Allowed check_json(const char* text, size_t size, const std::string& dir, std::vector<std::string>* gltf1) {
    JsonFacts facts;
    try {
        facts = precheck_json(text, size);
    } catch (const JsonRefusal& r) {
        fail(r.element, one_line(r.problem));  // malformed: the same parser and message tinygltf would give
    }
    check_version(facts);
    check_required_extensions(facts.extensions_required);
    *gltf1 = std::move(facts.gltf1_properties);
    Allowed allowed;
    const nlohmann::json& buffers = facts.buffers;
    if (!buffers.is_array()) return allowed;
    double total = 0;
    for (size_t i = 0; i < buffers.size(); ++i) {
        check_buffer(buffers[i], at("buffers", i), dir, allowed);
        const auto len = buffers[i].is_object() ? buffers[i].find("byteLength") : buffers[i].end();
        if (len != buffers[i].end() && len->is_number()) total += len->get<double>();
    }
    if (total > static_cast<double>(kMaxBufferBytes))
        fail("buffers", std::to_string(std::llround(total)) + " bytes in all exceeds the limit of 256 MiB");
    return allowed;
}

// ---------------------------------------------------------------- tinygltf

std::string canonical_key(const std::string& path) {
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(path, ec);
    return ec ? std::string() : p.string();
}

bool allowed_file(const std::string& path, void* user) {
    return static_cast<const Allowed*>(user)->count(canonical_key(path)) != 0;
}

// tinygltf looks for buffer files and for images' files. Every buffer file
// was checked (check_json: a missing one is refused there), so any other
// path is an image's: "found" without being looked at, so that tinygltf
// reports no missing file for a texture the loader never reads.
bool fs_exists(const std::string&, void*) { return true; }

// The default expands with wordexp(), i.e. runs shell expansion on names from the file.
std::string fs_expand(const std::string& path, void*) { return path; }

// A checked buffer file is read; an image's file is not opened: one
// placeholder byte stands for it, which ignore_image drops.
bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
    if (!allowed_file(path, user)) return out->assign(1, 0), true;
    return read_bytes(path, kMaxBufferBytes, *out, *err);
}

bool fs_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
    return *err = "the loader never writes", false;
}

bool ignore_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
    return true;
}

void add_lines(const std::string& text, Scene& s) {
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
        if (!one_line(line).empty()) s.notices.push_back("tinygltf: " + one_line(line));
}

Model parse_model(const std::vector<unsigned char>& bytes, const std::optional<Glb>& glb, const std::string& dir,
                  const Allowed& allowed, Scene& s) {
    tinygltf::TinyGLTF loader;
    loader.SetFsCallbacks({&fs_exists, &fs_expand, &fs_read, &fs_write, const_cast<Allowed*>(&allowed)});
    loader.SetImageLoader(&ignore_image, nullptr);
    Model m;
    std::string err, warn;
    const bool ok = glb ? loader.LoadBinaryFromMemory(&m, &err, &warn, bytes.data(), glb->length, dir)
                        : loader.LoadASCIIFromString(&m, &err, &warn, reinterpret_cast<const char*>(bytes.data()),
                                                     static_cast<unsigned>(bytes.size()), dir);
    add_lines(warn, s);
    if (!ok) fail("tinygltf", err.empty() ? "loading failed without a message" : one_line(err));
    add_lines(err, s);  // tinygltf reports some problems it tolerates as errors
    return m;
}

// ---------------------------------------------------------------- node hierarchy

int choose_scene(const Model& m, Scene& s) {
    if (m.scenes.empty()) fail("scenes", "the file has no scene");
    const int i = m.defaultScene < 0 ? 0 : m.defaultScene;
    if (!valid(i, m.scenes.size()))
        fail("scene",
             "default scene " + std::to_string(i) + " does not exist (" + plural(m.scenes.size(), "scene") + ")");
    if (m.scenes.size() > 1)
        s.notices.push_back("using scene " + std::to_string(i) + "; " + plural(m.scenes.size() - 1, "other scene") +
                            " ignored");
    return i;
}

void check_node_ref(const Model& m, int g, const std::string& element) {
    if (!valid(g, m.nodes.size()))
        fail(element, "node " + std::to_string(g) + " does not exist (" + plural(m.nodes.size(), "node") + ")");
}

// Depth-first pre-order (so "the first node with X" is the first in hierarchy
// order), with an explicit stack so a deep chain cannot overflow the C++ stack.
// Returns the glTF node index of each Scene node.
std::vector<int> walk_scene(const Model& m, int si, Scene& s) {
    const std::vector<int>& roots = m.scenes[static_cast<size_t>(si)].nodes;
    std::vector<std::pair<int, int>> stack;  // glTF node, parent Scene node
    for (size_t k = roots.size(); k-- > 0;) {
        check_node_ref(m, roots[k], at(at("scenes", si) + ".nodes", k));
        stack.emplace_back(roots[k], -1);
    }
    std::vector<char> seen(m.nodes.size(), 0);
    std::vector<int> gl_of;
    while (!stack.empty()) {
        const auto [g, parent] = stack.back();
        stack.pop_back();
        if (seen[static_cast<size_t>(g)])
            fail(at("nodes", g), "is reached twice in the hierarchy (cycle or shared child)");
        seen[static_cast<size_t>(g)] = 1;
        const tinygltf::Node& n = m.nodes[static_cast<size_t>(g)];
        const int self = static_cast<int>(s.nodes.size());
        s.nodes.push_back(Node{n.name, parent});
        s.nodes.back().gltf_index = g;
        gl_of.push_back(g);
        for (size_t k = n.children.size(); k-- > 0;) {
            check_node_ref(m, n.children[k], at(at("nodes", g) + ".children", k));
            stack.emplace_back(n.children[k], self);
        }
    }
    if (gl_of.size() < m.nodes.size())
        s.notices.push_back(plural(m.nodes.size() - gl_of.size(), "node") + " outside scene " + std::to_string(si) +
                            " ignored");
    return gl_of;
}

bool has_light(const tinygltf::Node& n) { return n.extensions.count("KHR_lights_punctual") != 0; }

// Scene node indices of the first node with a mesh / camera / light, and how
// many there are in all.
struct Roles {
    int mesh = -1, camera = -1, light = -1;
    size_t meshes = 0, cameras = 0, lights = 0;
};

void take(int i, bool has, int& first, size_t& count) {
    if (!has) return;
    if (first < 0) first = i;
    ++count;
}

Roles find_roles(const Model& m, const std::vector<int>& gl_of) {
    Roles r;
    for (size_t i = 0; i < gl_of.size(); ++i) {
        const tinygltf::Node& n = m.nodes[static_cast<size_t>(gl_of[i])];
        take(static_cast<int>(i), n.mesh >= 0, r.mesh, r.meshes);
        take(static_cast<int>(i), n.camera >= 0, r.camera, r.cameras);
        take(static_cast<int>(i), has_light(n), r.light, r.lights);
    }
    return r;
}

// ---------------------------------------------------------------- node transforms

glm::dvec3 read3(const std::vector<double>& v, glm::dvec3 fallback, const std::string& element) {
    if (v.empty()) return fallback;
    if (v.size() != 3) fail(element, "needs 3 numbers, has " + std::to_string(v.size()));
    const glm::dvec3 out(v[0], v[1], v[2]);
    if (!finite(out)) fail(element, "is not finite " + vec(out));
    return out;
}

glm::dquat read_rotation(const std::vector<double>& v, const std::string& element, Scene& s) {
    if (v.empty()) return glm::dquat(1.0, 0.0, 0.0, 0.0);
    if (v.size() != 4) fail(element, "needs 4 numbers, has " + std::to_string(v.size()));
    const glm::dquat q(v[3], v[0], v[1], v[2]);  // glTF stores [x, y, z, w]
    const double len = glm::length(q);
    if (!std::isfinite(len) || len < 1e-6) fail(element, "is not a rotation quaternion (zero or not finite)");
    if (std::abs(len - 1.0) > 1e-3) s.notices.push_back(element + ": quaternion of length " + num(len) + " normalised");
    return q / len;
}

// Frames are rigid; glTF's are not. Each node's world transform W = (L, t)
// (p_scene = L p + t, L composed with every ancestor's scale) is split into
// a rigid frame R (the rotation of L's polar decomposition, L = R S with
// det R = +1) at the world origin t, and what is left, S (symmetric: scale
// and, for det L < 0, a mirror). The frames of the scene graph are the rigid
// ones: the light and the eye are expressed in them as before. The mesh
// node's S is baked into its positions and, as the inverse transpose, into
// its normals (its winding flipped for a mirror); elsewhere S has nothing to
// act on (a point light is its origin, a camera looks down its frame's -Z).
// Where every ancestor is rigid and the node is too (within 1e-6), the file's
// rotation is kept as given, and a mesh node's TRS scale is baked as given.

bool is_rotation(const glm::dmat3& a) {
    const glm::dmat3 e = glm::transpose(a) * a - glm::dmat3(1.0);
    for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r)
            if (std::abs(e[c][r]) > 1e-6) return false;
    return glm::determinant(a) > 0;
}

bool is_unit(glm::dvec3 scale) { return glm::all(glm::lessThanEqual(glm::abs(scale - 1.0), glm::dvec3(1e-6))); }

double frobenius(const glm::dmat3& a) {
    double sum = 0;
    for (int c = 0; c < 3; ++c) sum += glm::dot(a[c], a[c]);
    return std::sqrt(sum);
}

// The rotation R of L = R S (S symmetric; negative definite part for a
// mirror): Newton's iteration for the orthogonal polar factor with Higham's
// Frobenius-norm scaling, quadratic from the first steps for any condition.
glm::dmat3 polar_rotation(const glm::dmat3& l) {
    const double sign = glm::determinant(l) < 0 ? -1.0 : 1.0;
    glm::dmat3 x = l * sign;  // det > 0: the factor is a rotation
    for (int i = 0; i < 100; ++i) {
        const glm::dmat3 inv_t = glm::transpose(glm::inverse(x));
        const double gamma = std::sqrt(frobenius(inv_t) / frobenius(x));
        const glm::dmat3 next = (x * gamma + inv_t / gamma) * 0.5;
        const double change = frobenius(next - x);
        x = next;
        if (change < 1e-15) break;
    }
    return x;
}

// A node's transform to its parent as the file gives it.
struct Local {
    glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
    glm::dmat3 linear{1.0};  // the whole linear part
    glm::dvec3 translation{0.0}, scale{1.0};
    bool rigid = true;  // linear is rotation (within 1e-6)
    bool trs = true;    // linear = rotation * diag(scale)
};

Local from_matrix(const std::vector<double>& v, const std::string& element) {
    if (v.size() != 16) fail(element, "needs 16 numbers, has " + std::to_string(v.size()));
    if (!std::all_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); })) fail(element, "is not finite");
    const glm::dmat4 m = glm::make_mat4(v.data());  // both column-major
    if (std::abs(m[0][3]) > 1e-9 || std::abs(m[1][3]) > 1e-9 || std::abs(m[2][3]) > 1e-9 ||
        std::abs(m[3][3] - 1) > 1e-9)
        fail(element, "is not affine (its last row is not 0 0 0 1)");
    Local out;
    out.linear = glm::dmat3(m);
    out.translation = glm::dvec3(m[3]);
    out.trs = false;
    out.rigid = is_rotation(out.linear);
    if (out.rigid) out.rotation = glm::normalize(glm::quat_cast(out.linear));
    else if (!(std::abs(glm::determinant(out.linear)) > 1e-300)) fail(element, "is singular");
    return out;
}

Local from_trs(const tinygltf::Node& n, const std::string& el, Scene& s) {
    Local out;
    out.rotation = read_rotation(n.rotation, el + ".rotation", s);
    out.translation = read3(n.translation, glm::dvec3(0.0), el + ".translation");
    out.scale = read3(n.scale, glm::dvec3(1.0), el + ".scale");
    out.rigid = is_unit(out.scale);
    if (out.rigid) out.scale = glm::dvec3(1.0);
    else if (out.scale.x * out.scale.y * out.scale.z == 0) fail(el + ".scale", "has a zero component " + vec(out.scale));
    out.linear = glm::mat3_cast(out.rotation) * glm::dmat3(glm::dvec3(out.scale.x, 0, 0), glm::dvec3(0, out.scale.y, 0),
                                                          glm::dvec3(0, 0, out.scale.z));
    return out;
}

// Sets every Scene node's rigid transform to its parent; returns each node's
// S, to bake into the mesh of a mesh node.
std::vector<glm::dmat3> set_transforms(const Model& m, const std::vector<int>& gl_of, const Roles& roles, Scene& s) {
    struct World {
        glm::dmat3 linear{1.0}, rotation{1.0};  // L, and its rigid part R
        glm::dvec3 origin{0.0};
        bool rigid = true;  // L == R: every transform up to here rigid
    };
    std::vector<World> world(gl_of.size());
    std::vector<glm::dmat3> bake(gl_of.size(), glm::dmat3(1.0));
    for (size_t i = 0; i < gl_of.size(); ++i) {
        const tinygltf::Node& n = m.nodes[static_cast<size_t>(gl_of[i])];
        const std::string el = at("nodes", gl_of[i]);
        const int self = static_cast<int>(i);
        if (!n.matrix.empty() && !(n.rotation.empty() && n.scale.empty() && n.translation.empty()))
            fail(el, "has both matrix and translation/rotation/scale");
        const Local local = n.matrix.empty() ? from_trs(n, el, s) : from_matrix(n.matrix, el + ".matrix");
        const int parent = s.nodes[i].parent;
        const World up = parent < 0 ? World{} : world[static_cast<size_t>(parent)];
        World& w = world[i];
        w.linear = up.linear * local.linear;
        w.origin = up.linear * local.translation + up.origin;
        w.rigid = up.rigid && local.rigid;
        Node& out = s.nodes[i];
        glm::dmat3 rest(1.0);  // S of this node
        if (up.rigid && (local.rigid || local.trs)) {
            // The file's rotation and translation as given; a TRS scale is S.
            out.rotation = local.rotation;
            out.translation = local.translation;
            w.rotation = up.rotation * glm::mat3_cast(local.rotation);
            rest = glm::dmat3(glm::dvec3(local.scale.x, 0, 0), glm::dvec3(0, local.scale.y, 0),
                              glm::dvec3(0, 0, local.scale.z));
        } else {
            w.rotation = polar_rotation(w.linear);
            const glm::dmat3 to_parent = glm::transpose(up.rotation) * w.rotation;
            out.rotation = glm::normalize(glm::quat_cast(to_parent));
            out.translation = glm::transpose(up.rotation) * (w.origin - up.origin);
            rest = glm::transpose(w.rotation) * w.linear;
        }
        if (w.rigid) continue;
        bake[i] = rest;  // a mesh node's mesh is drawn with it baked in
        if (n.mesh >= 0) continue;
        if (self == roles.camera) {
            s.notices.push_back(el + " " + quoted(n.name) +
                                ": the camera node's scale is ignored (the camera looks down -Z of its rigid frame)");
        } else if (n.children.empty() && !local.rigid) {
            s.notices.push_back(el + " " + quoted(n.name) + ": " +
                                (local.trs ? "scale " + vec(local.scale) : std::string("its non-rigid matrix")) +
                                " ignored (nothing rendered depends on it)");
        }
    }
    return bake;
}

// ---------------------------------------------------------------- accessors

// Where the elements of an accessor are, after checking every byte is inside
// its buffer.
struct Elements {
    const unsigned char* base = nullptr;
    size_t stride = 0, count = 0;
    const unsigned char* operator[](size_t i) const { return base + i * stride; }
};

const tinygltf::Accessor& accessor(const Model& m, int a, const std::string& user) {
    if (!valid(a, m.accessors.size()))
        fail(user,
             "accessor " + std::to_string(a) + " does not exist (" + plural(m.accessors.size(), "accessor") + ")");
    return m.accessors[static_cast<size_t>(a)];
}

const tinygltf::BufferView& buffer_view(const Model& m, int v) {
    const std::string el = at("bufferViews", v);
    const tinygltf::BufferView& view = m.bufferViews[static_cast<size_t>(v)];
    if (!valid(view.buffer, m.buffers.size()))
        fail(el + ".buffer",
             "buffer " + std::to_string(view.buffer) + " does not exist (" + plural(m.buffers.size(), "buffer") + ")");
    const size_t have = m.buffers[static_cast<size_t>(view.buffer)].data.size();
    if (view.byteOffset > have || view.byteLength > have - view.byteOffset)
        fail(el, "byteOffset " + std::to_string(view.byteOffset) + " + byteLength " + std::to_string(view.byteLength) +
                     " overruns buffers[" + std::to_string(view.buffer) + "] (" + plural(have, "byte") + ")");
    return view;
}

Elements locate(const Model& m, int a, size_t elem_size) {
    const tinygltf::Accessor& acc = m.accessors[static_cast<size_t>(a)];
    const std::string el = at("accessors", a);
    if (acc.sparse.isSparse) fail(el, "sparse accessors are not supported");
    if (acc.bufferView < 0) fail(el, "has no bufferView (all-zero accessors are not supported)");
    if (!valid(acc.bufferView, m.bufferViews.size()))
        fail(el + ".bufferView", "bufferView " + std::to_string(acc.bufferView) + " does not exist (" +
                                     plural(m.bufferViews.size(), "bufferView") + ")");
    const tinygltf::BufferView& view = buffer_view(m, acc.bufferView);
    const size_t stride = view.byteStride ? view.byteStride : elem_size;
    if (stride < elem_size)
        fail(at("bufferViews", acc.bufferView) + ".byteStride",
             "stride " + std::to_string(stride) + " is smaller than the " + std::to_string(elem_size) +
                 "-byte elements of " + el);
    const size_t room = view.byteLength;
    if (acc.count > 0 && (acc.byteOffset > room || elem_size > room - acc.byteOffset ||
                          acc.count - 1 > (room - acc.byteOffset - elem_size) / stride))
        fail(el, plural(acc.count, "element") + " of " + std::to_string(elem_size) + " bytes, stride " +
                     std::to_string(stride) + ", from byteOffset " + std::to_string(acc.byteOffset) +
                     " overrun bufferViews[" + std::to_string(acc.bufferView) + "] (" + plural(room, "byte") + ")");
    const unsigned char* data = m.buffers[static_cast<size_t>(view.buffer)].data.data();
    return Elements{data + view.byteOffset + acc.byteOffset, stride, acc.count};
}

std::string component_name(int c) {
    switch (c) {
        case TINYGLTF_COMPONENT_TYPE_BYTE: return "BYTE";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return "UNSIGNED_BYTE";
        case TINYGLTF_COMPONENT_TYPE_SHORT: return "SHORT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return "UNSIGNED_SHORT";
        case TINYGLTF_COMPONENT_TYPE_INT: return "INT";
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return "UNSIGNED_INT";
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return "FLOAT";
        case TINYGLTF_COMPONENT_TYPE_DOUBLE: return "DOUBLE";
        default: return "component type " + std::to_string(c);
    }
}

std::string type_name(int t) {
    switch (t) {
        case TINYGLTF_TYPE_SCALAR: return "SCALAR";
        case TINYGLTF_TYPE_VEC2: return "VEC2";
        case TINYGLTF_TYPE_VEC3: return "VEC3";
        case TINYGLTF_TYPE_VEC4: return "VEC4";
        case TINYGLTF_TYPE_MAT2: return "MAT2";
        case TINYGLTF_TYPE_MAT3: return "MAT3";
        case TINYGLTF_TYPE_MAT4: return "MAT4";
        default: return "type " + std::to_string(t);
    }
}

std::vector<glm::dvec3> read_vec3(const Model& m, int a, const std::string& user) {
    const tinygltf::Accessor& acc = accessor(m, a, user);
    const std::string el = at("accessors", a);
    if (acc.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || acc.type != TINYGLTF_TYPE_VEC3)
        fail(user, el + " must be FLOAT VEC3, not " + component_name(acc.componentType) + " " + type_name(acc.type));
    const Elements e = locate(m, a, 3 * sizeof(float));
    std::vector<glm::dvec3> out(e.count);
    for (size_t i = 0; i < e.count; ++i) {
        float f[3];
        std::memcpy(f, e[i], sizeof f);  // may be unaligned
        out[i] = glm::dvec3(f[0], f[1], f[2]);
        if (!finite(out[i])) fail(user, el + " element " + std::to_string(i) + " is not finite " + vec(out[i]));
    }
    return out;
}

size_t index_size(int component_type) {
    switch (component_type) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: return 4;
        default: return 0;
    }
}

std::uint32_t load_index(const unsigned char* p, size_t size) {
    std::uint32_t v = 0;
    for (size_t b = 0; b < size; ++b) v |= std::uint32_t{p[b]} << (8 * b);
    return v;
}

// Non-indexed primitives get 0, 1, 2, ...
std::vector<std::uint32_t> read_indices(const Model& m, int a, size_t vertices, const std::string& user) {
    std::vector<std::uint32_t> out;
    if (a < 0) {
        for (size_t i = 0; i < vertices; ++i) out.push_back(static_cast<std::uint32_t>(i));
        return out;
    }
    const tinygltf::Accessor& acc = accessor(m, a, user);
    const std::string el = at("accessors", a);
    const size_t size = index_size(acc.componentType);
    if (size == 0)
        fail(user, el + " has component type " + component_name(acc.componentType) +
                       "; indices must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
    if (acc.type != TINYGLTF_TYPE_SCALAR) fail(user, el + " must be SCALAR, not " + type_name(acc.type));
    const Elements e = locate(m, a, size);
    out.resize(e.count);
    for (size_t i = 0; i < e.count; ++i) {
        out[i] = load_index(e[i], size);
        if (out[i] >= vertices)
            fail(user, "index " + std::to_string(out[i]) + " out of range (" + plural(vertices, "vertex") + ")");
    }
    return out;
}

// ---------------------------------------------------------------- primitives

void check_mode(int mode, const std::string& where) {
    static const char* const names[] = {"POINTS", "LINES", "LINE_LOOP", "LINE_STRIP"};
    if (mode >= 0 && mode <= 3)
        fail(where, std::string("mode ") + names[mode] + " (" + std::to_string(mode) +
                        ") is not supported: only TRIANGLES, TRIANGLE_STRIP and TRIANGLE_FAN");
    if (mode < 0 || mode > 6) fail(where, "mode " + std::to_string(mode) + " is not a glTF primitive mode");
}

// Orders as in the glTF spec (3.7.2.1), which keeps every triangle of a strip
// or fan counter-clockwise when the first one is.
std::vector<std::uint32_t> to_triangles(const std::vector<std::uint32_t>& v, int mode, const std::string& where) {
    const size_t n = v.size();
    if (mode == TINYGLTF_MODE_TRIANGLES) {
        if (n % 3 != 0) fail(where, plural(n, "index") + " do not form whole triangles (not a multiple of 3)");
        return v;
    }
    if (n == 1 || n == 2) fail(where, "a triangle strip or fan needs at least 3 indices, it has " + std::to_string(n));
    std::vector<std::uint32_t> out;
    for (size_t i = 0; i + 2 < n; ++i) {
        if (mode == TINYGLTF_MODE_TRIANGLE_FAN)
            out.insert(out.end(), {v[i + 1], v[i + 2], v[0]});
        else if (i % 2 == 0)
            out.insert(out.end(), {v[i], v[i + 1], v[i + 2]});
        else
            out.insert(out.end(), {v[i], v[i + 2], v[i + 1]});
    }
    return out;
}

// The merged primitives before baking and clean-up.
struct RawMesh {
    std::vector<glm::dvec3> positions, normals;
    std::vector<char> smooth;  // 1 = the file gives no usable normal: compute one
    std::vector<std::uint32_t> indices;
    size_t primitives_without_normals = 0, zero_normals = 0, double_sided = 0;
    std::set<std::string> ignored_attributes;
    bool morph_targets = false;
};

// A normal this short is no direction (glTF normals are unit length).
constexpr double kZeroNormal = 1e-6;

void read_normals(const Model& m, const tinygltf::Primitive& p, size_t count, const std::string& where, RawMesh& r) {
    const auto it = p.attributes.find("NORMAL");
    if (it == p.attributes.end()) {
        r.normals.insert(r.normals.end(), count, glm::dvec3(0.0));
        r.smooth.insert(r.smooth.end(), count, 1);
        ++r.primitives_without_normals;
        return;
    }
    const std::vector<glm::dvec3> n = read_vec3(m, it->second, where + ".attributes.NORMAL");
    if (n.size() != count)
        fail(where + ".attributes.NORMAL", plural(n.size(), "normal") + " for " + plural(count, "position"));
    for (const glm::dvec3& v : n) {
        const bool zero = glm::length(v) < kZeroNormal;
        r.normals.push_back(v);
        r.smooth.push_back(zero ? 1 : 0);
        r.zero_normals += zero;
    }
}

// A primitive whose material is doubleSided is drawn from both sides: its
// triangles once more, reversed, on copies of its vertices with the normals
// flipped, so from behind the copy faces the eye with its normal towards it.
bool double_sided(const Model& m, const tinygltf::Primitive& p) {
    return valid(p.material, m.materials.size()) && m.materials[static_cast<size_t>(p.material)].doubleSided;
}

void append_primitive(const Model& m, int mi, size_t k, RawMesh& r) {
    const tinygltf::Primitive& p = m.meshes[static_cast<size_t>(mi)].primitives[k];
    const std::string where = at(at("meshes", mi) + ".primitives", k);
    check_mode(p.mode, where);
    const auto pos = p.attributes.find("POSITION");
    if (pos == p.attributes.end()) fail(where + ".attributes", "has no POSITION");
    const std::vector<glm::dvec3> positions = read_vec3(m, pos->second, where + ".attributes.POSITION");
    if (r.positions.size() + positions.size() > UINT32_MAX) fail(where, "too many vertices for 32-bit indices");
    const auto base = static_cast<std::uint32_t>(r.positions.size());
    for (std::uint32_t i :
         to_triangles(read_indices(m, p.indices, positions.size(), where + ".indices"), p.mode, where))
        r.indices.push_back(base + i);
    read_normals(m, p, positions.size(), where, r);
    r.positions.insert(r.positions.end(), positions.begin(), positions.end());
    if (double_sided(m, p)) {
        const auto n = static_cast<std::uint32_t>(positions.size()), back = base + n;
        r.positions.insert(r.positions.end(), positions.begin(), positions.end());
        for (std::uint32_t i = 0; i < n; ++i) {
            r.normals.push_back(-r.normals[base + i]);
            r.smooth.push_back(r.smooth[base + i]);  // computed ones come out flipped from the reversed faces
        }
        std::vector<std::uint32_t> tri;
        for (size_t t = r.indices.size(); t-- > 0 && r.indices[t] >= base;) tri.push_back(r.indices[t]);
        // tri holds this primitive's indices in reverse order: as triangles
        // that is every triangle reversed (c b a), in reverse order.
        for (std::uint32_t i : tri) r.indices.push_back(i - base + back);
        ++r.double_sided;
    }
    for (const auto& attribute : p.attributes)
        if (attribute.first != "POSITION" && attribute.first != "NORMAL") r.ignored_attributes.insert(attribute.first);
    r.morph_targets |= !p.targets.empty();
}

// ---------------------------------------------------------------- mesh clean-up

// Positions by a, normals by its inverse transpose (renormalised later).
void bake(RawMesh& r, const glm::dmat3& a) {
    if (a == glm::dmat3(1.0)) return;
    const glm::dmat3 n = glm::inverseTranspose(a);
    for (glm::dvec3& p : r.positions) p = a * p;
    for (glm::dvec3& v : r.normals) v = n * v;
    if (glm::determinant(a) < 0)  // a mirror: keep counter-clockwise = front
        for (size_t t = 0; t + 2 < r.indices.size(); t += 3) std::swap(r.indices[t + 1], r.indices[t + 2]);
}

glm::dvec3 face_normal(const RawMesh& r, size_t t) {  // length = twice the area
    const glm::dvec3& a = r.positions[r.indices[t]];
    return glm::cross(r.positions[r.indices[t + 1]] - a, r.positions[r.indices[t + 2]] - a);
}

size_t drop_degenerate(RawMesh& r) {
    glm::dvec3 lo(INFINITY), hi(-INFINITY);
    for (std::uint32_t i : r.indices) lo = glm::min(lo, r.positions[i]), hi = glm::max(hi, r.positions[i]);
    const double diag = r.indices.empty() ? 0.0 : glm::length(hi - lo);
    // Relative to the mesh size: far below what the fixed-point core resolves.
    const double eps = 1e-12 * diag * diag;
    std::vector<std::uint32_t> kept;
    for (size_t t = 0; t + 2 < r.indices.size(); t += 3)
        if (glm::length(face_normal(r, t)) > eps)
            kept.insert(kept.end(), r.indices.begin() + t, r.indices.begin() + t + 3);
    const size_t dropped = (r.indices.size() - kept.size()) / 3;
    r.indices = std::move(kept);
    return dropped;
}

// Area-weighted smooth normals where the file gives none; file normals are
// renormalised (scale baking and float storage leave them off unit length).
void finish_normals(RawMesh& r) {
    std::vector<glm::dvec3> sum(r.positions.size(), glm::dvec3(0.0));
    for (size_t t = 0; t + 2 < r.indices.size(); t += 3) {
        const glm::dvec3 n = face_normal(r, t);
        for (size_t c = 0; c < 3; ++c) sum[r.indices[t + c]] += n;
    }
    for (size_t v = 0; v < r.positions.size(); ++v) {
        const glm::dvec3 n = r.smooth[v] ? sum[v] : r.normals[v];
        const double len = glm::length(n);
        // Zero only for a vertex no triangle uses (or whose faces cancel): any
        // unit normal will do.
        r.normals[v] = len > 0 ? n / len : glm::dvec3(0.0, 0.0, 1.0);
    }
}

void note_mesh(const RawMesh& r, const std::string& el, size_t dropped, Scene& s) {
    if (r.primitives_without_normals)
        s.notices.push_back(el + ": " + plural(r.primitives_without_normals, "primitive") +
                            " without NORMAL: computed smooth area-weighted normals");
    if (r.zero_normals)
        s.notices.push_back(el + ": " + plural(r.zero_normals, "zero-length normal") +
                            " replaced by computed smooth normals");
    if (dropped) s.notices.push_back(el + ": dropped " + plural(dropped, "degenerate (zero-area) triangle"));
    if (r.double_sided)
        s.notices.push_back(el + ": " + plural(r.double_sided, "double-sided primitive") +
                            " drawn from both sides (a reversed copy, its normals flipped)");
    if (!r.ignored_attributes.empty())
        s.notices.push_back(el + ": ignored vertex attributes: " +
                            join({r.ignored_attributes.begin(), r.ignored_attributes.end()}, ", "));
    if (r.morph_targets) s.notices.push_back(el + ": morph targets ignored");
}

// The merged mesh's size from the accessors' counts, refused before anything
// is read or allocated: primitives may share one accessor, so a small file
// can describe a mesh of any size.
void check_totals(const Model& m, int mi, const std::string& el) {
    const std::vector<tinygltf::Primitive>& prims = m.meshes[static_cast<size_t>(mi)].primitives;
    std::uint64_t vertices = 0, indices = 0;
    bool twice = false;
    for (size_t k = 0; k < prims.size(); ++k) {
        const tinygltf::Primitive& p = prims[k];
        const auto pos = p.attributes.find("POSITION");
        if (pos == p.attributes.end() || !valid(pos->second, m.accessors.size())) continue;  // refused when read
        const std::uint64_t v = m.accessors[static_cast<size_t>(pos->second)].count;
        const std::uint64_t n = valid(p.indices, m.accessors.size()) ? m.accessors[static_cast<size_t>(p.indices)].count : v;
        const std::uint64_t copies = double_sided(m, p) ? 2 : 1;
        twice |= copies == 2;
        vertices += copies * v;
        indices += copies * (p.mode == TINYGLTF_MODE_TRIANGLE_STRIP || p.mode == TINYGLTF_MODE_TRIANGLE_FAN ? 3 * (n > 2 ? n - 2 : 0) : n);
    }
    const std::string in = " in " + plural(prims.size(), "primitive") +
                           (twice ? " (double-sided ones twice: their back faces are a reversed copy)" : "");
    if (vertices > kMaxLoadVertices)
        fail(el, plural(vertices, "vertex") + in + ": at most " + std::to_string(kMaxLoadVertices) + " (four batches of " +
                     std::to_string(kMaxMeshVertices) + ", the core's 16-bit indices)");
    if (indices > 3 * kMaxMeshTriangles)
        fail(el, plural(indices / 3, "triangle") + in + ": the limit is " + std::to_string(kMaxMeshTriangles));
}

// notes: whether its notices are added (a mesh two nodes instance under
// different scales is read once for each, its notices said once).
Mesh load_mesh(const Model& m, int mi, const glm::dmat3& linear, Scene& s, bool notes = true) {
    const std::string el = at("meshes", mi);
    const tinygltf::Mesh& mesh = m.meshes[static_cast<size_t>(mi)];
    if (mesh.primitives.empty()) fail(el, "has no primitives");
    check_totals(m, mi, el);
    RawMesh r;
    for (size_t k = 0; k < mesh.primitives.size(); ++k) append_primitive(m, mi, k, r);
    bake(r, linear);
    const size_t dropped = drop_degenerate(r);
    if (r.indices.empty())
        fail(el, dropped ? "no triangles left after dropping " + plural(dropped, "degenerate triangle")
                         : "has no triangles");
    finish_normals(r);
    if (!notes) return Mesh{std::move(r.positions), std::move(r.normals), std::move(r.indices)};
    note_mesh(r, el, dropped, s);
    if (r.positions.size() > kMaxMeshVertices)
        s.notices.push_back(el + ": " + plural(r.positions.size(), "vertex") + ": drawn as batches of at most " +
                            std::to_string(kMaxMeshVertices) + " (the core's 16-bit indices; a vertex on a batch border is copied)");
    return Mesh{std::move(r.positions), std::move(r.normals), std::move(r.indices)};
}

void check_mesh_ref(const Model& m, int g) {
    const tinygltf::Node& n = m.nodes[static_cast<size_t>(g)];
    if (!valid(n.mesh, m.meshes.size()))
        fail(at("nodes", g) + ".mesh",
             "mesh " + std::to_string(n.mesh) + " does not exist (" + plural(m.meshes.size(), "mesh") + ")");
}

// Every node of the scene with a mesh is drawn (at most kMaxMeshes, the
// core's objects); the first in hierarchy order is Scene::mesh_node.
std::vector<int> mesh_nodes(const Model& m, const std::vector<int>& gl_of, const Roles& roles, int si) {
    if (roles.mesh < 0) fail(at("scenes", si), "no node of the scene has a mesh");
    std::vector<int> out;
    for (size_t i = 0; i < gl_of.size(); ++i)
        if (m.nodes[static_cast<size_t>(gl_of[i])].mesh >= 0) {
            check_mesh_ref(m, gl_of[i]);
            out.push_back(static_cast<int>(i));
        }
    if (out.size() > static_cast<size_t>(qr::kMaxMeshes))
        fail(at("scenes", si), plural(out.size(), "mesh node") + ": the core draws at most " +
                                   std::to_string(qr::kMaxMeshes) + " objects");
    return out;
}

// ---------------------------------------------------------------- material

double phong_number(const tinygltf::Value& phong, const char* key, double fallback, const std::string& el) {
    if (!phong.Has(key)) return fallback;
    const tinygltf::Value& v = phong.Get(key);
    if (!v.IsNumber()) fail(el + "." + key, "is not a number");
    return v.GetNumberAsDouble();
}

glm::dvec3 phong_color(const tinygltf::Value& phong, const char* key, glm::dvec3 fallback, const std::string& el) {
    if (!phong.Has(key)) return fallback;
    const tinygltf::Value& v = phong.Get(key);
    const std::string field = el + "." + key;
    if (!v.IsArray() || v.ArrayLen() != 3) fail(field, "is not an array of 3 numbers");
    glm::dvec3 c;
    for (int i = 0; i < 3; ++i) {
        if (!v.Get(i).IsNumber()) fail(field, "is not an array of 3 numbers");
        c[i] = v.Get(i).GetNumberAsDouble();
    }
    if (!non_negative(c)) fail(field, "colour " + vec(c) + " must be finite and >= 0");
    return c;
}

void check_coefficient(double k, const std::string& field) {
    if (!std::isfinite(k) || k < 0) fail(field, num(k) + " must be finite and >= 0");
}

void read_phong(const tinygltf::Value& phong, const std::string& el, Material& out, Scene& s) {
    if (!phong.IsObject()) fail(el, "is not an object");
    out.ka = phong_number(phong, "ka", out.ka, el);
    out.kd = phong_number(phong, "kd", out.kd, el);
    out.ks = phong_number(phong, "ks", out.ks, el);
    out.shininess = phong_number(phong, "shininess", out.shininess, el);
    check_coefficient(out.ka, el + ".ka");
    check_coefficient(out.kd, el + ".kd");
    check_coefficient(out.ks, el + ".ks");
    if (!(out.shininess >= 1 && out.shininess <= 10000))
        fail(el + ".shininess", num(out.shininess) + " is not in [1, 10000]");
    out.Ca = phong_color(phong, "ambient", out.Ca, el);
    out.Cs = phong_color(phong, "specular", out.Cs, el);
    if (phong.Has("specular_behind")) {
        const tinygltf::Value& v = phong.Get("specular_behind");
        if (!v.IsBool()) fail(el + ".specular_behind", "is not true or false");
        out.specular_behind = v.Get<bool>();
    }
    static const std::set<std::string> known = {"ka", "kd", "ks", "shininess", "ambient", "specular", "specular_behind"};
    for (const std::string& key : phong.Keys())
        if (!known.count(key)) s.notices.push_back(el + "." + key + ": unknown field ignored");
}

glm::dvec3 base_color(const tinygltf::Material& mat, const std::string& el) {
    const std::vector<double>& f = mat.pbrMetallicRoughness.baseColorFactor;
    const std::string field = el + ".pbrMetallicRoughness.baseColorFactor";
    if (f.empty()) return glm::dvec3(1.0);
    if (f.size() != 4) fail(field, "needs 4 numbers, has " + std::to_string(f.size()));
    const glm::dvec3 c(f[0], f[1], f[2]);
    if (!non_negative(c)) fail(field, "colour " + vec(c) + " must be finite and >= 0");
    return c;
}

bool has_texture(const tinygltf::Material& mat) {
    return mat.pbrMetallicRoughness.baseColorTexture.index >= 0 ||
           mat.pbrMetallicRoughness.metallicRoughnessTexture.index >= 0 || mat.normalTexture.index >= 0 ||
           mat.occlusionTexture.index >= 0 || mat.emissiveTexture.index >= 0;
}

void note_material(const tinygltf::Material& mat, const std::string& el, Scene& s) {
    std::vector<std::string> parts;
    if (has_texture(mat)) parts.push_back("textures");
    if (mat.alphaMode != "OPAQUE") parts.push_back("alphaMode " + mat.alphaMode);
    if (std::any_of(mat.emissiveFactor.begin(), mat.emissiveFactor.end(), [](double e) { return e != 0; }))
        parts.push_back("emissiveFactor");
    for (const auto& ext : mat.extensions) parts.push_back("extension " + ext.first);
    if (!parts.empty()) s.notices.push_back(el + ": ignored " + join(parts, ", "));
}

void note_other_materials(const tinygltf::Mesh& mesh, const std::string& el, Scene& s) {
    const int first = mesh.primitives[0].material;
    const size_t others =
        static_cast<size_t>(std::count_if(mesh.primitives.begin(), mesh.primitives.end(),
                                          [&](const tinygltf::Primitive& p) { return p.material != first; }));
    if (others)
        s.notices.push_back(el + ": " + plural(others, "primitive") +
                            " with another material drawn with that of primitive 0");
}

// The Phong coefficients a material without extras.phong gets, as a notice says them.
std::string default_phong() {
    const Material d;
    return "the default Phong coefficients (ka " + num(d.ka) + ", kd " + num(d.kd) + ", ks " + num(d.ks) +
           ", shininess " + num(d.shininess) + ")";
}

Material read_material(const Model& m, int mi, Scene& s) {
    const tinygltf::Mesh& mesh = m.meshes[static_cast<size_t>(mi)];
    const std::string prim = at(at("meshes", mi) + ".primitives", 0);
    note_other_materials(mesh, at("meshes", mi), s);
    Material out;  // the seed's Phong defaults
    const int i = mesh.primitives[0].material;
    if (i < 0) {
        out.Ca = out.Cd = glm::dvec3(1.0);
        s.notices.push_back(prim + " has no material: glTF's default (white) with " + default_phong());
    } else {
        if (!valid(i, m.materials.size()))
            fail(prim + ".material",
                 "material " + std::to_string(i) + " does not exist (" + plural(m.materials.size(), "material") + ")");
        const tinygltf::Material& mat = m.materials[static_cast<size_t>(i)];
        const std::string el = at("materials", i);
        out.Cd = base_color(mat, el);
        if (mat.extras.IsObject() && mat.extras.Has("phong")) {
            read_phong(mat.extras.Get("phong"), el + ".extras.phong", out, s);
        } else {
            out.Ca = out.Cd;
            s.notices.push_back(el + ": no extras.phong: " + default_phong() + ", ambient colour = base colour");
        }
        note_material(mat, el, s);
    }
    return out;
}

// ---------------------------------------------------------------- camera

// Every object's bounding sphere in the scene frame: about the bounding-box
// centre of all their vertices, through the farthest one.
struct Sphere {
    glm::dvec3 centre;
    double radius = 0;
};

Sphere bounding_sphere(const Scene& s) {
    std::vector<glm::dvec3> points;
    for (const ObjectRef& o : objects(s)) {
        const glm::dmat4 to_scene = node_to_scene(s, o.node);
        for (std::uint32_t i : o.mesh.indices) points.push_back(glm::dvec3(to_scene * glm::dvec4(o.mesh.positions[i], 1.0)));
    }
    glm::dvec3 lo(INFINITY), hi(-INFINITY);
    for (const glm::dvec3& p : points) lo = glm::min(lo, p), hi = glm::max(hi, p);
    Sphere b{(lo + hi) * 0.5, 0.0};
    for (const glm::dvec3& p : points) b.radius = std::max(b.radius, glm::distance(b.centre, p));
    return b;
}

std::string fixed2(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.2f", v);
    return b;
}

// Frames the mesh's bounding sphere from +Z, looking along -Z, in a vertical
// field of view of 0.5 rad with 10% margin on the narrower side of the image
// (width / height = aspect): a tall panel is framed by its width.
void default_camera(Scene& s, double aspect) {
    const Sphere b = bounding_sphere(s);
    const double yfov = 0.5;
    const double half = std::min(yfov / 2, std::atan(std::tan(yfov / 2) * aspect));
    const double distance = 1.1 * b.radius / std::sin(half);
    Node cam;
    cam.name = "camera";
    cam.translation = b.centre + glm::dvec3(0.0, 0.0, distance);
    s.nodes.push_back(cam);
    s.camera = Camera{static_cast<int>(s.nodes.size()) - 1, yfov, 0.5 * (distance - b.radius)};
    s.notices.push_back("no camera: using a default camera framing the mesh (from +Z, " + num(distance) +
                        " units from its centre, fitting an image " + fixed2(aspect) + " times as wide as tall)");
}

void set_camera(const Model& m, const std::vector<int>& gl_of, const Roles& roles, double aspect, Scene& s) {
    if (roles.camera < 0) return default_camera(s, aspect);
    const int g = gl_of[static_cast<size_t>(roles.camera)];
    const tinygltf::Node& n = m.nodes[static_cast<size_t>(g)];
    if (!valid(n.camera, m.cameras.size()))
        fail(at("nodes", g) + ".camera",
             "camera " + std::to_string(n.camera) + " does not exist (" + plural(m.cameras.size(), "camera") + ")");
    const tinygltf::Camera& cam = m.cameras[static_cast<size_t>(n.camera)];
    const std::string el = at("cameras", n.camera);
    if (cam.type == "orthographic")
        fail(el, "orthographic camera (node " + quoted(n.name) + ") is not supported: perspective only");
    if (cam.type != "perspective") fail(el + ".type", quoted(cam.type) + " is not supported: perspective only");
    const double yfov = cam.perspective.yfov, znear = cam.perspective.znear;
    if (!(yfov > 0 && yfov < glm::pi<double>()))
        fail(el + ".perspective.yfov", num(yfov) + " is not in (0, pi) radians");
    if (!(znear > 0 && std::isfinite(znear))) fail(el + ".perspective.znear", num(znear) + " must be finite and > 0");
    s.camera = Camera{roles.camera, yfov, znear};
    if (roles.cameras > 1 || m.cameras.size() > 1)
        s.notices.push_back("using " + el + " of node " + quoted(n.name) + "; " +
                            plural(roles.cameras - 1, "other camera node") + " ignored (the file has " +
                            plural(m.cameras.size(), "camera") + ")");
}

// ---------------------------------------------------------------- light

int light_index(const Model& m, int g) {
    const std::string el = at("nodes", g) + ".extensions.KHR_lights_punctual";
    const tinygltf::Value& v = m.nodes[static_cast<size_t>(g)].extensions.at("KHR_lights_punctual");
    if (!v.IsObject() || !v.Has("light") || !v.Get("light").IsInt()) fail(el, "has no integer \"light\"");
    const int i = v.Get("light").Get<int>();
    if (!valid(i, m.lights.size()))
        fail(el + ".light",
             "light " + std::to_string(i) + " does not exist (" + plural(m.lights.size(), "light") + ")");
    return i;
}

// Above and in front of the mesh as the seed's light at (0, 30, 0) is for the
// bunny (3.79 bounding radii above its centre), scaled to the mesh: 3.8 radii
// above its centre (+Y) and as far towards the camera (horizontally; +Z if
// the camera is straight above or below), so the side the camera sees is lit
// from 45 degrees above.
void default_light(Scene& s) {
    const Sphere b = bounding_sphere(s);
    glm::dvec3 front = express_point(s, s.camera.node, -1, glm::dvec3(0.0)) - b.centre;
    front.y = 0;
    front = glm::length(front) > 1e-9 * b.radius ? glm::normalize(front) : glm::dvec3(0, 0, 1);
    Node n;
    n.name = "light";
    n.translation = b.centre + b.radius * (glm::dvec3(0.0, 3.8, 0.0) + 3.8 * front);
    s.nodes.push_back(n);
    s.light = Light{static_cast<int>(s.nodes.size()) - 1, glm::dvec3(1.0)};
    s.notices.push_back("no light: using a white point light above the mesh and in front of it, at " + vec(n.translation) +
                        " in the scene frame");
}

// KHR_lights_punctual's intensity (candela for a point light) as a factor of
// the light colour LC. The renderer has no falloff and no exposure, so the
// physical value means little here, and files range over orders of magnitude
// (Blender writes thousands): a log scale, 1 at intensity 1 (the bunny's),
// 1/10 more or less per factor of 10, kept within 0.5 .. 1.5 so that a
// typical file is neither black nor saturated.
double light_scale(double intensity) { return std::clamp(1.0 + std::log10(intensity) / 10.0, 0.5, 1.5); }

// A spot light becomes a point light at its node's origin (a notice, not an
// error): exporters put the lamp object there, so it is the best point
// approximation and files from e.g. Blender stay loadable. A directional
// light stays directional (Light::directional).
void set_light(const Model& m, const std::vector<int>& gl_of, const Roles& roles, Scene& s) {
    if (roles.light < 0) return default_light(s);
    const int g = gl_of[static_cast<size_t>(roles.light)];
    const int li = light_index(m, g);
    const tinygltf::Light& light = m.lights[static_cast<size_t>(li)];
    const std::string el = at("extensions.KHR_lights_punctual.lights", li);
    const std::string& node = m.nodes[static_cast<size_t>(g)].name;
    if (light.type == "spot")
        s.notices.push_back(el + ": spot light treated as a point light at the origin of node " + quoted(node) +
                            " (no cone)");
    else if (light.type != "point" && light.type != "directional")
        fail(el + ".type", quoted(light.type) + " is not a KHR_lights_punctual light type");
    const glm::dvec3 color = read3(light.color, glm::dvec3(1.0), el + ".color");
    if (!non_negative(color)) fail(el + ".color", "colour " + vec(color) + " must be >= 0");
    if (!(light.intensity > 0 && std::isfinite(light.intensity)))
        fail(el + ".intensity", num(light.intensity) + " must be finite and > 0");
    s.light = Light{roles.light, color * light_scale(light.intensity), light.type == "directional"};
    if (light.intensity != 1.0)
        s.notices.push_back(el + ": intensity " + num(light.intensity) + " drawn as " + num(light_scale(light.intensity)) +
                            " x its colour (1 + log10(intensity) / 10, within 0.5 .. 1.5: the renderer has no falloff)");
    if (roles.lights > 1 || m.lights.size() > 1)
        s.notices.push_back("using " + el + " of node " + quoted(node) + "; " +
                            plural(roles.lights - 1, "other light node") + " ignored (the file has " +
                            plural(m.lights.size(), "light") + ")");
}

// ---------------------------------------------------------------- the rest

void note_ignored(const Model& m, Scene& s) {
    std::vector<std::string> parts;
    const auto count = [&](size_t n, const char* word) {
        if (n) parts.push_back(plural(n, word));
    };
    count(m.textures.size(), "texture");
    count(m.images.size(), "image");
    count(m.samplers.size(), "sampler");
    count(m.skins.size(), "skin");
    count(m.animations.size(), "animation");
    for (const std::string& ext : m.extensionsUsed)
        if (ext != "KHR_lights_punctual") parts.push_back("extension " + ext);
    if (!parts.empty()) s.notices.push_back("ignored: " + join(parts, ", "));
}

void build_scene(const Model& m, double aspect, Scene& s) {
    const int si = choose_scene(m, s);
    const std::vector<int> gl_of = walk_scene(m, si, s);
    const Roles roles = find_roles(m, gl_of);
    const std::vector<int> meshes = mesh_nodes(m, gl_of, roles, si);
    const std::vector<glm::dmat3> rest = set_transforms(m, gl_of, roles, s);
    // Each mesh is read once, however many nodes instance it: its material
    // and notices once; a node whose non-rigid part is that of an earlier
    // node with the same mesh gets a copy of that node's mesh (convert_scene
    // then shares the core's arrays), another part reads it again, silently.
    struct Instance {
        int mesh;
        glm::dmat3 bake;
        size_t object;  // 0: Scene::mesh, k: Scene::more[k - 1]
    };
    std::vector<Instance> done;
    std::map<int, Material> materials;
    const auto mesh_of = [&](size_t object) -> const Mesh& { return object == 0 ? s.mesh : s.more[object - 1].mesh; };
    for (int node : meshes) {
        const int mi = m.nodes[static_cast<size_t>(gl_of[static_cast<size_t>(node)])].mesh;
        const glm::dmat3& bake = rest[static_cast<size_t>(node)];
        const size_t object = node == meshes.front() ? 0 : s.more.size() + 1;
        const auto same =
            std::find_if(done.begin(), done.end(), [&](const Instance& i) { return i.mesh == mi && i.bake == bake; });
        const bool seen = std::any_of(done.begin(), done.end(), [&](const Instance& i) { return i.mesh == mi; });
        Object o{node, same != done.end() ? mesh_of(same->object) : load_mesh(m, mi, bake, s, !seen), Material{}};
        if (!materials.count(mi)) materials.emplace(mi, read_material(m, mi, s));
        o.material = materials.at(mi);
        done.push_back({mi, bake, object});
        if (object == 0) {
            s.mesh_node = node, s.mesh = std::move(o.mesh), s.material = o.material;
        } else {
            s.more.push_back(std::move(o));
        }
    }
    if (meshes.size() > 1) s.notices.push_back("drawing " + plural(meshes.size(), "mesh node") + ", each in its own frame");
    set_camera(m, gl_of, roles, aspect, s);
    set_light(m, gl_of, roles, s);
    note_ignored(m, s);
}

Scene load(const std::string& path, double aspect) {
    Scene s;
    std::vector<unsigned char> bytes;
    std::string why;
    if (!read_bytes(path, kMaxFileBytes, bytes, why)) fail("file", why);
    if (bytes.empty()) fail("file", "empty file (0 bytes)");
    std::optional<Glb> glb;
    if (is_glb(bytes))
        glb = check_glb(bytes, s);
    else if (fs::path(path).extension() == ".glb")
        fail("GLB header", "bad magic: not a binary glTF file");
    const std::string dir = folder_of(path);
    const char* text = reinterpret_cast<const char*>(bytes.data());
    std::vector<std::string> gltf1;
    const Allowed allowed = glb ? check_json(text + 20, glb->json_size, dir, &gltf1) : check_json(text, bytes.size(), dir, &gltf1);
    // glTF 1.0 properties in a file that says 2.0: said first (a failure below may be their doing).
    const std::string old = gltf1.empty() ? ""
                                          : join(gltf1, ", ") +
                                                (gltf1.size() == 1 ? " is a glTF 1.0 property" : " are glTF 1.0 properties") +
                                                ", ignored: glTF 2.0 has node.mesh and material.pbrMetallicRoughness";
    if (!old.empty()) s.notices.push_back(old);
    try {
        build_scene(parse_model(bytes, glb, dir, allowed, s), aspect, s);
    } catch (const Bad& b) {
        if (old.empty()) throw;
        throw Bad{b.element, b.problem + " (the file has glTF 1.0 properties: " + join(gltf1, ", ") + ")"};
    }
    // Each notice once (a material several meshes share is read for each).
    std::vector<std::string> notices;
    std::set<std::string> said;
    for (const std::string& n : s.notices)
        if (said.insert(printable(one_line(n))).second) notices.push_back(printable(one_line(n)));
    s.notices = std::move(notices);
    return s;
}

}  // namespace

SceneError::SceneError(const std::string& path, const std::string& element, const std::string& problem)
    : std::runtime_error(printable(one_line(path) + ": " + one_line(element) + ": " + one_line(problem))),
      path_(path),
      element_(element),
      problem_(problem) {}

Scene load_gltf_scene(const std::string& path, double aspect) {
    if (!(aspect > 0 && std::isfinite(aspect))) throw std::invalid_argument("load_gltf_scene: aspect must be > 0");
    try {
        return load(path, aspect);
    } catch (const Bad& b) {
        throw SceneError(path, b.element, b.problem);
    }
}

}  // namespace qr::host
