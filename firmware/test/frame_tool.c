/* Host test tool for gift_frame.c, driven by tests/test_firmware_frames.py.
 * stdin lines:  sample SEQ T_US A0..A9 I0 I1 I2 FLAGS | ident ID MAJ MIN PATCH RATE | ack CMD STATUS | parse HEX
 * stdout: the encoded frame as hex, or for `parse`, one line "CMD VALUE" per command found, then "crc_errors N". */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "../gift_glove/gift_frame.h"

static void hex(const uint8_t *b, size_t n) { for (size_t i = 0; i < n; i++) printf("%02x", b[i]); printf("\n"); }

int main(void) {
    char kind[16];
    uint8_t out[GIFT_MAX_FRAME];
    while (scanf("%15s", kind) == 1) {
        if (!strcmp(kind, "sample")) {
            unsigned long long seq, t; uint16_t adc[10]; int16_t imu[3]; unsigned v, flags; int iv;
            if (scanf("%llu %llu", &seq, &t) != 2) return 2;
            for (int i = 0; i < 10; i++) { if (scanf("%u", &v) != 1) return 2; adc[i] = (uint16_t)v; }
            for (int i = 0; i < 3; i++) { if (scanf("%d", &iv) != 1) return 2; imu[i] = (int16_t)iv; }
            if (scanf("%u", &flags) != 1) return 2;
            hex(out, gift_encode_sample(out, (uint32_t)seq, (uint64_t)t, adc, imu, (uint16_t)flags));
        } else if (!strcmp(kind, "ident")) {
            char id[32]; unsigned a, b, c, rate;
            if (scanf("%31s %u %u %u %u", id, &a, &b, &c, &rate) != 5) return 2;
            hex(out, gift_encode_ident(out, id, (uint8_t)a, (uint8_t)b, (uint8_t)c, (uint16_t)rate, 12));
        } else if (!strcmp(kind, "ack")) {
            unsigned c, s;
            if (scanf("%u %u", &c, &s) != 2) return 2;
            hex(out, gift_encode_ack(out, (uint8_t)c, (uint8_t)s));
        } else if (!strcmp(kind, "parse")) {
            char h[4096]; gift_cmd_parser p; gift_cmd_init(&p);
            if (scanf("%4095s", h) != 1) return 2;
            for (size_t i = 0; i + 1 < strlen(h); i += 2) {
                unsigned byte; uint8_t cmd; uint16_t val;
                sscanf(h + i, "%2x", &byte);
                if (gift_cmd_feed(&p, (uint8_t)byte, &cmd, &val)) printf("%u %u\n", cmd, val);
            }
            printf("crc_errors %u\n", (unsigned)p.crc_errors);
        } else return 2;
    }
    return 0;
}
