/* GIFT glove wire protocol v1 (see gift_frame.h). */
#include "gift_frame.h"
#include <string.h>

uint16_t gift_crc16(const uint8_t *data, size_t n) {
    uint16_t crc = 0xFFFF;
    for (size_t i = 0; i < n; i++) {
        crc ^= (uint16_t)data[i] << 8;
        for (int b = 0; b < 8; b++) crc = (crc & 0x8000) ? (uint16_t)((crc << 1) ^ 0x1021) : (uint16_t)(crc << 1);
    }
    return crc;
}

static void put16(uint8_t *p, uint16_t v) { p[0] = (uint8_t)(v & 0xFF); p[1] = (uint8_t)(v >> 8); }
static void put32(uint8_t *p, uint32_t v) { for (int i = 0; i < 4; i++) p[i] = (uint8_t)(v >> (8 * i)); }
static void put64(uint8_t *p, uint64_t v) { for (int i = 0; i < 8; i++) p[i] = (uint8_t)(v >> (8 * i)); }

static size_t finish(uint8_t *out, uint8_t type, uint16_t payload_len) {
    out[0] = GIFT_SYNC0; out[1] = GIFT_SYNC1; out[2] = GIFT_PROTOCOL_VERSION; out[3] = type;
    put16(out + 4, payload_len);
    put16(out + 6 + payload_len, gift_crc16(out + 2, (size_t)4 + payload_len));
    return (size_t)8 + payload_len;
}

size_t gift_encode_sample(uint8_t *out, uint32_t seq, uint64_t t_us, const uint16_t adc[GIFT_N_ADC],
                          const int16_t imu[3], uint16_t flags) {
    uint8_t *p = out + 6;
    put32(p, seq); put64(p + 4, t_us);
    for (int i = 0; i < GIFT_N_ADC; i++) put16(p + 12 + 2 * i, adc[i]);
    for (int i = 0; i < 3; i++) put16(p + 32 + 2 * i, (uint16_t)imu[i]);
    put16(p + 38, flags);
    return finish(out, GIFT_T_SAMPLE, 40);
}

size_t gift_encode_ident(uint8_t *out, const char *glove_id, uint8_t fw_major, uint8_t fw_minor, uint8_t fw_patch,
                         uint16_t rate_hz, uint8_t adc_bits) {
    uint8_t *p = out + 6;
    memset(p, 0, 24);
    size_t n = strlen(glove_id);
    memcpy(p, glove_id, n > 16 ? 16 : n);
    p[16] = fw_major; p[17] = fw_minor; p[18] = fw_patch; p[19] = GIFT_PROTOCOL_VERSION;
    put16(p + 20, rate_hz); p[22] = adc_bits; p[23] = 0;
    return finish(out, GIFT_T_IDENT, 24);
}

size_t gift_encode_ack(uint8_t *out, uint8_t command, uint8_t status) {
    out[6] = command; out[7] = status;
    return finish(out, GIFT_T_ACK, 2);
}

void gift_cmd_init(gift_cmd_parser *p) { p->len = 0; p->crc_errors = 0; }

static int expected_len(uint8_t type) {
    switch (type) { case GIFT_C_CUE: case GIFT_C_RATE: return 2; case GIFT_C_IDENTIFY: return 0; default: return -1; }
}

/* Drop the first byte of the buffer and look for the next sync. */
static void shift(gift_cmd_parser *p) {
    size_t i = 1;
    while (i < p->len && p->buf[i] != GIFT_SYNC0) i++;
    memmove(p->buf, p->buf + i, p->len - i);
    p->len -= i;
}

int gift_cmd_feed(gift_cmd_parser *p, uint8_t byte, uint8_t *command, uint16_t *value) {
    if (p->len == 0 && byte != GIFT_SYNC0) return 0;
    p->buf[p->len++] = byte;
    for (;;) {
        if (p->len >= 2 && p->buf[1] != GIFT_SYNC1) { shift(p); continue; }
        if (p->len >= 3 && p->buf[2] != GIFT_PROTOCOL_VERSION) { shift(p); continue; }
        if (p->len >= 6) {
            int n = expected_len(p->buf[3]);
            uint16_t ln = (uint16_t)(p->buf[4] | (p->buf[5] << 8));
            if (n < 0 || ln != (uint16_t)n) { shift(p); continue; }
            if (p->len < (size_t)(8 + n)) return 0;
            uint16_t crc = (uint16_t)(p->buf[6 + n] | (p->buf[7 + n] << 8));
            if (crc != gift_crc16(p->buf + 2, (size_t)4 + n)) { p->crc_errors++; shift(p); continue; }
            *command = p->buf[3];
            *value = n == 2 ? (uint16_t)(p->buf[6] | (p->buf[7] << 8)) : 0;
            p->len = 0;
            return 1;
        }
        return 0;
    }
}
