#include "outputs.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace qr::host {

namespace {

[[noreturn]] void cannot_write(const std::string& path, const std::string& why) {
    throw std::runtime_error(path + ": cannot write there (" + why + ")");
}

}  // namespace

bool is_stdout(const std::string& path) {
    struct stat out, st;
    return !path.empty() && fstat(STDOUT_FILENO, &out) == 0 && stat(path.c_str(), &st) == 0 && st.st_dev == out.st_dev &&
           st.st_ino == out.st_ino;
}

OutputTarget output_target(const std::string& path) {
    if (is_stdout(path)) return {path, true};
    struct stat st;
    // What path leads to, through any symlinks (the kernel's, so that a
    // /proc/self/fd link to a pipe counts as the pipe).
    if (stat(path.c_str(), &st) == 0) {
        if (S_ISDIR(st.st_mode)) cannot_write(path, "it is a folder");
        if (S_ISSOCK(st.st_mode)) cannot_write(path, "it is a socket");
        if (!S_ISREG(st.st_mode)) return {path, true};  // a device node or a FIFO
    }
    // A regular file or none yet: follow the symlinks one by one to the file
    // to replace (the last may lead to no file yet).
    std::string file = path;
    for (int hops = 0; lstat(file.c_str(), &st) == 0 && S_ISLNK(st.st_mode); ++hops) {
        if (hops == 40) cannot_write(path, "too many levels of symbolic links");
        std::string link(static_cast<size_t>(st.st_size > 0 ? st.st_size : 4096) + 1, '\0');
        const ssize_t n = readlink(file.c_str(), link.data(), link.size());
        if (n < 0) cannot_write(path, std::strerror(errno));
        link.resize(static_cast<size_t>(n));
        const size_t slash = file.rfind('/');
        file = link[0] == '/' || slash == std::string::npos ? link : file.substr(0, slash + 1) + link;
    }
    return {file, false};
}

void check_writable(const std::string& path) {
    if (path.empty()) return;
    const OutputTarget t = output_target(path);
    if (t.in_place) {
        if (access(path.c_str(), W_OK) != 0) cannot_write(path, std::strerror(errno));
        return;
    }
    const std::string tmp = t.file + ".tmp";
    FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) cannot_write(path, std::strerror(errno));
    std::fclose(f);
    std::remove(tmp.c_str());
}

std::string StagedOutputs::stage(const std::string& path) {
    const OutputTarget t = output_target(path);
    if (t.in_place) return path;
    staged_.push_back(t.file);
    return t.file + ".new";
}

void StagedOutputs::commit() {
    for (const auto& p : staged_)
        if (std::rename((p + ".new").c_str(), p.c_str()) != 0)
            throw std::runtime_error(p + ": cannot replace it with " + p + ".new (" + std::strerror(errno) + ")");
    staged_.clear();
}

StagedOutputs::~StagedOutputs() {
    for (const auto& p : staged_) std::remove((p + ".new").c_str());
}

}  // namespace qr::host
