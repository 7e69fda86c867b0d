#!/usr/bin/env node
// tools/pico/run.mjs — runs a qraster Pico firmware ELF (firmware/boards/rp2040-pico)
// in rp2040js, Wokwi's RP2040 emulator (pinned in package.json), as the panel
// on its SPI1 sees it.
//
//   node tools/pico/run.mjs FIRMWARE.elf [--capture OUT.qrcap] [--uart OUT.txt]
//        [--report OUT.txt] [--max-cycles N] [--no-panel]
//
// --no-panel: a firmware that drives no panel (a device test such as
// qraster_pico_core1_test): no frame is expected and the SPI1 / panel-pin
// checks are skipped; the run still ends at "qraster-pico: done failures=N".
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
// cycles" and exit status 1; no capture is written then. A fault of core 1
// (see "Core 1" below) gives the same line with <what> = "core 1 fault: ...",
// core 1's PC and cycle.
//
// Core 1: rp2040js emulates one core; this harness adds the second (section
// "Core 1"): a second CortexM0Core on the same bus, interleaved with core 0
// by cycles, the per-core SIO registers (CPUID, the inter-core FIFOs, the
// divider and interpolators), SEV/WFE between the cores, and core 1's boot
// ROM (its wait for core 0's launch sequence) modelled in JS. Single-core
// firmware leaves core 1 in that boot ROM model, which costs no cycles.
// Once core 1 is launched the report gives its busy cycles (instructions it
// executed; asleep in WFE/WFI or in the boot ROM does not count).
import fs from 'node:fs';
import path from 'node:path';

const die = (msg) => {
  process.stderr.write(`pico-run: ${msg}\n`);
  process.exit(2);
};

