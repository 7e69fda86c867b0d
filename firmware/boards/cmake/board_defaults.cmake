# The boards' default strip heights and vertex caches: read by
# firmware/boards/CMakeLists.txt (its cache variables' defaults) and by the
# host's tools/ram_table (which prints what each board allocates), so both
# follow one set of numbers.
# 8 rows: one colour strip and a depth strip of 240x240 RGB565 in 7.5 KB.
set(QR_DEFAULT_STRIP_ROWS 8)
# The micro:bit's vertex cache (also built for mps2 as qraster_mps2_microbit):
# with 8-row strips and the 6.4 KB the core's stack needs, 16 records leave
# 564 B of the 16 KB beyond the stack's high-water mark (docs/firmware.md).
set(QR_DEFAULT_MICROBIT_CACHE_SLOTS 16)
# lm3s: 4 strips of 16 rows; two colour strips (GRAY4, a byte a pixel) and a
# depth strip are 8 KB; with 64 records the frame costs 1.27x the whole frame
# (docs/firmware.md, "The OLED").
set(QR_DEFAULT_OLED_STRIP_ROWS 16)
set(QR_DEFAULT_OLED_CACHE_SLOTS 64)
# pico: 40 rows, 6 strips a frame; two colour strips and a depth strip take
# 56 KB of the 264 KB next to the 80 KB of vertex records.
set(QR_DEFAULT_PICO_STRIP_ROWS 40)
