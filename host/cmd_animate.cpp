// qraster animate [SCENE] --out FILE.png: an animated PNG of a turntable of
// the mesh's node (or, --orbit light, of the light circling it), every frame
// rendered by the integer core; frame k is `qraster render` of the pose that
// --list-poses prints for it.
#include <algorithm>
#include <cstdio>

#include "animation.h"
#include "apng.h"
#include "cli.h"
#include "gltf_scene.h"
#include "outputs.h"

namespace qr::cli {

using namespace qr::host;

namespace {

struct AnimateArgs {
    SceneArgs scene;
    PixelFormat format = PixelFormat::rgb565;
    std::string out;
    int frames = 36, fps = 20;
    Orbit orbit = Orbit::object;
    bool list_poses = false;
};

int animate(const CLI::App* cmd, const AnimateArgs& a) {
    if (a.out.empty()) throw UsageError(cmd->get_name() + ": --out FILE.png is required");
    check_writable(a.out);
    const Scene loaded = load_unposed(a.scene);  // unposed: each frame's pose includes a.scene.pose
    const int w = a.scene.width, h = a.scene.height;
    ApngWriter apng(a.out, w, h, a.frames, 1, static_cast<uint16_t>(a.fps));
    // What it prints goes to stderr when the animation goes to standard output.
    std::FILE* say = is_stdout(a.out) ? stderr : stdout;
    unsigned shaded_max = 0;
    bool empty_warned = false;
    for (int k = 0; k < a.frames; ++k) {
        const Pose pose = animation_pose(loaded, a.scene.pose, a.orbit, k, a.frames);
        Scene s = loaded;
        apply_pose(s, pose);
        // A pose the core cannot hold (a light moved out of range) stops the
        // run before the file replaces anything; the notices once, with frame 0.
        const auto c = convert(a.scene.scene, s, w, h, k == 0);
        const SimFrame f = simulate(*c, shading_of(a.scene.mode), a.format, w, h);
        if (!empty_warned && f.stats.shaded == 0) {  // the first frame that draws nothing
            warn_if_nothing_drawn(a.scene.scene, s, w, h, 0, "frame " + std::to_string(k));
            empty_warned = true;
        }
        apng.add_frame(f.rgb888.data());
        shaded_max = std::max(shaded_max, f.stats.shaded);
        if (a.list_poses) std::fprintf(say, "frame %d: %s\n", k, pose_options(pose).c_str());
    }
    apng.finish();
    std::fprintf(say, "%s: %d frames %dx%d at %d fps, %s %s, up to %u px shaded per frame, %ld bytes\n", a.out.c_str(), a.frames, w,
                h, a.fps, a.orbit == Orbit::object ? "turntable" : "light orbit", mode_name(a.scene.mode), shaded_max,
                apng.bytes());
    return 0;
}

}  // namespace

Command add_animate(CLI::App& app) {
    CLI::App* cmd = app.add_subcommand("animate", "an animated PNG (APNG, exact colours) of a turntable or a light orbit");
    auto a = std::make_shared<AnimateArgs>();
    add_scene_args(cmd, a->scene, true);
    add_format(cmd, &a->format);
    cmd->add_option("--out", a->out, "the animated PNG to write (required)")->type_name("FILE.png");
    cmd->add_option_function<std::string>(
           "--frames", [a](const std::string& v) { a->frames = parse_int("--frames", v, 1, 3600); },
           "frames in one turn (default 36)")
        ->type_name("N");
    cmd->add_option_function<std::string>(
           "--fps", [a](const std::string& v) { a->fps = parse_int("--fps", v, 1, 100); },
           "frames per second when played (default 20)")
        ->type_name("N");
    cmd->add_option_function<std::string>(
           "--orbit",
           [a](const std::string& v) {
               if (v == "object") a->orbit = Orbit::object;
               else if (v == "light") a->orbit = Orbit::light;
               else throw UsageError("--orbit: unknown orbit '" + v + "' (object, light)");
           },
           "object (default): the mesh's node turns about its parent's Y axis; light: the light circles the mesh "
           "about the camera's line of sight")
        ->type_name("WHAT");
    cmd->add_flag("--list-poses", a->list_poses, "print each frame's pose as the options of qraster render");
    return {cmd, [cmd, a] { return animate(cmd, *a); }};
}

}  // namespace qr::cli
