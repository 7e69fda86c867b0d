// libgpiod's error paths: a chip that does not exist, by path and by name,
// gives one line naming it and what to check; the transport refuses lines
// on a chip that is not open.
#include <gtest/gtest.h>

#include "gpio.h"
#include "linux_transport.h"

namespace {

using qr::panel::Gpiod1Chip;

TEST(Gpiod, MissingChipByPath) {
    Gpiod1Chip chip;
    EXPECT_FALSE(chip.open("/dev/gpiochip99"));
    EXPECT_EQ(chip.error(), "/dev/gpiochip99: No such file or directory — check the chip name with gpiodetect (Raspberry Pi: gpiochip0)");
}

TEST(Gpiod, MissingChipByName) {
    Gpiod1Chip chip;
    EXPECT_FALSE(chip.open("gpiochip99"));
    EXPECT_EQ(chip.error(), "gpiochip99: No such file or directory — check the chip name with gpiodetect (Raspberry Pi: gpiochip0)");
}

TEST(Gpiod, LinesOfAChipThatIsNotOpen) {
    Gpiod1Chip chip;
    EXPECT_FALSE(chip.open("no-such-gpio-label"));
    EXPECT_EQ(chip.request_output(25, "dc", 0), -1);
    EXPECT_EQ(chip.error(), "no-such-gpio-label: not open");
    EXPECT_FALSE(chip.set(0, 1));

    qr::panel::SpiDev spi;
    qr::panel::LinuxTransport bus(spi, chip);
    EXPECT_FALSE(bus.attach(25, 27, 24));
    EXPECT_EQ(bus.error(), "no-such-gpio-label: not open");
}

}  // namespace
