/*
 * wmr_link: the board link protocol, board half (plain C99).
 *
 * The wire format is specified in serial_bridge/PROTOCOL.md; this header is its executable form.
 * Written for the PIC16F877 main board: no heap, no floats, no stdlib beyond <stdint.h>,
 * <stddef.h> and <string.h>, all buffers sized by the macros below, 8- and 16-bit arithmetic
 * only (one 32-bit subtraction in the signed-field reader; 32-bit shifts for the PARAM_SET and
 * PARAM_ACK fields, which only a board announcing WMR_CAP_PARAM_SET decodes). Every function is
 * real-time safe: bounded time, no allocation, no blocking.
 *
 * Frame before COBS:  version | id | seq | len | payload[len] (little-endian) | crc16 (MSB first)
 * On the wire:        0x00 | COBS(frame) | 0x00
 */
#ifndef WMR_LINK_H
#define WMR_LINK_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Framing constants ------------------------------------------------------------------ */

#define WMR_LINK_VERSION 1u     /* the frame format version this code speaks */
#define WMR_LINK_HEADER_SIZE 4u /* version, id, seq, len */
#define WMR_LINK_CRC_SIZE 2u
#define WMR_LINK_MAX_PAYLOAD 18u /* BOARD_SETPOINT, the longest payload */
/* Decoded frame: header + payload + CRC. The receive buffer holds exactly this much. */
#define WMR_LINK_MAX_FRAME (WMR_LINK_HEADER_SIZE + WMR_LINK_MAX_PAYLOAD + WMR_LINK_CRC_SIZE)
#define WMR_LINK_MIN_FRAME (WMR_LINK_HEADER_SIZE + WMR_LINK_CRC_SIZE)
/* COBS adds one byte per started 254-byte block (frames here are < 254 bytes: one). */
#define WMR_LINK_COBS_MAX_ENCODED(n) ((n) + ((n) / 254u) + 1u)
/* One encoded frame with its leading and trailing delimiter: the transmit buffer size. */
#define WMR_LINK_MAX_ENCODED (WMR_LINK_COBS_MAX_ENCODED(WMR_LINK_MAX_FRAME) + 2u)

/* CRC-16/CCITT-FALSE (catalogue name CRC-16/IBM-3740): poly 0x1021, init 0xFFFF, no
 * reflection, xorout 0x0000, check("123456789") = 0x29B1. */
#define WMR_CRC16_INIT 0xFFFFu
#define WMR_CRC16_CHECK 0x29B1u

/* ---- Message ids and payload lengths ---------------------------------------------------- */

#define WMR_MSG_HELLO 0x01u
#define WMR_MSG_HELLO_ACK 0x02u
#define WMR_MSG_SENSOR_REPORT 0x10u
#define WMR_MSG_SETPOINT 0x11u
#define WMR_MSG_SIM_SENSOR 0x20u
#define WMR_MSG_BOARD_SETPOINT 0x21u
#define WMR_MSG_HEARTBEAT 0x30u
#define WMR_MSG_FAULT 0x40u
#define WMR_MSG_ESTOP 0x41u
#define WMR_MSG_PARAM_SET 0x50u /* optional (WMR_CAP_PARAM_SET): live parameter change */
#define WMR_MSG_PARAM_ACK 0x51u

#define WMR_LEN_HELLO 4u
#define WMR_LEN_HELLO_ACK 8u
#define WMR_LEN_SENSOR_REPORT 14u
#define WMR_LEN_SETPOINT 8u
#define WMR_LEN_SIM_SENSOR 12u
#define WMR_LEN_BOARD_SETPOINT 18u
#define WMR_LEN_HEARTBEAT 4u
#define WMR_LEN_FAULT 4u
#define WMR_LEN_ESTOP 4u
#define WMR_LEN_PARAM_SET 12u
#define WMR_LEN_PARAM_ACK 9u
#define WMR_LEN_UNKNOWN 0xFFu /* wmr_link_payload_length() of an unknown id */

/* ---- Field values ----------------------------------------------------------------------- */

#define WMR_ADC_MAX 1023u /* 10-bit A/D: raw values 0..1023 */

