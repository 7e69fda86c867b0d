// qraster render SCENE --out FILE.png: one frame of the integer core (PNG,
// raw RGB565 and GRAY4 dumps); qraster compare SCENE --heatmap FILE.png: its
// error figures and heat map against the double reference.
#include <cstdio>

#include "cli.h"
#include "image.h"
#include "metrics.h"
#include "outputs.h"

namespace qr::cli {

using namespace qr::host;

namespace {

struct RenderArgs {
    SceneArgs scene;
    PixelFormat format = PixelFormat::rgb565;
    std::string out, raw, gray_raw;
};

int render(const CLI::App* cmd, const RenderArgs& a) {
    require_scene(cmd, a.scene);
    if (a.out.empty()) throw UsageError("render: --out FILE.png is required");
    check_writable(a.out);
    check_writable(a.raw);
    check_writable(a.gray_raw);
    const Scene s = load_scene(a.scene);
    const int w = a.scene.width, h = a.scene.height;
    const auto c = convert(a.scene.scene, s, w, h);
    const Shading sh = shading_of(a.scene.mode);
    const SimFrame f = simulate(*c, sh, a.format, w, h);
    warn_if_nothing_drawn(a.scene.scene, s, w, h, f.stats.shaded);
    StagedOutputs outputs;
    // The PNG first: tests/test_cli.cpp makes the (larger) raw dump fail after it.
    write_png(outputs.stage(a.out), w, h, f.rgb888.data());
    if (!a.raw.empty()) {
        const SimFrame f565 = a.format == PixelFormat::rgb565 ? f : simulate(*c, sh, PixelFormat::rgb565, w, h);
        write_raw_rgb565_le(outputs.stage(a.raw), w, h, f565.rgb565.data());
    }
    if (!a.gray_raw.empty()) {
        const SimFrame g = a.format == PixelFormat::gray4 ? f : simulate(*c, sh, PixelFormat::gray4, w, h);
        write_raw_gray4(outputs.stage(a.gray_raw), w, h, g.gray4.data());
    }
    outputs.commit();
    // Not after the PNG's bytes when an output is standard output (--out /dev/stdout).
    std::FILE* summary = is_stdout(a.out) || is_stdout(a.raw) || is_stdout(a.gray_raw) ? stderr : stdout;
    std::fprintf(summary, "%s: %s %dx%d, %u triangles drawn, %u px shaded\n", a.out.c_str(), mode_name(a.scene.mode), w, h,
                f.stats.rasterized, f.stats.shaded);
    return 0;
}

struct CompareArgs {
    SceneArgs scene;
    std::string heatmap;
};

int compare(const CLI::App* cmd, const CompareArgs& a) {
    require_scene(cmd, a.scene);
    if (a.heatmap.empty()) throw UsageError("compare: --heatmap FILE.png is required");
    check_writable(a.heatmap);
    const Scene s = load_scene(a.scene);
    const int w = a.scene.width, h = a.scene.height;
    const auto c = convert(a.scene.scene, s, w, h);
    const SimFrame f = simulate(*c, shading_of(a.scene.mode), PixelFormat::rgb888, w, h);
    warn_if_nothing_drawn(a.scene.scene, s, w, h, f.stats.shaded);
    const RefImage ref = render_reference(s, a.scene.mode, w, h);
    std::vector<uint8_t> ref_rgb, heat;
    to_rgb888(ref, ref_rgb);
    const ErrorStats e = compare_images(w, h, f.rgb888, f.covered, ref_rgb, ref.covered);
    error_heatmap(w, h, f.rgb888, f.covered, ref_rgb, ref.covered, heat);
    write_png(a.heatmap, w, h, heat.data());
    std::fprintf(is_stdout(a.heatmap) ? stderr : stdout, "%s %s\n", mode_name(a.scene.mode), format_stats(e).c_str());
    return 0;
}

}  // namespace

Command add_render(CLI::App& app) {
    CLI::App* cmd = app.add_subcommand("render", "one frame of the integer core as a PNG (and raw framebuffer dumps)");
    auto a = std::make_shared<RenderArgs>();
    add_scene_args(cmd, a->scene, false);
    add_format(cmd, &a->format);
    cmd->add_option("--out", a->out, "the PNG to write (required)")->type_name("FILE.png");
    cmd->add_option("--raw", a->raw, "also write the RGB565 framebuffer, little-endian, no header")->type_name("FILE");
    cmd->add_option("--gray-raw", a->gray_raw, "also write the GRAY4 framebuffer: one byte (0..15) per pixel, no header")
        ->type_name("FILE");
    return {cmd, [cmd, a] { return render(cmd, *a); }};
}

Command add_compare(CLI::App& app) {
    CLI::App* cmd = app.add_subcommand("compare", "error figures and a heat map against the double reference");
    auto a = std::make_shared<CompareArgs>();
    add_scene_args(cmd, a->scene, false);
    cmd->add_option("--heatmap", a->heatmap,
                    "the heat map PNG to write (required): black exact, blue 1, green 2, yellow 3-4, red >= 5 levels, "
                    "magenta covered by one image only")
        ->type_name("FILE.png");
    return {cmd, [cmd, a] { return compare(cmd, *a); }};
}

}  // namespace qr::cli
