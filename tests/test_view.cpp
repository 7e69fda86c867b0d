// qraster view (issue 13) on a real X server: Xvfb is started here (a test
// that cannot start it fails, it does not skip), keys go to the window with
// xdotool (XTEST, as a keyboard would send them) and the window is read back
// with xwd. Its pixels, scaled back by the zoom, must equal `qraster render`
// of the same pose and mode (the PNG and the raw RGB565 dump) exactly.
// Without a display, view says so in one line and exits non-zero while the
// other commands work.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_run.h"
#include "image.h"
#include "test_dir.h"

namespace qr::test {
bool send_wm_delete(const std::string& display, unsigned long window);  // x11_close.cpp
}

namespace {

namespace fs = std::filesystem;
using qr::test::CliRun;
using qr::test::shell_quote;
using Clock = std::chrono::steady_clock;

constexpr auto kPatience = std::chrono::seconds(20);  // for anything to appear (sanitizer builds are slow)

// Starts argv with stdout and stderr to files and DISPLAY set; keep_fd stays
// open in the child (Xvfb's -displayfd). Returns the child's pid.
pid_t spawn(const std::vector<std::string>& argv, const std::string& display, const fs::path& out, const fs::path& err,
            int keep_fd = -1) {
    const pid_t pid = fork();
    if (pid != 0) return pid;
    if (!display.empty()) setenv("DISPLAY", display.c_str(), 1);
    const int o = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), e = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(o, 1), dup2(e, 2);
    const int null = open("/dev/null", O_RDONLY);
    dup2(null, 0);
    for (int fd = 3; fd < 256; ++fd)
        if (fd != keep_fd) close(fd);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execvp(args[0], args.data());
    std::fprintf(stderr, "cannot run %s\n", args[0]);
    _exit(127);
}

// The exit status of pid, or -1 if it is still running after the wait.
int wait_exit(pid_t pid, std::chrono::milliseconds patience) {
    const auto end = Clock::now() + patience;
    for (;;) {
        int status = 0;
        if (waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        if (Clock::now() > end) return -1;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
}

// As wait_exit, and the child's CPU time (user + system) in *cpu_seconds.
int wait_exit_cpu(pid_t pid, std::chrono::milliseconds patience, double* cpu_seconds) {
    const auto end = Clock::now() + patience;
    for (;;) {
        int status = 0;
        struct rusage u {};
        if (wait4(pid, &status, WNOHANG, &u) == pid) {
            *cpu_seconds = double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + double(u.ru_utime.tv_usec + u.ru_stime.tv_usec) / 1e6;
            return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        }
        if (Clock::now() > end) return -1;
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
}

struct WindowImage {
    int width = 0, height = 0, visual_class = -1;
    std::vector<uint8_t> rgb;
};

uint32_t be32(const std::string& s, size_t at) {
    const auto* p = reinterpret_cast<const uint8_t*>(s.data() + at);
    return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3];
}

uint16_t be16(const std::string& s, size_t at) {
    return static_cast<uint16_t>(uint8_t(s[at]) << 8 | uint8_t(s[at + 1]));
}

// An xwd dump (X11 XWD file version 7, ZPixmap, 32 bits per pixel): a
// header of big-endian 32-bit fields, the window name, the window's colour
// map (12-byte XWDColor entries), then the pixels in the header's byte
// order. TrueColor: each mask's bits are the colour. DirectColor (the visual
// SDL prefers): each mask's bits index the colour map, whose entry i xwd
// queried for index i in every field.
WindowImage parse_xwd(const std::string& f) {
    WindowImage img;
    if (f.size() < 100) {
        ADD_FAILURE() << "xwd: " << f.size() << " bytes";
        return img;
    }
    const uint32_t header = be32(f, 0), version = be32(f, 4), format = be32(f, 8), bpp = be32(f, 44), line = be32(f, 48);
    const uint32_t byte_order = be32(f, 28), masks[3] = {be32(f, 56), be32(f, 60), be32(f, 64)}, colours = be32(f, 76);
    EXPECT_EQ(version, 7u);
    EXPECT_EQ(format, 2u) << "ZPixmap";
    EXPECT_EQ(bpp, 32u);
    img.visual_class = static_cast<int>(be32(f, 52));
    const bool direct = img.visual_class == 5;
    EXPECT_TRUE(direct || img.visual_class == 4) << "visual class " << img.visual_class << ": not TrueColor or DirectColor";
    img.width = static_cast<int>(be32(f, 16)), img.height = static_cast<int>(be32(f, 20));
    const size_t pixels = header + size_t(colours) * 12;
    if (f.size() < pixels + size_t(line) * img.height) {
        ADD_FAILURE() << "xwd: " << f.size() << " bytes, too short for " << img.width << "x" << img.height;
        return img;
    }
    img.rgb.resize(size_t(img.width) * img.height * 3);
    for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
            const auto* p = reinterpret_cast<const uint8_t*>(f.data() + pixels + size_t(y) * line + size_t(x) * 4);
            const uint32_t v = byte_order == 0 ? uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24
                                               : uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3];
            for (int c = 0; c < 3; ++c) {
                uint32_t m = masks[c], s = v & m;
                while (m && !(m & 1)) m >>= 1, s >>= 1;
                if (direct) {
                    if (s >= colours) {
                        ADD_FAILURE() << "xwd: colour index " << s << " beyond the " << colours << " entries";
                        return img;
                    }
                    s = be16(f, header + size_t(s) * 12 + 4 + 2 * size_t(c)) >> 8;  // XColor: 16 bits a channel
                }
                img.rgb[(size_t(y) * img.width + x) * 3 + c] = static_cast<uint8_t>(s);
            }
        }
    return img;
}

