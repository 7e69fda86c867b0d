#!/usr/bin/env node
// tools/pico/run.mjs — runs a qraster Pico firmware ELF (firmware/boards/rp2040-pico)
// in rp2040js, Wokwi's RP2040 emulator (pinned in package.json), as the panel
// on its SPI1 sees it.
//
//   node tools/pico/run.mjs FIRMWARE.elf [--capture OUT.qrcap] [--uart OUT.txt]
//        [--report OUT.txt] [--max-cycles N]
//
// Loading: the ELF's loadable segments go to flash (0x10000000) and SRAM at
// their load addresses. With a boot2 the run starts there as the boot ROM
// would start it (CRC checked, copied to 0x20041f00, lr = 0); boot2 sets
// VTOR, SP and PC from the vector table. Without one SP, PC and VTOR come
// from the vector table (symbol qr_vectors). No boot ROM is needed.
//
// The panel side, modelled here (rp2040js's PL022 calls back per frame and
// leaves the timing to its user):
//  - every frame SPI1 shifts out completes at its real bit time, bits / SCLK
//    in emulated time (8 bits at 62.5 MHz = 16 cycles of the 125 MHz clk_sys);
//    while it shifts, the FIFO and the DMA's TX DREQ wait, as on silicon;
//  - every byte is recorded with the D/C (GP8) and CS (GP9) levels and the
//    cycle it finished; a D/C or CS change while a frame shifts, or a byte sent
//    with CS high, is an error;
//  - RST (GP12) and BL (GP13) become reset and backlight records, the time
//    between events delay records (whole ms), GP27's toggles frame ends: the
//    capture is qraster-panel's format (firmware/boards/linux/capture.h), so
//    tools/panel_decode rebuilds the frames.
// Timing pins: GP26 high while the core renders, GP28 toggles at a frame's
// start; the report gives per frame the render cycles, the period (start to
// next start), the SPI's busy cycles in it and the bytes the panel received
// for it (since the previous frame's end; frame 0's include the panel's
// initialisation).
//
// Bad firmware: a fault (an instruction rp2040js does not know, e.g. UDF; a
// bus error; BKPT; an exception entry other than DMA_IRQ_0, the one the
// firmware enables), a lockup (a branch
// to itself, WFI with nothing to wake it) or no frame / no end within
// --max-cycles ends the run with one line "ELF: <what> at PC 0x... after N
// cycles" and exit status 1; no capture is written then.
import fs from 'node:fs';
import path from 'node:path';

const die = (msg) => {
  process.stderr.write(`pico-run: ${msg}\n`);
  process.exit(2);
};

// --- Arguments ---------------------------------------------------------------
const args = process.argv.slice(2);
const opt = { capture: '', uart: '', report: '', maxCycles: 2_000_000_000 };
let elfPath = '';
for (let i = 0; i < args.length; ++i) {
  const a = args[i];
  const value = () => {
    if (i + 1 >= args.length) die(`${a}: missing value`);
    return args[++i];
  };
  if (a === '--capture') opt.capture = value();
  else if (a === '--uart') opt.uart = value();
  else if (a === '--report') opt.report = value();
  else if (a === '--max-cycles') {
    const v = value();
    if (!/^[0-9]+$/.test(v) || Number(v) <= 0) die(`--max-cycles: expected a positive number of cycles, got '${v}'`);
    opt.maxCycles = Number(v);
  } else if (a.startsWith('-')) die(`unknown option '${a}'`);
  else if (elfPath) die('more than one ELF');
  else elfPath = a;
}
if (!elfPath) die('usage: run.mjs FIRMWARE.elf [--capture OUT.qrcap] [--uart OUT.txt] [--report OUT.txt] [--max-cycles N]');
const elfName = path.basename(elfPath);

let rp2040js;
try {
  rp2040js = await import('rp2040js');
} catch (e) {
  die(`rp2040js is not installed (${e.code || e.message}): run tools/setup.sh, or npm ci in tools/pico`);
}
const { RP2040 } = rp2040js;

