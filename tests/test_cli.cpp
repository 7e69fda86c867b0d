// The qraster command line on bad input (issue 6): unknown options, sizes out
// of range, outputs that cannot be written, broken scene files. Each failure
// is one line on stderr naming the problem (and the file), a non-zero exit
// and no output file; an existing output stays byte for byte what it was.
// Runs the built binary (QR_CLI_PATH).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_run.h"
#include "image.h"
#include "test_dir.h"

namespace {

namespace fs = std::filesystem;

using qr::test::CliRun;
using qr::test::read_all;
using qr::test::write_all;

// A triangle facing a camera, embedded buffer: renders in a few milliseconds.
const std::string kTriangleGltf = qr::test::triangle_gltf();

class Cli : public qr::test::TestDir {
protected:
    Cli() : TestDir("qr_cli_") {}
    void SetUp() override {
        TestDir::SetUp();
        scene = (dir / "tri.gltf").string();
        write_all(scene, kTriangleGltf);
    }

    // shell: commands run by /bin/sh before the program (exec'd), e.g. a ulimit.
    CliRun run(const std::vector<std::string>& args, const std::string& shell = "") const {
        return qr::test::run_cli(dir, args, shell);
    }
    std::string path(const std::string& name) const { return (dir / name).string(); }

    // Nothing but the scene files in the test folder: no output, no ".tmp".
    void expect_no_outputs(const std::vector<std::string>& keep) const {
        for (const auto& e : fs::directory_iterator(dir)) {
            const std::string name = e.path().filename().string();
            EXPECT_NE(std::find(keep.begin(), keep.end(), name), keep.end()) << "left behind: " << name;
        }
    }

