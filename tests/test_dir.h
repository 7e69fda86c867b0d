// A test's own folder, for tests that write files: under gtest's TempDir,
// named after the test and the process (unique even when two builds run
// their tests at once), created empty before the test and removed after it
// (owner permissions restored first, for tests that take them away).
#pragma once
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace qr::test {

class TestDir : public ::testing::Test {
protected:
    explicit TestDir(const char* prefix) : prefix_(prefix) {}
    void SetUp() override {
        dir = std::filesystem::path(::testing::TempDir()) /
              (prefix_ + ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" + std::to_string(getpid()));
        std::filesystem::remove_all(dir);
        std::filesystem::create_directories(dir);
    }
    void TearDown() override {
        std::error_code ec;
        std::filesystem::permissions(dir, std::filesystem::perms::owner_all, std::filesystem::perm_options::add, ec);
        std::filesystem::remove_all(dir, ec);
    }
    std::filesystem::path file(const std::string& name) const { return dir / name; }

    std::filesystem::path dir;

private:
    std::string prefix_;
};

}  // namespace qr::test
