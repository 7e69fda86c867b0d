#!/usr/bin/env python3
"""tools/oled_check.py - the lm3s6965evb firmware's OLED against the host simulator.

  oled_check.py --elf qraster_lm3s.elf --host-qraster QRASTER --scene SCENE.gltf
                --pose X,Y,Z --strip-rows N --work DIR [--qemu qemu-system-arm] [--timeout S]
                [--png OUT.png]

1. The host simulator renders the pose in phong mode at 128x64 in the GRAY4
   format (`qraster render --format gray4 --size 128x64 --gray-raw`).
2. QEMU runs the firmware (machine lm3s6965evb, monitor on a unix socket,
   UART0 on stdout) until the firmware prints "oled: frame sent" after its last
   SSI byte (bounded by --timeout).
3. `screendump` over the monitor writes what QEMU's SSD0323 model shows: a PPM
   of 512x256 (hw/display/ssd0323.c draws each panel pixel as a MAGNIFY = 4
   square, grey level i as the 8-bit value 17 * i on a 32-bit surface).
4. The firmware's UART report must say that the frame's data went out from
   the SSI0 interrupt: "interrupt_bytes=B ... interrupt_strips=S ...
   interrupts=E polled_data_bytes=P" with B = 128 * 64 / 2 (two pixels a
   byte), S = 64 / N strips, E >= S and P = 0 (no data byte of the frame
   written by polling).
5. Every 4x4 square must be one uniform grey 17 * i; i must equal the host's
   level at that pixel, for all 128x64 pixels.
With --png the capture is also converted to PNG (ImageMagick `convert`).
Exit status 0 only if all of it holds; a mismatch lists the first pixels.
"""
import argparse
import os
import re
import select
import shutil
import socket
import subprocess
import sys
import time

W, H, MAGNIFY = 128, 64, 4
DONE = b"qraster-lm3s: oled: frame sent"


def fail(msg):
    print(f"oled_check: {msg}", file=sys.stderr)
    sys.exit(1)


def read_ppm(path):
    data = open(path, "rb").read()
    fields, pos = [], 0
    while len(fields) < 4:  # magic, width, height, maxval; '#' comments allowed
        while data[pos:pos + 1].isspace():
            pos += 1
        if data[pos:pos + 1] == b"#":
            pos = data.index(b"\n", pos) + 1
            continue
        end = pos
        while not data[end:end + 1].isspace():
            end += 1
        fields.append(data[pos:end])
        pos = end
    pos += 1  # the single whitespace byte before the raster
    if fields[0] != b"P6" or fields[3] != b"255":
        fail(f"{path}: not an 8-bit binary PPM (P6, maxval 255)")
    w, h = int(fields[1]), int(fields[2])
    raster = data[pos:]
    if len(raster) != w * h * 3:
        fail(f"{path}: {len(raster)} bytes of pixels, expected {w * h * 3}")
    return w, h, raster


def capture_to_levels(w, h, rgb):
    """The panel's 128x64 grey levels from QEMU's magnified drawing."""
    if (w, h) != (W * MAGNIFY, H * MAGNIFY):
        fail(f"screendump is {w}x{h}, expected {W * MAGNIFY}x{H * MAGNIFY} (128x64 x MAGNIFY {MAGNIFY})")
    levels = bytearray(W * H)
    for y in range(H):
        for x in range(W):
            values = set()
            for dy in range(MAGNIFY):
                row = (y * MAGNIFY + dy) * w
                for dx in range(MAGNIFY):
                    i = 3 * (row + x * MAGNIFY + dx)
                    values.add(bytes(rgb[i:i + 3]))
            if len(values) != 1:
                fail(f"panel pixel ({x},{y}): its {MAGNIFY}x{MAGNIFY} square is not uniform: {sorted(values)}")
            r, g, b = values.pop()
            if not (r == g == b and r % 17 == 0):
                fail(f"panel pixel ({x},{y}): colour ({r},{g},{b}) is not one of the 16 greys 17*i")
            levels[y * W + x] = r // 17
    return bytes(levels)


def check_interrupt_fed(log, strip_rows):
    """The frame's data bytes all from the SSI0 interrupt, strip by strip."""
    m = re.search(r"interrupt_bytes=(\d+) .*interrupt_strips=(\d+) .*interrupts=(\d+) polled_data_bytes=(\d+)", log)
    if not m:
        fail("the firmware's report has no 'interrupt_bytes=... interrupt_strips=... interrupts=... polled_data_bytes=...' line")
    got_bytes, strips, entries, polled = map(int, m.groups())
    want_bytes, want_strips = W * H // 2, H // strip_rows
    if got_bytes != want_bytes:
        fail(f"the SSI0 interrupt sent {got_bytes} data bytes, expected the frame's {want_bytes} (128x64, two pixels a byte)")
    if strips != want_strips:
        fail(f"the SSI0 interrupt finished {strips} strips, expected {want_strips} ({H} rows / {strip_rows})")
    if entries < strips:
        fail(f"{entries} SSI0 interrupts for {strips} strips: expected at least one a strip")
    if polled:
        fail(f"{polled} data bytes of the frame were written by polling, expected 0")
    print(f"oled_check: the frame's {got_bytes} data bytes went out from the SSI0 interrupt in {strips} strips "
          f"({entries} interrupts), none polled")


