// qraster: the host simulator.
//   qraster                       the default scene in the three modes -> out/*.png, with time and error
//   qraster render SCENE [opts]   one image (PNG, optional raw RGB565 dump)
//   qraster compare SCENE [opts]  error figures and a heat map against the double reference
// Run `qraster help` for the options.
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "convert.h"
#include "gltf_scene.h"
#include "image.h"
#include "metrics.h"
#include "reference.h"
#include "simulate.h"

#ifndef QR_DEFAULT_SCENE
#define QR_DEFAULT_SCENE "assets/bunny.gltf"
#endif

namespace {

using namespace qr::host;

struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

const char* kHelp =
    "usage: qraster [--scene FILE] [--out-dir DIR] [--size WxH]\n"
    "       qraster render SCENE --out FILE.png [--mode M] [--raw FILE.raw] [--gray-raw FILE] [--format F] [pose] [--size WxH]\n"
    "       qraster compare SCENE --heatmap FILE.png [--mode M] [pose] [--size WxH]\n"
    "  --mode diffuse|gouraud|phong   (default phong)\n"
    "  --format rgb565|rgb888|gray4   framebuffer format of the PNG (default rgb565)\n"
    "  --raw FILE                     also write the RGB565 framebuffer, little-endian, no header\n"
    "  --gray-raw FILE                also write the GRAY4 framebuffer: one byte (0..15) per pixel, no header\n"
    "  --size WxH                     render size (default 240x240, at most 2048x2048)\n"
    "  pose: --rotate X,Y,Z  rotate the bunny's node (degrees about its parent's axes)\n"
    "        --move X,Y,Z    move the bunny's node\n"
    "        --light X,Y,Z   put the light at this point of the scene frame\n";

struct Options {
    std::string command, scene = QR_DEFAULT_SCENE, out, raw, gray_raw, heatmap, out_dir = "out";
    Mode mode = Mode::phong;
    PixelFormat format = PixelFormat::rgb565;
    int width = 240, height = 240;
    Pose pose;
};

glm::dvec3 parse_vec3(const std::string& opt, const std::string& v) {
    double a, b, c;
    char tail;
    if (std::sscanf(v.c_str(), "%lf,%lf,%lf%c", &a, &b, &c, &tail) != 3 || !std::isfinite(a + b + c))
        throw UsageError(opt + ": expected X,Y,Z (three numbers), got '" + v + "'");
    return {a, b, c};
}

void parse_size(const std::string& v, int* w, int* h) {
    long a, b;
    char tail;
    if (std::sscanf(v.c_str(), "%ldx%ld%c", &a, &b, &tail) != 2)
        throw UsageError("--size: expected WxH, got '" + v + "'");
    if (a < 1 || b < 1 || a > qr::kMaxTargetSize || b > qr::kMaxTargetSize)
        throw UsageError("--size: " + v + " outside 1x1 .. " + std::to_string(qr::kMaxTargetSize) + "x" +
                         std::to_string(qr::kMaxTargetSize));
    *w = static_cast<int>(a), *h = static_cast<int>(b);
}

Options parse(int argc, char** argv) {
    Options o;
    int i = 1;
    if (i < argc && argv[i][0] != '-') o.command = argv[i++];
    if (o.command == "render" || o.command == "compare") {
        if (i >= argc || argv[i][0] == '-') throw UsageError(o.command + ": missing SCENE file");
        o.scene = argv[i++];
    } else if (!o.command.empty() && o.command != "help") {
        throw UsageError("unknown command '" + o.command + "' (try: qraster help)");
    }
    for (; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) throw UsageError(a + ": missing value");
            return argv[++i];
        };
        if (a == "--mode") {
            const std::string v = value();
            if (!parse_mode(v, &o.mode)) throw UsageError("--mode: unknown mode '" + v + "' (diffuse, gouraud, phong)");
        } else if (a == "--format") {
            const std::string v = value();
            if (v == "rgb565") o.format = PixelFormat::rgb565;
            else if (v == "rgb888") o.format = PixelFormat::rgb888;
            else if (v == "gray4") o.format = PixelFormat::gray4;
            else throw UsageError("--format: unknown format '" + v + "' (rgb565, rgb888, gray4)");
        } else if (a == "--out") o.out = value();
        else if (a == "--raw") o.raw = value();
        else if (a == "--gray-raw" && o.command == "render") o.gray_raw = value();
        else if (a == "--heatmap") o.heatmap = value();
        else if (a == "--scene" && o.command.empty()) o.scene = value();
        else if (a == "--out-dir" && o.command.empty()) o.out_dir = value();
        else if (a == "--size") parse_size(value(), &o.width, &o.height);
        else if (a == "--rotate") o.pose.rotate_deg = parse_vec3(a, value());
        else if (a == "--move") o.pose.move = parse_vec3(a, value());
        else if (a == "--light") o.pose.light = parse_vec3(a, value()), o.pose.set_light = true;
        else throw UsageError("unknown option '" + a + "' (try: qraster help)");
    }
    if (o.command == "render" && o.out.empty()) throw UsageError("render: --out FILE.png is required");
    if (o.command == "compare" && o.heatmap.empty()) throw UsageError("compare: --heatmap FILE.png is required");
    return o;
}

