// The pixel core's side of the ring (pixel_queue.h).
#include "pixel_queue.h"

namespace qr {

void reset_pixel_queue(PixelQueue& q) {
    q.head = q.tail = 0;
    q.fragments = q.shaded = 0;
    for (uint32_t& n : q.variant) n = 0;
}

uint32_t draw_queued(PixelQueue& q) {
    uint32_t tail = q.tail, drawn = 0;
    while (tail != __atomic_load_n(&q.head, __ATOMIC_ACQUIRE)) {
        uint8_t* const entry = q.slot[tail & pixel_queue::kMask];
        reinterpret_cast<const pixel_queue::Header*>(entry)->draw(entry, q);
        __atomic_store_n(&q.tail, ++tail, __ATOMIC_RELEASE);
        pixel_queue::signal();
        ++drawn;
    }
    return drawn;
}

}  // namespace qr