    std::string scene;
};

// The one stderr line, exit code and no output of a failing run.
void expect_failure(const CliRun& r, int code, const std::string& line) {
    EXPECT_EQ(r.exit_code, code);
    EXPECT_EQ(r.err, line + "\n");
    EXPECT_EQ(r.out, "");
}

TEST_F(Cli, RendersThePngAndRawItIsAskedFor) {
    const CliRun r = run({"render", scene, "--out", path("a.png"), "--raw", path("a.raw"), "--size", "32x24"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out, path("a.png") + ": phong 32x24, 1 triangles drawn, 162 px shaded\n");
    // No light in the file: one notice line per default, none an error.
    EXPECT_EQ(r.err, "qraster: " + scene + ": notice: meshes[0]: 1 primitive without NORMAL: computed smooth area-weighted normals\n"
                     "qraster: " + scene + ": notice: meshes[0].primitives[0] has no material: glTF's default (white) with the default Phong "
                     "coefficients (ka 0.1, kd 0.6, ks 0.3, shininess 100)\n"
                     "qraster: " + scene + ": notice: no light: using a white point light above the mesh and in front of it, at (0, 5.37401, "
                     "5.37401) in the scene frame\n");
    int w = 0, h = 0;
    std::vector<uint8_t> rgb;
    ASSERT_TRUE(qr::host::read_png(path("a.png"), &w, &h, rgb));
    EXPECT_EQ(w, 32);
    EXPECT_EQ(h, 24);
    EXPECT_EQ(fs::file_size(path("a.raw")), 32u * 24u * 2u);
    expect_no_outputs({"tri.gltf", "a.png", "a.raw"});
}

TEST_F(Cli, UnknownOption) {
    expect_failure(run({"render", scene, "--out", path("a.png"), "--bogus"}), 2,
                   "qraster: unknown option '--bogus' (try: qraster help)");
    expect_no_outputs({"tri.gltf"});
}

TEST_F(Cli, UnknownCommand) {
    expect_failure(run({"rendr", scene}), 2, "qraster: unknown command 'rendr' (try: qraster help)");
}

TEST_F(Cli, OptionWithoutItsValue) {
    expect_failure(run({"render", scene, "--out"}), 2, "qraster: --out: missing value");
    expect_no_outputs({"tri.gltf"});
}

TEST_F(Cli, SizeZero) {
    expect_failure(run({"render", scene, "--out", path("a.png"), "--size", "0x0"}), 2,
                   "qraster: --size: 0x0 outside 1x1 .. 2048x2048");
    expect_no_outputs({"tri.gltf"});
}

TEST_F(Cli, SizeHuge) {
    expect_failure(run({"render", scene, "--out", path("a.png"), "--size", "100000x100000"}), 2,
                   "qraster: --size: 100000x100000 outside 1x1 .. 2048x2048");
    expect_no_outputs({"tri.gltf"});
}

TEST_F(Cli, SizeNotWxH) {
    expect_failure(run({"render", scene, "--out", path("a.png"), "--size", "64x64x"}), 2,
                   "qraster: --size: expected WxH, got '64x64x'");
}

TEST_F(Cli, OutputInProc) {
    // /proc takes no new files, even from root (for whom access(W_OK) says yes).
    expect_failure(run({"render", scene, "--out", "/proc/qr_cli_test.png"}), 1,
                   "qraster: /proc/qr_cli_test.png: cannot write there (No such file or directory)");
    EXPECT_FALSE(fs::exists("/proc/qr_cli_test.png"));
}

TEST_F(Cli, OutputInAFolderThatDoesNotExist) {
    const std::string out = path("none/a.png");
    expect_failure(run({"render", scene, "--out", out}), 1,
                   "qraster: " + out + ": cannot write there (No such file or directory)");
    expect_no_outputs({"tri.gltf"});
}

TEST_F(Cli, OutputIsAFolder) {
    fs::create_directory(path("a.png"));
    expect_failure(run({"render", scene, "--out", path("a.png")}), 1,
                   "qraster: " + path("a.png") + ": cannot write there (it is a folder)");
    expect_no_outputs({"tri.gltf", "a.png"});
}

TEST_F(Cli, RawDumpThatCannotBeWrittenStopsBeforeThePng) {
    const std::string raw = path("none/a.raw");
    expect_failure(run({"render", scene, "--out", path("a.png"), "--raw", raw}), 1,
                   "qraster: " + raw + ": cannot write there (No such file or directory)");
    expect_no_outputs({"tri.gltf"});
}

TEST_F(Cli, HeatmapThatCannotBeWritten) {
    expect_failure(run({"compare", scene, "--heatmap", "/proc/qr_cli_heat.png"}), 1,
                   "qraster: /proc/qr_cli_heat.png: cannot write there (No such file or directory)");
}

TEST_F(Cli, MissingSceneFile) {
    const std::string missing = path("none.gltf");
    expect_failure(run({"render", missing, "--out", path("a.png")}), 1, "qraster: " + missing + ": file: no such file");
    expect_no_outputs({"tri.gltf"});
}

TEST_F(Cli, BrokenSceneFile) {
    std::string text = kTriangleGltf;
    text.replace(text.find("\"count\":3"), 9, "\"count\":4");  // the accessor overruns its view
    write_all(path("bad.gltf"), text);
    expect_failure(run({"render", path("bad.gltf"), "--out", path("a.png")}), 1,
                   "qraster: " + path("bad.gltf") +
                       ": accessors[0]: 4 elements of 12 bytes, stride 12, from byteOffset 0 overrun bufferViews[0] "
                       "(36 bytes)");
    expect_no_outputs({"tri.gltf", "bad.gltf"});
}

TEST_F(Cli, TruncatedSceneFile) {
    const std::string text = kTriangleGltf;
    write_all(path("cut.gltf"), text.substr(0, 100));
    const CliRun r = run({"render", path("cut.gltf"), "--out", path("a.png")});
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err.rfind("qraster: " + path("cut.gltf") + ": JSON: [json.exception.parse_error.101] parse error", 0), 0u)
        << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
    expect_no_outputs({"tri.gltf", "cut.gltf"});
}

TEST_F(Cli, SceneTheCoreCannotHoldIsOneLineWithoutTheNotices) {
    // 1e30 units: loads (with notices: no normals, material or light) but no
    // fixed-point scale holds it. Only the error is printed.
    std::string text = kTriangleGltf;
    text.replace(text.find("AACAvwAAgL8AAAAAAACAPwAAgL8AAAAAAAAAAAAAgD8AAAAA"), 48,
                 "yvJJ8crySfEAAAAAyvJJccrySfEAAAAAAAAAAMrySXEAAAAA");  // the same triangle times 1e30
    write_all(path("huge.gltf"), text);
    expect_failure(run({"render", path("huge.gltf"), "--out", path("a.png")}), 1,
                   "qraster: " + path("huge.gltf") + ": mesh: extent 1e+30 outside what any fixed-point scale can hold");
    expect_no_outputs({"tri.gltf", "huge.gltf"});
}

TEST_F(Cli, DefaultCommandWithABrokenSceneCreatesNoFolder) {
    const std::string missing = path("none.gltf");
    expect_failure(run({"--scene", missing, "--out-dir", path("out")}), 1, "qraster: " + missing + ": file: no such file");
    EXPECT_FALSE(fs::exists(path("out")));
}

TEST_F(Cli, ExistingOutputsUntouchedByFailingRuns) {
    const std::string png = path("good.png"), raw = path("good.raw");
    ASSERT_EQ(run({"render", scene, "--out", png, "--raw", raw, "--size", "16x16"}).exit_code, 0);
    const std::string png_bytes = read_all(png), raw_bytes = read_all(raw);
    ASSERT_GT(png_bytes.size(), 0u);
    ASSERT_EQ(raw_bytes.size(), 16u * 16u * 2u);
    write_all(path("bad.gltf"), "{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [");
    // Each at another size, so an output it wrote would differ.
    const std::vector<std::vector<std::string>> failing = {
        {"render", path("bad.gltf"), "--out", png, "--raw", raw, "--size", "20x20"},           // broken scene
        {"render", path("none.gltf"), "--out", png, "--raw", raw, "--size", "20x20"},          // missing scene
        {"render", scene, "--out", png, "--raw", raw, "--size", "0x0"},                        // bad size
        {"render", scene, "--out", png, "--raw", raw, "--size", "20x20", "--bogus"},           // bad option
        {"render", scene, "--out", png, "--raw", "/proc/qr_cli_test.raw", "--size", "20x20"},  // raw cannot be written
        {"render", scene, "--out", "/proc/qr_cli_test.png", "--raw", raw, "--size", "20x20"},  // PNG cannot be written
        {"render", scene, "--out", png, "--gray-raw", path("none/g.raw"), "--size", "20x20"},  // gray dump cannot be written
        {"compare", path("bad.gltf"), "--heatmap", png, "--size", "20x20"},                    // broken scene, heat map
    };
    for (const auto& args : failing) {
        const CliRun r = run(args);
        EXPECT_NE(r.exit_code, 0) << args[1];
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
        EXPECT_EQ(read_all(png), png_bytes) << "PNG changed by: " << args[1] << " " << args.back();
        EXPECT_EQ(read_all(raw), raw_bytes) << "raw changed by: " << args[1] << " " << args.back();
    }
    expect_no_outputs({"tri.gltf", "bad.gltf", "good.png", "good.raw"});
}

// A write that fails after another output of the same run was written (here
// a file size limit the PNG fits under and the raw dump does not): neither
// output changes and no staged file is left. SIGXFSZ is ignored so that the
// write fails with EFBIG instead of killing the program.
TEST_F(Cli, AWriteFailingHalfwayLeavesEveryOutputAsItWas) {
    const std::string png = path("good.png"), raw = path("good.raw");
    ASSERT_EQ(run({"render", scene, "--out", png, "--raw", raw, "--size", "16x16"}).exit_code, 0);
    const std::string png_bytes = read_all(png), raw_bytes = read_all(raw);
    // 200x200: the raw dump is 80,000 B, the PNG of one triangle a few KB; the limit is 40,960 B.
    const CliRun r = run({"render", scene, "--out", png, "--raw", raw, "--size", "200x200"},
                         "trap '' XFSZ; ulimit -f 80; exec ");
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_NE(r.err.find("qraster: " + raw + ".new: write"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(read_all(png), png_bytes);
    EXPECT_EQ(read_all(raw), raw_bytes);
    expect_no_outputs({"tri.gltf", "good.png", "good.raw"});
    // Without the limit the same run replaces both.
    ASSERT_EQ(run({"render", scene, "--out", png, "--raw", raw, "--size", "200x200"}).exit_code, 0);
    EXPECT_EQ(fs::file_size(raw), 200u * 200u * 2u);
    EXPECT_NE(read_all(png), png_bytes);
    expect_no_outputs({"tri.gltf", "good.png", "good.raw"});
}

// compare on a frame where neither image covers a pixel (the camera looks
// away from the triangle): no PSNR, not 99 dB (issue 12).
TEST_F(Cli, CompareWithNoCommonPixelGivesNoPsnr) {
    std::string text = kTriangleGltf;
    const std::string front = R"("translation":[0,0,3])";
    ASSERT_NE(text.find(front), std::string::npos);
    text.replace(text.find(front), front.size(), R"("translation":[0,0,-3])");
    write_all(path("away.gltf"), text);
    const CliRun r = run({"compare", path("away.gltf"), "--heatmap", path("heat.png"), "--size", "20x20"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.err.find("qraster: " + path("away.gltf") +
                         ": warning: nothing drawn: the mesh is behind the camera (1 triangle, nearer than its near plane)\n"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.out, "phong 20x20 both 0 only-test 0 only-ref 0: no pixel covered by both images, no error figures\n");
    EXPECT_EQ(r.out.find("dB"), std::string::npos);
    EXPECT_TRUE(fs::exists(path("heat.png")));
    const CliRun main = run({"--scene", path("away.gltf"), "--out-dir", path("out"), "--size", "20x20"});
    EXPECT_EQ(main.exit_code, 0) << main.err;
    EXPECT_EQ(main.out.find("dB"), std::string::npos) << main.out;
    EXPECT_NE(main.out.find("error vs reference (rgb888): none (no pixel covered by both images), coverage diff 0+0 px"),
              std::string::npos)
        << main.out;
}

// A frame that draws nothing says why, on stderr, and the run succeeds (issue 12).
TEST_F(Cli, AnEmptyFrameSaysWhy) {
    const std::string front = R"("name":"cam","camera":0,"translation":[0,0,3])";
    const std::vector<std::pair<std::string, std::string>> cases = {
        {R"("name":"cam","camera":0,"translation":[0,0,-3])",
         "the mesh is behind the camera (1 triangle, nearer than its near plane)"},
        {R"("name":"cam","camera":0,"translation":[0,0,-3],"rotation":[0,1,0,0])",
         "the mesh faces away from the camera (1 triangle, seen from the back; back faces are not drawn)"},
        {R"("name":"cam","camera":0,"translation":[20,0,3])", "the mesh is outside the view (1 triangle, beyond its edges)"},
    };
    for (const auto& [camera, why] : cases) {
        std::string text = kTriangleGltf;
        ASSERT_NE(text.find(front), std::string::npos);
        text.replace(text.find(front), front.size(), camera);
        write_all(path("empty.gltf"), text);
        const CliRun r = run({"render", path("empty.gltf"), "--out", path("empty.png"), "--size", "20x20"});
        EXPECT_EQ(r.exit_code, 0) << r.err;
        EXPECT_NE(r.err.find("qraster: " + path("empty.gltf") + ": warning: nothing drawn: " + why + "\n"), std::string::npos)
            << r.err;
        EXPECT_EQ(r.out, path("empty.png") + ": phong 20x20, 0 triangles drawn, 0 px shaded\n");
        EXPECT_TRUE(fs::exists(path("empty.png")));
    }
    // animate names the first frame that draws nothing: the turntable's half turn shows the back.
    const CliRun a = run({"animate", scene, "--out", path("a.png"), "--frames", "2", "--size", "20x20"});
    EXPECT_EQ(a.exit_code, 0) << a.err;
    EXPECT_NE(a.err.find("qraster: " + scene +
                         ": warning: frame 1: nothing drawn: the mesh faces away from the camera (1 triangle, seen from the "
                         "back; back faces are not drawn)\n"),
              std::string::npos)
        << a.err;
    // A frame that draws something warns of nothing.
    const CliRun ok = run({"render", scene, "--out", path("ok.png"), "--size", "20x20"});
    EXPECT_EQ(ok.exit_code, 0);
    EXPECT_EQ(ok.err.find("warning"), std::string::npos) << ok.err;
}

// Outputs that are not regular files (issue 12): a symlink is followed (its
// target replaced, the link stays), a FIFO and a device node are written into,
// never renamed over.
TEST_F(Cli, OutputThroughASymlinkReplacesItsTargetAndKeepsTheLink) {
    ASSERT_EQ(run({"render", scene, "--out", path("direct.png"), "--raw", path("direct.raw"), "--size", "20x20"}).exit_code, 0);
    write_all(path("real.png"), "old");
    fs::create_symlink("real.png", path("link.png"));    // relative, to a file that exists
    fs::create_symlink("made.raw", path("link.raw"));    // dangling: the run creates its target
    const CliRun r = run({"render", scene, "--out", path("link.png"), "--raw", path("link.raw"), "--size", "20x20"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::is_symlink(path("link.png")));
    EXPECT_TRUE(fs::is_symlink(path("link.raw")));
    EXPECT_EQ(fs::read_symlink(path("link.png")), "real.png");
    EXPECT_EQ(read_all(path("real.png")), read_all(path("direct.png")));
    EXPECT_EQ(read_all(path("made.raw")), read_all(path("direct.raw")));
    // animate and compare write through a link the same way.
    fs::create_symlink("anim.png", path("anim-link.png"));
    fs::create_symlink("heat.png", path("heat-link.png"));
    EXPECT_EQ(run({"animate", scene, "--out", path("anim-link.png"), "--frames", "2", "--size", "20x20"}).exit_code, 0);
    EXPECT_EQ(run({"compare", scene, "--heatmap", path("heat-link.png"), "--size", "20x20"}).exit_code, 0);
    EXPECT_TRUE(fs::is_symlink(path("anim-link.png")));
    EXPECT_TRUE(fs::is_symlink(path("heat-link.png")));
    EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(path("anim.png"))));
    EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(path("heat.png"))));
    expect_no_outputs({"tri.gltf", "direct.png", "direct.raw", "real.png", "link.png", "made.raw", "link.raw", "anim.png",
                       "anim-link.png", "heat.png", "heat-link.png"});
}

// Reads a FIFO whole on a thread while the program writes into it.
std::string bytes_through_fifo(const std::string& fifo, const std::function<void()>& writer) {
    std::string got;
    std::thread reader([&] { got = read_all(fifo); });
    writer();
    // If the program never opened the FIFO, the reader still waits in open(): release it.
    const int fd = open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
    if (fd >= 0) close(fd);
    reader.join();
    return got;
}

TEST_F(Cli, AFifoReceivesTheBytes) {
    ASSERT_EQ(run({"render", scene, "--out", path("direct.png"), "--size", "20x20"}).exit_code, 0);
    ASSERT_EQ(run({"animate", scene, "--out", path("direct-anim.png"), "--frames", "2", "--size", "20x20"}).exit_code, 0);
    const std::string fifo = path("pipe.png");
    ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
    CliRun r;
    EXPECT_EQ(bytes_through_fifo(fifo, [&] { r = run({"render", scene, "--out", fifo, "--size", "20x20"}); }),
              read_all(path("direct.png")));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(bytes_through_fifo(fifo, [&] { r = run({"animate", scene, "--out", fifo, "--frames", "2", "--size", "20x20"}); }),
              read_all(path("direct-anim.png")));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    // Through a symlink to the FIFO: written into, the link and the FIFO stay.
    fs::create_symlink("pipe.png", path("pipe-link.png"));
    EXPECT_EQ(bytes_through_fifo(fifo, [&] { r = run({"render", scene, "--out", path("pipe-link.png"), "--size", "20x20"}); }),
              read_all(path("direct.png")));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::is_symlink(path("pipe-link.png")));
    EXPECT_EQ(fs::status(fifo).type(), fs::file_type::fifo);
    expect_no_outputs({"tri.gltf", "direct.png", "direct-anim.png", "pipe.png", "pipe-link.png"});
}

// Runs qraster through /bin/sh with stdout going where tail says (e.g.
// "| cat > FILE" or "> FILE"); stderr to a file. Returns the exit status.
int run_to(const fs::path& dir, const std::vector<std::string>& args, const std::string& tail, std::string* err) {
    std::string cmd = "set -o pipefail 2>/dev/null; " + qr::test::shell_quote(QR_CLI_PATH);
    for (const auto& a : args) cmd += " " + qr::test::shell_quote(a);
    const fs::path e = dir / "stderr.txt";
    cmd += " 2>" + qr::test::shell_quote(e.string()) + " </dev/null " + tail;
    const int status = std::system(("bash -c " + qr::test::shell_quote(cmd)).c_str());
    *err = read_all(e);
    fs::remove(e);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// --out /dev/stdout (issue 12): stdout carries the PNG alone, whether it is a
// pipe or a file, and the summary line goes to stderr; the same for compare's
// heat map and animate's APNG (with its --list-poses lines).
TEST_F(Cli, OutputToStdoutCarriesTheFileAloneAndTheSummaryGoesToStderr) {
    const CliRun direct = run({"render", scene, "--out", path("direct.png"), "--size", "20x20"});
    ASSERT_EQ(direct.exit_code, 0) << direct.err;
    const std::string summary = "/dev/stdout: phong 20x20, 1 triangles drawn, 128 px shaded\n";
    ASSERT_EQ(direct.out, path("direct.png") + summary.substr(std::string("/dev/stdout").size()));
    const std::string png = read_all(path("direct.png"));
    for (const std::string& how : {"| cat > ", "> "}) {
        SCOPED_TRACE(how);
        fs::remove(path("piped.png"));
        std::string err;
        EXPECT_EQ(run_to(dir, {"render", scene, "--out", "/dev/stdout", "--size", "20x20"}, how + path("piped.png"), &err), 0)
            << err;
        EXPECT_EQ(read_all(path("piped.png")), png);
        EXPECT_NE(err.find(summary), std::string::npos) << err;
        int w = 0, h = 0;
        std::vector<uint8_t> rgb;
        EXPECT_TRUE(qr::host::read_png(path("piped.png"), &w, &h, rgb));
        EXPECT_EQ(w, 20);
        // The raw dump to stdout: the summary leaves it alone too.
        ASSERT_EQ(run({"render", scene, "--out", path("r.png"), "--raw", path("direct.raw"), "--size", "20x20"}).exit_code, 0);
        EXPECT_EQ(run_to(dir, {"render", scene, "--out", path("r.png"), "--raw", "/dev/stdout", "--size", "20x20"},
                         how + path("piped.raw"), &err),
                  0)
            << err;
        EXPECT_EQ(read_all(path("piped.raw")), read_all(path("direct.raw")));
        // compare's heat map, animate's APNG and its pose lines.
        ASSERT_EQ(run({"compare", scene, "--heatmap", path("heat.png"), "--size", "20x20"}).exit_code, 0);
        EXPECT_EQ(run_to(dir, {"compare", scene, "--heatmap", "/dev/stdout", "--size", "20x20"}, how + path("piped-heat.png"),
                         &err),
                  0)
            << err;
        EXPECT_EQ(read_all(path("piped-heat.png")), read_all(path("heat.png")));
        EXPECT_NE(err.find("phong 20x20 both "), std::string::npos) << err;
        ASSERT_EQ(run({"animate", scene, "--out", path("anim.png"), "--frames", "2", "--size", "20x20"}).exit_code, 0);
        EXPECT_EQ(run_to(dir, {"animate", scene, "--out", "/dev/stdout", "--frames", "2", "--size", "20x20", "--list-poses"},
                         how + path("piped-anim.png"), &err),
                  0)
            << err;
        EXPECT_EQ(read_all(path("piped-anim.png")), read_all(path("anim.png")));
        EXPECT_NE(err.find("frame 1: --rotate 0,180,0"), std::string::npos) << err;
    }
    // The same file as stdout is written into, not renamed over: the shell's
    // descriptor still leads to the file that holds the PNG.
    std::string err;
    EXPECT_EQ(run_to(dir, {"render", scene, "--out", path("same.png"), "--size", "20x20"}, "> " + path("same.png"), &err), 0)
        << err;
    EXPECT_EQ(read_all(path("same.png")), png);
}

TEST_F(Cli, AFullDeviceFailsInOneLineAndStaysADevice) {
    if (!fs::is_character_file("/dev/full")) GTEST_SKIP() << "no /dev/full";
    const std::vector<std::vector<std::string>> runs = {
        {"render", scene, "--out", "/dev/full", "--size", "20x20"},
        {"render", scene, "--out", "/dev/full", "--size", "1000x1000"},  // 7.6 KB: libpng writes more than stdio buffers
        {"render", scene, "--out", path("a.png"), "--raw", "/dev/full", "--size", "20x20"},
        {"compare", scene, "--heatmap", "/dev/full", "--size", "20x20"},
        {"animate", scene, "--out", "/dev/full", "--frames", "2", "--size", "20x20"},
    };
    for (const auto& args : runs) {
        const CliRun r = run(args);
        EXPECT_EQ(r.exit_code, 1) << args[0];
        // The scene's notices (and animate's warning that frame 1 shows the
        // triangle's back), then one line naming the device.
        std::vector<std::string> errors;
        std::istringstream lines(r.err);
        for (std::string line; std::getline(lines, line);)
            if (line.find(": notice: ") == std::string::npos && line.find(": warning: ") == std::string::npos)
                errors.push_back(line);
        ASSERT_EQ(errors.size(), 1u) << r.err;
        EXPECT_EQ(errors[0].rfind("qraster: /dev/full: ", 0), 0u) << r.err;
        EXPECT_NE(errors[0].find("No space left on device"), std::string::npos) << r.err;
        EXPECT_EQ(r.err.back(), '\n');
        EXPECT_EQ(r.out, "") << args[0];
        EXPECT_TRUE(fs::is_character_file(fs::symlink_status("/dev/full")));
    }
    expect_no_outputs({"tri.gltf"});  // the PNG staged beside the raw dump is not left behind
}

TEST_F(Cli, ASocketIsRefused) {
    const std::string sock = path("s.png");
    const int fd = socket(AF_UNIX, SOCK_STREAM, 0);
    ASSERT_GE(fd, 0);
    sockaddr_un a{};
    a.sun_family = AF_UNIX;
    ASSERT_LT(sock.size(), sizeof a.sun_path);
    std::memcpy(a.sun_path, sock.c_str(), sock.size() + 1);
    ASSERT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    expect_failure(run({"render", scene, "--out", sock}), 1, "qraster: " + sock + ": cannot write there (it is a socket)");
    close(fd);
}

// A folder the user cannot write into: refused before the scene is loaded
// (no notice, no figures). Root writes anywhere, so as root the program runs
// as nobody (setpriv).
TEST_F(Cli, AFolderThatCannotBeWrittenIsRefusedBeforeRendering) {
    if (geteuid() == 0) fs::permissions(dir, fs::perms::all);  // nobody may write beside, not in ro
    fs::create_directory(path("ro"));
    fs::permissions(path("ro"), fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                                    fs::perms::group_exec | fs::perms::others_read | fs::perms::others_exec);
    const std::string as_user = geteuid() == 0 ? "exec setpriv --reuid=65534 --regid=65534 --clear-groups " : "";
    const std::string out = path("ro/a.png");
    const std::string line = "qraster: " + out + ": cannot write there (Permission denied)";
    expect_failure(run({"render", scene, "--out", out}, as_user), 1, line);
    expect_failure(run({"render", scene, "--out", path("ok.png"), "--raw", out}, as_user), 1, line);
    expect_failure(run({"compare", scene, "--heatmap", out}, as_user), 1, line);
    expect_failure(run({"animate", scene, "--out", out}, as_user), 1, line);
    expect_failure(run({"--scene", scene, "--out-dir", path("ro")}, as_user), 1,
                   "qraster: " + path("ro/diffuse.png") + ": cannot write there (Permission denied)");
    EXPECT_TRUE(fs::is_empty(path("ro")));
    expect_no_outputs({"tri.gltf", "ro"});
}

}  // namespace

// Usage on request (issue 13): stdout, exit 0, nothing on stderr.
TEST_F(Cli, HelpOnRequest) {
    for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{{"--help"}, {"-h"}, {"help"}}) {
        const CliRun r = run(args);
        EXPECT_EQ(r.exit_code, 0) << args[0];
        EXPECT_EQ(r.err, "") << args[0];
        EXPECT_EQ(r.out.rfind("qraster: the host simulator", 0), 0u) << r.out;
        for (const char* command : {"render", "compare", "view", "animate"})
            EXPECT_NE(r.out.find(std::string("\n  ") + command + " "), std::string::npos) << args[0] << " lists no " << command;
    }
    for (const char* command : {"render", "compare", "view", "animate"}) {
        for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{{command, "--help"}, {"help", command}}) {
            const CliRun r = run(args);
            EXPECT_EQ(r.exit_code, 0) << command;
            EXPECT_EQ(r.err, "") << command;
            EXPECT_NE(r.out.find(std::string("Usage: qraster ") + command + " [OPTIONS]"), std::string::npos) << r.out;
            EXPECT_NE(r.out.find("--mode MODE"), std::string::npos) << r.out;
        }
    }
    expect_failure(run({"help", "rendr"}), 2, "qraster: help: unknown command 'rendr' (try: qraster help)");
}

