# The boards' default strip heights and vertex caches: read by
# firmware/boards/CMakeLists.txt (its cache variables' defaults) and by the
# host's tools/ram_table (which prints what each board allocates), so both
# follow one set of numbers.
# 8 rows: one colour strip and a depth strip of 240x240 RGB565 in 7.5 KB.
set(QR_DEFAULT_STRIP_ROWS 8)
# The micro:bit's vertex cache (also built for mps2 as qraster_mps2_microbit):
# with 8-row strips, the clusters below and the 5.3 KB the core's stack
# needs, 16 records leave 388 B of the 16 KB (docs/firmware.md).
set(QR_DEFAULT_MICROBIT_CACHE_SLOTS 16)
# Its scene's clusters: 8 triangles (scene_to_c --cluster-triangles), not
# config.h's 32. Smaller clusters' rows bound their triangles more tightly,
# so a strip visits fewer triangles it does not reach, and a cluster's
# vertices stay in the 16 records while its triangles are drawn. Measured
# on the micro:bit (report.txt, pose 0, diffuse / gouraud / phong, M0):
# 12.293 / 12.576 / 16.212 M instructions with 16, 11.768 / 12.054 / 15.687 M
# with 8, whose 460 clusters' rows take 920 B more of bss (10,720 B then,
# 10,736 B now): the stack reserve (firmware/boards/CMakeLists.txt) is then
# 5,648 B, 516 B above the stack's high-water mark. (An earlier sweep, on the core of
# aab6382 with qraster_mps2_microbit: 15.70 / 16.43 / 19.96 M with 32, 14.92
# / 15.68 / 19.18 M with 16, 14.13 / 14.86 / 18.40 M with 8, 16.43 / 17.10 /
# 20.68 M with 64.) The whole frame is fastest with 32.
set(QR_DEFAULT_MICROBIT_CLUSTER_TRIANGLES 8)
# lm3s: 4 strips of 16 rows; two colour strips (GRAY4, a byte a pixel) and a
# depth strip are 8 KB; with 64 records the frame costs 1.27x the whole frame
# (docs/firmware.md, "The OLED").
set(QR_DEFAULT_OLED_STRIP_ROWS 16)
set(QR_DEFAULT_OLED_CACHE_SLOTS 64)
# pico: 40 rows, 6 strips a frame; two colour strips and a depth strip take
# 56 KB of the 264 KB next to the 80 KB of vertex records.
set(QR_DEFAULT_PICO_STRIP_ROWS 40)
