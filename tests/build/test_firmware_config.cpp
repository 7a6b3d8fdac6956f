// The firmware config renderer's register arithmetic and the static stack
// analysis, on hand-checked values.
#include <gtest/gtest.h>

#include "upright/avr_budget.hpp"
#include "upright/firmware_config.hpp"
#include "upright/spec_loader.hpp"

namespace upright::avr {
namespace {

TEST(FirmwareConfig, ControlTimerDividesExactly) {
  // The smallest prescaler that fits 8 bits: the finest busy-time resolution.
  const Timer2Setting t = control_timer(16e6, 500);  // 16e6 / 128 / 250
  EXPECT_EQ(t.prescaler, 128);
  EXPECT_EQ(t.clock_select, 5);
  EXPECT_EQ(t.top, 249);
  const Timer2Setting k = control_timer(16e6, 1000);  // 16e6 / 64 / 250
  EXPECT_EQ(k.prescaler, 64);
  EXPECT_EQ(k.top, 249);
  EXPECT_THROW(control_timer(16e6, 333), FirmwareConfigError);
}

TEST(FirmwareConfig, UartDivisorAndError) {
  const UartSetting u = uart_setting(16e6, 115200);  // U2X: 16e6 / 8 / 17 = 117647
  EXPECT_EQ(u.ubrr, 16);
  EXPECT_NEAR(u.error_fraction, 0.0212, 1e-3);
  EXPECT_EQ(uart_setting(16e6, 57600).ubrr, 34);
  EXPECT_THROW(uart_setting(16e6, 1500000), FirmwareConfigError);
}

TEST(FirmwareConfig, TwiAt400kHz) { EXPECT_EQ(twi_bit_rate(16e6, 400e3), 12); }

TEST(FirmwareConfig, A4988MicrostepPins) {
  EXPECT_EQ(a4988_microstep_pins(16), (std::array<bool, 3>{true, true, true}));
  EXPECT_EQ(a4988_microstep_pins(4), (std::array<bool, 3>{false, true, false}));
  EXPECT_THROW(a4988_microstep_pins(32), FirmwareConfigError);
}

TEST(FirmwareConfig, SeedHeaderCarriesTheSpecValues) {
  const RobotSpec spec = load_spec(std::string(UPRIGHT_MODELS_DIR) + "/seed-robot.yaml");
  const std::string h = render_firmware_config(spec, UPRIGHT_TEMPLATES_DIR, "test");
  EXPECT_NE(h.find("kControlTimerTop = 249;"), std::string::npos);
  EXPECT_NE(h.find("kTwiBitRate = 12;"), std::string::npos);
  EXPECT_NE(h.find("kMpuConfig = 4;"), std::string::npos);           // DLPF_CFG
  EXPECT_NE(h.find("kMpuAccelConfig = 0x08;"), std::string::npos);    // +-4 g
  EXPECT_NE(h.find("kMpuGyroConfig = 0x00;"), std::string::npos);     // +-250 dps
  EXPECT_NE(h.find("kMpuSampleRateDivider = 0;"), std::string::npos); // 1 kHz
  EXPECT_NE(h.find("kUbrr = 16;"), std::string::npos);
  EXPECT_NE(h.find("kFallCutoffDecideg = 450;"), std::string::npos);
  EXPECT_NE(h.find("kLinkTimeoutMs = 500;"), std::string::npos);
  EXPECT_NE(h.find("kBatteryCutoffMv = 10500ul;"), std::string::npos);
  EXPECT_NE(h.find("kMaxStepRateHz = 20000;"), std::string::npos);
  EXPECT_NE(h.find("#define UPRIGHT_CONFIG_DC_MOTOR 0"), std::string::npos);
  // 300 rad/s^2 x 3200 / (2 pi) steps/rad / 500 Hz = 305.6 steps/s per step
  EXPECT_NE(h.find("kMaxStepRateDelta = 306;"), std::string::npos);
}

// A hand-made disassembly: main (2 pushes + 10-byte frame) calls f (1 push),
// f calls g through icall (g's address is taken); one ISR with 3 pushes.
const char* kDisassembly = R"(
00000100 <main>:
 100:	cf 93       	push	r28
 102:	df 93       	push	r29
 104:	cd b7       	in	r28, 0x3d	; 61
 106:	de b7       	in	r29, 0x3e	; 62
 108:	2a 97       	sbiw	r28, 0x0a	; 10
 10a:	0e 94 00 02 	call	0x200	; 0x200 <f>
 10e:	ff cf       	rjmp	.-2      	; 0x10e <main+0xe>

00000200 <f>:
 200:	1f 93       	push	r17
 202:	09 95       	icall
 204:	1f 91       	pop	r17
 206:	08 95       	ret

00000300 <g>:
 300:	00 d0       	rcall	.+0      	; 0x302 <g+0x2>
 302:	08 95       	ret

00000400 <__vector_7>:
 400:	1f 92       	push	r1
 402:	0f 92       	push	r0
 404:	8f 93       	push	r24
 406:	18 95       	reti
)";
const char* kRelocations = R"(
Relocation section '.rela.text' at offset 0x8490 contains 2 entries:
 Offset     Info    Type            Sym.Value  Sym. Name + Addend
00000110  00000a17 R_AVR_LO8_LDI_GS       00000000   .text + 300
00000112  00000a18 R_AVR_HI8_LDI_GS       00000000   .text + 300
)";

TEST(StackAnalysis, FollowsCallsIndirectCallsAndInterrupts) {
  const StackReport r = analyse_stack(kDisassembly, kRelocations);
  ASSERT_TRUE(r.bounded) << r.problem;
  // main: 2 (call from __init) + 12 + 2 + f: 1 + 2 + g: 2
  EXPECT_EQ(r.main_bytes, 21);
  EXPECT_EQ(r.interrupt_bytes, 5);
  EXPECT_EQ(r.worst_bytes, 26);
  EXPECT_EQ(r.worst_interrupt, "__vector_7");
  ASSERT_EQ(r.main_path.size(), 3u);
  EXPECT_EQ(r.main_path[2], "g");
}

TEST(StackAnalysis, RecursionHasNoBound) {
  const std::string recursive = R"(
00000100 <main>:
 100:	0e 94 00 05 	call	0x500	; 0x500 <h>
00000500 <h>:
 500:	0e 94 00 05 	call	0x500	; 0x500 <h>
)";
  const std::string cyclic = R"(
00000100 <main>:
 100:	0e 94 00 02 	call	0x200	; 0x200 <a>
00000200 <a>:
 200:	0e 94 00 03 	call	0x300	; 0x300 <b>
00000300 <b>:
 300:	0e 94 00 02 	call	0x200	; 0x200 <a>
)";
  EXPECT_FALSE(analyse_stack(recursive, kRelocations).bounded);
  const StackReport r = analyse_stack(cyclic, "");
  EXPECT_FALSE(r.bounded);
  EXPECT_NE(r.problem.find("recursion"), std::string::npos);
}

TEST(SectionSizes, FromAvrSizeOutput) {
  const SectionSizes s = parse_size_sections(
      "upright_firmware.elf  :\nsection     size      addr\n.data         56   8388864\n.text      15392         0\n"
      ".bss         637   8388920\n.eeprom       44   8454144\n");
  EXPECT_EQ(s.flash(), 15448);
  EXPECT_EQ(s.static_ram(), 693);
  EXPECT_EQ(s.eeprom, 44);
}

}  // namespace
}  // namespace upright::avr
