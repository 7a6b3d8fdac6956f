// What fixed_arith.hpp's helpers need once per program: the AVR's two
// out-of-line multiply routines and the atan2's flash tables.
// tests/fixedpoint/test_fixed_arith.cpp checks the tables against the ones
// codegen/fixedpoint's atan model computes and proves its bound for.
#include "fixed_arith.hpp"

namespace upright {
namespace fixed {

const uint16_t kReciprocalTable[kReciprocalEntries] UPRIGHT_FIXED_FLASH = {
    65535, 63550, 61681, 59919, 58254, 56680, 55188, 53773, 52429, 51150, 49932, 48771,
    47663, 46603, 45590, 44620, 43691, 42799, 41943, 41121, 40330, 39569, 38836, 38130,
    37449, 36792, 36158, 35545, 34953, 34380, 33825, 33288, 32768
};

const uint16_t kAtanExcessTable[kAtanExcessEntries] UPRIGHT_FIXED_FLASH = {
    0, 0, 0, 1, 3, 5, 9, 14, 21, 30, 42, 55,
    72, 91, 114, 140, 170, 204, 242, 285, 332, 384, 442, 505,
    573, 647, 728, 815, 908, 1008, 1116, 1230, 1353, 1483, 1621, 1767,
    1921, 2084, 2257, 2438, 2628, 2828, 3038, 3258, 3488, 3728, 3979, 4241,
    4513, 4797, 5092, 5399, 5718, 6048, 6391, 6746, 7114, 7495, 7888, 8295,
    8715, 9148, 9595, 10056, 10531, 11020, 11523, 12041, 12573, 13121, 13683, 14260,
    14853, 15461, 16085, 16725, 17380, 18052, 18740, 19444, 20164, 20902, 21655, 22426,
    23214, 24019, 24841, 25680, 26537, 27412, 28304, 29214, 30142, 31088, 32052, 33035,
    34035, 35055, 36092, 37149, 38224, 39318, 40431, 41562, 42713, 43883, 45073, 46281,
    47509, 48757, 50024, 51310, 52617, 53943, 55288, 56654, 58039, 59445
};

}  // namespace fixed
}  // namespace upright

#if defined(__AVR__)
// x * k / 2^32 from three 16 x 16 products (fixed_arith.hpp's mul_hi).
// On the AVR one routine (about 100 bytes, 66 cycles with its RET) serves
// every call site: inline, each copy cost about 200 bytes of flash. It keeps
// avr-gcc's calling convention (x in r25:r22, k in r21:r18, result in
// r25:r22) and touches only call-clobbered registers, so it has no register
// saves of its own. MULS/MULSU read r16..r23 only: x_hi moves to r23:r22
// once x_lo is used up. r31 is a zero byte until the end. Typed and sized
// as a function (as is upright_mul16_hi), so that bench/pil can time it.
asm(".pushsection .text.upright_mul_hi,\"ax\",@progbits\n"
    ".global upright_mul_hi\n"
    ".type upright_mul_hi, @function\n"
    "upright_mul_hi:\n\t"
    "clr r31\n\t"
    // floor(k_hi x_lo / 2^16) -> r27:r26, its byte 1 in r30
    "mul r20, r22\n\t"
    "mov r30, r1\n\t"
    "mulsu r21, r23\n\t"
    "movw r26, r0\n\t"
    "mulsu r21, r22\n\t"
    "sbc r27, r31\n\t"
    "add r30, r0\n\t"
    "adc r26, r1\n\t"
    "adc r27, r31\n\t"
    "mul r23, r20\n\t"
    "add r30, r0\n\t"
    "adc r26, r1\n\t"
    "adc r27, r31\n\t"
    // floor(x_hi k_lo / 2^16) -> r25:r24, x_hi now in r23:r22
    "movw r22, r24\n\t"
    "mul r22, r18\n\t"
    "mov r30, r1\n\t"
    "mulsu r23, r19\n\t"
    "movw r24, r0\n\t"
    "mulsu r23, r18\n\t"
    "sbc r25, r31\n\t"
    "add r30, r0\n\t"
    "adc r24, r1\n\t"
    "adc r25, r31\n\t"
    "mul r19, r22\n\t"
    "add r30, r0\n\t"
    "adc r24, r1\n\t"
    "adc r25, r31\n\t"
    // their sum, 24 bits -> r30:r25:r24 (each sign-extended)
    "clr r30\n\t"
    "sbrc r25, 7\n\t"
    "com r30\n\t"
    "add r24, r26\n\t"
    "adc r25, r27\n\t"
    "adc r30, r31\n\t"
    "sbrc r27, 7\n\t"
    "dec r30\n\t"
    // x_hi k_hi -> r27:r26:r19:r18
    "mul r22, r20\n\t"
    "movw r18, r0\n\t"
    "muls r23, r21\n\t"
    "movw r26, r0\n\t"
    "mulsu r23, r20\n\t"
    "sbc r27, r31\n\t"
    "add r19, r0\n\t"
    "adc r26, r1\n\t"
    "adc r27, r31\n\t"
    "mulsu r21, r22\n\t"
    "sbc r27, r31\n\t"
    "add r19, r0\n\t"
    "adc r26, r1\n\t"
    "adc r27, r31\n\t"
    // plus the sign-extended sum -> r25:r22
    "sbrc r30, 7\n\t"
    "com r31\n\t"
    "add r18, r24\n\t"
    "adc r19, r25\n\t"
    "adc r26, r30\n\t"
    "adc r27, r31\n\t"
    "movw r22, r18\n\t"
    "movw r24, r26\n\t"
    "clr r1\n\t"
    "ret\n"
    ".size upright_mul_hi, .-upright_mul_hi\n"
    ".popsection");