// --- ELF ---------------------------------------------------------------------
let elf;
try {
  elf = fs.readFileSync(elfPath);
} catch (e) {
  die(`${elfPath}: ${e.code === 'ENOENT' ? 'no such file' : e.message}`);
}
const bad = (what) => die(`${elfPath}: ${what}`);
if (elf.length < 52 || elf.readUInt32BE(0) !== 0x7f454c46) bad('not an ELF file');
if (elf[4] !== 1 || elf[5] !== 1) bad('not a 32-bit little-endian ELF');
if (elf.readUInt16LE(18) !== 40) bad(`not an ARM ELF (e_machine ${elf.readUInt16LE(18)})`);
const FLASH = 0x10000000, FLASH_SIZE = 16 << 20, SRAM = 0x20000000, SRAM_SIZE = 264 << 10;
const segments = [];
{
  const phoff = elf.readUInt32LE(28), phentsize = elf.readUInt16LE(42), phnum = elf.readUInt16LE(44);
  for (let i = 0; i < phnum; ++i) {
    const p = phoff + i * phentsize;
    if (p + 32 > elf.length) bad('truncated program header table');
    if (elf.readUInt32LE(p) !== 1) continue;  // PT_LOAD
    const offset = elf.readUInt32LE(p + 4), paddr = elf.readUInt32LE(p + 12), filesz = elf.readUInt32LE(p + 16);
    if (filesz === 0) continue;
    if (offset + filesz > elf.length) bad(`segment ${i} runs past the end of the file`);
    const inFlash = paddr >= FLASH && paddr + filesz <= FLASH + FLASH_SIZE;
    const inRam = paddr >= SRAM && paddr + filesz <= SRAM + SRAM_SIZE;
    if (!inFlash && !inRam)
      bad(`segment ${i} at 0x${paddr.toString(16)} (+${filesz}) is outside the RP2040's flash and SRAM`);
    segments.push({ paddr, bytes: elf.subarray(offset, offset + filesz), inFlash });
  }
}
if (!segments.length) bad('no loadable segment');
// Symbols: the vector table, and names for the PC in error lines.
const symbols = [];
{
  const shoff = elf.readUInt32LE(32), shentsize = elf.readUInt16LE(46), shnum = elf.readUInt16LE(48);
  const sh = (i) => {
    const b = shoff + i * shentsize;
    return { type: elf.readUInt32LE(b + 4), offset: elf.readUInt32LE(b + 16), size: elf.readUInt32LE(b + 20), link: elf.readUInt32LE(b + 24) };
  };
  if (shoff && shoff + shnum * shentsize <= elf.length) {
    for (let i = 0; i < shnum; ++i) {
      const s = sh(i);
      if (s.type !== 2) continue;  // SHT_SYMTAB
      const str = sh(s.link);
      for (let p = s.offset; p + 16 <= s.offset + s.size; p += 16) {
        const nameOff = elf.readUInt32LE(p), value = elf.readUInt32LE(p + 4), size = elf.readUInt32LE(p + 8);
        const type = elf[p + 12] & 0xf;
        let e = str.offset + nameOff;
        while (e < elf.length && elf[e]) ++e;
        symbols.push({ name: elf.toString('latin1', str.offset + nameOff, e), value, size, type });
      }
    }
  }
}
const vectors = symbols.find((s) => s.name === 'qr_vectors');
if (!vectors) bad('no qr_vectors symbol (the vector table of firmware/boards/common/startup.c)');
const where = (pc) => {
  const f = symbols.find((s) => s.type === 2 && s.size && pc >= (s.value & ~1) && pc < (s.value & ~1) + s.size);
  return f ? ` (${f.name}+0x${(pc - (f.value & ~1)).toString(16)})` : '';
};