// Refuse before rendering, so a bad path leaves nothing behind: create the
// "<path>.tmp" the atomic writers will use (access() would pass for root
// where nothing can be created, e.g. /proc) and remove it again.
void check_writable(const std::string& path) {
    if (path.empty()) return;
    struct stat st;
    if (stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
        throw std::runtime_error(path + ": cannot write there (it is a folder)");
    const std::string tmp = path + ".tmp";
    FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw std::runtime_error(path + ": cannot write there (" + std::strerror(errno) + ")");
    std::fclose(f);
    std::remove(tmp.c_str());
}

Scene load(const Options& o) {
    Scene s = load_gltf_scene(o.scene);
    apply_pose(s, o.pose);
    return s;
}

std::unique_ptr<ConvertedScene> convert(const Options& o, const Scene& s) {
    std::unique_ptr<ConvertedScene> c;
    try {
        c = convert_scene(s);
    } catch (const ConvertError& e) {
        throw std::runtime_error(o.scene + ": " + e.what());
    }
    // The loader's notices once the scene converts: a failing run prints one line.
    for (const auto& n : s.notices) std::fprintf(stderr, "qraster: %s: notice: %s\n", o.scene.c_str(), n.c_str());
    return c;
}

// Median host time per frame over enough frames for a stable figure.
double time_per_frame_ms(const ConvertedScene& c, qr::Shading sh, const Options& o) {
    std::vector<double> t;
    const auto start = std::chrono::steady_clock::now();
    while (t.size() < 5 || (t.size() < 200 && std::chrono::steady_clock::now() - start < std::chrono::milliseconds(300))) {
        const auto a = std::chrono::steady_clock::now();
        simulate(c, sh, PixelFormat::rgb565, o.width, o.height);
        t.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count());
    }
    std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
    return t[t.size() / 2];
}

ErrorStats error_of(const SimFrame& f, const RefImage& ref) {
    std::vector<uint8_t> ref_rgb;
    to_rgb888(ref, ref_rgb);
    return compare_images(f.width, f.height, f.rgb888, f.covered, ref_rgb, ref.covered);
}

int main_job(const Options& o) {
    const Scene s = load(o);
    const auto c = convert(o, s);
    const Mode modes[] = {Mode::diffuse, Mode::gouraud, Mode::phong};
    std::vector<std::string> paths;
    for (Mode m : modes) paths.push_back(o.out_dir + "/" + mode_name(m) + ".png");
    if (access(o.out_dir.c_str(), F_OK) != 0 && mkdir(o.out_dir.c_str(), 0777) != 0)
        throw std::runtime_error(o.out_dir + ": cannot create the output folder (" + std::strerror(errno) + ")");
    for (const auto& p : paths) check_writable(p);
    std::printf("scene %s: %u vertices, %u triangles, %dx%d, 1 LU = 2^-%d units, pow table %zu entries (max error %.3f levels)\n",
                o.scene.c_str(), c->fixed.vertex_count, c->fixed.triangle_count, o.width, o.height, c->fixed.length_frac,
                c->pow.values.size(), c->pow.max_error_levels);
    for (size_t k = 0; k < 3; ++k) {
        const qr::Shading sh = shading_of(modes[k]);
        const SimFrame f = simulate(*c, sh, PixelFormat::rgb565, o.width, o.height);
        const SimFrame f888 = simulate(*c, sh, PixelFormat::rgb888, o.width, o.height);
        write_png(paths[k], f.width, f.height, f.rgb888.data());
        const ErrorStats e = error_of(f888, render_reference(s, modes[k], o.width, o.height));
        std::printf("%-8s %7.3f ms/frame  %6u px shaded  error vs reference (rgb888): max %d, mean %.4f, PSNR %.2f dB, >1 level %.3f%%, "
                    "coverage diff %ld+%ld px  -> %s\n",
                    mode_name(modes[k]), time_per_frame_ms(*c, sh, o), f.stats.shaded, e.max_abs, e.mean_abs, e.psnr_db,
                    100.0 * e.share_over1, e.only_test, e.only_ref, paths[k].c_str());
    }
    return 0;
}