/* HELLO.role, HELLO_ACK.role */
#define WMR_ROLE_NONE 0u       /* HELLO_ACK only: role refused */
#define WMR_ROLE_ROBOT 1u      /* the board is the plant: host sends SETPOINT */
#define WMR_ROLE_CONTROLLER 2u /* the board is the controller under test: host sends SIM_SENSOR */

/* HELLO_ACK.result */
#define WMR_HELLO_OK 0u
#define WMR_HELLO_ROLE_UNSUPPORTED 1u
#define WMR_HELLO_PERIOD_UNSUPPORTED 2u
#define WMR_HELLO_FAULT_LATCHED 3u

/* HELLO_ACK.capabilities */
#define WMR_CAP_ROLE_ROBOT 0x0001u
#define WMR_CAP_ROLE_CONTROLLER 0x0002u
#define WMR_CAP_LAW_FIXED_TORCH 0x0004u
#define WMR_CAP_LAW_CONTROLLABLE_TORCH 0x0008u
#define WMR_CAP_SWITCH_SAT 0x0010u  /* smoothed switching sat(s/theta), Eq. (39) */
#define WMR_CAP_ERRORS_EQ40 0x0020u /* board computes e1..e3 from the A/D by Eq. (40) */
#define WMR_CAP_TORCH_SERVO 0x0040u /* a torch-slider servo board answers on I2C */
#define WMR_CAP_PARAM_SET 0x0080u   /* answers PARAM_SET with PARAM_ACK (live parameters) */

/* Status flags (SENSOR_REPORT, BOARD_SETPOINT, HEARTBEAT) */
#define WMR_STATUS_ENABLED 0x01u     /* servos enabled, following set-points */
#define WMR_STATUS_SAFE_STATE 0x02u  /* wheels commanded to 0, torch held */
#define WMR_STATUS_LINK_OK 0x04u     /* fresh valid frames from the host */
#define WMR_STATUS_ROLE_CTRL 0x08u   /* running in the controller role */
#define WMR_STATUS_TORCH_MIN 0x10u   /* torch slider at its inner end stop */
#define WMR_STATUS_TORCH_MAX 0x20u   /* torch slider at its outer end stop */
#define WMR_STATUS_STALE_INPUT 0x40u /* last set-point / sim input older than one cycle */
#define WMR_STATUS_HANDSHAKEN 0x80u  /* a HELLO was accepted */

/* Fault flags (SENSOR_REPORT, HEARTBEAT) */
#define WMR_FAULT_I2C 0x01u         /* a servo board did not acknowledge */
#define WMR_FAULT_ADC 0x02u         /* A/D conversion timed out */
#define WMR_FAULT_SERVO_RIGHT 0x04u /* right wheel servo reports a fault */
#define WMR_FAULT_SERVO_LEFT 0x08u
#define WMR_FAULT_SERVO_TORCH 0x10u
#define WMR_FAULT_OVERRUN 0x20u   /* the 10 ms cycle overran */
#define WMR_FAULT_RX_ERRORS 0x40u /* receive errors since the last report */
#define WMR_FAULT_ESTOP 0x80u     /* an ESTOP is latched */

/* SETPOINT.flags */
#define WMR_SETPOINT_ENABLE 0x01u /* 0: go to the safe state (wheels stopped, torch held) */
#define WMR_SETPOINT_RESERVED 0xFEu

/* PARAM_SET.param_id: the board's live constants (PROTOCOL.md 2, "Live parameters"). Values in
 * Q8.24 (wmr_board.h) except SWITCHING (0 sat(s/theta), 1 sgn(s)). */
#define WMR_PARAM_K1 1u
#define WMR_PARAM_K3 2u
#define WMR_PARAM_K22 3u
#define WMR_PARAM_P1 4u
#define WMR_PARAM_P2 5u
#define WMR_PARAM_Q1 6u
#define WMR_PARAM_Q2 7u
#define WMR_PARAM_THETA 8u /* boundary layer theta of sat(s/theta); the board keeps 1/theta */
#define WMR_PARAM_SWITCHING 9u
#define WMR_PARAM_COUNT 9u

/* PARAM_SET.flags */
#define WMR_PARAM_MORE 0x01u /* more PARAM_SETs of the same request follow: apply them together */
#define WMR_PARAM_RESERVED 0xFEu
/* PARAM_SET.apply_seq: apply before the update of the next SIM_SENSOR received */
#define WMR_PARAM_APPLY_NEXT 0xFFFFFFFFul