// --- The emulator -----------------------------------------------------------
const mcu = new RP2040();
let fault = null;  // {what, pc}
let pcNow = 0;
const noted = (what) => {
  if (!fault) fault = { what, pc: pcNow };
};
mcu.logger = {
  debug() {},
  info() {},
  warn(_, msg) {
    if (/not implemented/.test(msg)) noted('fault: undefined or unemulated instruction');
    else if (/invalid memory address|undefined address/.test(msg)) noted(`fault: bus error (${msg})`);
    // Other warnings (unimplemented peripheral registers) are not faults of the firmware.
  },
  error(_, msg) {
    noted(`fault: ${msg}`);
  },
};
mcu.onBreak = (code) => noted(`fault: ${mcu.readUint16(pcNow) >> 8 === 0xde ? 'UDF (undefined instruction)' : 'BKPT'} #${code}`);
for (const s of segments) {
  if (s.inFlash) mcu.flash.set(s.bytes, s.paddr - FLASH);
  else mcu.sram.set(s.bytes, s.paddr - SRAM);
}
const core = mcu.core;
// With a boot2 (symbol qr_boot2_image at 0x10000000) start as the boot ROM
// does: check its CRC-32 (tools/pico/uf2.py's), copy the 256 bytes to SRAM at
// 0x20041f00 and run them with lr = 0; boot2 sets VTOR, SP and PC. Without
// one, set them from the vector table directly.
const boot2 = symbols.find((s) => s.name === 'qr_boot2_image');
if (boot2 && boot2.value === FLASH) {
  const b = mcu.flash.subarray(0, 256);
  let crc = 0xffffffff;
  for (let i = 0; i < 252; ++i) {
    crc ^= b[i] << 24;
    for (let k = 0; k < 8; ++k) crc = crc & 0x80000000 ? (crc << 1) ^ 0x04c11db7 : crc << 1;
    crc >>>= 0;
  }
  const stored = b[252] | (b[253] << 8) | (b[254] << 16) | (b[255] << 24);
  if (stored >>> 0 !== crc) bad(`boot2 checksum 0x${(stored >>> 0).toString(16)}, the boot ROM computes 0x${crc.toString(16)}`);
  mcu.sram.set(b, 0x41f00);
  core.SP = 0x20042000;
  core.LR = 0;
  core.PC = 0x20041f00;
} else {
  core.VTOR = vectors.value;
  core.SP = mcu.readUint32(vectors.value);
  core.PC = mcu.readUint32(vectors.value + 4) & ~1;
}

// Emulated time: the clock runs in ns; cycles of clk_sys follow its frequency.
const clock = mcu.clock;
let cycleBase = 0, nanosBase = 0;
const cycleAt = (nanos) => cycleBase + ((nanos - nanosBase) * mcu.clkSys) / 1e9;
mcu.addClockListener(() => {
  // (called after clkSys changed: re-base at the current time with the new rate)
  cycleBase = Math.round(cycleBase + ((clock.nanos - nanosBase) * lastClkSys) / 1e9);
  nanosBase = clock.nanos;
  lastClkSys = mcu.clkSys;
});
let lastClkSys = mcu.clkSys;
const cycleNow = () => Math.round(cycleAt(clock.nanos));

// --- Pins and the capture ------------------------------------------------------
const PIN = { dc: 8, cs: 9, rst: 12, bl: 13, render: 26, sent: 27, start: 28 };
// A pin's level once the firmware drives it; before that (reset: an input,
// the module's pull-ups) it counts as high. A pin's first driven level is its
// starting level, not an event.
const driven = new Set();
const level = (pin) => {
  const g = mcu.gpio[pin];
  return g.outputEnable ? g.outputValue : true;
};
const records = [];  // [tag, Buffer]
let lastDelayNanos = 0;
const errors = [];
const error = (msg) => {
  if (errors.length < 20) errors.push(`${msg} (cycle ${cycleNow()})`);
};
const elapse = () => {
  const ms = Math.floor((clock.nanos - lastDelayNanos) / 1e6);
  if (ms > 0) {
    const b = Buffer.alloc(4);
    b.writeUInt32LE(ms);
    records.push(['T', b]);
    lastDelayNanos += ms * 1e6;
  }
};
let dataRun = null;  // the open 'D' record's bytes
const flushData = () => {
  if (dataRun) records.push(['D', Buffer.from(dataRun)]), (dataRun = null);
};
const event = (tag, byte) => {
  flushData();
  elapse();
  records.push([tag, Buffer.from([byte])]);
};
let rstLevel = level(PIN.rst), blLevel = level(PIN.bl), renderLevel = level(PIN.render);
let sentLevel = level(PIN.sent), startLevel = level(PIN.start);
const frames = [];  // {start, sent, render, bus}
let renderSince = 0;
let busCycles = 0;  // SPI busy cycles so far
let framesSent = 0;
let bytesAtSent = 0;  // bytes to the panel when the last frame was marked sent
const onPin = () => {
  const now = cycleNow();
  for (const [name, p] of Object.entries(PIN)) {
    if (driven.has(p) || !mcu.gpio[p].outputEnable) continue;
    driven.add(p);
    const v = mcu.gpio[p].outputValue;
    if (name === 'rst') rstLevel = v;
    else if (name === 'bl') blLevel = v;
    else if (name === 'render') renderLevel = v;
    else if (name === 'sent') sentLevel = v;
    else if (name === 'start') startLevel = v;
  }
  const rst = level(PIN.rst), bl = level(PIN.bl), render = level(PIN.render);
  const sent = level(PIN.sent), start = level(PIN.start);
  if (rst !== rstLevel) event('R', rst ? 0 : 1), (rstLevel = rst);
  if (bl !== blLevel) event('B', bl ? 1 : 0), (blLevel = bl);
  if (render !== renderLevel) {
    if (render) renderSince = now;
    else if (frames.length) frames[frames.length - 1].render += now - renderSince;
    renderLevel = render;
  }
  if (start !== startLevel) {
    if (renderLevel && frames.length) frames[frames.length - 1].render += now - renderSince, (renderSince = now);
    frames.push({ start: now, sent: -1, render: 0, busStart: busCycles + busInFlight(now) });
    startLevel = start;
  }
  if (sent !== sentLevel) {
    flushData();
    elapse();
    const b = Buffer.alloc(4);
    b.writeUInt32LE(framesSent);
    records.push(['F', b]);
    if (framesSent < frames.length) (frames[framesSent].sent = now), (frames[framesSent].bytes = sentBytes - bytesAtSent);
    else error(`GP27 marked frame ${framesSent} sent before GP28 started it`);
    ++framesSent;
    bytesAtSent = sentBytes;
    sentLevel = sent;
  }
};
for (const p of Object.values(PIN)) mcu.gpio[p].addListener(onPin);

