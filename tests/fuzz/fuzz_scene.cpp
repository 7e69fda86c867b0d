// fuzz_scene: bytes -> a .gltf or .glb file -> load_gltf_scene -> convert_scene
// -> a small frame from the integer core (and the double reference).
//
// The input is written to a private temporary folder as s.glb when it starts
// with the GLB magic "glTF", else as s.gltf. Bytes after the marker "#qr-bin#"
// (if any) become the file s.bin beside it, so external buffers are fuzzed too.
//
// What counts as a bug (abort, so libFuzzer reports it): any crash or
// sanitizer report; an exception other than SceneError from the loader or
// ConvertError from the converter; an error message that is not one line or
// does not start with the file's path.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include "convert.h"
#include "gltf_scene.h"
#include "reference.h"
#include "simulate.h"

namespace {

[[noreturn]] void bug(const std::string& what) {
    std::fprintf(stderr, "fuzz_scene: BUG: %s\n", what.c_str());
    std::abort();
}

const std::string& folder();

void remove_folder() {
    for (const char* name : {"/s.gltf", "/s.glb", "/s.bin"}) std::remove((folder() + name).c_str());
    rmdir(folder().c_str());
}

const std::string& folder() {
    static const std::string dir = [] {
        const char* tmp = std::getenv("TMPDIR");
        std::string templ = std::string(tmp && *tmp ? tmp : "/tmp") + "/qr_fuzz_scene_XXXXXX";
        if (!mkdtemp(templ.data())) bug("cannot create a temporary folder " + templ);
        return templ;
    }();
    static const bool cleanup = std::atexit(remove_folder) == 0;
    (void)cleanup;
    return dir;
}

void write_file(const std::string& path, const uint8_t* data, size_t size) {
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f || (size && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0)
        bug("cannot write " + path);
}

void check_message(const std::string& kind, const std::string& what, const std::string& prefix) {
    if (what.find('\n') != std::string::npos || what.find('\r') != std::string::npos)
        bug(kind + " message is not one line: " + what);
    if (what.compare(0, prefix.size(), prefix) != 0) bug(kind + " message does not start with '" + prefix + "': " + what);
}

}  // namespace

int fuzz_scene_one(const uint8_t* data, size_t size) {
    static const char kMarker[] = "#qr-bin#";
    const std::string bytes(reinterpret_cast<const char*>(data), size);
    const size_t cut = bytes.rfind(kMarker);
    const size_t scene_size = cut == std::string::npos ? size : cut;
    const bool glb = scene_size >= 4 && std::memcmp(data, "glTF", 4) == 0;
    const std::string path = folder() + (glb ? "/s.glb" : "/s.gltf");
    const std::string bin = folder() + "/s.bin";
    std::remove((folder() + "/s.glb").c_str());
    std::remove((folder() + "/s.gltf").c_str());
    std::remove(bin.c_str());
    write_file(path, data, scene_size);
    if (cut != std::string::npos) {
        const size_t from = cut + sizeof kMarker - 1;
        write_file(bin, data + from, size - from);
    }

    qr::host::Scene scene;
    try {
        scene = qr::host::load_gltf_scene(path);
    } catch (const qr::host::SceneError& e) {
        check_message("SceneError", e.what(), path + ": ");
        return 0;
    } catch (const std::exception& e) {
        bug(std::string("load_gltf_scene threw something other than SceneError: ") + e.what());
    }
    for (const std::string& n : scene.notices) check_message("notice", n, "");

    std::unique_ptr<qr::host::ConvertedScene> converted;
    try {
        converted = qr::host::convert_scene(scene);
    } catch (const qr::host::ConvertError& e) {
        check_message("ConvertError", e.what(), "");
        return 0;
    } catch (const std::exception& e) {
        bug(std::string("convert_scene threw something other than ConvertError: ") + e.what());
    }

    // A small frame in each shading; the size and format from the data, so
    // both vary with the input.
    const int w = 1 + data[0] % 24, h = 1 + data[size - 1] % 24;
    const qr::host::PixelFormat formats[] = {qr::host::PixelFormat::rgb565, qr::host::PixelFormat::rgb888,
                                             qr::host::PixelFormat::gray4};
    const qr::host::PixelFormat format = formats[size % 3];
    try {
        for (qr::Shading sh : {qr::Shading::diffuse, qr::Shading::gouraud, qr::Shading::phong}) {
            const qr::host::SimFrame f = qr::host::simulate(*converted, sh, format, w, h);
            if (f.stats.shaded > f.stats.fragments) bug("more pixels shaded than fragments");
        }
        qr::host::render_reference(scene, qr::host::Mode::phong, w, h);
    } catch (const std::exception& e) {
        bug(std::string("rendering a converted scene threw: ") + e.what());
    }
    return 0;
}

#ifndef QR_FUZZ_NO_ENTRY
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) { return fuzz_scene_one(data, size); }
#endif
