// The resource contract (README, issue 15): for any input file every command
// either succeeds or refuses in one line naming the element, the limit and
// the value; it never dies on a signal; it takes at most 2 s + 0.5 s per MiB
// of input and at most 256 MiB + 8 x the input of memory (2 GiB at most).
// One test per class of pathology found, each one triangle plus the
// pathology (generated here; tests/fuzz/make_corpus.py makes the same classes
// as fuzz seeds), run through every command in a child process whose time
// and peak resident memory (wait4 ru_maxrss) are held to the contract. The
// time asserted is the child's CPU time (user + system): its wall time on
// the shared machine, with ctest running two tests at once, varies with the
// load (a run of 0.8 s alone took 2.6 s there); a child is killed at four
// times the bound in wall time.
// Under the sanitizers (the sanitize preset) the bounds are multiplied by
// what ASan + UBSan cost (kSanitizer* below).
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "gltf_builder.h"
#include "gltf_scene.h"
#include "reference.h"
#include "render_work.h"
#include "simulate.h"
#include "test_dir.h"

namespace {

namespace fs = std::filesystem;
using qr::test::Gltf;
using qr::test::json;
using qr::test::primitive;

#if defined(__SANITIZE_ADDRESS__)
// ASan + UBSan cost (measured on these tests, sanitize over host preset) up to
// 4.7 x the time and 4.2 x the peak memory.
constexpr double kSanitizerTime = 5, kSanitizerMemory = 5;
#else
constexpr double kSanitizerTime = 1, kSanitizerMemory = 1;
#endif

constexpr double kMiB = 1 << 20;

struct Bounds {
    double seconds, mib;
};

Bounds contract(std::uintmax_t bytes) {
    const double mb = double(bytes) / kMiB;
    return {(2 + 0.5 * mb) * kSanitizerTime, std::min(256 + 8 * mb, 2048.0) * kSanitizerMemory};
}

struct ChildRun {  // plain data: the spawner sends it through a pipe
    bool exited = false;
    int code = -1, signal = 0;
    double seconds = 0, cpu_seconds = 0, peak_mib = 0;  // wall; user + system
};

std::string read_all(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// argv[0] is the program's path; stdout is dropped, stderr kept. A child
// still running after kill_after seconds is killed (SIGKILL), which fails
// the test like any other signal.
ChildRun wait_for_child(const std::vector<std::string>& argv, const std::string& err_file, double kill_after) {
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const auto start = std::chrono::steady_clock::now();
    const pid_t pid = fork();
    if (pid == 0) {
        const int out = open("/dev/null", O_WRONLY), err = open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (out < 0 || err < 0 || dup2(out, 1) < 0 || dup2(err, 2) < 0) _exit(126);
        execv(args[0], args.data());
        _exit(127);
    }
    ChildRun r;
    int status = 0;
    struct rusage usage {};
    while (pid > 0 && wait4(pid, &status, WNOHANG, &usage) == 0) {
        if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > kill_after) {
            kill(pid, SIGKILL);
            wait4(pid, &status, 0, &usage);
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.peak_mib = double(usage.ru_maxrss) / 1024;  // KiB on Linux
    r.cpu_seconds = double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                    double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) / 1e6;
    r.exited = pid > 0 && WIFEXITED(status);
    r.code = r.exited ? WEXITSTATUS(status) : -1;
    r.signal = pid > 0 && WIFSIGNALED(status) ? WTERMSIG(status) : 0;
    return r;
}

// Children are started by a spawner process forked as this program starts,
// while it is small: Linux counts the resident memory a process had before
// exec in its ru_maxrss, so a child forked from the test process (which
// builds large files) would report the test's memory as its own. The
// spawner reads requests from a pipe and ends when the pipe closes.
class Spawner {
public:
    Spawner() {
        int req[2], rep[2];
        if (pipe(req) != 0 || pipe(rep) != 0) return;
        pid_ = fork();
        if (pid_ == 0) {
            close(req[1]);
            close(rep[0]);
            serve(req[0], rep[1]);
            _exit(0);
        }
        close(req[0]);
        close(rep[1]);
        to_ = req[1];
        from_ = rep[0];
    }

    ChildRun run(const std::vector<std::string>& argv, const std::string& err_file, double kill_after) {
        std::vector<std::string> msg = {err_file, std::to_string(kill_after)};
        msg.insert(msg.end(), argv.begin(), argv.end());
        ChildRun r;
        if (!send(to_, msg) || !read_fd(from_, &r, sizeof r)) ADD_FAILURE() << "the spawner is gone";
        return r;
    }

private:
    static bool write_fd(int fd, const void* p, size_t n) {
        for (size_t done = 0; done < n;) {
            const ssize_t k = write(fd, static_cast<const char*>(p) + done, n - done);
            if (k <= 0) return false;
            done += size_t(k);
        }
        return true;
    }
    static bool read_fd(int fd, void* p, size_t n) {
        for (size_t done = 0; done < n;) {
            const ssize_t k = read(fd, static_cast<char*>(p) + done, n - done);
            if (k <= 0) return false;
            done += size_t(k);
        }
        return true;
    }
    static bool send(int fd, const std::vector<std::string>& strings) {
        const uint32_t n = uint32_t(strings.size());
        if (!write_fd(fd, &n, sizeof n)) return false;
        for (const auto& s : strings) {
            const uint32_t len = uint32_t(s.size());
            if (!write_fd(fd, &len, sizeof len) || !write_fd(fd, s.data(), len)) return false;
        }
        return true;
    }
    static bool receive(int fd, std::vector<std::string>& strings) {
        uint32_t n = 0;
        if (!read_fd(fd, &n, sizeof n)) return false;
        strings.assign(n, "");
        for (auto& s : strings) {
            uint32_t len = 0;
            if (!read_fd(fd, &len, sizeof len)) return false;
            s.resize(len);
            if (!read_fd(fd, s.data(), len)) return false;
        }
        return n >= 3;
    }
    static void serve(int in, int out) {
        for (std::vector<std::string> msg; receive(in, msg);) {
            const ChildRun r = wait_for_child({msg.begin() + 2, msg.end()}, msg[0], std::stod(msg[1]));
            if (!write_fd(out, &r, sizeof r)) return;
        }
    }

    pid_t pid_ = -1;
    int to_ = -1, from_ = -1;
};

Spawner spawner;  // forked before main, while this program is small

class Resources : public qr::test::TestDir {
protected:
    Resources() : TestDir("qr_res_") {}

    std::string path(const std::string& name) const { return file(name).string(); }

    struct Command {
        const char* name;
        std::string prefix;  // what the program's messages start with
        std::vector<std::string> argv;
    };
    std::vector<Command> commands(const std::string& scene) const {
        return {
            {"render", "qraster: ", {QR_CLI_PATH, "render", scene, "--out", path("out.png")}},
            {"compare", "qraster: ", {QR_CLI_PATH, "compare", scene, "--heatmap", path("heat.png")}},
            {"default", "qraster: ", {QR_CLI_PATH, "--scene", scene, "--out-dir", path("out")}},
            {"animate", "qraster: ", {QR_CLI_PATH, "animate", scene, "--out", path("turn.png")}},
            {"scene_to_c", "scene_to_c: ", {QR_SCENE_TO_C_PATH, scene, "-o", path("scene.cpp")}},
        };
    }

    // Every command on scene (those that render, if renders_only) refused
    // with "<program>: <scene>: <line>", or succeeding if line is empty,
    // within the contract. A line "A ... B" matches any text in place of "...".
    // Returns each command's run, for tests that hold them to more than the contract.
    std::vector<ChildRun> expect_every_command(const std::string& scene, const std::string& line, bool renders_only = false) {
        const Bounds b = contract(fs::file_size(scene));
        std::vector<ChildRun> runs;
        for (const Command& c : commands(scene)) {
            if (renders_only && std::string(c.name) == "scene_to_c") continue;
            SCOPED_TRACE(c.name);
            const ChildRun r = spawner.run(c.argv, path("stderr.txt"), 4 * b.seconds + 10);
            const std::string err = read_all(file("stderr.txt"));
            EXPECT_TRUE(r.exited) << "signal " << r.signal << ", stderr: " << err;
            if (line.empty()) {
                EXPECT_EQ(r.code, 0) << err;
            } else {
                EXPECT_EQ(r.code, 1);
                expect_line(err, c.prefix + scene + ": " + line + "\n");
            }
            EXPECT_LE(r.cpu_seconds, b.seconds) << "contract: " << b.seconds << " s for " << fs::file_size(scene) << " bytes";
            EXPECT_LE(r.peak_mib, b.mib) << "contract: " << b.mib << " MiB for " << fs::file_size(scene) << " bytes";
            std::printf("[ resources] %-10s %6.2f s CPU (bound %.1f), %.2f s wall  %7.1f MiB (bound %.0f)\n", c.name,
                        r.cpu_seconds, b.seconds, r.seconds, r.peak_mib, b.mib);
            runs.push_back(r);
        }
        return runs;
    }

    static void expect_line(const std::string& got, const std::string& want) {
        const size_t gap = want.find(" ... ");
        if (gap == std::string::npos) {
            EXPECT_EQ(got, want);
            return;
        }
        const std::string head = want.substr(0, gap + 1), tail = want.substr(gap + 4);
        EXPECT_TRUE(got.size() > head.size() + tail.size() && got.compare(0, head.size(), head) == 0 &&
                    got.compare(got.size() - tail.size(), tail.size(), tail) == 0 &&
                    got.find('\n') == got.size() - 1)
            << "got: " << got << "want: " << want;
    }

    // g written with a data: buffer, then the string "@@deep@@" (with its
    // quotes) replaced by count levels of open ... close around a 0.
    std::string write_deep(Gltf& g, const std::string& name, size_t count, const std::string& open,
                           const std::string& close) {
        const std::string p = g.write_embedded(file(name));
        std::string text = read_all(p);
        std::string deep;
        deep.reserve(count * (open.size() + close.size()) + 1);
        for (size_t i = 0; i < count; ++i) deep += open;
        deep += "0";
        for (size_t i = 0; i < count; ++i) deep += close;
        const size_t at = text.find("\"@@deep@@\"");
        EXPECT_NE(at, std::string::npos);
        text.replace(at, 10, deep);
        qr::test::write_text(p, text);
        return p;
    }
};

// tinygltf converts extras recursively: 15,000 levels overflowed its stack (SIGSEGV).
TEST_F(Resources, DeepExtrasRefusedBeforeTinygltf) {
    Gltf g = qr::test::triangle_scene();
    g.doc["nodes"][1]["extras"] = "@@deep@@";
    expect_every_command(write_deep(g, "deep_extras.gltf", 15000, "[", "]"),
                         "nodes[1].extras: nested 15003 levels deep, the limit is 128");
}

// The same nesting elsewhere: objects in a material's extension, arrays under
// a key no reader looks at (500,000 levels: the pre-check must not recurse).
TEST_F(Resources, DeepNestingElsewhereRefused) {
    Gltf g = qr::test::triangle_scene();
    g.doc["materials"] = json::array({json{{"extensions", {{"QR_deep", "@@deep@@"}}}}});
    g.doc["meshes"][0]["primitives"][0]["material"] = 0;
    expect_every_command(write_deep(g, "deep_material.gltf", 15000, "{\"a\":", "}"),
                         "materials[0].extensions: nested 15004 levels deep, the limit is 128");
    Gltf h = qr::test::triangle_scene();
    h.doc["qrUnknown"] = "@@deep@@";
    expect_every_command(write_deep(h, "deep_unknown.gltf", 500000, "[", "]"),
                         "qrUnknown[0][0]: nested 500001 levels deep, the limit is 128");
}

// needed_nodes walked every node per depth level and every kept node's path:
// 3,000 nodes took 36 s before the refusal.
TEST_F(Resources, DeepChainRefusedInLinearTime) {
    Gltf g = qr::test::triangle_scene();
    const int n = 3000;
    g.doc["nodes"] = json::array();
    for (int i = 0; i + 1 < n; ++i) g.node({{"name", "n" + std::to_string(i)}, {"children", {i + 1}}});
    g.node({{"name", "tri"}, {"mesh", 0}});
    expect_every_command(g.write_embedded(file("chain.gltf")), "nodes: 3002 frames needed, the core holds 1024");
}

// One root with 80,000 empty children (quadratic before: 200,000 took 23 s)
// renders; 200,000 are more than the JSON limit lets tinygltf load.
TEST_F(Resources, WideChildrenRenderInLinearTime) {
    for (const int n : {80000, 200000}) {
        Gltf g = qr::test::triangle_scene();
        json children = json::array();
        for (int i = 1; i <= n + 1; ++i) children.push_back(i);
        g.doc["nodes"] = json::array({json{{"name", "root"}, {"children", children}}, json{{"name", "tri"}, {"mesh", 0}}});
        for (int i = 0; i < n; ++i) g.doc["nodes"].push_back(json::object());
        const std::string scene = g.write_embedded(file("wide" + std::to_string(n) + ".gltf"));
        SCOPED_TRACE(scene);
        expect_every_command(scene, n == 80000 ? ""
                                                : "nodes: 200002 entries: loading this JSON would take about ... MiB, "
                                                  "the limit is 160 MiB");
    }
}

// 1,000 primitives over one 65,535-vertex accessor were merged (4.9 GB)
// before the vertex limit was checked.
TEST_F(Resources, PrimitivesSharingAnAccessorRefusedBeforeMerging) {
    Gltf g;
    std::vector<float> xyz;
    for (int i = 0; i < 65535; ++i) xyz.insert(xyz.end(), {float(i % 256), float(i / 256), float(i % 3) * 0.5f});
    const int pos = g.vec3(xyz);
    g.mesh(json::array({}), "shared");
    for (int k = 0; k < 1000; ++k) g.doc["meshes"][0]["primitives"].push_back(primitive(pos));
    g.node({{"name", "shared"}, {"mesh", 0}});
    expect_every_command(g.write_embedded(file("shared.gltf")),
                         "meshes[0]: 65535000 vertices in 1000 primitives: at most 262140 (four batches of 65535, "
                         "the core's 16-bit indices)");
}

// The same with a shared index accessor: few vertices, too many triangles.
TEST_F(Resources, PrimitivesSharingIndicesRefusedBeforeMerging) {
    Gltf g;
    const int pos = g.vec3({0, 0, 0, 1, 0, 0, 0, 1, 0});
    std::vector<uint16_t> idx;
    for (int t = 0; t < 1000; ++t) idx.insert(idx.end(), {0, 1, 2});
    const int ind = g.indices(idx, qr::test::kUShort);
    g.mesh(json::array({}), "shared");
    for (int k = 0; k < 600; ++k) g.doc["meshes"][0]["primitives"].push_back(primitive(pos, ind));
    g.node({{"name", "shared"}, {"mesh", 0}});
    expect_every_command(g.write_embedded(file("indices.gltf")),
                         "meshes[0]: 600000 triangles in 600 primitives: the limit is 262144");
}

// 1.2 million unused accessors (138 MB) took 2.55 GB: the JSON was parsed
// twice. 400,000 (42 MB) took 18 x its size before, more than the contract.
TEST_F(Resources, ManyUnusedAccessorsRefusedByTheStreamingPreCheck) {
    Gltf g = qr::test::triangle_scene();
    const json unused = {{"bufferView", 0}, {"byteOffset", 0}, {"componentType", qr::test::kFloat}, {"type", "VEC3"},
                         {"count", 3}, {"min", {0, 0, 0}}, {"max", {1, 1, 0}}};
    for (int i = 0; i < 400000; ++i) g.doc["accessors"].push_back(unused);
    expect_every_command(g.write_embedded(file("accessors.gltf")),
                         "accessors: 400002 entries: loading this JSON would take about ... MiB, the limit is 160 MiB");
}

// Triangles drawn over each other: 4,000 layers filling the view are 8,000
// images of pixels to test per frame (the default command renders 24 frames).
TEST_F(Resources, OverdrawRefusedBeforeRendering) {
    Gltf g;
    std::vector<float> xyz;
    for (int k = 0; k < 4000; ++k) xyz.insert(xyz.end(), {-1, -1, k / 4000.f, 1, -1, k / 4000.f, 0, 1, k / 4000.f});
    g.mesh(json::array({primitive(g.vec3(xyz))}), "layers");
    g.node({{"name", "layers"}, {"mesh", 0}});
    expect_every_command(g.write_embedded(file("layers.gltf")),
                         "mesh: the screen boxes of its front faces cover 79925336 pixels at 240x240, 1388 times the "
                         "image; the limit is 16 times",
                         true);
}

// The file limit (README: 256 MiB of buffers as base64 and 8 MiB of JSON),
// checked before the file is read: a file one byte over it (sparse: only its
// last byte is written) is refused at once, its bytes never loaded.
TEST_F(Resources, FileOverTheLimitRefusedBeforeReading) {
    const std::uint64_t limit = 4 * qr::host::kMaxBufferBytes / 3 + (std::uint64_t{8} << 20);
    ASSERT_EQ(limit, 366302549u);  // the README's figure
    const std::string scene = path("big.gltf");
    {
        std::ofstream f(scene, std::ios::binary);
        f.seekp(static_cast<std::streamoff>(limit));
        f.put('}');
    }
    ASSERT_EQ(fs::file_size(scene), limit + 1);
    for (const ChildRun& r : expect_every_command(scene, "file: 366302550 bytes exceeds the limit of 366302549 bytes")) {
        EXPECT_LE(r.cpu_seconds, 0.5 * kSanitizerTime);  // the contract allows 177 s
        EXPECT_LE(r.peak_mib, 64 * kSanitizerMemory) << "the file was read";  // and 2 GiB
    }
}

// The overdraw limit against the scene the project renders: the bunny's front
// faces cover about the image once (their boxes), far below the limit.
TEST(RenderWork, TheBunnyIsFarBelowTheOverdrawLimit) {
    const qr::host::Scene bunny = qr::host::load_gltf_scene(QR_SOURCE_DIR "/assets/bunny.gltf");
    double lo = 1e9, hi = 0;
    for (const qr::host::Pose& p : qr::host::accuracy_poses()) {
        qr::host::Scene s = bunny;
        qr::host::apply_pose(s, p);
        const double images = qr::host::raster_box_pixels(s, 240, 240) / (240.0 * 240.0);
        lo = std::min(lo, images), hi = std::max(hi, images);
    }
    std::printf("[ resources] the bunny's front faces' boxes: %.2f to %.2f images\n", lo, hi);
    EXPECT_GE(lo, 0.6);
    EXPECT_LE(hi, 1.05);
    EXPECT_LE(hi * 15, qr::host::kMaxOverdraw);
}

}  // namespace