// --- SPI1: frames complete at their bit time -------------------------------------
const spi = mcu.spi[1];
let shifting = null;  // {dc, cs, bits, value, start}
const busInFlight = (now) => (shifting ? now - shifting.start : 0);
const spiDone = clock.createAlarm(() => {
  const s = shifting;
  shifting = null;
  const now = cycleNow();
  busCycles += now - s.start;
  const dc = level(PIN.dc), cs = level(PIN.cs);
  if (dc !== s.dc) error(`D/C changed while SPI1 was shifting a frame (0x${s.value.toString(16)})`);
  if (cs !== s.cs) error(`CS changed while SPI1 was shifting a frame (0x${s.value.toString(16)})`);
  if (cs) ++ignoredBytes;
  else {
    const bytes = s.bits === 16 ? [s.value >> 8, s.value & 0xff] : s.bits === 8 ? [s.value] : null;
    if (!bytes) error(`a ${s.bits}-bit SPI frame (the panel takes 8- or 16-bit frames)`);
    else if (!dc) for (const b of bytes) event('C', b);
    else {
      if (!dataRun) elapse(), (dataRun = []);
      for (const b of bytes) dataRun.push(b);
      if (dataRun.length >= 65536) flushData();
    }
    sentBytes += bytes ? bytes.length : 0;
  }
  spi.completeTransmit(0);
});
let ignoredBytes = 0, sentBytes = 0;
spi.onTransmit = (value) => {
  const sclk = spi.clockFrequency;
  if (!sclk) {
    error('SPI1 transmits with no clock (SSPCPSR is 0)');
    spi.completeTransmit(0);
    return;
  }
  shifting = { dc: level(PIN.dc), cs: level(PIN.cs), bits: spi.dataBits, value, start: cycleNow() };
  spiDone.schedule((spi.dataBits * 1e9) / sclk);
};

// --- UART0: the firmware's report ------------------------------------------------
let uartText = '';
let done = null;  // failures reported by the firmware
mcu.uart[0].onByte = (b) => {
  uartText += String.fromCharCode(b);
  if (b === 10) {
    const line = uartText.slice(uartText.lastIndexOf('\n', uartText.length - 2) + 1);
    const m = /^qraster-pico: done failures=(\d+)/.exec(line);
    if (m) done = Number(m[1]);
  }
};

// --- Run ---------------------------------------------------------------------------
let selfLoops = 0;
const stop = (what) => {
  process.stderr.write(`${elfPath}: ${what} at PC 0x${pcNow.toString(16)}${where(pcNow)} after ${cycleNow()} cycles\n`);
  process.exit(1);
};
try {
  while (done === null) {
    if (core.waiting) {
      if (!clock.nextAlarm) stop('lockup: WFI with no interrupt or event that could wake it');
      clock.tick(clock.nanosToNextAlarm);
    } else {
      pcNow = core.PC;
      const c = core.executeInstruction();
      clock.tick((c * 1e9) / mcu.clkSys);
      if (fault) break;
      if (core.PC === pcNow && !clock.nextAlarm) {
        if (++selfLoops > 1000) stop('lockup: a branch to itself with nothing that could end it');
      } else selfLoops = 0;
      if (core.IPSR !== 0 && core.IPSR !== 16 + 11) noted(`fault: exception ${core.IPSR} entered (the firmware enables only DMA_IRQ_0, exception 27)`);
      if (fault) break;
    }
    if (cycleNow() > opt.maxCycles) {
      pcNow = core.PC;
      stop(framesSent ? `no end of the run within ${opt.maxCycles} cycles (${framesSent} frames sent)` : `no frame within ${opt.maxCycles} cycles`);
    }
  }
} catch (e) {
  noted(`fault: the emulator stopped (${e.message})`);
}
if (fault) {
  pcNow = fault.pc;
  stop(fault.what);
}
flushData();

