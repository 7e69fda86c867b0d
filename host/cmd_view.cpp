// qraster view [SCENE]: the panel simulator. A window (SDL2) shows the panel's
// RGB565 framebuffer as the integer core wrote it, each pixel a zoom x zoom
// block, while the mesh's node turns (turntable) and the light stays in the
// scene frame (seed 2.1.2). Only this command initialises SDL.
//
// The window is SDL's window surface, written here pixel by pixel (no
// renderer, no scaling filter): what the X server shows is exactly the
// framebuffer expanded to RGB888 as `qraster render` writes its PNG.
#define SDL_MAIN_HANDLED
#include <SDL.h>

#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <thread>
#include <vector>

#include "animation.h"
#include "cli.h"
#include "gltf_scene.h"
#include "image.h"
#include "metrics.h"
#include "nothing_drawn.h"
#include "outputs.h"

#if defined(__SANITIZE_ADDRESS__)  // GCC; clang:
#define QR_LEAK_CHECKED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define QR_LEAK_CHECKED 1
#endif
#endif
#ifdef QR_LEAK_CHECKED
// Sanitizer builds: SDL's D-Bus connection (screen saver inhibition, IME)
// keeps libdbus's global allocations to the end, because SDL does not call
// dbus_shutdown() (SDL_dbus.c). They are not qraster's; LeakSanitizer would
// otherwise fail every run of view.
extern "C" const char* __lsan_default_suppressions() { return "leak:libdbus-1.so\n"; }
#endif

namespace qr::cli {

using namespace qr::host;

namespace {

using Clock = std::chrono::steady_clock;

double ms_between(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double, std::milli>(b - a).count();
}

double median(std::vector<double> v) {
    if (v.empty()) return 0;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
}

constexpr double kRotateStepDeg = 10;  // per arrow key press
constexpr double kLightStep = 5;       // scene units per W/A/S/D/Q/E press

struct ViewArgs {
    SceneArgs scene;
    int zoom = 0;  // 0: the largest that fits the screen
    bool paused = false;
    double spin = 45;  // turntable, degrees per second
    long frames = 0;   // quit after this many frames drawn (0: at Esc)
    std::string save_dir = ".";
};

std::string no_display_message() {
    const char* display = std::getenv("DISPLAY");
    return std::string("view: no display found (SDL: ") + SDL_GetError() +
           (display && *display ? std::string("; DISPLAY=") + display : std::string("; DISPLAY is not set")) +
           "): set DISPLAY to a running X server, or run under a virtual one: xvfb-run -s '-screen 0 1280x1024x24' "
           "qraster view";
}

class Viewer {
public:
    Viewer(const ViewArgs& a, Scene loaded) : a_(a), loaded_(std::move(loaded)), pose_(a.scene.pose), mode_(a.scene.mode) {}
    ~Viewer() {
        if (zoomed_) SDL_FreeSurface(zoomed_);
        if (window_) SDL_DestroyWindow(window_);
        SDL_Quit();
    }

    int run(Clock::time_point start);

private:
    void open_window();
    void draw();
    void show();
    void handle(const SDL_Event& e);
    void key(const SDL_Keysym& k);
    void move_light(glm::dvec3 d);
    void save();
    void set_title();

    const ViewArgs& a_;
    const Scene loaded_;
    Pose pose_;                // the pose the keys set; the turntable turns it further
    double spin_deg_ = 0;      // the turntable's angle
    Mode mode_;
    bool paused_ = false, heat_ = false, running_ = true, dirty_ = true;
    int w_ = 0, h_ = 0, zoom_ = 1, refresh_hz_ = 60;
    SDL_Window* window_ = nullptr;
    SDL_Surface* zoomed_ = nullptr;  // the window's pixels, XRGB8888

