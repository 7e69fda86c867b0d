// Runs the built qraster (QR_CLI_PATH) as a user would, through /bin/sh,
// and keeps its exit status, stdout and stderr.
#pragma once
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace qr::test {

inline std::string read_all(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void write_all(const std::filesystem::path& p, const std::string& bytes) {
    std::ofstream(p, std::ios::binary) << bytes;
}

inline std::string shell_quote(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

// A triangle in front of a camera at +Z (embedded buffer, a few milliseconds
// to render): wound to face the camera, or, facing_camera false, away from
// it until it turns past 90 degrees about Y.
inline std::string triangle_gltf(bool facing_camera = true) {
    // (-1,-1,0) (1,-1,0) (0,1,0), or (-1,-1,0) (0,1,0) (1,-1,0), as little-endian floats
    const char* points = facing_camera ? "AACAvwAAgL8AAAAAAACAPwAAgL8AAAAAAAAAAAAAgD8AAAAA"
                                       : "AACAvwAAgL8AAAAAAAAAAAAAgD8AAAAAAACAPwAAgL8AAAAA";
    return std::string(R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0,1]}],)"
                       R"("nodes":[{"name":"tri","mesh":0},{"name":"cam","camera":0,"translation":[0,0,3]}],)"
                       R"("cameras":[{"type":"perspective","perspective":{"yfov":0.8,"znear":0.1}}],)"
                       R"("meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],)"
                       R"("accessors":[{"bufferView":0,"componentType":5126,"type":"VEC3","count":3}],)"
                       R"("bufferViews":[{"buffer":0,"byteLength":36}],)"
                       R"("buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,)") +
           points + R"("}]})";
}

struct CliRun {
    int exit_code = -1;
    std::string out, err;
};

// shell: commands run by /bin/sh before the program (exec'd), e.g. a ulimit
// or "env -u DISPLAY". stdout and stderr pass through files in dir.
inline CliRun run_cli(const std::filesystem::path& dir, const std::vector<std::string>& args, const std::string& shell = "") {
    std::string cmd = shell + shell_quote(QR_CLI_PATH);
    for (const auto& a : args) cmd += " " + shell_quote(a);
    const std::filesystem::path out = dir / "stdout.txt", err = dir / "stderr.txt";
    cmd += " >" + shell_quote(out.string()) + " 2>" + shell_quote(err.string()) + " </dev/null";
    const int status = std::system(cmd.c_str());
    CliRun r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    r.out = read_all(out);
    r.err = read_all(err);
    std::filesystem::remove(out);
    std::filesystem::remove(err);
    return r;
}

}  // namespace qr::test