// --- Checks of the board set-up ---------------------------------------------------
const clk = mcu.clocks;
if (!((clk.sysCtrl & 1) === 1 && ((clk.sysCtrl >> 5) & 7) === 0)) error('clk_sys does not run from PLL_SYS');
if ((clk.refCtrl & 3) !== 2) error('clk_ref does not run from the crystal (XOSC)');
if (mcu.pllSys.frequency !== 125e6) error(`PLL_SYS runs at ${mcu.pllSys.frequency / 1e6} MHz, not 125 MHz`);
if (mcu.clkSys !== 125e6) error(`clk_sys is ${mcu.clkSys / 1e6} MHz, not 125 MHz`);
if (spi.clockFrequency !== 62.5e6) error(`SPI1 SCLK is ${spi.clockFrequency / 1e6} MHz, not 62.5 MHz`);
for (const [pin, fn] of [[10, 1], [11, 1]])
  if (mcu.gpio[pin].functionSelect !== fn) error(`GP${pin} is not SPI1 (FUNCSEL ${mcu.gpio[pin].functionSelect})`);
if (ignoredBytes) error(`${ignoredBytes} SPI frames sent with CS high (the panel ignored them)`);
if (!framesSent) error('no frame marked sent (GP27)');
if (done !== 0) error(`the firmware reported failures=${done}`);

// --- Report -------------------------------------------------------------------------
const uartFrames = new Map();
for (const line of uartText.split('\n')) {
  const m = /^frame (\d+) (.*)$/.exec(line);
  if (m) uartFrames.set(Number(m[1]), m[2]);
}
const out = [];
const mhz = mcu.clkSys / 1e6;
out.push(`pico-run ${elfName}: clk_sys ${mhz} MHz, SPI1 ${spi.clockFrequency / 1e6} MHz, ${framesSent} frames, ` +
         `${sentBytes} bytes to the panel, ${cycleNow()} cycles`);
for (const line of uartText.split('\n')) if (/^(qraster-pico |stack_used=)/.test(line)) out.push(line);
for (let i = 0; i < frames.length; ++i) {
  const f = frames[i];
  const end = i + 1 < frames.length ? frames[i + 1].start : f.sent;
  const busEnd = i + 1 < frames.length ? frames[i + 1].busStart : busCycles;
  const period = end - f.start, bus = busEnd - f.busStart;
  out.push(`frame ${i} ${uartFrames.get(i) ?? 'NO UART LINE'} render_cycles=${f.render} period_cycles=${period} ` +
           `bus_cycles=${bus} sent_cycle=${f.sent} sent_bytes=${f.bytes ?? -1} fps=${(mcu.clkSys / period).toFixed(2)} bus_util=${((100 * bus) / period).toFixed(1)}`);
}
const report = out.join('\n') + '\n';
process.stdout.write(report);
const writeAtomic = (file, data) => {
  fs.writeFileSync(file + '.tmp', data);
  fs.renameSync(file + '.tmp', file);
};
try {
  if (opt.uart) writeAtomic(opt.uart, uartText);
  if (opt.report) writeAtomic(opt.report, report);
} catch (e) {
  die(`${e.path || ''}: ${e.message}`);
}
if (errors.length) {
  for (const e of errors) process.stderr.write(`${elfPath}: ${e}\n`);
  process.exit(1);
}
if (opt.capture) {
  const parts = [Buffer.from('QRCAP01\n', 'latin1')];
  const meta = Buffer.from(`panel=st7789-240x240 rotation=0 mirror=0 speed_hz=${spi.clockFrequency} source=rp2040js elf=${elfName}`, 'latin1');
  for (const [tag, payload] of [['M', meta], ...records]) {
    const head = Buffer.alloc(5);
    head[0] = tag.charCodeAt(0);
    head.writeUInt32LE(payload.length, 1);
    parts.push(head, payload);
  }
  try {
    writeAtomic(opt.capture, Buffer.concat(parts));
  } catch (e) {
    die(`${opt.capture}: ${e.message}`);
  }
}
