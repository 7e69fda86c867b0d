// The device tests' random numbers (span_test, walk_test): xorshift32, each
// test with its own seed, so a failure repeats exactly.
#pragma once
#include <stdint.h>

struct Xorshift32 {
    uint32_t state;
    uint32_t operator()() {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        return state;
    }
};