/* PARAM_ACK.status: the numbering of wmr::msg::ParameterReason (idl/wmr.idl) */
#define WMR_PARAM_OK 0u
#define WMR_PARAM_UNKNOWN 1u       /* param_id not in the board's table */
#define WMR_PARAM_OUT_OF_RANGE 2u  /* value outside the board's range for it */
#define WMR_PARAM_MALFORMED 5u     /* a batch too long, or mixing request ids */
#define WMR_PARAM_TOO_LATE 6u      /* apply_seq is a sample the board has updated already */
#define WMR_PARAM_INVALID 7u       /* not now: not in the controller role, ESTOP latched, busy */
#define WMR_PARAM_NOT_SUPPORTED 8u /* host side: the board does not announce WMR_CAP_PARAM_SET */
#define WMR_PARAM_NO_ANSWER 9u     /* host side: no PARAM_ACK */
/* PARAM_ACK.flags */
#define WMR_PARAM_ACK_DUPLICATE 0x01u /* the request id was applied before: not applied again */

/* FAULT.reason, ESTOP.reason. Unknown reasons are accepted (a stop is never dropped). */
#define WMR_REASON_OPERATOR 0x01u
#define WMR_REASON_LINK_TIMEOUT 0x02u
#define WMR_REASON_SETPOINT_INVALID 0x03u
#define WMR_REASON_I2C 0x04u
#define WMR_REASON_ADC 0x05u
#define WMR_REASON_SERVO 0x06u /* detail: 1 right wheel, 2 left wheel, 3 torch */
#define WMR_REASON_TORCH_LIMIT 0x07u
#define WMR_REASON_OVERRUN 0x08u
#define WMR_REASON_TRACKING_LIMIT 0x09u /* errors beyond the sensors' range */
#define WMR_REASON_PROTOCOL 0x0Au       /* too many receive errors */
#define WMR_REASON_SHUTDOWN 0x0Bu

/* ---- Wire structs (fixed point; field names carry the LSB) ------------------------------- */

typedef struct {
  uint8_t role;      /* WMR_ROLE_ROBOT or WMR_ROLE_CONTROLLER */
  uint8_t period_ms; /* the host's cycle period, 10 */
  uint16_t nonce;    /* echoed in HELLO_ACK */
} wmr_hello;

typedef struct {
  uint8_t board_id;
  uint8_t fw_version;
  uint16_t capabilities; /* WMR_CAP_* */
  uint16_t nonce;        /* the HELLO's nonce */
  uint8_t role;          /* accepted role, WMR_ROLE_NONE if refused */
  uint8_t result;        /* WMR_HELLO_* */
} wmr_hello_ack;

typedef struct {
  uint16_t adc_linear;        /* raw 10-bit A/D, linear potentiometer, 0..1023 */
  uint16_t adc_rotary;        /* raw 10-bit A/D, rotary potentiometer, 0..1023 */
  int16_t wheel_right_mrad_s; /* encoder speed, 1e-3 rad/s */
  int16_t wheel_left_mrad_s;  /* encoder speed, 1e-3 rad/s */
  uint16_t torch_length_10um; /* torch slider position, 1e-5 m */
  uint8_t status;             /* WMR_STATUS_* */
  uint8_t faults;             /* WMR_FAULT_* */
  uint16_t cycle;             /* board cycle counter, +1 per 10 ms, wraps */
} wmr_sensor_report;

typedef struct {
  int16_t wheel_right_mrad_s; /* 1e-3 rad/s */
  int16_t wheel_left_mrad_s;  /* 1e-3 rad/s */
  int16_t torch_rate_2um_s;   /* 2e-6 m/s */
  uint8_t answers;            /* seq of the SENSOR_REPORT this was computed from */
  uint8_t flags;              /* WMR_SETPOINT_*; reserved bits must be 0 */
} wmr_setpoint;

typedef struct {
  uint16_t adc_linear;         /* 0..1023 */
  uint16_t adc_rotary;         /* 0..1023 */
  int16_t wheel_right_mrad_s;  /* 1e-3 rad/s */
  int16_t wheel_left_mrad_s;   /* 1e-3 rad/s */
  uint16_t torch_length_10um;  /* 1e-5 m */
  int16_t omega_ref_100urad_s; /* reference angular rate omega_r, 1e-4 rad/s */
} wmr_sim_sensor;

