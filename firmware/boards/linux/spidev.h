// Linux spidev: the SPI bus a panel hangs on (/dev/spidevB.C). The system
// calls go through SysIo so a test can put a fake fd layer underneath.
#pragma once
#include <sys/types.h>

#include <cstdint>
#include <string>

namespace qr::panel {

struct SysIo {
    int (*open)(const char* path, int flags);
    int (*ioctl)(int fd, unsigned long request, void* arg);
    int (*close)(int fd);
    ssize_t (*read)(int fd, void* buffer, size_t count);
};
const SysIo& real_sys_io();

struct SpiConfig {
    std::string device = "/dev/spidev0.0";
    uint32_t speed_hz = 62500000;
    uint8_t mode = 0;  // SPI_MODE_0: ST7789 and ILI9341 sample on the rising edge, clock idle low
    uint8_t bits_per_word = 8;
    std::string bufsiz_path = "/sys/module/spidev/parameters/bufsiz";
};

class SpiDev {
public:
    explicit SpiDev(const SysIo& io = real_sys_io()) : io_(io) {}
    ~SpiDev() { close(); }
    SpiDev(const SpiDev&) = delete;
    SpiDev& operator=(const SpiDev&) = delete;

    // Opens the device, sets mode, bits per word and the clock, reads each
    // back and checks it, and reads spidev's buffer size. False with error()
    // one line naming the device and what to check.
    bool open(const SpiConfig& config);
    // Sends count bytes as SPI_IOC_MESSAGE(1) transfers of at most
    // chunk_bytes() each; on EMSGSIZE the chunk is halved and the rest resent.
    bool write(const uint8_t* bytes, uint32_t count);
    void close();

    const std::string& error() const { return error_; }
    uint32_t chunk_bytes() const { return chunk_; }
    uint32_t speed_hz() const { return config_.speed_hz; }
    uint32_t transfers() const { return transfers_; }

    static constexpr uint32_t kDefaultBufsiz = 4096;  // spidev's default

private:
    bool fail(const std::string& what, int err);
    uint32_t read_bufsiz();

    const SysIo& io_;
    SpiConfig config_;
    int fd_ = -1;
    uint32_t chunk_ = kDefaultBufsiz;
    uint32_t transfers_ = 0;
    std::string error_;
};

}  // namespace qr::panel
