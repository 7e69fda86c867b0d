// A line of text built from strings and integers, without stdio (printf would
// bring in newlib's FILE machinery and its heap).
#pragma once
#include <stdint.h>

class Text {
public:
    Text& operator<<(const char* s) {
        while (*s && len_ < kCap) buf_[len_++] = *s++;
        buf_[len_] = 0;
        return *this;
    }
    Text& operator<<(uint32_t v) {
        char d[10];
        int n = 0;
        do d[n++] = static_cast<char>('0' + v % 10), v /= 10;
        while (v);
        while (n && len_ < kCap) buf_[len_++] = d[--n];
        buf_[len_] = 0;
        return *this;
    }
    Text& operator<<(int32_t v) {
        if (v < 0) *this << "-";
        return *this << (v < 0 ? 0u - static_cast<uint32_t>(v) : static_cast<uint32_t>(v));
    }
    Text& operator<<(int v) { return *this << static_cast<int32_t>(v); }
    Text& operator<<(unsigned v) { return *this << static_cast<uint32_t>(v); }
    // v / 1000 with three decimals (e.g. instructions per tick).
    Text& milli(uint32_t v) {
        *this << v / 1000 << ".";
        const uint32_t f = v % 1000;
        if (f < 100) *this << "0";
        if (f < 10) *this << "0";
        return *this << f;
    }
    const char* c_str() const { return buf_; }
    uint32_t size() const { return len_; }
    void clear() { len_ = 0, buf_[0] = 0; }

private:
    static constexpr uint32_t kCap = 511;
    char buf_[kCap + 1] = {};
    uint32_t len_ = 0;
};
