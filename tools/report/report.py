#!/usr/bin/env python3
"""The speed-against-error sweep: builds every configuration of POINTS in its
own directory (build/sweep/<name>, QR_EXTRA_DEFINES), measures it with
qraster_sweep_point, builds its firmware for Cortex-M3 and M0
(build/sweep-mcu/<cpu>/<name>) and counts its instructions under QEMU, and
writes docs/report.md and docs/report_<mode>.png. Every figure in the report
comes from this run. Run through tools/report.sh.

Phases: build every point (host, M3, M0); errors (one run per point,
deterministic); instruction counts (one QEMU run per point and CPU,
deterministic);
timing (--procs processes of every point's program stay up in --serve mode,
pinned to one CPU, and each of --rounds rounds asks each of them in a
shuffled order for one frame of every pose and mode, so that a busy spell
of the machine spreads over all of them; a process's figure is the first
quartile of its rounds per pose and mode, a point's the fastest process); Google Benchmark and the
per-stage split of the default build; tools/bench_mcu.sh if present; the
report.
"""
import argparse
import datetime
import json
import math
import os
import platform
import random
import shutil
import subprocess
import sys
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
MODES = ["diffuse", "gouraud", "phong"]
# The fragment programs a mode's triangle setup chooses from, by index of
# RenderStats::variant: ColourFrag<V> (shaders_cpp/vertex_colour.h) and
# PhongFrag<V> (shaders_cpp/phong.h).
PROGRAMS = {
    "diffuse": ["affine", "perspective 32-bit", "perspective 64-bit", "flat"],
    "gouraud": ["affine", "perspective 32-bit", "perspective 64-bit", "flat"],
    "phong": ["fast", "exact", "no highlight", "facing away"],
}

# name, group, defines, what the point changes (words only: figures come from the run).
POINTS = [
    ("default", "default", {}, "the shipped configuration (config.h defaults)"),
    ("pow-nearest", "pow method", {"QR_POW_METHOD": 1},
     "pow table by 1 - x, nearest entry instead of interpolation (the generator refines the step until the bound holds)"),
    ("pow-squaring", "pow method", {"QR_POW_METHOD": 2}, "x^s by repeated squaring in Q30, no table"),
    ("pow-by-x", "pow method", {"QR_POW_METHOD": 3},
     "pow table indexed by x, uniform over [0, 1], interpolated; no cut-off"),
    ("pow-err-0.05", "pow table bound", {"QR_POW_TABLE_ERROR_MILLI": 50}, "pow table error bound 0.05 level (finer step)"),
    ("pow-err-0.2", "pow table bound", {"QR_POW_TABLE_ERROR_MILLI": 200}, "pow table error bound 0.2 level"),
    ("pow-err-0.45", "pow table bound", {"QR_POW_TABLE_ERROR_MILLI": 450},
     "pow table error bound 0.45 level (the smallest table within the issue's half a level)"),
    ("pow-err-2", "pow table bound", {"QR_POW_TABLE_ERROR_MILLI": 2000}, "pow table error bound 2 levels (coarser step)"),
    ("pow-err-8", "pow table bound", {"QR_POW_TABLE_ERROR_MILLI": 8000}, "pow table error bound 8 levels (coarser step)"),
    # QR_AFFINE_COLOUR_MILLI enters shaders_cpp/vertex_colour.h's 32-bit test as
    # milli * 65536 (unsigned): 65535 is the largest value that does not wrap, and
    # the test rounds its tolerance down to whole quarter levels of 2 * bound, so
    # 125 is the smallest bound that is not perspective everywhere.
    ("affine-all", "colour interpolation", {"QR_AFFINE_COLOUR_MILLI": 65535},
     "per-vertex modes: affine colours wherever the 32-bit test can decide (weights spread by less than one), "
     "whatever the error bound (65.535 levels, the largest the test's arithmetic holds)"),
    ("affine-0.125", "colour interpolation", {"QR_AFFINE_COLOUR_MILLI": 125},
     "per-vertex modes: affine colours only where the bound on their error is within 0.125 level (the tightest "
     "bound the test resolves; smaller values act as 0)"),
    ("perspective-all", "colour interpolation", {"QR_AFFINE_COLOUR_MILLI": 0},
     "per-vertex modes: perspective-correct colours on every triangle (the seed's interpolation, no affine program)"),
    ("phong-exact", "phong programs", {"QR_PHONG_FAST": 0},
     "phong: the exact program (each vector normalised per fragment by normalize_q14) on every triangle"),
    ("phong-no-unlit", "phong programs", {"QR_PHONG_UNLIT": 0},
     "phong: the full program also on triangles that provably hold no highlight or face away from the light"),
    ("phong-lv-per-vertex", "not the seed's model", {"QR_PHONG_LV_PER_VERTEX": 1},
     "NOT the seed's model, for comparison only: phong's fast programs interpolate L and V normalised per vertex "
     "and do not re-normalise them per fragment (the exact program still does)"),
    ("subpixel4", "sub-pixel", {"QR_SUBPIXEL_BITS": 4}, "screen coordinates snapped to 1/16 pixel (the reference snaps alike)"),
    ("subpixel6", "sub-pixel", {"QR_SUBPIXEL_BITS": 6}, "screen coordinates snapped to 1/64 pixel (the reference snaps alike)"),
    ("depth24", "depth", {"QR_DEPTH_BITS": 24}, "24-bit depth buffer (uint32 per pixel)"),
]


def log(msg):
    print(msg, flush=True)


def defines_str(d):
    return ";".join(f"{k}={v}" for k, v in d.items())


def run(cmd, logf, cwd=ROOT, timeout=None):
    with open(logf, "a") as f:
        f.write("$ " + " ".join(cmd) + "\n")
        f.flush()
        return subprocess.run(cmd, cwd=cwd, stdout=f, stderr=subprocess.STDOUT, timeout=timeout).returncode


def tail(path, n=15):
    try:
        with open(path) as f:
            return "".join(f.readlines()[-n:])
    except OSError:
        return ""


def cached_defines(build_dir):
    try:
        with open(os.path.join(build_dir, "CMakeCache.txt")) as f:
            cache = f.read().splitlines()
    except OSError:
        return None
    vals = {}
    for line in cache:
        for key in ("QR_EXTRA_DEFINES", "CMAKE_BUILD_TYPE"):
            if line.startswith(key + ":"):
                vals[key] = line.split("=", 1)[1].replace("\\;", ";")  # the cache escapes list separators
    return vals