// floor(x * k / 2^16) exactly, from eight MULs (two 16 x 16 products), 52
// cycles with its RET: the bytes of x k are summed column by column from
// byte 1 up (byte 0 has one term and no carry), in r30 (byte 1), r27:r26
// (bytes 2-3) and r25:r24 (bytes 4-5); r31 is a zero byte. After a MULS or
// MULSU the carry is the partial product's sign: its extension is one
// subtracted from the byte above the product, borrowed up to byte 5. x moves
// to r19:r18 for MULS/MULSU; the calling convention as for upright_mul_hi
// (x in r25:r24, k in r23:r20, result in r25:r22).
asm(".pushsection .text.upright_mul16_hi,\"ax\",@progbits\n"
    ".global upright_mul16_hi\n"
    ".type upright_mul16_hi, @function\n"
    "upright_mul16_hi:\n\t"
    "movw r18, r24\n\t"
    "clr r31\n\t"
    "mul r18, r20\n\t"  // x_lo k_b0 -> byte 1 (its byte 0 is dropped: the floor)
    "mov r30, r1\n\t"
    "muls r19, r23\n\t"  // x_hi k_b3 -> bytes 4-5
    "movw r24, r0\n\t"
    "mul r18, r22\n\t"  // x_lo k_b2 -> bytes 2-3
    "movw r26, r0\n\t"
    "mul r18, r21\n\t"  // x_lo k_b1 -> bytes 1-2
    "add r30, r0\n\t"
    "adc r26, r1\n\t"
    "adc r27, r31\n\t"
    "adc r24, r31\n\t"
    "adc r25, r31\n\t"
    "mulsu r19, r20\n\t"  // x_hi k_b0, signed -> bytes 1-2
    "sbc r27, r31\n\t"
    "sbc r24, r31\n\t"
    "sbc r25, r31\n\t"
    "add r30, r0\n\t"
    "adc r26, r1\n\t"
    "adc r27, r31\n\t"
    "adc r24, r31\n\t"
    "adc r25, r31\n\t"
    "mulsu r19, r21\n\t"  // x_hi k_b1, signed -> bytes 2-3
    "sbc r24, r31\n\t"
    "sbc r25, r31\n\t"
    "add r26, r0\n\t"
    "adc r27, r1\n\t"
    "adc r24, r31\n\t"
    "adc r25, r31\n\t"
    "mulsu r23, r18\n\t"  // k_b3 x_lo, signed -> bytes 3-4
    "sbc r25, r31\n\t"
    "add r27, r0\n\t"
    "adc r24, r1\n\t"
    "adc r25, r31\n\t"
    "mulsu r19, r22\n\t"  // x_hi k_b2, signed -> bytes 3-4
    "sbc r25, r31\n\t"
    "add r27, r0\n\t"
    "adc r24, r1\n\t"
    "adc r25, r31\n\t"
    "movw r22, r26\n\t"
    "clr r1\n\t"
    "ret\n"
    ".size upright_mul16_hi, .-upright_mul16_hi\n"
    ".popsection");
#endif
