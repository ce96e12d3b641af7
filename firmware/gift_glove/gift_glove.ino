// GIFT sensing glove firmware for the Seeed XIAO ESP32-S3 (Arduino core for ESP32 3.x).
// Streams protocol-v1 sample frames over native USB CDC (see gift_frame.h and nbs/10_glove_protocol.ipynb).
//
// Wiring (the XIAO exposes 9 ADC1 pins; 10 channels go through a CD74HC4067 multiplexer on one pin):
//   CD74HC4067 SIG -> A0 (GPIO1); S0..S3 -> D1, D2, D3, D8 (GPIO2, 3, 4, 7); EN -> GND
//   mux inputs C0..C4 = flex thumb..pinky (divider with 47 kOhm), C5..C9 = FSR thumb..pinky (divider with 4.7 kOhm to GND)
//   WitMotion WT901 TX -> D7 (GPIO44, Serial1 RX), RX -> D6 (GPIO43, Serial1 TX), 115200 baud, angle packets at 200 Hz
//   LED -> D9 (GPIO8) through 330 Ohm; active buzzer -> D10 (GPIO9) through an NPN transistor
#include <Arduino.h>
#include "gift_frame.h"

static const char *GLOVE_ID = "GIFT-L-001";          // written on the glove's label; the calibration file names it
static const uint8_t FW_MAJOR = 1, FW_MINOR = 0, FW_PATCH = 0;
static const int PIN_SIG = A0, PIN_LED = D9, PIN_BUZZER = D10;
static const int PIN_S[4] = {D1, D2, D3, D8};
static const int OVERSAMPLE = 8;                      // ADC reads averaged per channel per sample
static const uint32_t MUX_SETTLE_US = 5;

static uint16_t rate_hz = 500;
static uint32_t period_us = 2000, next_us = 0, seq = 0, cue_until_us = 0;
static int16_t imu[3] = {0, 0, 0};
static bool imu_fresh = false;
static gift_cmd_parser cmd_parser;
static uint8_t wit[11];
static size_t wit_len = 0;

static void select_channel(int ch) {
    for (int b = 0; b < 4; b++) digitalWrite(PIN_S[b], (ch >> b) & 1);
    delayMicroseconds(MUX_SETTLE_US);
}

static uint16_t read_channel(int ch) {
    select_channel(ch);
    uint32_t acc = 0;
    for (int k = 0; k < OVERSAMPLE; k++) acc += analogRead(PIN_SIG);
    return (uint16_t)(acc / OVERSAMPLE);
}

// WitMotion standard protocol: 0x55, type, 8 data bytes, checksum = sum of the first 10 bytes.
static void poll_witmotion() {
    while (Serial1.available()) {
        uint8_t b = (uint8_t)Serial1.read();
        if (wit_len == 0 && b != 0x55) continue;
        wit[wit_len++] = b;
        if (wit_len < 11) continue;
        uint8_t sum = 0;
        for (int i = 0; i < 10; i++) sum += wit[i];
        if (sum == wit[10] && wit[1] == 0x53) {   // angle packet: roll, pitch, yaw int16, raw * 180 / 32768 deg
            for (int i = 0; i < 3; i++) imu[i] = (int16_t)(wit[2 + 2 * i] | (wit[3 + 2 * i] << 8));
            imu_fresh = true;
            wit_len = 0;
        } else if (sum == wit[10]) {
            wit_len = 0;
        } else {                                   // resync: drop one byte and look for the next 0x55
            memmove(wit, wit + 1, --wit_len);
            while (wit_len && wit[0] != 0x55) memmove(wit, wit + 1, --wit_len);
        }
    }
}

static void send(const uint8_t *frame, size_t n) { Serial.write(frame, n); }

static void handle_command(uint8_t cmd, uint16_t value) {
    uint8_t out[GIFT_MAX_FRAME];
    switch (cmd) {
    case GIFT_C_CUE:
        cue_until_us = micros() + (uint32_t)value * 1000u;
        digitalWrite(PIN_LED, HIGH); digitalWrite(PIN_BUZZER, HIGH);
        send(out, gift_encode_ack(out, cmd, GIFT_ACK_OK));
        break;
    case GIFT_C_RATE:
        if (value < 1 || value > 1000) { send(out, gift_encode_ack(out, cmd, GIFT_ACK_BAD_ARG)); break; }
        rate_hz = value; period_us = 1000000u / value;
        send(out, gift_encode_ack(out, cmd, GIFT_ACK_OK));
        break;
    case GIFT_C_IDENTIFY:
        send(out, gift_encode_ident(out, GLOVE_ID, FW_MAJOR, FW_MINOR, FW_PATCH, rate_hz, 12));
        break;
    default:
        send(out, gift_encode_ack(out, cmd, GIFT_ACK_UNKNOWN));
    }
}

void setup() {
    Serial.begin(921600);                          // native USB CDC: the baud rate is nominal
    Serial1.begin(115200, SERIAL_8N1, D7, D6);
    analogReadResolution(12);
    analogSetAttenuation(ADC_11db);                // 0 .. ~3.1 V
    for (int b = 0; b < 4; b++) pinMode(PIN_S[b], OUTPUT);
    pinMode(PIN_LED, OUTPUT); pinMode(PIN_BUZZER, OUTPUT);
    gift_cmd_init(&cmd_parser);
    next_us = micros();
}

void loop() {
    while (Serial.available()) {
        uint8_t cmd; uint16_t value;
        if (gift_cmd_feed(&cmd_parser, (uint8_t)Serial.read(), &cmd, &value)) handle_command(cmd, value);
    }
    poll_witmotion();
    uint32_t now = micros();
    if ((int32_t)(now - cue_until_us) >= 0) { digitalWrite(PIN_LED, LOW); digitalWrite(PIN_BUZZER, LOW); }
    if ((int32_t)(now - next_us) < 0) return;
    next_us += period_us;
    uint16_t adc[GIFT_N_ADC];
    uint16_t flags = 0;
    for (int ch = 0; ch < GIFT_N_ADC; ch++) {
        adc[ch] = read_channel(ch);
        if (adc[ch] >= 4095) flags |= GIFT_FLAG_ADC_SAT;
    }
    if (!imu_fresh) flags |= GIFT_FLAG_IMU_STALE;
    imu_fresh = false;
    if ((int32_t)(now - cue_until_us) < 0) flags |= GIFT_FLAG_CUE;
    uint8_t out[GIFT_MAX_FRAME];
    send(out, gift_encode_sample(out, seq++, (uint64_t)esp_timer_get_time(), adc, imu, flags));
}
