// How the commands write their outputs: refused before rendering when they
// cannot be written, and written beside their targets, replacing them only
// once complete, so a failing run leaves what a user had as it was. Only a
// regular file (or a new one) is replaced that way: a symlink is followed
// (its target is replaced, the link stays a link) and a device node or a
// FIFO is written into (never renamed over).
#pragma once
#include <string>
#include <vector>

namespace qr::host {

// Where the bytes of an output path go.
struct OutputTarget {
    // The file to replace: path itself, or the file its symlinks lead to
    // (which need not exist yet). For a device or FIFO: path, written into.
    std::string file;
    // A device node or a FIFO: opened and written, not staged and renamed.
    bool in_place = false;
};

// Throws std::runtime_error "<path>: cannot write there (<why>)" for a folder,
// a socket or a loop of symlinks. The file standard output writes to
// (is_stdout) is written into too, whatever it is: a regular file there was
// opened (and truncated) by the shell, and renaming over it would leave
// standard output on the replaced file.
OutputTarget output_target(const std::string& path);

// Whether path leads to the file standard output writes to (/dev/stdout,
// /proc/self/fd/1, or the pipe, device or file that stdout is): the
// commands then print their summary line on stderr, so that stdout carries
// the output's bytes alone. An empty path is no output (false).
bool is_stdout(const std::string& path);

// Throws std::runtime_error "<path>: cannot write there (<why>)" if no file
// can be created at path (it is a folder, its folder is missing, the file
// system takes no files). It creates and removes "<file>.tmp" beside the file
// the output replaces to find out: access() says yes for root where nothing
// can be created (/proc). A device node or a FIFO is asked with access(W_OK)
// (opening a FIFO would wait for its reader). An empty path is no output and
// passes.
void check_writable(const std::string& path);

// The outputs of one run as a set: each is written whole under a staging
// name beside its target (FILE.new), and only once every one is written do
// they replace their targets. A failure on the way (a full disk, a file size
// limit) removes the staged files, so outputs of an earlier run stay as they
// were rather than half of them being replaced.
class StagedOutputs {
public:
    StagedOutputs() = default;
    StagedOutputs(const StagedOutputs&) = delete;
    StagedOutputs& operator=(const StagedOutputs&) = delete;
    ~StagedOutputs();

    // The name to write path's content under: "<file>.new" beside the file it
    // replaces, or path itself for a device node or a FIFO (written at once).
    std::string stage(const std::string& path);
    // Renames every staged file over its target.
    void commit();

private:
    std::vector<std::string> staged_;
};

}  // namespace qr::host