def monitor_command(sock_path, command, deadline):
    s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    while True:
        try:
            s.connect(sock_path)
            break
        except (FileNotFoundError, ConnectionRefusedError):
            if time.monotonic() > deadline:
                fail(f"no QEMU monitor at {sock_path}")
            time.sleep(0.05)
    s.settimeout(max(0.1, deadline - time.monotonic()))
    buf = b""
    while b"(qemu)" not in buf:  # the banner and the first prompt
        chunk = s.recv(4096)
        if not chunk:
            fail("the QEMU monitor closed the connection")
        buf += chunk
    s.sendall(command.encode() + b"\n")
    buf = b""
    while b"(qemu)" not in buf:  # the prompt after the command: it has completed
        chunk = s.recv(4096)
        if not chunk:
            break
        buf += chunk
    return s, buf.decode(errors="replace")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--elf", required=True)
    ap.add_argument("--host-qraster", required=True)
    ap.add_argument("--scene", required=True)
    ap.add_argument("--pose", required=True)
    ap.add_argument("--strip-rows", type=int, required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--timeout", type=float, default=50)
    ap.add_argument("--png")
    a = ap.parse_args()
    if a.strip_rows < 1 or H % a.strip_rows:
        fail(f"--strip-rows {a.strip_rows}: expected a divisor of the {H} rows")
    for f in (a.elf, a.scene):
        if not os.path.isfile(f):
            fail(f"{f}: no such file")
    if not os.access(a.host_qraster, os.X_OK):
        fail(f"{a.host_qraster}: not executable (build the host preset first)")
    if not shutil.which(a.qemu):
        fail(f"{a.qemu}: not found (tools/setup.sh installs qemu-system-arm)")
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    work = os.path.abspath(a.work)
    host_raw = os.path.join(work, "host_gray4.raw")
    ppm = os.path.join(work, "oled.ppm")
    sock = os.path.join(work, "monitor.sock")

    r = subprocess.run([a.host_qraster, "render", a.scene, "--mode", "phong", "--format", "gray4", "--size", f"{W}x{H}",
                        "--rotate", a.pose, "--gray-raw", host_raw, "--out", os.path.join(work, "host_gray4.png")],
                       capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"host render failed: {r.stderr.strip()}")
    host = open(host_raw, "rb").read()
    if len(host) != W * H or max(host) > 15:
        fail(f"{host_raw}: expected {W * H} levels 0..15")

    deadline = time.monotonic() + a.timeout
    qemu = subprocess.Popen([a.qemu, "-M", "lm3s6965evb", "-nographic", "-icount", "shift=0",
                             "-monitor", f"unix:{sock},server,nowait", "-serial", "stdio", "-kernel", os.path.abspath(a.elf)],
                            stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, cwd=work)
    log = b""
    try:
        while DONE not in log and b"oled: FAILED" not in log:
            left = deadline - time.monotonic()
            if left <= 0:
                fail(f"the firmware did not report the frame within {a.timeout:.0f}s; it printed:\n{log.decode(errors='replace')}")
            ready, _, _ = select.select([qemu.stdout], [], [], min(left, 0.5))
            if ready:
                chunk = os.read(qemu.stdout.fileno(), 4096)
                if not chunk:
                    fail(f"QEMU exited (status {qemu.wait()}) before the frame was sent:\n{log.decode(errors='replace')}")
                log += chunk
        print(log.decode(errors="replace").replace("\r", "").rstrip())
        if DONE not in log:
            fail("the firmware reports that the OLED update failed")
        check_interrupt_fed(log.decode(errors="replace"), a.strip_rows)
        s, reply = monitor_command(sock, f"screendump {ppm}", deadline)
        s.sendall(b"quit\n")
        try:
            while s.recv(4096):  # QEMU closes the monitor as it exits
                pass
        except socket.timeout:
            pass
        s.close()
        qemu.wait(timeout=max(1.0, deadline - time.monotonic()))
    finally:
        if qemu.poll() is None:
            qemu.kill()
            qemu.wait()
    if not os.path.isfile(ppm):
        fail(f"screendump wrote no {ppm}: {reply.strip()}")

    w, h, rgb = read_ppm(ppm)
    oled = capture_to_levels(w, h, rgb)
    open(os.path.join(work, "oled_gray4.raw"), "wb").write(oled)
    if a.png:
        subprocess.run(["convert", ppm, a.png], check=True)
    diffs = [(i % W, i // W, oled[i], host[i]) for i in range(W * H) if oled[i] != host[i]]
    lit = sum(1 for v in host if v)
    if diffs:
        shown = ", ".join(f"({x},{y}) oled {o} host {h_}" for x, y, o, h_ in diffs[:10])
        fail(f"{len(diffs)} of {W * H} pixels differ from the host simulator: {shown}")
    print(f"oled_check: the OLED shows the host simulator's frame exactly: {W}x{H}, 16 grey levels, "
          f"{lit} lit pixels, levels {min(host)}..{max(host)} (capture {ppm})")


if __name__ == "__main__":
    main()