typedef struct {
  int16_t wheel_right_mrad_s; /* 1e-3 rad/s */
  int16_t wheel_left_mrad_s;  /* 1e-3 rad/s */
  int16_t torch_rate_2um_s;   /* 2e-6 m/s */
  int16_t s1_100um_s;         /* sliding surface s1, 1e-4 m/s */
  int16_t s2_mrad_s;          /* sliding surface s2, 1e-3 rad/s */
  int16_t e1_10um;            /* tracking error e1, 1e-5 m */
  int16_t e2_10um;            /* tracking error e2, 1e-5 m */
  int16_t e3_100urad;         /* tracking error e3, 1e-4 rad */
  uint8_t answers;            /* seq of the SIM_SENSOR this was computed from */
  uint8_t status;             /* WMR_STATUS_* */
} wmr_board_setpoint;

typedef struct {
  uint16_t cycle; /* sender's cycle counter */
  uint8_t status; /* WMR_STATUS_* (host: 0) */
  uint8_t faults; /* WMR_FAULT_* (host: 0) */
} wmr_heartbeat;

typedef struct {
  uint8_t reason; /* WMR_REASON_* */
  uint8_t detail; /* reason-specific */
  uint16_t cycle; /* sender's cycle counter when it happened */
} wmr_fault;      /* FAULT and ESTOP share this layout */

typedef struct {
  uint16_t request_id; /* chosen by the host, never 0; the ACK carries it back */
  uint32_t apply_seq;  /* the board's sample number (SIM_SENSORs since HELLO, from 0) to apply
                          before, or WMR_PARAM_APPLY_NEXT */
  uint8_t param_id;    /* WMR_PARAM_* */
  uint8_t flags;       /* WMR_PARAM_MORE; reserved bits must be 0 (else rejected) */
  int32_t value;       /* Q8.24, or the switching code */
} wmr_param_set;

typedef struct {
  uint16_t request_id;  /* the PARAM_SET's */
  uint8_t status;       /* WMR_PARAM_OK or the reason it was refused */
  uint8_t flags;        /* WMR_PARAM_ACK_DUPLICATE */
  uint32_t applied_seq; /* OK: the board's sample number first updated with it; else 0xFFFFFFFF */
  uint8_t answers;      /* OK: seq of that SIM_SENSOR frame (of the session it was applied in) */
} wmr_param_ack;

typedef struct {
  uint8_t version; /* set by the decoder; the encoder always writes WMR_LINK_VERSION */
  uint8_t id;      /* WMR_MSG_*: selects the member of u */
  uint8_t seq;     /* sender's frame counter, +1 per frame, wraps */
  union {
    wmr_hello hello;
    wmr_hello_ack hello_ack;
    wmr_sensor_report sensor_report;
    wmr_setpoint setpoint;
    wmr_sim_sensor sim_sensor;
    wmr_board_setpoint board_setpoint;
    wmr_heartbeat heartbeat;
    wmr_fault fault; /* WMR_MSG_FAULT and WMR_MSG_ESTOP */
    wmr_param_set param_set;
    wmr_param_ack param_ack;
  } u;
} wmr_msg;

/* ---- Status ------------------------------------------------------------------------------ */

typedef enum {
  WMR_LINK_NEED_MORE = 0,      /* byte consumed, no frame finished */
  WMR_LINK_MSG_READY = 1,      /* *out holds a valid message */
  WMR_LINK_DISCARDED = 2,      /* byte dropped while hunting for a delimiter */
  WMR_LINK_ERR_CRC = 3,        /* frame rejected: CRC mismatch */
  WMR_LINK_ERR_LENGTH = 4,     /* frame rejected: runt, or length wrong for the id */
  WMR_LINK_ERR_VERSION = 5,    /* frame rejected: CRC good, unknown version */
  WMR_LINK_ERR_UNKNOWN_ID = 6, /* frame rejected: CRC good, unknown message id */
  WMR_LINK_ERR_COBS = 7,       /* frame rejected: delimiter inside a COBS block */
  WMR_LINK_ERR_OVERLONG = 8,   /* frame longer than WMR_LINK_MAX_FRAME; hunting */
  WMR_LINK_ERR_RANGE = 9,      /* a field outside its defined range (A/D, reserved bits) */
  WMR_LINK_ERR_BUFFER = 10     /* encode: output buffer too small */
} wmr_link_status;