TEST_F(Cli, MainJobOptionWithACommand) {
    expect_failure(run({"--out-dir", path("o"), "render", scene, "--out", path("a.png")}), 2,
                   "qraster: --out-dir: an option of the main job (qraster without a command), not of render");
    expect_no_outputs({"tri.gltf"});
}

TEST_F(Cli, ExtraArgumentAfterTheScene) {
    expect_failure(run({"render", scene, path("b.gltf"), "--out", path("a.png")}), 2,
                   "qraster: render: unexpected argument '" + path("b.gltf") + "' (try: qraster render --help)");
    expect_no_outputs({"tri.gltf"});
}

TEST_F(Cli, BadValuesOfTheAnimationCommands) {
    expect_failure(run({"animate", scene, "--out", path("a.png"), "--frames", "0"}), 2,
                   "qraster: --frames: expected a whole number 1 .. 3600, got '0'");
    expect_failure(run({"animate", scene, "--out", path("a.png"), "--orbit", "camera"}), 2,
                   "qraster: --orbit: unknown orbit 'camera' (object, light)");
    expect_failure(run({"animate", scene}), 2, "qraster: animate: --out FILE.png is required");
    expect_failure(run({"view", scene, "--panel", "st7735"}), 2,
                   "qraster: --panel: unknown panel 'st7735' (st7789-240x240, st7789-240x320, ili9341-320x240)");
    expect_failure(run({"view", scene, "--zoom", "2x"}), 2, "qraster: --zoom: expected a whole number 1 .. 16, got '2x'");
    expect_no_outputs({"tri.gltf"});
}
