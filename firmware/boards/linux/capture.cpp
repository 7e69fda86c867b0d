#include "capture.h"

#include <cerrno>
#include <cstring>

namespace qr::panel {

CaptureTransport::~CaptureTransport() {
    if (file_) {
        std::fclose(file_);
        std::remove(tmp_.c_str());
    }
}

bool CaptureTransport::open(const std::string& path) {
    if (file_) return error_ = path_ + ": capture already open", false;
    path_ = path;
    tmp_ = path + ".tmp";
    file_ = std::fopen(tmp_.c_str(), "wb");
    if (!file_) return error_ = tmp_ + ": " + std::strerror(errno) + " — is the folder there and writable?", false;
    buffer_.resize(1 << 16);
    std::setvbuf(file_, buffer_.data(), _IOFBF, buffer_.size());
    failed_ = false;
    if (std::fwrite(kCaptureMagic, 1, 8, file_) != 8) return error_ = tmp_ + ": " + std::strerror(errno), false;
    return true;
}

bool CaptureTransport::close() {
    if (!file_) return error_.empty();
    if (failed_) {
        std::fclose(file_);
        file_ = nullptr;
        std::remove(tmp_.c_str());
        return false;  // error_ says why
    }
    const bool flushed = std::fflush(file_) == 0 && !std::ferror(file_);
    const int saved = errno;
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (!flushed || !closed) {
        error_ = tmp_ + ": " + std::strerror(flushed ? errno : saved);
        std::remove(tmp_.c_str());
        return false;
    }
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
        error_ = path_ + ": cannot rename " + tmp_ + " over it (" + std::strerror(errno) + ")";
        std::remove(tmp_.c_str());
        return false;
    }
    return true;
}

bool CaptureTransport::record(char tag, const void* payload, uint32_t length) {
    if (!file_) return error_ = "capture not open", false;
    if (failed_) return false;
    const uint8_t head[5] = {static_cast<uint8_t>(tag), static_cast<uint8_t>(length), static_cast<uint8_t>(length >> 8),
                             static_cast<uint8_t>(length >> 16), static_cast<uint8_t>(length >> 24)};
    if (std::fwrite(head, 1, 5, file_) != 5 || (length && std::fwrite(payload, 1, length, file_) != length)) {
        error_ = tmp_ + ": " + std::strerror(errno);
        failed_ = true;
        return false;
    }
    return true;
}

static void put_u32(uint8_t* p, uint32_t v) {
    for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}

bool CaptureTransport::metadata(const std::string& text) {
    return record('M', text.data(), static_cast<uint32_t>(text.size()));
}
bool CaptureTransport::mark_frame(uint32_t frame) {
    uint8_t p[4];
    put_u32(p, frame);
    return record('F', p, 4);
}
bool CaptureTransport::write(bool data, const uint8_t* bytes, uint32_t count) {
    return record(data ? 'D' : 'C', bytes, count);
}
bool CaptureTransport::reset(bool asserted) {
    const uint8_t v = asserted ? 1 : 0;
    return record('R', &v, 1);
}
bool CaptureTransport::backlight(bool on) {
    const uint8_t v = on ? 1 : 0;
    return record('B', &v, 1);
}
void CaptureTransport::delay_ms(uint32_t ms) {
    uint8_t p[4];
    put_u32(p, ms);
    record('T', p, 4);
}

bool read_capture(const std::string& path, std::vector<CaptureRecord>& records, std::string* error) {
    auto fail = [&](const std::string& what) {
        if (error) *error = path + ": " + what;
        return false;
    };
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (!f) return fail(std::strerror(errno));
    std::vector<uint8_t> all;
    uint8_t chunk[1 << 16];
    size_t n;
    while ((n = std::fread(chunk, 1, sizeof chunk, f)) > 0) all.insert(all.end(), chunk, chunk + n);
    const bool bad = std::ferror(f);
    std::fclose(f);
    if (bad) return fail("read error");
    if (all.size() < 8 || std::memcmp(all.data(), kCaptureMagic, 8) != 0) return fail("not a qraster capture (no QRCAP01 header)");
    records.clear();
    size_t pos = 8;
    while (pos < all.size()) {
        if (all.size() - pos < 5) return fail("truncated record header at byte " + std::to_string(pos));
        const char tag = static_cast<char>(all[pos]);
        const uint32_t len = all[pos + 1] | (all[pos + 2] << 8) | (all[pos + 3] << 16) | (static_cast<uint32_t>(all[pos + 4]) << 24);
        if (std::strchr("MCDRBTF", tag) == nullptr || tag == 0) {
            char b[64];
            std::snprintf(b, sizeof b, "unknown record tag 0x%02X at byte %zu", static_cast<unsigned>(all[pos]), pos);
            return fail(b);
        }
        pos += 5;
        if (all.size() - pos < len) return fail("truncated record at byte " + std::to_string(pos - 5));
        records.push_back({tag, std::vector<uint8_t>(all.begin() + pos, all.begin() + pos + len)});
        pos += len;
    }
    return true;
}

std::string metadata_value(const std::string& text, const std::string& key) {
    size_t pos = 0;
    while (pos < text.size()) {
        size_t end = text.find(' ', pos);
        if (end == std::string::npos) end = text.size();
        const std::string item = text.substr(pos, end - pos);
        if (item.compare(0, key.size() + 1, key + "=") == 0) return item.substr(key.size() + 1);
        pos = end + 1;
    }
    return "";
}

}  // namespace qr::panel