    // The frame shown and what is known about it.
    std::vector<uint8_t> shown_;  // rgb888 at panel size: the framebuffer, or the heat map
    RenderStats stats_{};
    bool have_errors_ = false;
    ErrorStats errors_{};
    std::string problem_, saved_;
    std::string empty_;          // why the frame shown draws nothing ("" when it draws)
    bool empty_warned_ = false;  // the first frame that draws nothing is said on stderr, once a run
    std::vector<double> render_ms_, interval_ms_;
    long frames_ = 0;
};

void Viewer::open_window() {
    SDL_SetMainReady();
    // Only drivers that show a window: SDL would otherwise fall back to its
    // offscreen driver and run with nothing to see. Wayland only when a
    // compositor is announced (libwayland prints to stderr when probed
    // without one). SDL_VIDEODRIVER in the environment still decides.
    const char* wayland = std::getenv("WAYLAND_DISPLAY");
    SDL_SetHint(SDL_HINT_VIDEODRIVER, wayland && *wayland ? "x11,wayland,KMSDRM" : "x11,KMSDRM");
    // The window surface as the X server's own image (XShm), not a texture
    // drawn by an OpenGL renderer: no filtering, nothing between the pixels
    // written here and the window, and no second window created on the way.
    SDL_SetHint(SDL_HINT_FRAMEBUFFER_ACCELERATION, "0");
    if (SDL_Init(SDL_INIT_VIDEO) != 0) throw std::runtime_error(no_display_message());
    w_ = a_.scene.width, h_ = a_.scene.height;
    zoom_ = a_.zoom;
    if (zoom_ == 0) {
        SDL_Rect r{0, 0, 640, 480};
        SDL_GetDisplayUsableBounds(0, &r);
        zoom_ = std::max(1, std::min(r.w * 9 / 10 / w_, r.h * 9 / 10 / h_));
    }
    window_ = SDL_CreateWindow("qraster view", SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, w_ * zoom_, h_ * zoom_, 0);
    if (!window_) throw std::runtime_error(std::string("view: cannot open a window: ") + SDL_GetError());
    SDL_DisplayMode mode;
    if (SDL_GetWindowDisplayMode(window_, &mode) == 0 && mode.refresh_rate > 0) refresh_hz_ = mode.refresh_rate;
    zoomed_ = SDL_CreateRGBSurfaceWithFormat(0, w_ * zoom_, h_ * zoom_, 32, SDL_PIXELFORMAT_RGB888);
    if (!zoomed_) throw std::runtime_error(std::string("view: ") + SDL_GetError());
}

// Renders the current pose: the scene converted and rendered by the integer
// core exactly as `qraster render` does it, so a paused frame is that
// command's output bit for bit.
void Viewer::draw() {
    const Pose pose = turntable(pose_, spin_deg_);
    Scene s = loaded_;
    apply_pose(s, pose);
    const auto t0 = Clock::now();
    std::unique_ptr<ConvertedScene> c;
    try {
        c = convert_scene(s);
    } catch (const ConvertError& e) {
        // A pose the core cannot hold (the light moved too far): said in the
        // title, the last frame stays.
        problem_ = e.what();
        set_title();
        return;
    }
    problem_.clear();
    const Shading sh = shading_of(mode_);
    const SimFrame f = simulate(*c, sh, PixelFormat::rgb565, w_, h_);
    render_ms_.push_back(ms_between(t0, Clock::now()));
    stats_ = f.stats;
    shown_ = f.rgb888;
    // A frame that draws nothing: why, in the title while it is shown, and
    // on stderr for the first such frame (as animate says it).
    empty_ = f.stats.shaded == 0 ? why_nothing_drawn(s, w_, h_) : std::string();
    if (!empty_.empty() && !empty_warned_) {
        warn_if_nothing_drawn(a_.scene.scene, s, w_, h_, 0, "frame " + std::to_string(frames_) + " (" + pose_options(pose) + ")");
        empty_warned_ = true;
    }
    have_errors_ = paused_ || heat_;
    if (have_errors_) {
        // As `qraster compare`: the RGB888 framebuffer against the double reference.
        const SimFrame f888 = simulate(*c, sh, PixelFormat::rgb888, w_, h_);
        const RefImage ref = render_reference(s, mode_, w_, h_);
        std::vector<uint8_t> ref_rgb;
        to_rgb888(ref, ref_rgb);
        errors_ = compare_images(w_, h_, f888.rgb888, f888.covered, ref_rgb, ref.covered);
        if (heat_) error_heatmap(w_, h_, f888.rgb888, f888.covered, ref_rgb, ref.covered, shown_);
    }
    show();
    ++frames_;
}

// The frame into the window, nearest neighbour: pixel (x, y) fills the block
// [x*zoom, (x+1)*zoom) x [y*zoom, (y+1)*zoom).
void Viewer::show() {
    if (shown_.empty()) return;
    const int z = zoom_;
    for (int y = 0; y < h_; ++y) {
        uint32_t* row = reinterpret_cast<uint32_t*>(static_cast<uint8_t*>(zoomed_->pixels) + static_cast<size_t>(y) * z * zoomed_->pitch);
        for (int x = 0; x < w_; ++x) {
            const uint8_t* p = &shown_[(static_cast<size_t>(y) * w_ + x) * 3];
            const uint32_t v = SDL_MapRGB(zoomed_->format, p[0], p[1], p[2]);
            std::fill(row + x * z, row + (x + 1) * z, v);
        }
        for (int r = 1; r < z; ++r)
            std::copy(reinterpret_cast<uint8_t*>(row), reinterpret_cast<uint8_t*>(row) + w_ * z * 4,
                      reinterpret_cast<uint8_t*>(row) + static_cast<size_t>(r) * zoomed_->pitch);
    }
    SDL_Surface* target = SDL_GetWindowSurface(window_);
    if (!target || SDL_BlitSurface(zoomed_, nullptr, target, nullptr) != 0 || SDL_UpdateWindowSurface(window_) != 0)
        throw std::runtime_error(std::string("view: cannot draw into the window: ") + SDL_GetError());
    // After the pixels: the title says which frame the window holds (the tests wait for it).
    set_title();
}

void Viewer::set_title() {
    char b[512];
    // Running: the median of the last two seconds or so; paused: this frame's.
    const size_t recent = std::min<size_t>(render_ms_.size(), paused_ ? 1 : 120);
    const double ms = median(std::vector<double>(render_ms_.end() - recent, render_ms_.end()));
    std::snprintf(b, sizeof b, "qraster view: %s%s | %.2f ms/frame | %u fragments", mode_name(mode_), heat_ ? " heat map" : "",
                  ms, stats_.fragments);
    std::string t = b;
    if (paused_) {
        // The exact options of `qraster render` that give this frame.
        t += " | paused " + pose_options(turntable(pose_, spin_deg_));
        if (have_errors_ && errors_.covered_both == 0) {
            t += " | vs reference: no pixel covered by both";
        } else if (have_errors_) {
            std::snprintf(b, sizeof b, " | vs reference: max %d, mean %.4f, PSNR %.2f dB", errors_.max_abs, errors_.mean_abs,
                          errors_.psnr_db);
            t += b;
        }
    }
    if (!empty_.empty()) t += " | nothing drawn: " + empty_;
    if (!problem_.empty()) t += " | " + problem_;
    if (!saved_.empty()) t += " | saved " + saved_;
    SDL_SetWindowTitle(window_, t.c_str());
}

void Viewer::move_light(glm::dvec3 d) {
    if (!pose_.set_light) {
        pose_.light = light_in_scene(loaded_);
        pose_.set_light = true;
    }
    pose_.light += d;
}

void Viewer::save() {
    const std::string prefix = a_.save_dir + "/qraster-" + mode_name(mode_) + (heat_ ? "-heat-" : "-");
    for (int k = 1; k < 10000; ++k) {
        char n[16];
        std::snprintf(n, sizeof n, "%03d.png", k);
        const std::string path = prefix + n;
        struct stat st;
        if (stat(path.c_str(), &st) == 0) continue;
        try {
            write_png(path, w_, h_, shown_.data());
            saved_ = path;
            std::printf("saved %s\n", path.c_str());
            std::fflush(stdout);
        } catch (const std::exception& e) {
            problem_ = e.what();
            std::fprintf(stderr, "qraster: %s\n", e.what());
        }
        return;
    }
}

void Viewer::key(const SDL_Keysym& k) {
    const bool ctrl = (k.mod & KMOD_CTRL) != 0;
    saved_.clear();
    switch (k.sym) {
        case SDLK_ESCAPE: running_ = false; return;
        case SDLK_1: case SDLK_KP_1: mode_ = Mode::diffuse; break;
        case SDLK_2: case SDLK_KP_2: mode_ = Mode::gouraud; break;
        case SDLK_3: case SDLK_KP_3: mode_ = Mode::phong; break;
        case SDLK_LEFT: pose_.rotate_deg.y -= kRotateStepDeg; break;
        case SDLK_RIGHT: pose_.rotate_deg.y += kRotateStepDeg; break;
        case SDLK_UP: pose_.rotate_deg.x -= kRotateStepDeg; break;
        case SDLK_DOWN: pose_.rotate_deg.x += kRotateStepDeg; break;
        // The light in the scene frame: A/D along X, Q/E along Y (down, up),
        // W/S along Z (away from a camera looking down -Z, towards it).
        case SDLK_a: move_light({-kLightStep, 0, 0}); break;
        case SDLK_d: move_light({kLightStep, 0, 0}); break;
        case SDLK_q: move_light({0, -kLightStep, 0}); break;
        case SDLK_e: move_light({0, kLightStep, 0}); break;
        case SDLK_w: move_light({0, 0, -kLightStep}); break;
        case SDLK_s:
            if (ctrl) {
                if (dirty_) draw(), dirty_ = false;  // keys before it in the same batch count
                save();
                set_title();
                return;
            }
            move_light({0, 0, kLightStep});
            break;
        case SDLK_SPACE: paused_ = !paused_; break;
        case SDLK_h: heat_ = !heat_; break;
        default: return;
    }
    dirty_ = true;
}

void Viewer::handle(const SDL_Event& e) {
    if (e.type == SDL_QUIT) running_ = false;
    else if (e.type == SDL_KEYDOWN) key(e.key.keysym);
    else if (e.type == SDL_WINDOWEVENT && e.window.event == SDL_WINDOWEVENT_EXPOSED) show();
}

int Viewer::run(Clock::time_point start) {
    open_window();
    paused_ = a_.paused;
    draw();
    const double open_ms = ms_between(start, Clock::now());
    std::printf("view: %s, %dx%d at zoom %d (%dx%d window), display %d Hz; first frame shown %.0f ms after the start\n",
                a_.scene.scene.c_str(), w_, h_, zoom_, w_ * zoom_, h_ * zoom_, refresh_hz_, open_ms);
    std::fflush(stdout);
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / refresh_hz_));
    auto last = Clock::now(), next = last;
    dirty_ = false;
    while (running_ && !(a_.frames > 0 && frames_ >= a_.frames)) {
        SDL_Event e;
        // Paused and nothing to redraw: sleep a little until an event comes.
        // Not SDL_WaitEventTimeout: SDL 2.26's X11 wait wakes itself with a
        // ClientMessage sent to the window on a second connection, and when
        // that message reaches the server after the window was destroyed (a
        // key that quits, handled inside the wait), the BadWindow error ends
        // the process with status 1 when SDL_Quit closes that connection.
        if (paused_ && !dirty_) {
            if (!SDL_PollEvent(&e)) {
                std::this_thread::sleep_for(std::chrono::milliseconds(10));
                last = Clock::now();
                continue;
            }
            handle(e);
            if (!paused_) last = Clock::now();  // the turntable resumes where it stopped
        }
        while (running_ && SDL_PollEvent(&e)) {
            const bool was_paused = paused_;
            handle(e);
            if (was_paused && !paused_) last = Clock::now();  // the turntable resumes where it stopped
        }
        if (!running_) break;
        const auto now = Clock::now();
        if (!paused_) {
            spin_deg_ = std::fmod(spin_deg_ + a_.spin * ms_between(last, now) / 1000.0, 360.0);
            interval_ms_.push_back(ms_between(last, now));
            dirty_ = true;
        }
        last = now;
        if (dirty_) {
            draw();
            dirty_ = false;
        }
        if (!paused_) {
            // One frame per display refresh (the window surface has no vsync).
            next = std::max(next + period, Clock::now());
            std::this_thread::sleep_until(next);
        }
    }
    const double period_ms = 1000.0 / refresh_hz_;
    const long late = std::count_if(interval_ms_.begin(), interval_ms_.end(), [&](double t) { return t > 1.5 * period_ms; });
    std::printf("view: %ld frames drawn, host render median %.2f ms/frame (conversion + integer core), frame interval median "
                "%.2f ms, %ld of %zu intervals over 1.5 refresh periods\n",
                frames_, median(render_ms_), median(interval_ms_), late, interval_ms_.size());
    return 0;
}

}  // namespace