def build_point(name, defines, args, targets, logs):
    d = os.path.join(args.build_root, name)
    logf = os.path.join(logs, name + ".log")
    open(logf, "w").close()
    want = {"QR_EXTRA_DEFINES": defines_str(defines), "CMAKE_BUILD_TYPE": "Release"}
    if cached_defines(d) != want:
        rc = run(["cmake", "-S", ROOT, "-B", d, "-DCMAKE_BUILD_TYPE=Release",
                  "-DQR_EXTRA_DEFINES=" + defines_str(defines)], logf)
        if rc != 0:
            return False, logf
    rc = run(["cmake", "--build", d, "-j", str(args.jobs), "--target"] + targets, logf)
    return rc == 0, logf


# The MCU speed axis: every point's firmware (firmware/boards, mps2-an385) built
# for each CPU against that point's host build (its scene_to_c converts the
# scene with the same switches), run under QEMU with -icount shift=0.
MCU_CPUS = ["m3", "m0"]
INSTR_TOL = 0.005  # instruction counts within 0.5% of each other count as equal


def mcu_poses(args):
    """The rotations among the sweep's poses (host/simulate.h's accuracy_poses(),
    printed by the point's own program): the firmware moves the mesh only, so
    the light positions of the host sweep are not among its poses."""
    exe = os.path.join(args.build_root, "default", "tools", "qraster_sweep_point")
    out = subprocess.run([exe, "--rotations"], capture_output=True, text=True)
    if out.returncode != 0 or not out.stdout.strip():
        raise RuntimeError(f"{exe} --rotations: exit {out.returncode}: {out.stderr.strip()}")
    return out.stdout.strip()


def build_mcu(name, defines, cpu, args, logs):
    d = os.path.join(args.mcu_root, cpu, name)
    logf = os.path.join(logs, f"{name}-{cpu}.log")
    open(logf, "w").close()
    want = defines_str(defines)
    if (cached_defines(d) or {}).get("QR_EXTRA_DEFINES") != want:
        rc = run(["cmake", "-S", ROOT, "-B", d, "-DCMAKE_TOOLCHAIN_FILE=" + os.path.join(ROOT, "cmake", "arm-none-eabi.cmake"),
                  "-DCMAKE_BUILD_TYPE=Release", "-DQR_MCU_CPU=cortex-" + cpu, "-DQR_BOARD=mps2-an385",
                  "-DQR_PIXEL_FORMAT=RGB565", "-DQR_PIPELINE_FORMATS=RGB565", "-DQR_FIRMWARE_POSES=" + args.mcu_poses,
                  "-DQR_HOST_BUILD_DIR=" + os.path.join(args.build_root, name), "-DQR_EXTRA_DEFINES=" + want], logf)
        if rc != 0:
            return False, logf
    rc = run(["cmake", "--build", d, "-j", str(args.jobs), "--target", "qraster_mps2_noprof"], logf)
    return rc == 0, logf


def fnv1a(data):
    """As tools/report/sweep_point.cpp's hash of an RGB565 frame (its bytes, little-endian)."""
    h = 1469598103934665603
    for b in data:
        h = ((h ^ b) * 1099511628211) & 0xFFFFFFFFFFFFFFFF
    return "%016x" % h


def run_mcu(name, cpu, args):
    """Runs a point's firmware under QEMU; per mode: instructions and shaded
    pixels summed over the poses, frames, and the hash of the pose-0 frame."""
    import tempfile
    elf = os.path.join(args.mcu_root, cpu, name, "firmware", "boards", "qraster_mps2_noprof.elf")
    with tempfile.TemporaryDirectory(prefix="qraster-sweep-") as work:
        r = subprocess.run(["qemu-system-arm", "-M", "mps2-an385", "-nographic", "-monitor", "none",
                            "-semihosting-config", "enable=on,target=native", "-icount", "shift=0", "-kernel", elf],
                           cwd=work, capture_output=True, text=True, timeout=300)
        try:
            with open(os.path.join(work, "report.txt")) as f:
                lines = f.read().splitlines()
        except OSError:
            lines = []
        if r.returncode != 0 or not lines:
            raise RuntimeError(f"{elf}: QEMU exit {r.returncode}: {(r.stdout + r.stderr).strip()[-500:]}")
        if not any("instructions_per_tick=40.000" in ln for ln in lines):
            raise RuntimeError(f"{elf}: calibration is not 40 instructions per tick")
        out = {m: {"instructions": 0, "shaded": 0, "frames": 0} for m in MODES}
        for ln in lines:
            if not ln.startswith("frame "):
                continue
            kv = dict(f.split("=", 1) for f in ln.split()[1:] if "=" in f)
            m = out[kv["mode"]]
            m["instructions"] += int(kv["instructions"])
            m["shaded"] += int(kv["shaded"])
            m["frames"] += 1
            if kv["pose"] == "0":
                with open(os.path.join(work, kv["file"]), "rb") as f:
                    m["hash"] = fnv1a(f.read())
    return out


def sweep_point(name, args, extra):
    exe = os.path.join(args.build_root, name, "tools", "qraster_sweep_point")
    out = subprocess.run([exe, "--name", name] + extra, cwd=ROOT, capture_output=True, text=True)
    if out.returncode != 0:
        raise RuntimeError(f"{exe}: exit {out.returncode}: {out.stderr.strip()}")
    rows = [json.loads(line) for line in out.stdout.splitlines() if line.strip()]
    return {r["mode"]: r for r in rows}


