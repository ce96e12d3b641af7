/* GIFT glove wire protocol v1: frame encoder, CRC and command parser.
 * Plain C99 (also valid C++), no Arduino dependency, so the host tests compile it and check it byte for
 * byte against the Python decoder (nbs/10_glove_protocol.ipynb has the spec). */
#ifndef GIFT_FRAME_H
#define GIFT_FRAME_H
#include <stddef.h>
#include <stdint.h>
#ifdef __cplusplus
extern "C" {
#endif

#define GIFT_SYNC0 0xA5
#define GIFT_SYNC1 0x5A
#define GIFT_PROTOCOL_VERSION 1
#define GIFT_T_SAMPLE 0x01
#define GIFT_T_IDENT 0x02
#define GIFT_T_ACK 0x03
#define GIFT_C_CUE 0x10
#define GIFT_C_RATE 0x11
#define GIFT_C_IDENTIFY 0x12
#define GIFT_FLAG_CUE 0x1
#define GIFT_FLAG_IMU_STALE 0x2
#define GIFT_FLAG_ADC_SAT 0x4
#define GIFT_ACK_OK 0
#define GIFT_ACK_BAD_ARG 1
#define GIFT_ACK_UNKNOWN 2
#define GIFT_N_ADC 10
#define GIFT_SAMPLE_FRAME_SIZE 48
#define GIFT_IDENT_FRAME_SIZE 32
#define GIFT_ACK_FRAME_SIZE 10
#define GIFT_MAX_FRAME 48

/* CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, no final xor. */
uint16_t gift_crc16(const uint8_t *data, size_t n);

/* Each encoder writes one complete frame into out (at least GIFT_MAX_FRAME bytes) and returns its length. */
size_t gift_encode_sample(uint8_t *out, uint32_t seq, uint64_t t_us, const uint16_t adc[GIFT_N_ADC],
                          const int16_t imu[3], uint16_t flags);
size_t gift_encode_ident(uint8_t *out, const char *glove_id, uint8_t fw_major, uint8_t fw_minor, uint8_t fw_patch,
                         uint16_t rate_hz, uint8_t adc_bits);
size_t gift_encode_ack(uint8_t *out, uint8_t command, uint8_t status);

/* Host-to-glove commands, parsed one byte at a time (resynchronising on garbage and bad CRCs). */
typedef struct {
    uint8_t buf[16];
    size_t len;
    uint32_t crc_errors;
} gift_cmd_parser;

void gift_cmd_init(gift_cmd_parser *p);
/* Returns 1 when byte completes a valid command frame (*command and *value set; value 0 if none), else 0. */
int gift_cmd_feed(gift_cmd_parser *p, uint8_t byte, uint8_t *command, uint16_t *value);

#ifdef __cplusplus
}
#endif
#endif