/* Error counters of one receiver. 16-bit, wrapping: a host reads differences. */
typedef struct {
  uint16_t frames_ok;
  uint16_t crc_errors;
  uint16_t length_errors;
  uint16_t version_errors;
  uint16_t unknown_id_errors;
  uint16_t cobs_errors;
  uint16_t overlong_errors;
  uint16_t range_errors;
  uint16_t discarded_bytes;
} wmr_link_counters;

/* Incremental receiver, 48 bytes of RAM. Initialise with wmr_link_rx_init(). The CRC is updated
 * byte by byte, so the work per call is bounded: one CRC step (8 shift/xor rounds), plus at a
 * delimiter the header checks and two copies of at most 18 payload bytes. On the PIC the safe
 * default is a receive interrupt that only queues bytes and a main loop that calls
 * wmr_link_rx_push(); calling it from the interrupt itself is possible (no blocking, no
 * recursion) but the worst case must fit the USART's two-byte receive FIFO. */
typedef struct {
  uint8_t buf[WMR_LINK_MAX_FRAME]; /* decoded bytes of the frame in progress */
  uint8_t len;                     /* decoded bytes so far */
  uint8_t remaining;               /* data bytes left in the current COBS block */
  uint8_t flags;                   /* private */
  uint8_t last_foreign_version;    /* version byte of the last WMR_LINK_ERR_VERSION frame */
  uint16_t crc;                    /* running CRC of buf[0..len) */
  wmr_link_counters counters;
} wmr_link_rx;

/* ---- Functions ---------------------------------------------------------------------------- */

/* CRC-16/CCITT-FALSE, bitwise (no table: RAM and flash are scarce on the board). */
uint16_t wmr_crc16_update(uint16_t crc, uint8_t byte);
/* CRC over data, starting from WMR_CRC16_INIT. */
uint16_t wmr_crc16(const uint8_t* data, size_t len);

#define WMR_COBS_ERROR ((size_t)-1)
/* COBS-encodes len bytes (no delimiter written). Returns the encoded length (>= 1), or 0 if
 * out_cap is too small. in and out must not overlap. */
size_t wmr_cobs_encode(const uint8_t* in, size_t len, uint8_t* out, size_t out_cap);
/* Decodes one COBS block sequence (no delimiter inside). Returns the decoded length, or
 * WMR_COBS_ERROR on a zero byte, a truncated block or insufficient out_cap. */
size_t wmr_cobs_decode(const uint8_t* in, size_t len, uint8_t* out, size_t out_cap);

/* Payload length of a message id, or WMR_LEN_UNKNOWN. */
uint8_t wmr_link_payload_length(uint8_t id);

/* Checks the fields a receiver range-checks (A/D <= 1023, reserved bits 0). WMR_LINK_MSG_READY
 * if valid, else WMR_LINK_ERR_UNKNOWN_ID or WMR_LINK_ERR_RANGE. */
wmr_link_status wmr_link_validate(const wmr_msg* msg);

/* Encodes msg as 0x00 | COBS(frame) | 0x00 into out (out_cap >= WMR_LINK_MAX_ENCODED always
 * suffices) and sets *out_len. Returns WMR_LINK_MSG_READY on success; on WMR_LINK_ERR_UNKNOWN_ID,
 * WMR_LINK_ERR_RANGE or WMR_LINK_ERR_BUFFER nothing valid is written. */
wmr_link_status wmr_link_encode(const wmr_msg* msg, uint8_t* out, size_t out_cap, size_t* out_len);

void wmr_link_rx_init(wmr_link_rx* rx);
/* Feeds one received byte. Real-time safe, bounded time. On WMR_LINK_MSG_READY *out holds the
 * message (out is written only then). Errors are counted in rx->counters; after any error the
 * receiver is back in sync at the next 0x00. */
wmr_link_status wmr_link_rx_push(wmr_link_rx* rx, uint8_t byte, wmr_msg* out);

#ifdef __cplusplus
}
#endif

#endif /* WMR_LINK_H */