// --- Arguments ---------------------------------------------------------------
const args = process.argv.slice(2);
const opt = { capture: '', uart: '', report: '', maxCycles: 2_000_000_000, panel: true };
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
  } else if (a === '--no-panel') opt.panel = false;
  else if (a.startsWith('-')) die(`unknown option '${a}'`);
  else if (elfPath) die('more than one ELF');
  else elfPath = a;
}
if (!elfPath) die('usage: run.mjs FIRMWARE.elf [--capture OUT.qrcap] [--uart OUT.txt] [--report OUT.txt] [--max-cycles N] [--no-panel]');
if (!opt.panel && opt.capture) die('--capture: a run with --no-panel has no panel to capture');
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
let fault = null;  // {what, pc, core}
let pcNow = 0;  // the PC of the instruction executing now, on core `executing`
let executing = 0;  // the core whose instruction executes now: 0, or 1 while the loop runs core 1
const noted = (what) => {
  if (!fault) fault = { what: executing ? `core 1 ${what}` : what, pc: pcNow, core: executing };
};
mcu.logger = {
  debug() {},
  // rp2040js's SEV only logs 'SEV' (core 1 section: what it signals here).
  info(_, msg) {
    if (msg === 'SEV') sev();
  },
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

// --- Core 1 --------------------------------------------------------------------
// rp2040js 1.4.3 emulates one core (mcu.core); upstream core 1 support is an
// open pull request (wokwi/rp2040js #112). Core 1 here is a second
// CortexM0Core (rp2040js's class, taken from mcu.core: the package does not
// export it) on the same bus: its loads, stores and fetches go through mcu's
// memory map, so SRAM, flash and the peripherals are shared, as on silicon.
//
// Time: core 0 runs as before and drives the clock; core 1 keeps its own cycle
// count (c1.cycle, in clk_sys cycles like cycleNow()). After each instruction
// of core 0, core 1 runs while it is behind core 0. While core 0 sleeps (WFI /
// WFE) core 1 drives the clock itself, up to the next alarm (which may wake
// core 0). Core 1's peripheral accesses see the clock of core 0's last
// instruction (a few cycles ahead at most). No bus contention: on silicon the
// cores share the bus fabric and the SRAM banks and stall each other on a
// clash; here every access costs what rp2040js charges one core.
//
// SIO: per core as on silicon (datasheet 2.3.1): CPUID (0 or 1 by the core
// making the access); the two inter-core FIFOs (2.3.1.3), 8 x 32 bits each
// way: FIFO_ST (bit 0 VLD: this core's RX FIFO has data, bit 1 RDY: its TX
// FIFO has room, bit 2 WOF: TX written while full (the write is dropped),
// bit 3 ROE: RX read while empty (the read returns 0); a write to FIFO_ST
// clears WOF and ROE), FIFO_WR (to the other core's RX) and FIFO_RD; and the
// divider and interpolators (core 1's are a second RPSIO). GPIO, spinlocks
// and the rest are one shared block. Core 0's SIO_IRQ_PROC0 (IRQ 15) follows
// VLD | WOF | ROE of its FIFO_ST (the check below still takes only DMA_IRQ_0).
// FIFO timing is not modelled: a value is in the other FIFO at once.
//
// SEV / WFE: rp2040js's WFE sleeps unless the core's event register is set
// (an exception entry or return sets it), and wakes only for an interrupt
// taken; its SEV does nothing but log. Here SEV sets the event register of
// both cores (the ARMv6-M rule) and wakes the other core if it sleeps in WFE
// (not WFI). So WFE is a real wait, not a no-op: a core in WFE costs nothing
// until the other core's SEV (or, core 0, an interrupt) wakes it.
//
// Boot ROM: core 1 starts in the boot ROM's wait (not modelled as
// instructions: the state machine below, in zero cycles). As the RP2040's
// ROM does (datasheet 2.8.2): drain its RX FIFO, send 0, receive; a 0
// restarts (drain, send 0); then it expects 1, VTOR, SP, entry, echoing each
// (with SEV); a value other than 1 first restarts. After the entry's echo
// core 1 runs with VTOR = vector_table, SP = sp, PC = entry & ~1 and LR =
// kRomReturn: if the entry returns, core 1 sleeps for good (the ROM's
// _dead: WFI). An entry without the Thumb bit faults (blx to ARM state).
//
// Core 1 takes no interrupts: the NVIC, SysTick and SCB (the PPB at
// 0xe0000000) of rp2040js are core 0's, so any access of core 1 there ends
// the run, as do an exception entry (e.g. SVC), a fault (UDF, BKPT, an
// unknown instruction, a bus error) and a jump into the boot ROM.
const core1 = new core.constructor(mcu);
const sio1 = new mcu.sio.constructor(mcu);  // core 1's divider and interpolators
const ROM_END = 0x4000, kRomReturn = 0x000000f0;  // (a place in the ROM; the model's return address)
const C1_ROM = 0, C1_RUNNING = 1, C1_DEAD = 2;
const c1 = {
  state: C1_ROM,
  cycle: 0,  // core 1's clk_sys cycle (its next instruction starts there)
  busy: 0,  // cycles of instructions core 1 executed
  launched: -1,  // the cycle core 1 left the boot ROM
  sleep: ['', ''],  // per core: 'wfe' or 'wfi' while the core sleeps
};
const cpus = [core, core1];
const sev = () => {
  for (let k = 0; k < 2; ++k) {
    const cpu = cpus[k];
    if (k === 1 && c1.state !== C1_RUNNING) continue;  // the ROM model needs no event
    if (cpu.waiting && c1.sleep[k] === 'wfe') {
      cpu.waiting = false;  // the event wakes the WFE (and is consumed by it)
      c1.sleep[k] = '';
      if (k === 1) c1.cycle = Math.max(c1.cycle, cycleNow());
    } else cpu.eventRegistered = true;
  }
};

// The FIFOs: rx[k] is core k's RX FIFO (the other core's TX), oldest first.
const FIFO_DEPTH = 8, VLD = 1, RDY = 2, WOF = 4, ROE = 8, IRQ_SIO_PROC0 = 15;
const rx = [[], []];
const sticky = [0, 0];  // WOF | ROE of core k's FIFO_ST
const fifoSt = (k) => (rx[k].length ? VLD : 0) | (rx[1 - k].length < FIFO_DEPTH ? RDY : 0) | sticky[k];
const fifoChanged = () => {
  if (c1.state === C1_ROM) romStep();
  mcu.setInterrupt(IRQ_SIO_PROC0, (fifoSt(0) & (VLD | WOF | ROE)) !== 0);
};
const fifoWrite = (k, value) => {
  if (rx[1 - k].length < FIFO_DEPTH) rx[1 - k].push(value >>> 0);
  else sticky[k] |= WOF;
  fifoChanged();
};
const fifoRead = (k) => {
  let v = 0;
  if (rx[k].length) v = rx[k].shift();
  else sticky[k] |= ROE;
  fifoChanged();
  return v;
};
{
  const SIO_CPUID = 0x000, FIFO_ST = 0x050, FIFO_WR = 0x054, FIFO_RD = 0x058;
  const perCore = (offset) => offset >= 0x060 && offset < 0x100;  // divider 0x060-0x078, interpolators 0x080-0x0fc
  const read = mcu.sio.readUint32.bind(mcu.sio), write = mcu.sio.writeUint32.bind(mcu.sio);
  const read1 = sio1.readUint32.bind(sio1), write1 = sio1.writeUint32.bind(sio1);
  mcu.sio.readUint32 = (offset) => {
    if (offset === SIO_CPUID) return executing;
    if (offset === FIFO_ST) return fifoSt(executing);
    if (offset === FIFO_RD) return fifoRead(executing);
    return executing && perCore(offset) ? read1(offset) : read(offset);
  };
  mcu.sio.writeUint32 = (offset, value) => {
    if (offset === FIFO_ST) (sticky[executing] = 0), fifoChanged();
    else if (offset === FIFO_WR) fifoWrite(executing, value);
    else if (executing && perCore(offset)) write1(offset, value);
    else write(offset, value);
  };
}

// The boot ROM's wait for core 0's launch sequence (see above), as a state
// machine run whenever a FIFO changes: 'drain' empties the RX FIFO, 'send'
// pushes rom.send once the TX FIFO has room (then SEV), 'recv' takes a value.
const rom = { state: 'drain', send: 0, stage: 0, vtor: 0, sp: 0 };
const romStep = () => {
  for (;;) {
    if (rom.state === 'drain') {
      rx[1].length = 0;
      rom.send = 0, rom.stage = 0, rom.state = 'send';
    } else if (rom.state === 'send') {
      if (rx[0].length >= FIFO_DEPTH) return;  // (the ROM waits in WFE for room)
      rx[0].push(rom.send);
      sev();
      if (rom.stage === 4) return launchCore1(rom.send);
      rom.state = 'recv';
    } else {
      if (!rx[1].length) return;  // (the ROM waits in WFE)
      const v = rx[1].shift();
      if (v === 0 || (rom.stage === 0 && v !== 1)) {
        rom.state = 'drain';
        continue;
      }
      if (rom.stage === 1) rom.vtor = v;
      else if (rom.stage === 2) rom.sp = v;
      rom.send = v, ++rom.stage, rom.state = 'send';
    }
  }
};
const launchCore1 = (entry) => {
  c1.state = C1_RUNNING;
  c1.cycle = c1.launched = cycleNow();
  core1.VTOR = rom.vtor;
  core1.SP = rom.sp;
  core1.LR = kRomReturn | 1;
  core1.PC = entry & ~1;
  if (!(entry & 1) && !fault)
    fault = { what: `core 1 fault: entry 0x${entry.toString(16)} without the Thumb bit (blx to ARM state)`, pc: entry, core: 1 };
};
// Core 1's memory accesses: the PPB (NVIC, SysTick, SCB) is core 0's in rp2040js.
{
  const offLimits = (address) =>
    noted(`fault: access to 0x${(address >>> 0).toString(16)} in the PPB (this model gives core 1 no NVIC, SysTick or SCB)`);
  for (const name of ['readUint32', 'readUint16', 'readUint8']) {
    const f = mcu[name].bind(mcu);
    core1[name] = (address) => (address >>> 28 === 0xe ? (offLimits(address), 0) : f(address));
  }
  for (const name of ['writeUint32', 'writeUint16', 'writeUint8']) {
    const f = mcu[name].bind(mcu);
    core1[name] = (address, value) => (address >>> 28 === 0xe ? offLimits(address) : f(address, value));
  }
}
const core1Runs = () => c1.state === C1_RUNNING && !core1.waiting;
// One instruction of core 1 (faults are noted, the loop stops on them).
const stepCore1 = () => {
  const pc0 = pcNow;  // (core 0's, for its error lines; a fault of core 1 keeps its own PC)
  executing = 1;
  pcNow = core1.PC;
  if (pcNow < ROM_END) {
    if (pcNow === kRomReturn) c1.state = C1_DEAD;  // the entry returned: the ROM's WFI loop
    else noted('fault: a jump into the boot ROM (not modelled)');
  } else {
    const c = core1.executeInstruction();
    c1.cycle += c;
    c1.busy += c;
    if (core1.waiting) c1.sleep[1] = mcu.readUint16(pcNow) === 0xbf20 ? 'wfe' : 'wfi';
    if (core1.IPSR !== 0) noted(`fault: exception ${core1.IPSR} entered (core 1 takes no exceptions in this model)`);
  }
  executing = 0;
  pcNow = pc0;
};
fifoChanged();  // reset: the ROM drains its RX FIFO and sends 0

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
    frames.push({ start: now, sent: -1, render: 0, busStart: busCycles + busInFlight(now), c1Busy: c1.busy });
    startLevel = start;
  }
  if (sent !== sentLevel) {
    flushData();
    elapse();
    const b = Buffer.alloc(4);
    b.writeUInt32LE(framesSent);
    records.push(['F', b]);
    if (framesSent < frames.length)
      (frames[framesSent].sent = now), (frames[framesSent].bytes = sentBytes - bytesAtSent), (frames[framesSent].c1Sent = c1.busy);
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
const stop = (what, cycles = cycleNow()) => {
  process.stderr.write(`${elfPath}: ${what} at PC 0x${pcNow.toString(16)}${where(pcNow)} after ${cycles} cycles\n`);
  process.exit(1);
};
try {
  while (done === null) {
    if (core1Runs() && (c1.cycle < cycleNow() || (core.waiting && c1.cycle <= cycleNow()))) {
      // Core 1 is behind core 0 (or level with a sleeping core 0): its turn.
      stepCore1();
      if (fault) break;
    } else if (core.waiting) {
      if (core1Runs()) {
        // Core 0 sleeps, core 1 is ahead: the clock follows core 1, stopping at
        // the next alarm (it may wake core 0).
        const nanos = ((c1.cycle - cycleAt(clock.nanos)) * 1e9) / mcu.clkSys;
        clock.tick(clock.nextAlarm ? Math.min(nanos, clock.nanosToNextAlarm) : nanos);
      } else {
        if (!clock.nextAlarm) stop(`lockup: ${c1.sleep[0] === 'wfe' ? 'WFE' : 'WFI'} with no interrupt or event that could wake it`);
        clock.tick(clock.nanosToNextAlarm);
      }
    } else {
      pcNow = core.PC;
      const c = core.executeInstruction();
      clock.tick((c * 1e9) / mcu.clkSys);
      if (fault) break;
      if (core.waiting) c1.sleep[0] = mcu.readUint16(pcNow) === 0xbf20 ? 'wfe' : 'wfi';
      if (core.PC === pcNow && !clock.nextAlarm && !core1Runs()) {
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
  stop(fault.what, fault.core ? c1.cycle : cycleNow());
}
flushData();

// --- Checks of the board set-up ---------------------------------------------------
const clk = mcu.clocks;
if (!((clk.sysCtrl & 1) === 1 && ((clk.sysCtrl >> 5) & 7) === 0)) error('clk_sys does not run from PLL_SYS');
if ((clk.refCtrl & 3) !== 2) error('clk_ref does not run from the crystal (XOSC)');
if (mcu.pllSys.frequency !== 125e6) error(`PLL_SYS runs at ${mcu.pllSys.frequency / 1e6} MHz, not 125 MHz`);
if (mcu.clkSys !== 125e6) error(`clk_sys is ${mcu.clkSys / 1e6} MHz, not 125 MHz`);
if (opt.panel) {
  if (spi.clockFrequency !== 62.5e6) error(`SPI1 SCLK is ${spi.clockFrequency / 1e6} MHz, not 62.5 MHz`);
  for (const [pin, fn] of [[10, 1], [11, 1]])
    if (mcu.gpio[pin].functionSelect !== fn) error(`GP${pin} is not SPI1 (FUNCSEL ${mcu.gpio[pin].functionSelect})`);
  if (!framesSent) error('no frame marked sent (GP27)');
}
if (ignoredBytes) error(`${ignoredBytes} SPI frames sent with CS high (the panel ignored them)`);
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
// (Core 1's figures only once it was launched: single-core reports stay as they were.)
const dual = c1.launched >= 0;
if (dual) out.push(`core1 launched_cycle=${c1.launched} busy_cycles=${c1.busy} cycles_since_launch=${cycleNow() - c1.launched}`);
for (const line of uartText.split('\n')) if (/^(qraster-pico |stack_used=)/.test(line)) out.push(line);
for (let i = 0; i < frames.length; ++i) {
  const f = frames[i];
  const end = i + 1 < frames.length ? frames[i + 1].start : f.sent;
  const busEnd = i + 1 < frames.length ? frames[i + 1].busStart : busCycles;
  const c1End = i + 1 < frames.length ? frames[i + 1].c1Busy : (f.c1Sent ?? c1.busy);  // (the last frame: to its end)
  const period = end - f.start, bus = busEnd - f.busStart;
  out.push(`frame ${i} ${uartFrames.get(i) ?? 'NO UART LINE'} render_cycles=${f.render} period_cycles=${period} ` +
           `bus_cycles=${bus} sent_cycle=${f.sent} sent_bytes=${f.bytes ?? -1} fps=${(mcu.clkSys / period).toFixed(2)} bus_util=${((100 * bus) / period).toFixed(1)}` +
           (dual ? ` core1_busy_cycles=${c1End - f.c1Busy}` : ''));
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
