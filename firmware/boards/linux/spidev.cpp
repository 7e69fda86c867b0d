#include "spidev.h"

#include <fcntl.h>
#include <linux/spi/spidev.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace qr::panel {

namespace {
int sys_open(const char* path, int flags) { return ::open(path, flags); }
int sys_ioctl(int fd, unsigned long request, void* arg) { return ::ioctl(fd, request, arg); }
int sys_close(int fd) { return ::close(fd); }
ssize_t sys_read(int fd, void* buffer, size_t count) { return ::read(fd, buffer, count); }
const SysIo kRealIo = {sys_open, sys_ioctl, sys_close, sys_read};
}  // namespace

const SysIo& real_sys_io() { return kRealIo; }

bool SpiDev::fail(const std::string& what, int err) {
    error_ = config_.device + ": " + what + (err ? std::string(": ") + std::strerror(err) : std::string());
    return false;
}

uint32_t SpiDev::read_bufsiz() {
    const int fd = io_.open(config_.bufsiz_path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return kDefaultBufsiz;  // module built in without the parameter file: its default
    char text[32] = {};
    const ssize_t n = io_.read(fd, text, sizeof text - 1);
    io_.close(fd);
    if (n <= 0) return kDefaultBufsiz;
    char* end = nullptr;
    const unsigned long v = std::strtoul(text, &end, 10);
    if (end == text || v == 0 || v > (1u << 24)) return kDefaultBufsiz;
    return static_cast<uint32_t>(v);
}

bool SpiDev::open(const SpiConfig& config) {
    close();
    config_ = config;
    error_.clear();
    fd_ = io_.open(config.device.c_str(), O_RDWR | O_CLOEXEC);
    if (fd_ < 0) {
        const int e = errno;
        if (e == ENOENT)
            return fail(std::string(std::strerror(e)) + " — is SPI enabled (dtparam=spi=on in config.txt) and is this the bus.chip-select "
                        "the panel is on?", 0);
        if (e == EACCES || e == EPERM)
            return fail(std::string(std::strerror(e)) + " — run as root or add the user to the spi group", 0);
        if (e == EBUSY) return fail(std::string(std::strerror(e)) + " — another program has the device open", 0);
        return fail(std::string("cannot open: ") + std::strerror(e), 0);
    }
    auto set_and_check = [&](unsigned long wr, unsigned long rd, void* want, void* got, size_t size, const char* what) {
        if (io_.ioctl(fd_, wr, want) < 0) {
            const int e = errno;
            error_ = config_.device + ": " + what + ": " + std::strerror(e) + " — is this an spidev device?";
            return false;
        }
        if (io_.ioctl(fd_, rd, got) < 0) {
            const int e = errno;
            error_ = config_.device + ": reading back " + what + ": " + std::strerror(e);
            return false;
        }
        return std::memcmp(want, got, size) == 0;
    };
    uint8_t mode = config.mode, mode_back = 0;
    if (!set_and_check(SPI_IOC_WR_MODE, SPI_IOC_RD_MODE, &mode, &mode_back, 1, "SPI_IOC_WR_MODE")) {
        if (error_.empty())
            error_ = config_.device + ": asked for SPI mode " + std::to_string(mode) + ", the controller reports " +
                     std::to_string(mode_back) + " — it does not support this mode";
        close();
        return false;
    }
    uint8_t bits = config.bits_per_word, bits_back = 0;
    if (!set_and_check(SPI_IOC_WR_BITS_PER_WORD, SPI_IOC_RD_BITS_PER_WORD, &bits, &bits_back, 1, "SPI_IOC_WR_BITS_PER_WORD")) {
        if (error_.empty())
            error_ = config_.device + ": asked for " + std::to_string(bits) + " bits per word, the controller reports " +
                     std::to_string(bits_back);
        close();
        return false;
    }
    uint32_t speed = config.speed_hz, speed_back = 0;
    if (!set_and_check(SPI_IOC_WR_MAX_SPEED_HZ, SPI_IOC_RD_MAX_SPEED_HZ, &speed, &speed_back, 4, "SPI_IOC_WR_MAX_SPEED_HZ")) {
        if (error_.empty())
            error_ = config_.device + ": asked for " + std::to_string(speed) + " Hz, the controller set " +
                     std::to_string(speed_back) + " Hz — pick a --speed the SPI controller supports (e.g. " +
                     std::to_string(speed_back) + ")";
        else
            error_ += " (--speed " + std::to_string(speed) + ": is it within what the SPI controller supports?)";
        close();
        return false;
    }
    chunk_ = read_bufsiz();
    return true;
}

bool SpiDev::write(const uint8_t* bytes, uint32_t count) {
    if (fd_ < 0) return error_ = config_.device + ": not open", false;
    while (count) {
        const uint32_t n = count < chunk_ ? count : chunk_;
        spi_ioc_transfer t;
        std::memset(&t, 0, sizeof t);
        t.tx_buf = reinterpret_cast<uintptr_t>(bytes);
        t.len = n;
        t.speed_hz = config_.speed_hz;
        t.bits_per_word = config_.bits_per_word;
        const int r = io_.ioctl(fd_, SPI_IOC_MESSAGE(1), &t);
        if (r < 0) {
            const int e = errno;
            if (e == EINTR) continue;
            if (e == EMSGSIZE && chunk_ > 1) {
                // The limit is lower than bufsiz said (e.g. a DMA limit): halve and resend.
                chunk_ = n / 2 ? n / 2 : 1;
                continue;
            }
            return fail("SPI transfer of " + std::to_string(n) + " bytes failed", e);
        }
        if (static_cast<uint32_t>(r) != n)
            return fail("SPI transfer sent " + std::to_string(r) + " of " + std::to_string(n) + " bytes", 0);
        ++transfers_;
        bytes += n;
        count -= n;
    }
    return true;
}

void SpiDev::close() {
    if (fd_ >= 0) io_.close(fd_);
    fd_ = -1;
}

}  // namespace qr::panel
