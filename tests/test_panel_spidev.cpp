// The spidev transport against a fake fd layer: set-and-read-back of mode,
// bits and clock; transfers split at spidev's bufsiz; EMSGSIZE handled by
// resending smaller; failures reported as one line naming the device.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <linux/spi/spidev.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <vector>

#include "spidev.h"

namespace {

using qr::panel::SpiConfig;
using qr::panel::SpiDev;
using qr::panel::SysIo;

struct Fake {
    bool device_exists = true;
    int open_errno = ENOENT;
    std::string bufsiz_text;  // empty: no parameter file
    uint32_t max_speed = 0;   // the controller clamps to this (0: takes anything)
    uint32_t emsgsize_above = 0;  // transfers longer than this fail with EMSGSIZE (0: none)
    int fail_transfer_at = -1;    // this transfer (0-based) fails with EIO
    unsigned long fail_request = 0;  // this ioctl request fails with ENOTTY
    uint8_t mode = 0xFF, bits = 0;
    uint32_t speed = 0;
    int attempts = 0;
    std::vector<uint32_t> lengths;  // successful transfers
    std::vector<uint8_t> wire;
    std::vector<uint32_t> transfer_speed;
    int open_fds = 0;
};
Fake g;

constexpr int kSpiFd = 7, kBufsizFd = 8;

int fake_open(const char* path, int) {
    if (std::string(path) == "/sys/module/spidev/parameters/bufsiz") {
        if (g.bufsiz_text.empty()) return errno = ENOENT, -1;
        ++g.open_fds;
        return kBufsizFd;
    }
    if (std::string(path) == "/dev/spidev0.0" && g.device_exists) return ++g.open_fds, kSpiFd;
    errno = g.device_exists ? ENOENT : g.open_errno;
    return -1;
}
ssize_t fake_read(int fd, void* buf, size_t n) {
    if (fd != kBufsizFd) return errno = EBADF, -1;
    const size_t k = std::min(n, g.bufsiz_text.size());
    std::memcpy(buf, g.bufsiz_text.data(), k);
    return static_cast<ssize_t>(k);
}
int fake_close(int) { return --g.open_fds, 0; }
int fake_ioctl(int fd, unsigned long req, void* arg) {
    if (fd != kSpiFd) return errno = EBADF, -1;
    if (req == g.fail_request) return errno = ENOTTY, -1;
    if (req == SPI_IOC_WR_MODE) return g.mode = *static_cast<uint8_t*>(arg), 0;
    if (req == SPI_IOC_RD_MODE) return *static_cast<uint8_t*>(arg) = g.mode, 0;
    if (req == SPI_IOC_WR_BITS_PER_WORD) return g.bits = *static_cast<uint8_t*>(arg), 0;
    if (req == SPI_IOC_RD_BITS_PER_WORD) return *static_cast<uint8_t*>(arg) = g.bits, 0;
    if (req == SPI_IOC_WR_MAX_SPEED_HZ) {
        const uint32_t v = *static_cast<uint32_t*>(arg);
        g.speed = g.max_speed && v > g.max_speed ? g.max_speed : v;
        return 0;
    }
    if (req == SPI_IOC_RD_MAX_SPEED_HZ) return *static_cast<uint32_t*>(arg) = g.speed, 0;
    if (req == SPI_IOC_MESSAGE(1)) {
        const auto* t = static_cast<const spi_ioc_transfer*>(arg);
        const int attempt = g.attempts++;
        if (attempt == g.fail_transfer_at) return errno = EIO, -1;
        if (g.emsgsize_above && t->len > g.emsgsize_above) return errno = EMSGSIZE, -1;
        const auto* p = reinterpret_cast<const uint8_t*>(static_cast<uintptr_t>(t->tx_buf));
        g.wire.insert(g.wire.end(), p, p + t->len);
        g.lengths.push_back(t->len);
        g.transfer_speed.push_back(t->speed_hz);
        return static_cast<int>(t->len);
    }
    return errno = ENOTTY, -1;
}
const SysIo kFake = {fake_open, fake_ioctl, fake_close, fake_read};

class Spidev : public ::testing::Test {
protected:
    void SetUp() override { g = Fake{}; }
    std::vector<uint8_t> pattern(size_t n) {
        std::vector<uint8_t> v(n);
        for (size_t i = 0; i < n; ++i) v[i] = static_cast<uint8_t>(i * 7 + (i >> 8));
        return v;
    }
};

TEST_F(Spidev, SetsModeBitsSpeedAndSplitsAtDefaultBufsiz) {
    SpiDev spi(kFake);
    SpiConfig c;
    c.speed_hz = 62500000;
    ASSERT_TRUE(spi.open(c)) << spi.error();
    EXPECT_EQ(g.mode, 0);
    EXPECT_EQ(g.bits, 8);
    EXPECT_EQ(g.speed, 62500000u);
    EXPECT_EQ(spi.chunk_bytes(), 4096u);  // no parameter file: spidev's default
    const auto data = pattern(10000);
    ASSERT_TRUE(spi.write(data.data(), 10000));
    EXPECT_EQ(g.lengths, (std::vector<uint32_t>{4096, 4096, 1808}));
    EXPECT_EQ(g.wire, data);
    for (uint32_t s : g.transfer_speed) EXPECT_EQ(s, 62500000u);
    spi.close();
    EXPECT_EQ(g.open_fds, 0);
}

TEST_F(Spidev, ShortBufsizFromTheModuleParameter) {
    g.bufsiz_text = "1000\n";
    SpiDev spi(kFake);
    ASSERT_TRUE(spi.open(SpiConfig{})) << spi.error();
    EXPECT_EQ(spi.chunk_bytes(), 1000u);
    const auto data = pattern(2500);
    ASSERT_TRUE(spi.write(data.data(), 2500));
    EXPECT_EQ(g.lengths, (std::vector<uint32_t>{1000, 1000, 500}));
    EXPECT_EQ(g.wire, data);
    EXPECT_EQ(spi.transfers(), 3u);
}

TEST_F(Spidev, EmsgsizeHalvesAndResends) {
    g.bufsiz_text = "4096";
    g.emsgsize_above = 1500;
    SpiDev spi(kFake);
    ASSERT_TRUE(spi.open(SpiConfig{}));
    const auto data = pattern(5000);
    ASSERT_TRUE(spi.write(data.data(), 5000)) << spi.error();
    EXPECT_EQ(g.wire, data);  // nothing lost or repeated
    for (uint32_t n : g.lengths) EXPECT_LE(n, 1500u);
    EXPECT_EQ(spi.chunk_bytes(), 1024u);
    EXPECT_EQ(g.lengths, (std::vector<uint32_t>{1024, 1024, 1024, 1024, 904}));
}

TEST_F(Spidev, TransferFailureIsOneLine) {
    g.fail_transfer_at = 1;
    SpiDev spi(kFake);
    ASSERT_TRUE(spi.open(SpiConfig{}));
    const auto data = pattern(6000);
    EXPECT_FALSE(spi.write(data.data(), 6000));
    EXPECT_EQ(spi.error(), "/dev/spidev0.0: SPI transfer of 1904 bytes failed: Input/output error");
    EXPECT_EQ(g.wire.size(), 4096u);
}

TEST_F(Spidev, SpeedReadBackDifferentIsRefused) {
    g.max_speed = 50000000;
    SpiDev spi(kFake);
    SpiConfig c;
    c.speed_hz = 62500000;
    EXPECT_FALSE(spi.open(c));
    EXPECT_EQ(spi.error(),
              "/dev/spidev0.0: asked for 62500000 Hz, the controller set 50000000 Hz — pick a --speed the SPI controller supports "
              "(e.g. 50000000)");
    EXPECT_EQ(g.open_fds, 0);  // closed again
    c.speed_hz = 40000000;
    EXPECT_TRUE(spi.open(c)) << spi.error();
}

TEST_F(Spidev, IoctlFailureNamesTheRequest) {
    g.fail_request = SPI_IOC_WR_MODE;
    SpiDev spi(kFake);
    EXPECT_FALSE(spi.open(SpiConfig{}));
    EXPECT_EQ(spi.error(), "/dev/spidev0.0: SPI_IOC_WR_MODE: Inappropriate ioctl for device — is this an spidev device?");
    g.fail_request = SPI_IOC_WR_MAX_SPEED_HZ;
    EXPECT_FALSE(spi.open(SpiConfig{}));
    EXPECT_NE(spi.error().find("SPI_IOC_WR_MAX_SPEED_HZ: Inappropriate ioctl for device"), std::string::npos);
    EXPECT_EQ(spi.error().find('\n'), std::string::npos);
}

TEST_F(Spidev, MissingAndForbiddenDevice) {
    g.device_exists = false;
    SpiDev spi(kFake);
    EXPECT_FALSE(spi.open(SpiConfig{}));
    EXPECT_EQ(spi.error().rfind("/dev/spidev0.0: No such file or directory — is SPI enabled (dtparam=spi=on", 0), 0u) << spi.error();
    g.open_errno = EACCES;
    EXPECT_FALSE(spi.open(SpiConfig{}));
    EXPECT_EQ(spi.error(), "/dev/spidev0.0: Permission denied — run as root or add the user to the spi group");
}

TEST(SpidevReal, MissingDeviceThroughTheRealSystemCalls) {
    SpiDev spi;
    SpiConfig c;
    c.device = "/dev/spidev9.9";
    EXPECT_FALSE(spi.open(c));
    EXPECT_EQ(spi.error().rfind("/dev/spidev9.9: No such file or directory — is SPI enabled (dtparam=spi=on", 0), 0u) << spi.error();
    const uint8_t b = 0;
    EXPECT_FALSE(spi.write(&b, 1));
}

}  // namespace
