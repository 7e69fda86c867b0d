// Between stage 3 and stage 4 on two cores (pipeline.h, PixelQueue): the
// ring of set-up triangles, put by the core that set them up (pipeline.cpp:
// the entries) and drawn by the other (draw_queued), in order. Each side
// writes its own index, the other reads it: a release store after the
// entry's (or the drawing's) stores, an acquire load before it reads them.
#pragma once
#include <stdint.h>

#include "qraster/pipeline.h"

namespace qr {
namespace pixel_queue {

constexpr uint32_t kMask = PixelQueue::kSlots - 1;
static_assert((PixelQueue::kSlots & kMask) == 0, "PixelQueue::kSlots: a power of two");

// A core's wait for the other, and the event that ends it.
inline void signal() {
#if defined(__arm__)
    __asm volatile("sev" ::: "memory");
#endif
}
inline void wait(const PixelQueue& q) {
    if (q.wait) {
        q.wait();
        return;
    }
#if defined(__arm__)
    __asm volatile("wfe" ::: "memory");
#endif
}

// Every entry starts with the function that draws it.
struct Header {
    void (*draw)(uint8_t* entry, PixelQueue& q);
};

// The producer: the next entry, once the pixel core has drawn the one there before.
inline uint8_t* next_free(PixelQueue& q) {
    while (q.head - __atomic_load_n(&q.tail, __ATOMIC_ACQUIRE) >= PixelQueue::kSlots) wait(q);
    return q.slot[q.head & kMask];
}
// ... and puts it (its stores first).
inline void put(PixelQueue& q) {
    __atomic_store_n(&q.head, q.head + 1, __ATOMIC_RELEASE);
    signal();
}
// Triangles put and not yet drawn (the pixel core's backlog, as the producer sees it).
inline uint32_t waiting(const PixelQueue& q) { return q.head - __atomic_load_n(&q.tail, __ATOMIC_ACQUIRE); }
// Waits until the pixel core has drawn every triangle put, then takes its counts.
inline void drain(PixelQueue& q, RenderStats& st) {
    while (__atomic_load_n(&q.tail, __ATOMIC_ACQUIRE) != q.head) wait(q);
    st.fragments += q.fragments, st.shaded += q.shaded;
    q.fragments = q.shaded = 0;
    for (int i = 0; i < 4; ++i) st.variant[i] += q.variant[i], q.variant[i] = 0;
}

}  // namespace pixel_queue
}  // namespace qr