class View : public qr::test::TestDir {
protected:
    View() : TestDir("qr_view_") {}

    void SetUp() override {
        TestDir::SetUp();
        // Xvfb picks a free display and writes its number to the pipe once it
        // accepts clients.
        int fds[2];
        ASSERT_EQ(pipe(fds), 0);
        xvfb_ = spawn({QR_XVFB, "-displayfd", std::to_string(fds[1]), "-screen", "0", "1024x768x24", "-nolisten", "tcp",
                       "-noreset"},
                      "", file("xvfb.out"), file("xvfb.err"), fds[1]);
        close(fds[1]);
        pollfd p{fds[0], POLLIN, 0};
        std::string number;
        char c;
        while (poll(&p, 1, 20000) == 1 && read(fds[0], &c, 1) == 1 && c != '\n') number += c;
        close(fds[0]);
        ASSERT_FALSE(number.empty()) << "Xvfb (" << QR_XVFB << ") did not start: " << qr::test::read_all(file("xvfb.err"));
        display_ = ":" + number;
    }

    void TearDown() override {
        if (view_ > 0 && wait_exit(view_, std::chrono::milliseconds(0)) < 0) {
            kill(view_, SIGKILL);
            waitpid(view_, nullptr, 0);
            ADD_FAILURE() << "qraster view was still running";
        }
        if (xvfb_ > 0) {
            kill(xvfb_, SIGTERM);
            if (wait_exit(xvfb_, std::chrono::seconds(10)) < 0) kill(xvfb_, SIGKILL), waitpid(xvfb_, nullptr, 0);
        }
        TestDir::TearDown();
    }

    // An X client with this test's display; its stdout, and its exit status in *status.
    std::string x(const std::string& command, int* status = nullptr) {
        const std::string cmd = "DISPLAY=" + display_ + " timeout 20 " + command + " 2>" + shell_quote(file("x.err").string());
        FILE* p = popen(cmd.c_str(), "r");
        std::string out;
        char b[4096];
        for (size_t n; p && (n = std::fread(b, 1, sizeof b, p)) > 0;) out.append(b, n);
        const int s = p ? pclose(p) : -1;
        if (status) *status = WIFEXITED(s) ? WEXITSTATUS(s) : -1;
        return out;
    }
    void x_ok(const std::string& command) {
        int status = 0;
        x(command, &status);
        EXPECT_EQ(status, 0) << command << ": " << qr::test::read_all(file("x.err"));
    }