Command add_view(CLI::App& app) {
    CLI::App* cmd = app.add_subcommand("view", "the panel simulator: a window showing the RGB565 framebuffer, animated");
    auto a = std::make_shared<ViewArgs>();
    add_scene_args(cmd, a->scene, true);
    cmd->add_option_function<std::string>(
           "--zoom", [a](const std::string& v) { a->zoom = parse_int("--zoom", v, 1, 16); },
           "each panel pixel as N x N window pixels (default: the largest that fits the screen)")
        ->type_name("N");
    cmd->add_flag("--paused", a->paused,
                  "start paused: the window shows exactly `qraster render` of the pose given (see the title)");
    cmd->add_option_function<std::string>(
           "--spin", [a](const std::string& v) { a->spin = parse_int("--spin", v, -3600, 3600); },
           "turntable speed, degrees per second (default 45)")
        ->type_name("DEG");
    cmd->add_option_function<std::string>(
           "--frames", [a](const std::string& v) { a->frames = parse_int("--frames", v, 1, 1000000); },
           "quit after N frames drawn (for measurements; default: at Esc)")
        ->type_name("N");
    cmd->add_option("--save-dir", a->save_dir, "where Ctrl+S saves the frame shown (default .)")->type_name("DIR");
    cmd->footer(
        "Keys: 1/2/3 diffuse/gouraud/phong; arrows rotate the mesh's node (10 degrees); W/A/S/D/Q/E move the light\n"
        "in the scene frame (5 units along -Z/-X/+Z/+X/-Y/+Y); space pauses; H toggles the error heat map against\n"
        "the double reference; Ctrl+S saves the frame shown as PNG; Esc or closing the window quits.");
    return {cmd, [a] {
                const auto start = Clock::now();
                struct stat st;
                if (stat(a->save_dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
                    throw std::runtime_error(a->save_dir + ": --save-dir is not a folder");
                check_writable(a->save_dir + "/qraster-view-check.png");
                Scene loaded = load_unposed(a->scene);
                Scene posed = loaded;
                apply_pose(posed, a->scene.pose);
                // A scene the core cannot hold fails here, before any window.
                convert(a->scene.scene, posed, a->scene.width, a->scene.height);
                Viewer v(*a, std::move(loaded));
                return v.run(start);
            }};
}

}  // namespace qr::cli
