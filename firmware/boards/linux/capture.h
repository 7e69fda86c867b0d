// The capture file: every transaction a panel driver makes, for replay
// without hardware (tools/panel_decode) and for exact comparisons in tests.
//
//   file    = magic record*
//   magic   = "QRCAP01\n"
//   record  = tag:u8 length:u32le payload[length]
//   tags    'M' metadata, text "key=value key=value" (panel, rotation, mirror, speed_hz)
//           'C' bytes sent with D/C low (commands)     'D' bytes sent with D/C high (parameters, pixels)
//           'R' reset line, 1 byte: 1 = asserted (low)  'B' backlight, 1 byte: 1 = on
//           'T' delay, u32le milliseconds               'F' end of a frame, u32le frame number
//
// CaptureTransport writes "<path>.tmp" and renames it over <path> at close(),
// so a reader never sees half a capture.
#pragma once
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "qraster/display/transport.h"

namespace qr::panel {

constexpr char kCaptureMagic[] = "QRCAP01\n";  // 8 bytes without the terminator

class CaptureTransport final : public display::Transport {
public:
    CaptureTransport() = default;
    ~CaptureTransport();  // an open capture that was never closed is removed
    CaptureTransport(const CaptureTransport&) = delete;
    CaptureTransport& operator=(const CaptureTransport&) = delete;

    // Creates "<path>.tmp". False with error() set if it cannot.
    bool open(const std::string& path);
    // Flushes, closes and renames "<path>.tmp" to path. False with error() set on failure.
    bool close();

    bool metadata(const std::string& text);
    bool mark_frame(uint32_t frame);

    bool write(bool data, const uint8_t* bytes, uint32_t count) override;
    bool reset(bool asserted) override;
    bool backlight(bool on) override;
    void delay_ms(uint32_t ms) override;

    const std::string& error() const { return error_; }

private:
    bool record(char tag, const void* payload, uint32_t length);

    std::FILE* file_ = nullptr;
    std::vector<char> buffer_;
    bool failed_ = false;  // a record could not be written: every later call fails
    std::string path_, tmp_, error_;
};

struct CaptureRecord {
    char tag;
    std::vector<uint8_t> bytes;
};

// Reads a whole capture. False with *error = "<path>: <problem>" if it is not one.
bool read_capture(const std::string& path, std::vector<CaptureRecord>& records, std::string* error);

// The value of key in a metadata text ("" if absent).
std::string metadata_value(const std::string& text, const std::string& key);

}  // namespace qr::panel