def median(v):
    s = sorted(v)
    n = len(s)
    return s[n // 2] if n % 2 else 0.5 * (s[n // 2 - 1] + s[n // 2])


def quartile1(v):
    """First quartile, linear between order statistics (as sweep_point.cpp)."""
    s = sorted(v)
    pos = 0.25 * (len(s) - 1)
    i = int(pos)
    return s[i] + (pos - i) * (s[i + 1] - s[i]) if i + 1 < len(s) else s[i]


def git(*a):
    try:
        return subprocess.run(["git"] + list(a), cwd=ROOT, capture_output=True, text=True).stdout.strip()
    except OSError:
        return ""


def source_fingerprint():
    """A hash of every source the sweep builds, to notice edits made while it runs."""
    import hashlib
    h = hashlib.sha256()
    for top in ("CMakeLists.txt", "firmware/CMakeLists.txt", "firmware/include", "firmware/src", "shaders_cpp", "host",
                "tools/CMakeLists.txt", "tools/bench", "tools/report"):
        path = os.path.join(ROOT, top)
        files = [path] if os.path.isfile(path) else sorted(
            os.path.join(d, f) for d, _, fs in os.walk(path) for f in fs if not f.endswith(".pyc"))
        for f in files:
            h.update(os.path.relpath(f, ROOT).encode())
            with open(f, "rb") as fh:
                h.update(fh.read())
    return h.hexdigest()


def cpu_model():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def loadavg():
    try:
        return os.getloadavg()
    except OSError:
        return (float("nan"),) * 3


# ---------------------------------------------------------------- Pareto front

# Mean errors count as equal when the difference of the two sums of |error|
# is within ERROR_SIGMAS standard deviations of rounding luck. A change of the
# arithmetic moves some samples across a rounding boundary one way and some the
# other, as if at random: the sums differ by chance with a variance of about the
# sum of the squared errors of both images (a difference of two sums of
# independent per-sample errors). The errors are pooled over the same pixels in
# every configuration (the poses are the same), so the sums compare as means.
ERROR_SIGMAS = 2.0


def error_sigma(ra, rb):
    """Standard deviation of the difference of the mean errors of rows ra and rb, by rounding luck alone."""
    na, nb = 3 * ra["covered"], 3 * rb["covered"]
    return math.sqrt(ra["sum_sq"] / na ** 2 + rb["sum_sq"] / nb ** 2)


def equal_error(ra, rb):
    return abs(ra["mean_abs"] - rb["mean_abs"]) <= ERROR_SIGMAS * error_sigma(ra, rb)


class Axis:
    """A speed axis of the Pareto front: the row key, its name, and the
    tolerance (name, mode) -> relative difference that counts as equal."""
    def __init__(self, key, label, tol):
        self.key, self.label, self.tol = key, label, tol


def front(points, tol_of):
    """points: name -> (speed, row). a dominates b if a is no slower and no
    less accurate, and better in one of the two, where speeds within tol_of
    and mean errors within ERROR_SIGMAS of rounding luck count as equal."""
    def dominates(a, b):
        (ta, ra), (tb, rb) = points[a], points[b]
        ea, eb = ra["mean_abs"], rb["mean_abs"]
        tol = max(tol_of(a), tol_of(b))
        faster = ta < tb * (1 - tol)
        no_slower = ta <= tb * (1 + tol)
        same = equal_error(ra, rb)
        better = ea < eb and not same
        no_worse = ea <= eb or same
        return no_slower and no_worse and (faster or better)
    return {b: sorted((a for a in points if a != b and dominates(a, b)), key=lambda a: points[a][0]) for b in points}


# ---------------------------------------------------------------- formatting

def fmt_ns(v):
    return "%.0f" % v if v >= 100 else "%.1f" % v


def fmt_err(v):
    return "%#.3g" % v


def fmt_rsqrt(v):
    return "2^%.1f" % math.log2(v) if v > 0 else "0"


def fmt_pow(r):
    return "unused" if r["pow_method"] == 2 else str(r["pow_entries"])


def pow_words(r):
    return "none used" if r["pow_method"] == 2 else f"{r['pow_entries']} entries"


def pct(v):
    return "%.2f%%" % (100.0 * v) if v < 0.1 else "%.1f%%" % (100.0 * v)


def gnuplot_terminal():
    if shutil.which("gnuplot") is None:
        return None
    for term in ("pngcairo", "png"):
        r = subprocess.run(["gnuplot", "-e", f"set terminal {term}"], capture_output=True)
        if r.returncode == 0 and not r.stderr.strip():
            return term
    return None


def plot(mode, rows, fronts, default, out_png, work, term, axis, which):
    """Speed (axis.key) against mean error, the front marked, the default
    highlighted. Host time has a bar from the fastest to the slowest process;
    instruction counts are exact."""
    os.makedirs(work, exist_ok=True)
    dat = os.path.join(work, f"{mode}_points.dat")
    fr = os.path.join(work, f"{mode}_front.dat")
    de = os.path.join(work, f"{mode}_default.dat")
    floor = 1e-5  # log scale: a mean error of exactly 0 is drawn at the floor
    font = "Sans,10" if term == "pngcairo" else "10"
    key = axis.key
    d = rows[default]

    def bar(r):
        return (r["ns_px_min"], r["ns_px_max"]) if key == "ns_px" else (r[key], r[key])
    # Points indistinguishable from the default (speed within the tolerance, mean
    # error within rounding luck) sit on top of it: they are counted, not labelled.
    same = [n for n, r in rows.items() if n != default
            and abs(r[key] / d[key] - 1) <= max(axis.tol(n, mode), axis.tol(default, mode))
            and equal_error(r, d)]
    with open(dat, "w") as f:
        for name, r in rows.items():
            label = "" if name in same or name == default or name in fronts else name  # front: labelled below
            lo, hi = bar(r)
            f.write(f"\"{label}\" {r[key]:.4f} {max(r['mean_abs'], floor):.6g} {lo:.4f} {hi:.4f}\n")
    front_sorted = sorted(fronts, key=lambda n: (rows[n][key], rows[n]["mean_abs"]))
    with open(fr, "w") as f:
        for name in front_sorted:
            f.write(f"\"\" {rows[name][key]:.4f} {max(rows[name]['mean_abs'], floor):.6g}\n")
    errs = [max(r["mean_abs"], floor) for r in rows.values()]
    # Front labels on three staggered lines below their points, so that
    # neighbours on the front do not print over each other.
    frl = []
    for j in range(3):
        path = os.path.join(work, f"{mode}_front_labels{j}.dat")
        with open(path, "w") as f:
            for i, name in enumerate(front_sorted):
                if i % 3 == j and name != default and name not in same:
                    f.write(f"\"{name}\" {rows[name][key]:.4f} {max(rows[name]['mean_abs'], floor):.6g}\n")
        frl.append(f'     "{path}" using 2:3:1 with labels left offset 0.8,{-0.9 - 1.0 * j:.1f} font "{font}" '
                   f'tc rgb "#1f5fbf" notitle, \\\n')
    # At least +-10% around the default on the speed axis, so that small
    # differences do not fill the whole plot.
    ts = [v for r in rows.values() for v in bar(r)]
    x0, x1 = min(min(ts), 0.9 * d[key]), max(max(ts), 1.1 * d[key])
    with open(de, "w") as f:
        label = default + (f" (+{len(same)} alike, unlabelled)" if same else "")
        f.write(f"\"{label}\" {d[key]:.4f} {max(d['mean_abs'], floor):.6g}\n")
    if which == "host":
        title = f"{mode}: host CPU time per covered pixel against mean error (sweep of tools/report.sh)"
        xlabel = "ns per covered pixel (host CPU time; point: fastest process, bar: to the slowest)"
    else:
        title = f"{mode}: Cortex-M3 instructions per covered pixel against mean error (sweep of tools/report.sh)"
        xlabel = "instructions per covered pixel, Cortex-M3 firmware under QEMU -icount (exact counts)"
    script = f"""
set terminal {term} size 1100,750 font "{font}"
set output "{out_png}.tmp"
set title "{title}"
set xlabel "{xlabel}"
set ylabel "mean |error| vs double reference (8-bit levels, log scale)"
set logscale y
set yrange [{min(errs) / 2:.6g}:{max(errs) * 3:.6g}]
set xrange [{x0 - 0.03 * (x1 - x0):.4f}:{x1 + 0.10 * (x1 - x0):.4f}]
set grid
set key top right
plot "{dat}" using 2:3:4:5 with xerrorbars pt 7 ps 1 lc rgb "#808080" title "configurations", \\
     "{dat}" using 2:3:1 with labels left offset 0.6,0.6 font "{font}" tc rgb "#404040" notitle, \\
{"".join(frl)}     "{fr}" using 2:3 with steps lw 2 lc rgb "#1f5fbf" title "Pareto front", \\
     "{fr}" using 2:3 with points pt 6 ps 2 lw 2 lc rgb "#1f5fbf" notitle, \\
     "{de}" using 2:3 with points pt 7 ps 2.2 lc rgb "#d62728" title "default", \\
     "{de}" using 2:3:1 with labels center offset 0,1.2 font "{font}" tc rgb "#d62728" notitle
"""
    gp = os.path.join(work, f"{mode}.gp")
    with open(gp, "w") as f:
        f.write(script)
    r = subprocess.run(["gnuplot", gp], capture_output=True, text=True)
    if r.returncode != 0:
        if os.path.exists(out_png + ".tmp"):
            os.remove(out_png + ".tmp")
        raise RuntimeError("gnuplot: " + r.stderr.strip())
    os.replace(out_png + ".tmp", out_png)  # the committed plot is replaced only by a complete one


# ---------------------------------------------------------------- main

def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--jobs", type=int, default=2, help="parallel compile jobs per point (default 2)")
    ap.add_argument("--rounds", type=int, default=40,
                    help="timing rounds; each renders every pose and mode once per process (default 40)")
    ap.add_argument("--procs", type=int, default=2, help="timing processes per configuration (default 2)")
    ap.add_argument("--only", help="comma-separated point names (default: all; 'default' is always added)")
    ap.add_argument("--no-mcu", action="store_true",
                    help="skip the firmware builds and QEMU counts (the front then uses host time) and tools/bench_mcu.sh")
    ap.add_argument("--mcu-timeout", type=int, default=600, help="seconds for tools/bench_mcu.sh (default 600)")
    ap.add_argument("--build-root", default=os.path.join(ROOT, "build", "sweep"))
    ap.add_argument("--mcu-root", default=os.path.join(ROOT, "build", "sweep-mcu"))
    ap.add_argument("--out", default=os.path.join(ROOT, "docs", "report.md"))
    args = ap.parse_args()
    args.build_root = os.path.abspath(args.build_root)
    args.mcu_root = os.path.abspath(args.mcu_root)
    if not args.no_mcu:
        for tool in ("arm-none-eabi-g++", "qemu-system-arm"):
            if shutil.which(tool) is None:
                sys.exit(f"report: {tool} not found (bash tools/setup.sh), or pass --no-mcu")
    t_start = time.time()
    started = datetime.datetime.now(datetime.timezone.utc)
    fingerprint = source_fingerprint()
    # Before this run writes its own outputs (tracked files too).
    args.dirty = bool(git("status", "--porcelain", "--untracked-files=no"))

    points = POINTS
    if args.only:
        want = set(args.only.split(",")) | {"default"}
        unknown = want - {p[0] for p in POINTS}
        if unknown:
            sys.exit("report: unknown point(s): " + ", ".join(sorted(unknown)))
        points = [p for p in POINTS if p[0] in want]
    n = len(points)
    logs = os.path.join(args.build_root, "logs")
    os.makedirs(logs, exist_ok=True)
    term = gnuplot_terminal()
    if term is None:
        sys.exit("report: gnuplot with a png or pngcairo terminal is needed (Debian: gnuplot-nox)")

    # 1. Build.
    built, failed = [], {}
    for i, (name, group, defines, _) in enumerate(points, 1):
        log(f"[{i}/{n}] building {name} ({defines_str(defines) or 'no extra defines'}) ...")
        t0 = time.time()
        targets = ["qraster_sweep_point"] + (["qraster_bench", "qraster_bench_stages"] if name == "default" else [])
        if not args.no_mcu:
            targets += ["scene_to_c", "qraster"]  # what the firmware build of this point uses
        ok, logf = build_point(name, defines, args, targets, logs)
        if ok and name == "default" and not args.no_mcu:  # the default is built first
            args.mcu_poses = mcu_poses(args)
        for cpu in ([] if args.no_mcu or not ok else MCU_CPUS):
            ok, logf = build_mcu(name, defines, cpu, args, logs)
            if not ok:
                break
        if ok:
            built.append(name)
            log(f"[{i}/{n}] built {name} in {time.time() - t0:.0f} s")
        else:
            failed[name] = tail(logf)
            log(f"[{i}/{n}] FAILED to build {name} (log: {logf})")
            if name == "default":
                sys.exit("report: the default configuration does not build, so neither will the others:\n"
                         + failed[name])
    if "default" not in built:
        sys.exit("report: the default configuration does not build; see " + os.path.join(logs, "default.log"))
    t_built = time.time()

    # 2. Errors (deterministic: once per point).
    results = {}
    for i, name in enumerate(built, 1):
        log(f"[{i}/{len(built)}] errors of {name} ...")
        try:
            results[name] = sweep_point(name, args, ["--no-timing"])
        except RuntimeError as e:
            failed[name] = str(e)
            log(f"[{i}/{len(built)}] FAILED: {e}")
    measured = [b for b in built if b in results]

    # 2b. MCU instruction counts (deterministic: once per point and CPU).
    counts = {}
    if not args.no_mcu:
        for i, name in enumerate(list(measured), 1):
            log(f"[{i}/{len(measured)}] QEMU instruction counts of {name} ({', '.join(MCU_CPUS)}) ...")
            try:
                counts[name] = {cpu: run_mcu(name, cpu, args) for cpu in MCU_CPUS}
            except (RuntimeError, subprocess.TimeoutExpired) as e:
                failed[name] = str(e)
                measured.remove(name)
                log(f"[{i}/{len(measured)}] FAILED: {e}")
        if "default" not in measured:
            sys.exit("report: the default configuration's firmware failed: " + failed.get("default", "?"))

    # 3. Timing: --procs processes of every configuration's program stay up,
    # all on one CPU (so none of them gets a quieter or busier core than the
    # others); each round asks each of them, in a shuffled order, for one pass
    # over every pose and mode, so whatever else the machine does spreads
    # over all of them.
    load_before = loadavg()
    cpu = max(os.sched_getaffinity(0))
    keys = [(name, k) for name in measured for k in range(args.procs)]
    procs = {}
    for name, k in keys:
        exe = os.path.join(args.build_root, name, "tools", "qraster_sweep_point")
        procs[(name, k)] = subprocess.Popen([exe, "--name", name, "--serve", "--no-errors"], cwd=ROOT,
                                            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True,
                                            preexec_fn=lambda: os.sched_setaffinity(0, {cpu}))
    for key in keys:
        line = procs[key].stdout.readline()
        if not line or "ready" not in json.loads(line):
            sys.exit(f"report: {key[0]}: the timing server did not start")
    samples = {key: [] for key in keys}  # per round: cpu ns per (pose, mode)
    rng = random.Random(1)
    for r in range(1, args.rounds + 1):
        if r == 1 or r % 10 == 0 or r == args.rounds:
            log(f"timing round {r}/{args.rounds} ({len(keys)} processes on CPU {cpu}) ...")
        order = keys[:]
        rng.shuffle(order)
        for key in order:
            p = procs[key]
            p.stdin.write("time\n")
            p.stdin.flush()
            samples[key].append(json.loads(p.stdout.readline())["cpu"])
    for p in procs.values():
        p.stdin.write("quit\n")
        p.stdin.flush()
        p.wait()
    load_after = loadavg()

    # 4. Google Benchmark and the per-stage split, default build.
    bench = {}
    for exe in ("qraster_bench", "qraster_bench_stages"):
        path = os.path.join(args.build_root, "default", "tools", exe)
        log(f"running {exe} (default configuration) ...")
        out = subprocess.run([path, "--benchmark_min_time=0.5", "--benchmark_format=json"], cwd=ROOT,
                             capture_output=True, text=True)
        if out.returncode == 0:
            bench[exe] = json.loads(out.stdout)
        else:
            bench[exe] = {"error": out.stderr.strip()[-2000:]}

    # 5. The MCU counts, if another part of the project provides them.
    mcu = None
    mcu_script = os.path.join(ROOT, "tools", "bench_mcu.sh")
    if args.no_mcu:
        mcu = ("skipped", "skipped (--no-mcu)")
    elif not os.path.exists(mcu_script):
        mcu = ("missing", "tools/bench_mcu.sh does not exist in this tree")
    else:
        log(f"running tools/bench_mcu.sh (timeout {args.mcu_timeout} s) ...")
        try:
            r = subprocess.run(["bash", mcu_script], cwd=ROOT, capture_output=True, text=True, timeout=args.mcu_timeout)
            if r.returncode == 0:
                mcu = ("ok", r.stdout.rstrip())
            else:
                mcu = ("failed", f"exit {r.returncode}\n" + (r.stdout + r.stderr).rstrip()[-3000:])
        except subprocess.TimeoutExpired:
            mcu = ("failed", f"timed out after {args.mcu_timeout} s")

    # 6. Aggregate: per process, (pose, mode) the first quartile over the
    # rounds (other work on the machine only adds time), summed over the
    # poses; per configuration the fastest of its processes, and as spread
    # how much its slowest process differs from that.
    def estimate(key, mode):
        k = MODES.index(mode)
        rounds = samples[key]
        return sum(quartile1([rr[p * 3 + k] for rr in rounds]) for p in range(len(rounds[0]) // 3))

    rows = {m: {} for m in MODES}
    for name in measured:
        for m in MODES:
            r = results[name][m]
            e = r["error"]
            per_proc = [estimate((name, k), m) for k in range(args.procs)]
            total = min(per_proc)
            rows[m][name] = {
                "ns_px": total / r["shaded"], "ns_frame": total / r["poses"],
                "spread": (max(per_proc) - total) / total,
                "ns_px_min": min(per_proc) / r["shaded"], "ns_px_max": max(per_proc) / r["shaded"],
                "max_abs": e["max_abs"], "mean_abs": e["mean_abs"], "psnr": e["psnr_db"],
                "over1": e["share_over1"], "exact": e["share_exact"],
                "only_test": e["only_test"], "only_ref": e["only_ref"], "covered": e["covered_both"],
                "sum_abs": e["sum_abs"], "sum_sq": e["sum_sq"],
                "int_vs_phong": r["int_vs_phong"], "ref_vs_phong": r["ref_vs_phong"],
                "pow_entries": r["pow_entries"], "pow_bytes": r["pow_bytes"], "pow_table_error": r["pow_table_error"],
                "pow_method": r["defines"]["QR_POW_METHOD"], "rsqrt_error": r["rsqrt_rel_error"],
                "hash": r["hash"], "shaded": r["shaded"], "rasterized": r["rasterized"], "poses": r["poses"],
                "variant": r["variant"][:len(PROGRAMS[m])],
            }
            if name in counts:
                c = counts[name]
                for cpu in MCU_CPUS:
                    rows[m][name][cpu + "_px"] = c[cpu][m]["instructions"] / c[cpu][m]["shaded"]
                    rows[m][name][cpu + "_frame"] = c[cpu][m]["instructions"] / c[cpu][m]["frames"]
                rows[m][name]["mcu_frames"] = c["m3"][m]["frames"]
                # Bit-exact: the firmware's pose-0 frame is the host build's (same hash), on every CPU.
                rows[m][name]["fw_match"] = all(c[cpu][m].get("hash") == r["hash"] for cpu in MCU_CPUS)
    # Times closer than this count as equal: at least 2%, or twice the median
    # spread (process to process) over every configuration and mode; a pair
    # also counts as equal within either configuration's own spread.
    spreads = sorted(rows[m][n]["spread"] for m in MODES for n in measured)
    noise = {"median": median(spreads), "max": spreads[-1],
             "max_at": max(((rows[m][n]["spread"], f"{n} {m}") for m in MODES for n in measured))[1]}
    tol_floor = max(0.02, 2 * noise["median"])
    # Two fronts per mode: over M3 instructions per covered pixel (deterministic;
    # the one the default must sit on) and over host CPU time (noisy).
    axes = {"host": Axis("ns_px", "host ns/px", lambda name, m: max(tol_floor, rows[m][name]["spread"]))}
    if counts:
        axes["m3"] = Axis("m3_px", "M3 instructions/px", lambda name, m: INSTR_TOL)
    primary = "m3" if counts else "host"
    fronts, dominated = {a: {} for a in axes}, {a: {} for a in axes}
    for a, ax in axes.items():
        for m in MODES:
            pts = {name: (rows[m][name][ax.key], rows[m][name]) for name in measured}
            dom = front(pts, lambda name, m=m, ax=ax: ax.tol(name, m))
            dominated[a][m] = dom
            fronts[a][m] = [name for name in measured if not dom[name]]
    plots = {}
    for m in MODES:
        png = os.path.join(os.path.dirname(args.out), f"report_{m}.png")
        plot(m, rows[m], fronts[primary][m], "default", png, os.path.join(args.build_root, "plot"), term,
             axes[primary], primary)
        plots[m] = os.path.basename(png)

    # Sources edited during the run would mix versions across configurations.
    sources_changed = source_fingerprint() != fingerprint
    if sources_changed:
        log("report: WARNING: the sources changed during the run; the configurations may not be of the same code")

    golden = {}
    try:
        with open(os.path.join(ROOT, "tests", "data", "golden_hashes.txt")) as f:
            for line in f:
                k, v = line.split()
                golden[k] = v
    except (OSError, ValueError):
        pass

    with open(os.path.join(args.build_root, "results.json"), "w") as f:  # the figures behind the report
        json.dump({"rows": rows, "noise": noise, "fronts": fronts, "failed": failed}, f, indent=1)
    write_report(args, started, time.time() - t_start, t_built - t_start, points, measured, failed, rows, noise, fronts,
                 dominated, plots, bench, mcu, golden, load_before, load_after, tol_floor, term, sources_changed,
                 axes, primary)
    log(f"wrote {os.path.relpath(args.out, ROOT)} and {', '.join(plots.values())} in {time.time() - t_start:.0f} s")


def changed(name):
    for p in POINTS:
        if p[0] == name:
            return defines_str(p[2]) or "-"
    return "?"


def described(name):
    for p in POINTS:
        if p[0] == name:
            return p[3]
    return ""


def versus(rows, name, ref="default", key="ns_px"):
    a, b = rows[name], rows[ref]
    dt = (a[key] / b[key] - 1) * 100
    er = a["mean_abs"] / b["mean_abs"] if b["mean_abs"] > 0 else float("inf")
    return dt, er


def write_report(args, started, elapsed, build_s, points, measured, failed, rows, noise, fronts, dominated, plots,
                 bench, mcu, golden, load_before, load_after, tol_floor, term, sources_changed, axes, primary):
    rev = git("rev-parse", "--short", "HEAD") or "unknown"
    dirty = args.dirty
    d = rows["phong"]["default"]
    L = []
    w = L.append
    w("# qraster: speed against error")
    w("")
    w(f"Generated by `bash tools/report.sh` on {started.strftime('%Y-%m-%d %H:%M UTC')} from commit {rev}"
      f"{' with uncommitted changes' if dirty else ''}, in {elapsed / 60:.1f} min ({build_s / 60:.1f} min of builds). "
      "Do not edit: run the command again.")
    w("")
    if sources_changed:
        w("**Warning: sources of the core, host or tools changed while this report was being made, so its "
          "configurations may not all be builds of the same code. Run the command again.**")
        w("")
    w("## How it was measured")
    w("")
    w(f"- {len(measured)} configurations of the same code, each built in its own directory "
      f"(`build/sweep/<name>`, `-DQR_EXTRA_DEFINES=...`, Release) with only `qraster_sweep_point` "
      "(tools/report/sweep_point.cpp)" + (
          ", and its firmware (firmware/boards, mps2-an385, without profiling marks) for Cortex-M3 and for Cortex-M0 "
          "(`build/sweep-mcu/<cpu>/<name>`, converted by that configuration's own scene_to_c)." if primary == "m3" else "."))
    w(f"- Scene: the default bunny scene, 240x240, in {d['poses']} poses (the default, 7 more rotations of the bunny, "
      "3 light positions: those of tests/test_modes.cpp).")
    if primary == "m3":
        nf = rows["phong"]["default"]["mcu_frames"]
        w(f"- Speed on the MCU (the axis of the Pareto front): instructions counted by QEMU (`-icount shift=0`, "
          f"mps2-an385; SysTick calibrated to 40 instructions per tick on a loop of known length) for render() into "
          f"the firmware's static RGB565 framebuffer, summed over {nf} frames per mode (the {nf} bunny rotations among "
          "the poses; the firmware does not move the light), divided by the fragments shaded in them (M3 instr/px, "
          "M0 instr/px; instr/frame = that sum / frames). The M0 build is ARMv6-M code run on QEMU's Cortex-M3 "
          "model: instructions, not Cortex-M0 cycles. fw = host: the firmware's default-pose frame has the host "
          "build's hash (bit-exact), on both CPUs.")
    w(f"- Speed on the host: host CPU time (thread CPU clock) of clear + render() into an RGB565 target. {args.procs} processes "
      f"of every configuration's program stay up, all on one CPU, and in each of {args.rounds} rounds each of them "
      "renders every pose in every mode once, taking turns in a shuffled order, so that other work on the machine "
      "spreads over all of them. Per process, pose and mode the figure is the first quartile over the rounds (other "
      "work only adds time), summed over the poses; per configuration, the fastest of its processes: ns/px = that "
      "sum / covered pixels (`RenderStats::shaded`, fragments that passed the depth test, overdraw included), "
      "ns/frame = that sum / poses.")
    w(f"- Noise: spread = how much a configuration's slowest process differs from its fastest (the same program: "
      f"process placement and the machine's other work); median {noise['median'] * 100:.1f}%, largest "
      f"{noise['max'] * 100:.1f}% ({noise['max_at']}). Builds of different configurations can add code-placement "
      "effects on top.")
    w(f"- Host: {cpu_model()}, {os.cpu_count()} cores; load average {load_before[0]:.1f} before and "
      f"{load_after[0]:.1f} after the timing rounds (other work on the machine slows the wall clock, "
      "less the thread CPU time used here).")
    w(f"- Error: the RGB888 framebuffer against the double reference renderer (host/reference.h), pooled over "
      "every pose: max and mean |error| per channel in 8-bit levels, PSNR, share of pixels with an error above one "
      "level (>1) and with none (exact); pixels covered by one image only are counted apart "
      "(coverage only-int / only-ref) and not in the errors.")
    w(f"- Pareto front: over ({axes[primary].label}, mean |error|), per mode. A configuration dominates another if it "
      "is no slower and no less accurate and better in one. Mean errors count as equal when they differ by less than "
      f"{ERROR_SIGMAS:.0f} standard deviations of rounding luck: a change of the arithmetic moves samples across "
      "rounding boundaries both ways as if at random, so two means differ by chance with a standard deviation of "
      "sqrt(sum_a e^2 / n_a^2 + sum_b e^2 / n_b^2) (e: the per-sample errors, n: the samples; column ±2σ "
      "gives twice that against the default). "
      + (f"Instruction counts within {INSTR_TOL * 100:.1f}% count as equal. A second front over host ns/px "
         "(column front host) treats times as equal " if primary == "m3" else "Host times count as equal ")
      + f"when closer than {tol_floor * 100:.1f}% (2%, or twice the median spread if larger) or than either "
      "configuration's spread.")
    w("")

    # Default.
    w("## Default configuration")
    w("")
    w("| mode | M3 instr/frame | M3 instr/px | M0 instr/px | fw = host | ns/frame | ns/px | max | mean | PSNR dB | >1 | "
      "exact | coverage only-int/only-ref | golden hash |")
    w("|---|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---|")
    for m in MODES:
        r = rows[m]["default"]
        g = golden.get(m)
        gh = "matches" if g == r["hash"] else (f"differs ({r['hash']} vs {g})" if g else "no golden file")
        w(f"| {m} | {mcu_cells(r, 'm3_frame')} | {mcu_cells(r, 'm3_px')} | {mcu_cells(r, 'm0_px')} | {fw_cell(r)} | "
          f"{r['ns_frame']:.0f} | {fmt_ns(r['ns_px'])} | {r['max_abs']} | {fmt_err(r['mean_abs'])} | "
          f"{r['psnr']:.2f} | {pct(r['over1'])} | {pct(r['exact'])} | {r['only_test']}/{r['only_ref']} | {gh} |")
    w("")
    rsqrt_other = sorted({n for n in measured if fmt_rsqrt(rows["phong"][n]["rsqrt_error"]) != fmt_rsqrt(d["rsqrt_error"])})
    w(f"Pow table: {d['pow_entries']} entries ({d['pow_bytes']} bytes), exhaustive error {d['pow_table_error']:.3f} "
      f"levels; rsqrt_q15's largest relative error {fmt_rsqrt(d['rsqrt_error'])} (dense sweep of its input; "
      + ("the same in every configuration" if not rsqrt_other else "other in " + ", ".join(
          f"{n} ({fmt_rsqrt(rows['phong'][n]['rsqrt_error'])})" for n in rsqrt_other)) + "). The "
      "golden hash is that of the default pose's RGB565 frame (tests/data/golden_hashes.txt). In the tables below, "
      "coverage = pixels covered by the integer image only / by the reference only, pow table = its entries, "
      "programs = rasterized triangles per fragment program, in the order of the next table, front = on the Pareto "
      "front of that mode.")
    w("")
    w(f"Fragment programs of the default configuration: rasterized triangles (front-facing, after clipping) per "
      f"program the mode's triangle setup chose (`RenderStats::variant`), summed over the {d['poses']} poses.")
    w("")
    w("| mode | rasterized | triangles per program |")
    w("|---|---:|---|")
    for m in MODES:
        r = rows[m]["default"]
        w(f"| {m} | {r['rasterized']} | " + ", ".join(
            f"{p} {c} ({pct(c / r['rasterized']) if r['rasterized'] else '-'})" for p, c in zip(PROGRAMS[m], r["variant"]))
          + " |")
    w("")

    # Sweep tables.
    for m in MODES:
        w(f"## Sweep: {m}")
        w("")
        w("| configuration | changes | M3 instr/px | vs default | M0 instr/px | fw = host | ns/px | spread | vs default | "
          "max | mean | mean vs default | ±2σ | PSNR dB | >1 | exact | coverage | pow table | programs | front | front host |")
        w("|---|---|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---|")
        for name in measured:
            r = rows[m][name]
            dt, er = versus(rows[m], name)
            on = "yes" if name in fronts[primary][m] else "no"
            on_host = "yes" if name in fronts["host"][m] else "no"
            noise = abs(dt) <= 100 * max(tol_floor, r["spread"], rows[m]["default"]["spread"])
            di = (r["m3_px"] / rows[m]["default"]["m3_px"] - 1) * 100 if "m3_px" in r else None
            w(f"| {name} | `{changed(name)}` | {mcu_cells(r, 'm3_px')} | {'-' if di is None else '%+.1f%%' % di} | "
              f"{mcu_cells(r, 'm0_px')} | {fw_cell(r)} | {fmt_ns(r['ns_px'])} | {r['spread'] * 100:.1f}% | "
              f"{dt:+.1f}%{' (noise)' if noise and name != 'default' else ''} | {r['max_abs']} | {fmt_err(r['mean_abs'])} | x{er:.2f} | {fmt_err(ERROR_SIGMAS * error_sigma(r, rows[m]['default']))} | {r['psnr']:.2f} | {pct(r['over1'])} | "
              f"{pct(r['exact'])} | {r['only_test']}/{r['only_ref']} | {fmt_pow(r)} | {'/'.join(map(str, r['variant']))} | {on} | {on_host} |")
        w("")
        w(f"![{m}: speed against error]({plots[m]})")
        w("")
        w(front_text(m, rows[m], fronts[primary][m], dominated[primary][m], axes[primary]))
        if primary != "host":
            w("")
            w(front_text(m, rows[m], fronts["host"][m], dominated["host"][m], axes["host"]))
        w("")
    if failed:
        w("### Configurations that did not build or run")
        w("")
        for name, why in failed.items():
            w(f"- **{name}** (`{changed(name)}`):")
            w("")
            w("```")
            w(why.rstrip())
            w("```")
        w("")

    # Per-vertex against per-fragment.
    w("## Per-vertex against per-fragment lighting")
    w("")
    w("Each mode against the per-fragment (phong) double reference: `int` is the integer image of that mode, `ref` the "
      "double reference of that mode, so `ref` is what per-vertex lighting itself costs and `int` adds the integer "
      "arithmetic. Diffuse has no specular term at all, so its figures include the missing highlight.")
    w("")
    w("| configuration | gouraud int: max / mean / PSNR / >1 | gouraud ref: max / mean / PSNR / >1 | "
      "diffuse int: max / mean / PSNR / >1 | diffuse ref: max / mean / PSNR / >1 |")
    w("|---|---|---|---|---|")

    def vs(s):
        return f"{s['max_abs']} / {fmt_err(s['mean_abs'])} / {s['psnr_db']:.2f} / {pct(s['share_over1'])}"
    for name in measured:
        g, df = rows["gouraud"][name], rows["diffuse"][name]
        w(f"| {name} | {vs(g['int_vs_phong'])} | {vs(g['ref_vs_phong'])} | {vs(df['int_vs_phong'])} | "
          f"{vs(df['ref_vs_phong'])} |")
    w("")

    # Knobs.
    w("## Which knobs matter")
    w("")
    w(f"Per group, the range over its configurations of the change in {axes[primary].label} and of the mean error "
      "relative to the default, for phong and gouraud" + (
          "; a time change inside the noise tolerance above is noise." if primary == "host" else "."))
    w("")
    groups = []
    for name, group, _, _ in points:
        if name in measured and group != "default" and group not in groups:
            groups.append(group)
    w("| group | configurations | phong time | phong mean error | gouraud time | gouraud mean error | max error (phong) |")
    w("|---|---|---:|---:|---:|---:|---:|")
    for group in groups:
        names = [p[0] for p in points if p[1] == group and p[0] in measured]
        cells = []
        for m in ("phong", "gouraud"):
            dts = [versus(rows[m], nm, key=axes[primary].key)[0] for nm in names]
            ers = [versus(rows[m], nm)[1] for nm in names]
            cells.append(f"{min(dts):+.1f}% .. {max(dts):+.1f}%")
            cells.append(f"x{min(ers):.2f} .. x{max(ers):.2f}")
        mx = [rows["phong"][nm]["max_abs"] for nm in names]
        w(f"| {group} | {', '.join(names)} | {cells[0]} | {cells[1]} | {cells[2]} | {cells[3]} | "
          f"{min(mx)} .. {max(mx)} |")
    w("")
    w("What each configuration changes:")
    w("")
    for name in measured:
        w(f"- **{name}** (`{changed(name)}`): {described(name)}.")
    w("")

    # Google Benchmark.
    w("## Google Benchmark, default configuration")
    w("")
    gb = bench.get("qraster_bench", {})
    if "benchmarks" in gb:
        w("`qraster_bench --benchmark_min_time=0.5` (the default pose only):")
        w("")
        w("| benchmark | real time us | CPU time us | covered px | CPU ns per covered px | triangles rasterized |")
        w("|---|---:|---:|---:|---:|---:|")
        for b in gb["benchmarks"]:
            tp = b.get("time_per_px")
            w(f"| {b['name']} | {b['real_time']:.1f} | {b['cpu_time']:.1f} | {b.get('covered_px', 0):.0f} | "
              f"{(tp * 1e9) if tp else 0:.1f} | {b.get('triangles', 0):.0f} |")
        w("")
    else:
        w(f"qraster_bench failed: `{gb.get('error', 'not run')}`")
        w("")
    st = bench.get("qraster_bench_stages", {})
    if "benchmarks" in st:
        stages = [b for b in st["benchmarks"] if b["name"].startswith("stages/")]
        frames = {b["name"]: b for b in st["benchmarks"] if b["name"].startswith("frame/")}
        w("Per-stage split (`qraster_bench_stages`: its own copy of the pipeline with the QR_PROFILE marks reading "
          "the TSC; a stage runs from its mark to the next; shares of CPU time per frame):")
        w("")
        w("| mode | frame (uniforms, cache reset) | vertex | setup | pixel | marks per frame | profiled frame CPU us | "
          "unprofiled frame CPU us |")
        w("|---|---:|---:|---:|---:|---:|---:|---:|")
        plain = {b["name"]: b for b in gb.get("benchmarks", [])}
        for b in stages:
            mode = b["name"].split("/", 1)[1]
            cells = [f"{b[k + '_ns'] / 1000:.0f} us ({b[k + '_pct']:.1f}%)" for k in ("frame", "vertex", "setup", "pixel")]
            prof = frames.get("frame/" + mode, {}).get("cpu_time", float("nan"))
            unprof = plain.get("frame/" + mode, {}).get("cpu_time", float("nan"))
            w(f"| {mode} | {' | '.join(cells)} | {b['marks']:.0f} | {prof:.0f} | {unprof:.0f} |")
        w("")
        w("The difference between the last two columns is what the marks cost (plus noise); the split is only as "
          "good as that difference is small.")
        w("")
    else:
        w(f"qraster_bench_stages failed: `{st.get('error', 'not run')}`")
        w("")

    # MCU.
    w("## MCU instruction counts (tools/bench_mcu.sh)")
    w("")
    status, text = mcu
    if status == "ok":
        w("Output of `bash tools/bench_mcu.sh` (QEMU mps2-an385, default configuration as built by that script):")
        w("")
        w("```")
        w(text)
        w("```")
    else:
        w(f"Not included: {text.splitlines()[0] if text else status}.")
        if status == "failed" and len(text.splitlines()) > 1:
            w("")
            w("```")
            w("\n".join(text.splitlines()[1:]))
            w("```")
    w("")
    with open(args.out + ".tmp", "w") as f:
        f.write("\n".join(L))
    os.replace(args.out + ".tmp", args.out)  # never a half-written report


def mcu_cells(r, key):
    return "%.0f" % r[key] if key in r else "-"


def fw_cell(r):
    return "-" if "fw_match" not in r else ("yes" if r["fw_match"] else "**NO**")


def front_text(mode, rows, fr, dom, axis):
    d = rows["default"]
    k = axis.key
    unit = "ns/px" if k == "ns_px" else axis.label.split(" ", 1)[1]
    s = []
    on = sorted(fr, key=lambda n: rows[n][k])
    s.append(f"Pareto front over {axis.label} ({mode}), fastest first: " + ", ".join(
        f"{n} ({fmt_ns(rows[n][k])} {unit}, mean {fmt_err(rows[n]['mean_abs'])})" for n in on) + ".")
    if "default" in fr:
        s.append(f"**The default is on the front** ({mode}, {axis.label}): no configuration is both at least as fast "
                 "(within the tolerance) and at least as accurate.")
    else:
        parts = []
        for n in dom["default"]:
            r = rows[n]
            dt = (r[k] / d[k] - 1) * 100
            extra = ""
            if fmt_pow(r) != fmt_pow(d):
                extra += f"; pow table {pow_words(r)} against {pow_words(d)}"
            if fmt_rsqrt(r["rsqrt_error"]) != fmt_rsqrt(d["rsqrt_error"]):
                extra += f"; rsqrt relative error {fmt_rsqrt(r['rsqrt_error'])} against {fmt_rsqrt(d['rsqrt_error'])}"
            tol = max(axis.tol(n, mode), axis.tol("default", mode))
            how = ("faster" if r[k] < d[k] * (1 - tol) else "as fast within the tolerance") + " and " + (
                "as accurate within rounding luck" if equal_error(r, d) else "more accurate")
            parts.append(f"{n}, {how} (`{changed(n)}`: {fmt_ns(r[k])} {unit}, {dt:+.1f}%; mean {fmt_err(r['mean_abs'])} "
                         f"against {fmt_err(d['mean_abs'])}; max {r['max_abs']} against {d['max_abs']}{extra}) — "
                         f"{described(n)}")
        s.append(f"**The default is not on the front** ({mode}, {axis.label}); it is dominated by: " + "; ".join(parts) + ".")
    return "\n\n".join(s)


if __name__ == "__main__":
    main()