    // Starts qraster view and finds its window (the only one on this server).
    void start_view(const std::vector<std::string>& args) {
        std::vector<std::string> argv = {QR_CLI_PATH, "view", scene_, "--save-dir", dir.string()};
        argv.insert(argv.end(), args.begin(), args.end());
        view_ = spawn(argv, display_, file("view.out"), file("view.err"));
        const auto end = Clock::now() + kPatience;
        while (window_.empty() && Clock::now() < end) {
            std::istringstream ids(x(std::string(QR_XDOTOOL) + " search --name '^qraster view'"));
            ids >> window_;
            if (window_.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
        }
        ASSERT_FALSE(window_.empty()) << "no qraster view window; stderr: " << qr::test::read_all(file("view.err"));
    }

    std::string title() {
        std::string t = x(std::string(QR_XDOTOOL) + " getwindowname " + window_);
        if (!t.empty() && t.back() == '\n') t.pop_back();
        return t;
    }
    // The title once it contains every one of parts: view sets it after the
    // frame it describes is in the window.
    std::string wait_title(const std::vector<std::string>& parts) {
        const auto end = Clock::now() + kPatience;
        std::string t;
        for (;;) {
            t = title();
            bool all = true;
            for (const auto& p : parts) all = all && t.find(p) != std::string::npos;
            if (all) return t;
            if (Clock::now() > end) break;
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
        ADD_FAILURE() << "title never showed " << ::testing::PrintToString(parts) << "; it is: " << t;
        return t;
    }
    void keys(const std::string& names) {
        x_ok(std::string(QR_XDOTOOL) + " windowfocus --sync " + window_);
        x_ok(std::string(QR_XDOTOOL) + " key --delay 30 " + names);
    }

    WindowImage screenshot() {
        x_ok(std::string(QR_XWD) + " -id " + window_ + " -silent -out " + shell_quote(file("w.xwd").string()));
        return parse_xwd(qr::test::read_all(file("w.xwd")));
    }

    // The window, each zoom x zoom block one pixel, against an RGB888 image.
    static void expect_window_is(const WindowImage& win, int w, int h, int zoom, const std::vector<uint8_t>& rgb,
                                 const std::string& what) {
        ASSERT_EQ(win.width, w * zoom) << what;
        ASSERT_EQ(win.height, h * zoom) << what;
        ASSERT_EQ(rgb.size(), size_t(w) * h * 3) << what;
        long wrong = 0;
        std::string first;
        for (int y = 0; y < win.height; ++y)
            for (int X = 0; X < win.width; ++X)
                for (int c = 0; c < 3; ++c) {
                    const uint8_t got = win.rgb[(size_t(y) * win.width + X) * 3 + c];
                    const uint8_t want = rgb[(size_t(y / zoom) * w + X / zoom) * 3 + c];
                    if (got != want && wrong++ == 0)
                        first = "window (" + std::to_string(X) + "," + std::to_string(y) + ") channel " + std::to_string(c) + ": " +
                                std::to_string(got) + ", want " + std::to_string(want);
                }
        EXPECT_EQ(wrong, 0) << what << ": " << first;
    }

    // `qraster render` (or compare: its heat map) of the scene view shows; RGB888.
    std::vector<uint8_t> cli_image(const std::vector<std::string>& args, const std::string& output) {
        std::vector<std::string> a = args;
        a.insert(a.begin() + 1, scene_);
        a.push_back(output);
        a.push_back(file("r.png").string());
        const CliRun r = qr::test::run_cli(dir, a);
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return png(file("r.png"));
    }
    static std::vector<uint8_t> png(const fs::path& p) {
        int w = 0, h = 0;
        std::vector<uint8_t> rgb;
        EXPECT_TRUE(qr::host::read_png(p.string(), &w, &h, rgb)) << p;
        return rgb;
    }

    // The window against `qraster render` of mode and pose: the PNG, and the
    // raw RGB565 dump (each window pixel back to RGB565).
    void expect_window_renders(int w, int h, int zoom, const std::string& mode, const std::vector<std::string>& pose) {
        std::vector<std::string> args = {"render", "--size", std::to_string(w) + "x" + std::to_string(h), "--mode", mode,
                                         "--raw", file("r.raw").string()};
        args.insert(args.end(), pose.begin(), pose.end());
        const std::vector<uint8_t> rgb = cli_image(args, "--out");
        const WindowImage win = screenshot();
        const std::string what = "render --mode " + mode + " " + ::testing::PrintToString(pose);
        expect_window_is(win, w, h, zoom, rgb, what);
        const std::string raw = qr::test::read_all(file("r.raw"));
        ASSERT_EQ(raw.size(), size_t(w) * h * 2);
        long wrong = 0;
        for (int y = 0; y < win.height && win.width == w * zoom; ++y)
            for (int X = 0; X < win.width; ++X) {
                const uint8_t* p = &win.rgb[(size_t(y) * win.width + X) * 3];
                const size_t i = (size_t(y / zoom) * w + X / zoom) * 2;
                wrong += qr::host::rgb888_to_rgb565(p[0], p[1], p[2]) != (uint8_t(raw[i]) | uint8_t(raw[i + 1]) << 8);
            }
        EXPECT_EQ(wrong, 0) << what << ": window pixels that are not the RGB565 dump";
    }

    void close_window() {
        EXPECT_TRUE(qr::test::send_wm_delete(display_, std::stoul(window_))) << display_;
        const int status = wait_exit(view_, kPatience);
        EXPECT_EQ(status, 0) << "stderr: " << qr::test::read_all(file("view.err"));
        if (status >= 0) view_ = -1;
    }

    void quit_view() {
        keys("Escape");
        const int status = wait_exit(view_, kPatience);
        EXPECT_EQ(status, 0) << "stderr: " << qr::test::read_all(file("view.err"));
        if (status >= 0) view_ = -1;  // reaped
        EXPECT_NE(qr::test::read_all(file("view.out")).find("frames drawn"), std::string::npos);
    }

    pid_t xvfb_ = -1, view_ = -1;
    std::string display_, window_;
    std::string scene_ = QR_DEFAULT_SCENE;  // what start_view shows
};

TEST_F(View, KeysGiveTheFramesOfRenderForTheSamePoseAndMode) {
    start_view({"--paused", "--mode", "diffuse", "--rotate", "0,30,0", "--light", "10,30,0", "--zoom", "3"});
    // Paused, the title has the mode, the host time, the fragments, the pose
    // and the error figures against the reference.
    wait_title({"view: diffuse |", " ms/frame | ", " fragments | ", "paused --rotate 0,30,0 --light 10,30,0 | vs reference: max "});
    expect_window_renders(240, 240, 3, "diffuse", {"--rotate", "0,30,0", "--light", "10,30,0"});

    keys("3 Right d");  // phong, the node 10 degrees about Y, the light 5 along +X of the scene frame
    wait_title({"view: phong |", "paused --rotate 0,40,0 --light 15,30,0 |"});
    expect_window_renders(240, 240, 3, "phong", {"--rotate", "0,40,0", "--light", "15,30,0"});

    keys("2 Up w");  // gouraud, -10 degrees about X, the light 5 along -Z
    wait_title({"view: gouraud |", "paused --rotate -10,40,0 --light 15,30,-5 |"});
    const std::vector<std::string> pose = {"--rotate", "-10,40,0", "--light", "15,30,-5"};
    expect_window_renders(240, 240, 3, "gouraud", pose);

    // H: the heat map of `qraster compare`; Ctrl+S saves what is shown.
    keys("h");
    wait_title({"view: gouraud heat map |", "paused --rotate -10,40,0 --light 15,30,-5 | vs reference: max "});
    std::vector<std::string> compare = {"compare", "--size", "240x240", "--mode", "gouraud"};
    compare.insert(compare.end(), pose.begin(), pose.end());
    const std::vector<uint8_t> heat = cli_image(compare, "--heatmap");
    expect_window_is(screenshot(), 240, 240, 3, heat, "compare --heatmap");
    keys("ctrl+s");
    wait_title({"saved " + file("qraster-gouraud-heat-001.png").string()});
    EXPECT_TRUE(png(file("qraster-gouraud-heat-001.png")) == heat);
    keys("h ctrl+s");
    wait_title({"saved " + file("qraster-gouraud-001.png").string()});
    std::vector<std::string> render = {"render", "--size", "240x240", "--mode", "gouraud"};
    render.insert(render.end(), pose.begin(), pose.end());
    EXPECT_TRUE(png(file("qraster-gouraud-001.png")) == cli_image(render, "--out"));

    // The other keys: diffuse, +10 degrees about X, the light 10 along -X, 5
    // along -Y (Q, E, Q) and 5 along +Z (S alone moves the light).
    keys("1 Down a a q e q s");
    wait_title({"view: diffuse |", "paused --rotate 0,40,0 --light 5,25,0 |"});
    expect_window_renders(240, 240, 3, "diffuse", {"--rotate", "0,40,0", "--light", "5,25,0"});
    quit_view();
}

TEST_F(View, DefaultZoomFitsTheScreenAndThePanelSetsTheSize) {
    // 320x240 on the 1024x768 screen: zoom 2 is the largest within 90% of it.
    start_view({"--paused", "--panel", "ili9341-320x240"});
    wait_title({"view: phong |", "paused --rotate 0,0,0 |"});
    expect_window_renders(320, 240, 2, "phong", {});
    quit_view();
}

TEST_F(View, TheTurntableTurnsPausesOnAFrameRenderGivesAndClosingTheWindowQuits) {
    start_view({"--zoom", "1", "--spin", "90"});
    wait_title({"view: phong |", "fragments"});
    const WindowImage a = screenshot();
    // It turns: a later screenshot differs (polled, so a loaded machine only waits longer).
    bool turned = false;
    for (const auto end = Clock::now() + kPatience; !turned && Clock::now() < end;) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        turned = !(a.rgb == screenshot().rgb);
    }
    EXPECT_TRUE(turned) << "the turntable did not turn";
    keys("space");
    const std::string t = wait_title({"paused --rotate "});
    // The pose in the title is one render reproduces: "paused OPTIONS |".
    const size_t from = t.find("paused ") + 7, to = t.find(" |", from);
    std::istringstream words(t.substr(from, to - from));
    std::vector<std::string> pose;
    for (std::string w; words >> w;) pose.push_back(w);
    ASSERT_EQ(pose.size(), 2u) << t;
    EXPECT_NE(pose[1], "0,0,0") << "paused before it turned";
    expect_window_renders(240, 240, 1, "phong", pose);
    close_window();
}

// A frame that draws nothing (issue 12): the title says why while it is
// shown, and stderr once, for the first such frame, as animate does.
TEST_F(View, AFrameThatDrawsNothingSaysWhyInTheTitleAndOnceOnStderr) {
    // A triangle wound clockwise seen from the camera at +Z: its front faces
    // away until it turns past 90 degrees about Y.
    scene_ = file("away.gltf").string();
    qr::test::write_all(scene_, qr::test::triangle_gltf(false));
    const std::string why =
        "nothing drawn: the mesh faces away from the camera (1 triangle, seen from the back; back faces are not drawn)";
    start_view({"--paused", "--size", "64x64", "--zoom", "2", "--rotate", "0,60,0"});
    wait_title({"paused --rotate 0,60,0 |", " | " + why});
    expect_window_renders(64, 64, 2, "phong", {"--rotate", "0,60,0"});  // black, as render draws it
    keys("Right Right Right Right Right Right");  // 120 degrees: its front faces the camera
    const std::string drawn = wait_title({"paused --rotate 0,120,0 |"});
    EXPECT_EQ(drawn.find("nothing drawn"), std::string::npos) << drawn;
    expect_window_renders(64, 64, 2, "phong", {"--rotate", "0,120,0"});
    const WindowImage lit = screenshot();
    EXPECT_TRUE(std::any_of(lit.rgb.begin(), lit.rgb.end(), [](uint8_t v) { return v > 0; })) << "nothing drawn at 120 degrees";
    keys("Left Left Left Left Left Left");  // back to 60: nothing drawn again
    wait_title({"paused --rotate 0,60,0 |", " | " + why});
    quit_view();
    // qraster's lines (a sanitizer build adds its report of suppressions at exit).
    std::istringstream lines(qr::test::read_all(file("view.err")));
    std::string err;
    for (std::string line; std::getline(lines, line);)
        if (line.rfind("qraster: ", 0) == 0) err += line + "\n";
    EXPECT_EQ(err, "qraster: " + scene_ + ": notice: meshes[0]: 1 primitive without NORMAL: computed smooth area-weighted normals\n"
                   "qraster: " + scene_ + ": notice: meshes[0].primitives[0] has no material: glTF's default (white) with the "
                   "default Phong coefficients (ka 0.1, kd 0.6, ks 0.3, shininess 100)\n"
                   "qraster: " + scene_ + ": notice: no light: using a white point light above the mesh and in front of it, at "
                   "(0, 5.37401, 5.37401) in the scene frame\n"
                   "qraster: " + scene_ + ": warning: frame 0 (--rotate 0,60,0): " + why + "\n");
}

#if defined(__SANITIZE_ADDRESS__)
constexpr double kSanitizerTime = 5;  // what ASan + UBSan cost (as tests/test_resources.cpp)
#else
constexpr double kSanitizerTime = 1;
#endif

// Issue 13: view opens in under a second and draws at the display's refresh
// on one core, for the default scene (at zoom 3, the README's figure).
TEST_F(View, OpensWithinASecondAndDrawsAtTheRefreshOnOneCore) {
    // The whole of a run that quits after its first frame: start, the
    // scene loaded, the window opened, the frame shown, SDL shut down.
    const auto start = Clock::now();
    view_ = spawn({QR_CLI_PATH, "view", scene_, "--zoom", "3", "--save-dir", dir.string(), "--frames", "1"}, display_,
                  file("view.out"), file("view.err"));
    double cpu = 0;
    int status = wait_exit_cpu(view_, kPatience, &cpu);
    const double first_s = std::chrono::duration<double>(Clock::now() - start).count();
    ASSERT_EQ(status, 0) << qr::test::read_all(file("view.err"));
    view_ = -1;
    std::string out = qr::test::read_all(file("view.out"));
    int hz = 0, shown_ms = -1;
    ASSERT_EQ(std::sscanf(out.substr(out.find("display ")).c_str(), "display %d Hz; first frame shown %d ms", &hz, &shown_ms), 2)
        << out;
    std::printf("[ view] --frames 1: %.3f s from the start to the exit, first frame shown %d ms after the start; %d Hz\n",
                first_s, shown_ms, hz);
    EXPECT_LT(first_s, 1.0 * kSanitizerTime);
    EXPECT_LT(shown_ms, 1000 * kSanitizerTime);
    ASSERT_GT(hz, 0);

    // Two seconds of the turntable: a frame every refresh period, and the
    // CPU the view takes (it has one thread that renders) well within one core.
    const long frames = 2 * hz;
    const auto t0 = Clock::now();
    view_ = spawn({QR_CLI_PATH, "view", scene_, "--zoom", "3", "--save-dir", dir.string(), "--frames", std::to_string(frames)},
                  display_, file("view.out"), file("view.err"));
    status = wait_exit_cpu(view_, kPatience, &cpu);
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    ASSERT_EQ(status, 0) << qr::test::read_all(file("view.err"));
    view_ = -1;
    out = qr::test::read_all(file("view.out"));
    long drawn = 0, late = 0, intervals = 0;
    double render_ms = 0, interval_ms = 0;
    const size_t at = out.find("view: ", out.find('\n'));
    ASSERT_NE(at, std::string::npos) << out;
    ASSERT_EQ(std::sscanf(out.c_str() + at,
                          "view: %ld frames drawn, host render median %lf ms/frame (conversion + integer core), frame "
                          "interval median %lf ms, %ld of %ld intervals",
                          &drawn, &render_ms, &interval_ms, &late, &intervals),
              5)
        << out;
    const double period_ms = 1000.0 / hz;
    std::printf("[ view] --frames %ld: %.2f s wall, %.2f s CPU (%.2f ms a frame); render median %.2f ms, interval median "
                "%.2f ms (period %.2f), %ld of %ld intervals over 1.5 periods\n",
                frames, wall, cpu, 1000 * cpu / drawn, render_ms, interval_ms, period_ms, late, intervals);
    EXPECT_EQ(drawn, frames);
    EXPECT_EQ(intervals, frames - 1);
    // One core is enough: the CPU per frame is below the period. This holds
    // whatever the load; the intervals do not: with both cores of the shared
    // machine busy (a build beside the test) the median interval was 19.9 ms
    // at 60 Hz, 7 to 10 of 119 over 1.5 periods (alone: 16.67 ms, 0).
    EXPECT_LT(1000 * cpu / drawn, period_ms * kSanitizerTime);
    // Paced at the refresh: the loop sleeps to the next period, so the median
    // interval is one period (at 30 Hz pacing it would be two), few are late.
    EXPECT_GE(interval_ms, 0.9 * period_ms);
    EXPECT_LE(interval_ms, 1.5 * period_ms * kSanitizerTime);
    EXPECT_LE(late, intervals / 4 + (kSanitizerTime > 1 ? intervals : 0));
}

class ViewWithoutDisplay : public qr::test::TestDir {
protected:
    ViewWithoutDisplay() : TestDir("qr_view_nodisplay_") {}
};

TEST_F(ViewWithoutDisplay, SaysSoInOneLineAndTheOtherCommandsWork) {
    const std::string no_display = "env -u DISPLAY -u WAYLAND_DISPLAY -u SDL_VIDEODRIVER ";
    const CliRun r = qr::test::run_cli(dir, {"view"}, no_display);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err.rfind("qraster: view: no display found (", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("DISPLAY is not set"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("xvfb-run"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    const CliRun render = qr::test::run_cli(dir, {"render", QR_DEFAULT_SCENE, "--out", file("a.png").string()}, no_display);
    EXPECT_EQ(render.exit_code, 0) << render.err;
    const CliRun animate = qr::test::run_cli(
        dir, {"animate", "--size", "32x32", "--frames", "2", "--out", file("b.png").string()}, no_display);
    EXPECT_EQ(animate.exit_code, 0) << animate.err;
    const CliRun compare = qr::test::run_cli(
        dir, {"compare", QR_DEFAULT_SCENE, "--size", "32x32", "--heatmap", file("c.png").string()}, no_display);
    EXPECT_EQ(compare.exit_code, 0) << compare.err;
    EXPECT_TRUE(fs::exists(file("a.png")) && fs::exists(file("b.png")) && fs::exists(file("c.png")));
}

}  // namespace