// The GRAY4 framebuffer as w*h bytes 0..15 (what the SSD0323 firmware sends), atomically.
void write_raw_gray4(const std::string& path, const std::vector<uint8_t>& gray4) {
    const std::string tmp = path + ".tmp";
    FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw std::runtime_error(path + ": cannot create " + tmp + " (" + std::strerror(errno) + ")");
    const bool ok = std::fwrite(gray4.data(), 1, gray4.size(), f) == gray4.size();
    if (std::fclose(f) != 0 || !ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
        const int e = errno;
        std::remove(tmp.c_str());
        throw std::runtime_error(path + ": cannot write (" + std::strerror(e) + ")");
    }
}

// The outputs of one run as a set: each is written whole under a staging
// name beside its target (FILE.new), and only once every one is written do
// they replace their targets. A failure on the way (a full disk, a file size
// limit) removes the staged files, so outputs of an earlier run stay as they
// were rather than half of them being replaced.
class StagedOutputs {
public:
    std::string stage(const std::string& path) {
        staged_.push_back(path);
        return path + ".new";
    }
    void commit() {
        for (const auto& p : staged_)
            if (std::rename((p + ".new").c_str(), p.c_str()) != 0)
                throw std::runtime_error(p + ": cannot replace it with " + p + ".new (" + std::strerror(errno) + ")");
        staged_.clear();
    }
    ~StagedOutputs() {
        for (const auto& p : staged_) std::remove((p + ".new").c_str());
    }

private:
    std::vector<std::string> staged_;
};

int render_cmd(const Options& o) {
    check_writable(o.out);
    check_writable(o.raw);
    check_writable(o.gray_raw);
    const Scene s = load(o);
    const auto c = convert(o, s);
    const qr::Shading sh = shading_of(o.mode);
    const SimFrame f = simulate(*c, sh, o.format, o.width, o.height);
    StagedOutputs outputs;
    // The PNG first: tests/test_cli.cpp makes the (larger) raw dump fail after it.
    write_png(outputs.stage(o.out), f.width, f.height, f.rgb888.data());
    if (!o.raw.empty()) {
        const SimFrame f565 = o.format == PixelFormat::rgb565 ? f : simulate(*c, sh, PixelFormat::rgb565, o.width, o.height);
        write_raw_rgb565_le(outputs.stage(o.raw), f565.width, f565.height, f565.rgb565.data());
    }
    if (!o.gray_raw.empty())
        write_raw_gray4(outputs.stage(o.gray_raw), o.format == PixelFormat::gray4
                                                       ? f.gray4
                                                       : simulate(*c, sh, PixelFormat::gray4, o.width, o.height).gray4);
    outputs.commit();
    std::printf("%s: %s %dx%d, %u triangles drawn, %u px shaded\n", o.out.c_str(), mode_name(o.mode), f.width, f.height,
                f.stats.rasterized, f.stats.shaded);
    return 0;
}

int compare_cmd(const Options& o) {
    check_writable(o.heatmap);
    const Scene s = load(o);
    const auto c = convert(o, s);
    const SimFrame f = simulate(*c, shading_of(o.mode), PixelFormat::rgb888, o.width, o.height);
    const RefImage ref = render_reference(s, o.mode, o.width, o.height);
    std::vector<uint8_t> ref_rgb, heat;
    to_rgb888(ref, ref_rgb);
    const ErrorStats e = compare_images(f.width, f.height, f.rgb888, f.covered, ref_rgb, ref.covered);
    error_heatmap(f.width, f.height, f.rgb888, f.covered, ref_rgb, ref.covered, heat);
    write_png(o.heatmap, f.width, f.height, heat.data());
    std::printf("%s %s\n", mode_name(o.mode), format_stats(e).c_str());
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const Options o = parse(argc, argv);
        if (o.command == "help") return std::fputs(kHelp, stdout), 0;
        if (o.command == "render") return render_cmd(o);
        if (o.command == "compare") return compare_cmd(o);
        return main_job(o);
    } catch (const UsageError& e) {
        std::fprintf(stderr, "qraster: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "qraster: %s\n", e.what());
        return 1;
    }
}
