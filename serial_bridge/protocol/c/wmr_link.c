/*
 * wmr_link: the board link protocol, board half. See wmr_link.h and serial_bridge/PROTOCOL.md.
 */
#include "wmr_link.h"

#include <string.h>

#define RX_STARTED 0x01u      /* at least one byte since the last delimiter */
#define RX_PENDING_ZERO 0x02u /* the current COBS block ends in an implied zero */
#define RX_DISCARDING 0x04u   /* over-long frame: dropping bytes up to the next delimiter */

uint16_t wmr_crc16_update(uint16_t crc, uint8_t byte) {
  uint8_t bit;
  crc ^= (uint16_t)((uint16_t)byte << 8);
  for (bit = 0; bit < 8u; ++bit) {
    if (crc & 0x8000u) {
      crc = (uint16_t)((uint16_t)(crc << 1) ^ 0x1021u);
    } else {
      crc = (uint16_t)(crc << 1);
    }
  }
  return crc;
}

uint16_t wmr_crc16(const uint8_t* data, size_t len) {
  uint16_t crc = WMR_CRC16_INIT;
  size_t i;
  for (i = 0; i < len; ++i) {
    crc = wmr_crc16_update(crc, data[i]);
  }
  return crc;
}

size_t wmr_cobs_encode(const uint8_t* in, size_t len, uint8_t* out, size_t out_cap) {
  size_t code_pos = 0; /* where the current block's code byte goes */
  size_t o = 1;
  uint8_t code = 1; /* 1 + data bytes in the current block */
  size_t i;
  if (out_cap < 1u) {
    return 0;
  }
  for (i = 0; i < len; ++i) {
    /* A full block is closed only when more input follows, so a 254-byte run at the end does
     * not get a redundant 0x01 block (the canonical encoding). */
    if (code == 0xFFu) {
      out[code_pos] = code;
      if (o >= out_cap) {
        return 0;
      }
      code_pos = o++;
      code = 1;
    }
    if (in[i] == 0u) {
      out[code_pos] = code;
      if (o >= out_cap) {
        return 0;
      }
      code_pos = o++;
      code = 1;
    } else {
      if (o >= out_cap) {
        return 0;
      }
      out[o++] = in[i];
      ++code;
    }
  }
  out[code_pos] = code;
  return o;
}

size_t wmr_cobs_decode(const uint8_t* in, size_t len, uint8_t* out, size_t out_cap) {
  size_t i = 0;
  size_t o = 0;
  while (i < len) {
    uint8_t code = in[i++];
    uint8_t k;
    if (code == 0u) {
      return WMR_COBS_ERROR;
    }
    for (k = 1; k < code; ++k) {
      if (i >= len || in[i] == 0u || o >= out_cap) {
        return WMR_COBS_ERROR;
      }
      out[o++] = in[i++];
    }
    if (code != 0xFFu && i < len) {
      if (o >= out_cap) {
        return WMR_COBS_ERROR;
      }
      out[o++] = 0;
    }
  }
  return o;
}

uint8_t wmr_link_payload_length(uint8_t id) {
  switch (id) {
    case WMR_MSG_HELLO:
      return WMR_LEN_HELLO;
    case WMR_MSG_HELLO_ACK:
      return WMR_LEN_HELLO_ACK;
    case WMR_MSG_SENSOR_REPORT:
      return WMR_LEN_SENSOR_REPORT;
    case WMR_MSG_SETPOINT:
      return WMR_LEN_SETPOINT;
    case WMR_MSG_SIM_SENSOR:
      return WMR_LEN_SIM_SENSOR;
    case WMR_MSG_BOARD_SETPOINT:
      return WMR_LEN_BOARD_SETPOINT;
    case WMR_MSG_HEARTBEAT:
      return WMR_LEN_HEARTBEAT;
    case WMR_MSG_FAULT:
      return WMR_LEN_FAULT;
    case WMR_MSG_ESTOP:
      return WMR_LEN_ESTOP;
    case WMR_MSG_PARAM_SET:
      return WMR_LEN_PARAM_SET;
    case WMR_MSG_PARAM_ACK:
      return WMR_LEN_PARAM_ACK;
    default:
      return WMR_LEN_UNKNOWN;
  }
}

wmr_link_status wmr_link_validate(const wmr_msg* msg) {
  switch (msg->id) {
    case WMR_MSG_SENSOR_REPORT:
      if (msg->u.sensor_report.adc_linear > WMR_ADC_MAX ||
          msg->u.sensor_report.adc_rotary > WMR_ADC_MAX) {
        return WMR_LINK_ERR_RANGE;
      }
      return WMR_LINK_MSG_READY;
    case WMR_MSG_SIM_SENSOR:
      if (msg->u.sim_sensor.adc_linear > WMR_ADC_MAX ||
          msg->u.sim_sensor.adc_rotary > WMR_ADC_MAX) {
        return WMR_LINK_ERR_RANGE;
      }
      return WMR_LINK_MSG_READY;
    case WMR_MSG_SETPOINT:
      if (msg->u.setpoint.flags & WMR_SETPOINT_RESERVED) {
        return WMR_LINK_ERR_RANGE;
      }
      return WMR_LINK_MSG_READY;
    case WMR_MSG_PARAM_SET:
      if (msg->u.param_set.flags & WMR_PARAM_RESERVED) {
        return WMR_LINK_ERR_RANGE;
      }
      return WMR_LINK_MSG_READY;
    default:
      return wmr_link_payload_length(msg->id) == WMR_LEN_UNKNOWN ? WMR_LINK_ERR_UNKNOWN_ID
                                                                 : WMR_LINK_MSG_READY;
  }
}

/* ---- Little-endian field access ---- */

static void put_u16(uint8_t* p, uint16_t v) {
  p[0] = (uint8_t)(v & 0xFFu);
  p[1] = (uint8_t)(v >> 8);
}

static void put_i16(uint8_t* p, int16_t v) {
  /* Conversion to unsigned is defined modulo 2^16 (two's complement bit pattern). */
  put_u16(p, (uint16_t)v);
}

static void put_u32(uint8_t* p, uint32_t v) {
  put_u16(p, (uint16_t)(v & 0xFFFFu));
  put_u16(p + 2, (uint16_t)(v >> 16));
}

static void put_i32(uint8_t* p, int32_t v) { put_u32(p, (uint32_t)v); }

static uint16_t get_u16(const uint8_t* p) { return (uint16_t)(p[0] | ((uint16_t)p[1] << 8)); }

static int16_t get_i16(const uint8_t* p) {
  uint16_t u = get_u16(p);
  /* Avoids the implementation-defined unsigned-to-signed conversion for u > 32767. */
  if (u < 0x8000u) {
    return (int16_t)u;
  }
  return (int16_t)((int32_t)u - 65536L);
}

static uint32_t get_u32(const uint8_t* p) {
  return (uint32_t)get_u16(p) | ((uint32_t)get_u16(p + 2) << 16);
}

static int32_t get_i32(const uint8_t* p) {
  uint32_t u = get_u32(p);
  /* As get_i16: no implementation-defined conversion for u > INT32_MAX. */
  if (u < 0x80000000ul) {
    return (int32_t)u;
  }
  return (int32_t)(u - 0x80000000ul) - INT32_MAX - 1;
}

static void put_payload(const wmr_msg* m, uint8_t* p) {
  switch (m->id) {
    case WMR_MSG_HELLO:
      p[0] = m->u.hello.role;
      p[1] = m->u.hello.period_ms;
      put_u16(p + 2, m->u.hello.nonce);
      break;
    case WMR_MSG_HELLO_ACK:
      p[0] = m->u.hello_ack.board_id;
      p[1] = m->u.hello_ack.fw_version;
      put_u16(p + 2, m->u.hello_ack.capabilities);
      put_u16(p + 4, m->u.hello_ack.nonce);
      p[6] = m->u.hello_ack.role;
      p[7] = m->u.hello_ack.result;
      break;
    case WMR_MSG_SENSOR_REPORT:
      put_u16(p + 0, m->u.sensor_report.adc_linear);
      put_u16(p + 2, m->u.sensor_report.adc_rotary);
      put_i16(p + 4, m->u.sensor_report.wheel_right_mrad_s);
      put_i16(p + 6, m->u.sensor_report.wheel_left_mrad_s);
      put_u16(p + 8, m->u.sensor_report.torch_length_10um);
      p[10] = m->u.sensor_report.status;
      p[11] = m->u.sensor_report.faults;
      put_u16(p + 12, m->u.sensor_report.cycle);
      break;
    case WMR_MSG_SETPOINT:
      put_i16(p + 0, m->u.setpoint.wheel_right_mrad_s);
      put_i16(p + 2, m->u.setpoint.wheel_left_mrad_s);
      put_i16(p + 4, m->u.setpoint.torch_rate_2um_s);
      p[6] = m->u.setpoint.answers;
      p[7] = m->u.setpoint.flags;
      break;
    case WMR_MSG_SIM_SENSOR:
      put_u16(p + 0, m->u.sim_sensor.adc_linear);
      put_u16(p + 2, m->u.sim_sensor.adc_rotary);
      put_i16(p + 4, m->u.sim_sensor.wheel_right_mrad_s);
      put_i16(p + 6, m->u.sim_sensor.wheel_left_mrad_s);
      put_u16(p + 8, m->u.sim_sensor.torch_length_10um);
      put_i16(p + 10, m->u.sim_sensor.omega_ref_100urad_s);
      break;
    case WMR_MSG_BOARD_SETPOINT:
      put_i16(p + 0, m->u.board_setpoint.wheel_right_mrad_s);
      put_i16(p + 2, m->u.board_setpoint.wheel_left_mrad_s);
      put_i16(p + 4, m->u.board_setpoint.torch_rate_2um_s);
      put_i16(p + 6, m->u.board_setpoint.s1_100um_s);
      put_i16(p + 8, m->u.board_setpoint.s2_mrad_s);
      put_i16(p + 10, m->u.board_setpoint.e1_10um);
      put_i16(p + 12, m->u.board_setpoint.e2_10um);
      put_i16(p + 14, m->u.board_setpoint.e3_100urad);
      p[16] = m->u.board_setpoint.answers;
      p[17] = m->u.board_setpoint.status;
      break;
    case WMR_MSG_HEARTBEAT:
      put_u16(p + 0, m->u.heartbeat.cycle);
      p[2] = m->u.heartbeat.status;
      p[3] = m->u.heartbeat.faults;
      break;
    case WMR_MSG_PARAM_SET:
      put_u16(p + 0, m->u.param_set.request_id);
      put_u32(p + 2, m->u.param_set.apply_seq);
      p[6] = m->u.param_set.param_id;
      p[7] = m->u.param_set.flags;
      put_i32(p + 8, m->u.param_set.value);
      break;
    case WMR_MSG_PARAM_ACK:
      put_u16(p + 0, m->u.param_ack.request_id);
      p[2] = m->u.param_ack.status;
      p[3] = m->u.param_ack.flags;
      put_u32(p + 4, m->u.param_ack.applied_seq);
      p[8] = m->u.param_ack.answers;
      break;
    default: /* WMR_MSG_FAULT, WMR_MSG_ESTOP */
      p[0] = m->u.fault.reason;
      p[1] = m->u.fault.detail;
      put_u16(p + 2, m->u.fault.cycle);
      break;
  }
}

static void get_payload(wmr_msg* m, const uint8_t* p) {
  switch (m->id) {
    case WMR_MSG_HELLO:
      m->u.hello.role = p[0];
      m->u.hello.period_ms = p[1];
      m->u.hello.nonce = get_u16(p + 2);
      break;
    case WMR_MSG_HELLO_ACK:
      m->u.hello_ack.board_id = p[0];
      m->u.hello_ack.fw_version = p[1];
      m->u.hello_ack.capabilities = get_u16(p + 2);
      m->u.hello_ack.nonce = get_u16(p + 4);
      m->u.hello_ack.role = p[6];
      m->u.hello_ack.result = p[7];
      break;
    case WMR_MSG_SENSOR_REPORT:
      m->u.sensor_report.adc_linear = get_u16(p + 0);
      m->u.sensor_report.adc_rotary = get_u16(p + 2);
      m->u.sensor_report.wheel_right_mrad_s = get_i16(p + 4);
      m->u.sensor_report.wheel_left_mrad_s = get_i16(p + 6);
      m->u.sensor_report.torch_length_10um = get_u16(p + 8);
      m->u.sensor_report.status = p[10];
      m->u.sensor_report.faults = p[11];
      m->u.sensor_report.cycle = get_u16(p + 12);
      break;
    case WMR_MSG_SETPOINT:
      m->u.setpoint.wheel_right_mrad_s = get_i16(p + 0);
      m->u.setpoint.wheel_left_mrad_s = get_i16(p + 2);
      m->u.setpoint.torch_rate_2um_s = get_i16(p + 4);
      m->u.setpoint.answers = p[6];
      m->u.setpoint.flags = p[7];
      break;
    case WMR_MSG_SIM_SENSOR:
      m->u.sim_sensor.adc_linear = get_u16(p + 0);
      m->u.sim_sensor.adc_rotary = get_u16(p + 2);
      m->u.sim_sensor.wheel_right_mrad_s = get_i16(p + 4);
      m->u.sim_sensor.wheel_left_mrad_s = get_i16(p + 6);
      m->u.sim_sensor.torch_length_10um = get_u16(p + 8);
      m->u.sim_sensor.omega_ref_100urad_s = get_i16(p + 10);
      break;
    case WMR_MSG_BOARD_SETPOINT:
      m->u.board_setpoint.wheel_right_mrad_s = get_i16(p + 0);
      m->u.board_setpoint.wheel_left_mrad_s = get_i16(p + 2);
      m->u.board_setpoint.torch_rate_2um_s = get_i16(p + 4);
      m->u.board_setpoint.s1_100um_s = get_i16(p + 6);
      m->u.board_setpoint.s2_mrad_s = get_i16(p + 8);
      m->u.board_setpoint.e1_10um = get_i16(p + 10);
      m->u.board_setpoint.e2_10um = get_i16(p + 12);
      m->u.board_setpoint.e3_100urad = get_i16(p + 14);
      m->u.board_setpoint.answers = p[16];
      m->u.board_setpoint.status = p[17];
      break;
    case WMR_MSG_HEARTBEAT:
      m->u.heartbeat.cycle = get_u16(p + 0);
      m->u.heartbeat.status = p[2];
      m->u.heartbeat.faults = p[3];
      break;
    case WMR_MSG_PARAM_SET:
      m->u.param_set.request_id = get_u16(p + 0);
      m->u.param_set.apply_seq = get_u32(p + 2);
      m->u.param_set.param_id = p[6];
      m->u.param_set.flags = p[7];
      m->u.param_set.value = get_i32(p + 8);
      break;
    case WMR_MSG_PARAM_ACK:
      m->u.param_ack.request_id = get_u16(p + 0);
      m->u.param_ack.status = p[2];
      m->u.param_ack.flags = p[3];
      m->u.param_ack.applied_seq = get_u32(p + 4);
      m->u.param_ack.answers = p[8];
      break;
    default: /* WMR_MSG_FAULT, WMR_MSG_ESTOP */
      m->u.fault.reason = p[0];
      m->u.fault.detail = p[1];
      m->u.fault.cycle = get_u16(p + 2);
      break;
  }
}

wmr_link_status wmr_link_encode(const wmr_msg* msg, uint8_t* out, size_t out_cap, size_t* out_len) {
  uint8_t raw[WMR_LINK_MAX_FRAME];
  uint8_t plen;
  uint8_t n;
  uint16_t crc;
  size_t encoded;
  wmr_link_status status = wmr_link_validate(msg);
  *out_len = 0;
  if (status != WMR_LINK_MSG_READY) {
    return status;
  }
  plen = wmr_link_payload_length(msg->id);
  raw[0] = (uint8_t)WMR_LINK_VERSION;
  raw[1] = msg->id;
  raw[2] = msg->seq;
  raw[3] = plen;
  put_payload(msg, raw + WMR_LINK_HEADER_SIZE);
  n = (uint8_t)(WMR_LINK_HEADER_SIZE + plen);
  /* MSB first: the CRC over the whole frame, CRC included, is then 0 (what the receiver
   * checks). */
  crc = wmr_crc16(raw, n);
  raw[n] = (uint8_t)(crc >> 8);
  raw[n + 1u] = (uint8_t)(crc & 0xFFu);
  n = (uint8_t)(n + WMR_LINK_CRC_SIZE);
  if (out_cap < 3u) {
    return WMR_LINK_ERR_BUFFER;
  }
  encoded = wmr_cobs_encode(raw, n, out + 1, out_cap - 2u);
  if (encoded == 0u) {
    return WMR_LINK_ERR_BUFFER;
  }
  out[0] = 0;
  out[encoded + 1u] = 0;
  *out_len = encoded + 2u;
  return WMR_LINK_MSG_READY;
}

void wmr_link_rx_init(wmr_link_rx* rx) {
  memset(rx, 0, sizeof(*rx));
  rx->crc = WMR_CRC16_INIT;
}

static void rx_restart(wmr_link_rx* rx) {
  rx->len = 0;
  rx->remaining = 0;
  rx->flags = 0;
  rx->crc = WMR_CRC16_INIT;
}

/* Validates the complete decoded frame in rx->buf. */
static wmr_link_status rx_finish(wmr_link_rx* rx, wmr_msg* out) {
  wmr_msg msg;
  uint8_t plen;
  wmr_link_status status;
  if (rx->len < WMR_LINK_MIN_FRAME) {
    return WMR_LINK_ERR_LENGTH;
  }
  /* CRC first, so that version and id errors count only frames a sender really built. */
  if (rx->crc != 0u) {
    return WMR_LINK_ERR_CRC;
  }
  if (rx->buf[0] != WMR_LINK_VERSION) {
    rx->last_foreign_version = rx->buf[0];
    return WMR_LINK_ERR_VERSION;
  }
  plen = wmr_link_payload_length(rx->buf[1]);
  if (plen == WMR_LEN_UNKNOWN) {
    return WMR_LINK_ERR_UNKNOWN_ID;
  }
  if (rx->buf[3] != plen || rx->len != WMR_LINK_HEADER_SIZE + plen + WMR_LINK_CRC_SIZE) {
    return WMR_LINK_ERR_LENGTH;
  }
  msg.version = rx->buf[0];
  msg.id = rx->buf[1];
  msg.seq = rx->buf[2];
  get_payload(&msg, rx->buf + WMR_LINK_HEADER_SIZE);
  status = wmr_link_validate(&msg);
  if (status == WMR_LINK_MSG_READY) {
    *out = msg;
  }
  return status;
}

static void rx_count(wmr_link_rx* rx, wmr_link_status status) {
  switch (status) {
    case WMR_LINK_MSG_READY:
      ++rx->counters.frames_ok;
      break;
    case WMR_LINK_ERR_CRC:
      ++rx->counters.crc_errors;
      break;
    case WMR_LINK_ERR_LENGTH:
      ++rx->counters.length_errors;
      break;
    case WMR_LINK_ERR_VERSION:
      ++rx->counters.version_errors;
      break;
    case WMR_LINK_ERR_UNKNOWN_ID:
      ++rx->counters.unknown_id_errors;
      break;
    case WMR_LINK_ERR_COBS:
      ++rx->counters.cobs_errors;
      break;
    case WMR_LINK_ERR_OVERLONG:
      ++rx->counters.overlong_errors;
      break;
    case WMR_LINK_ERR_RANGE:
      ++rx->counters.range_errors;
      break;
    default:
      break;
  }
}

static wmr_link_status rx_append(wmr_link_rx* rx, uint8_t byte) {
  if (rx->len >= WMR_LINK_MAX_FRAME) {
    rx_restart(rx);
    rx->flags = RX_DISCARDING;
    ++rx->counters.overlong_errors;
    return WMR_LINK_ERR_OVERLONG;
  }
  rx->buf[rx->len++] = byte;
  rx->crc = wmr_crc16_update(rx->crc, byte);
  return WMR_LINK_NEED_MORE;
}

wmr_link_status wmr_link_rx_push(wmr_link_rx* rx, uint8_t byte, wmr_msg* out) {
  wmr_link_status status;
  if (rx->flags & RX_DISCARDING) {
    if (byte == 0u) {
      rx_restart(rx);
      return WMR_LINK_NEED_MORE;
    }
    ++rx->counters.discarded_bytes;
    return WMR_LINK_DISCARDED;
  }
  if (byte == 0u) {
    if (!(rx->flags & RX_STARTED)) {
      return WMR_LINK_NEED_MORE; /* empty frame: idle delimiters are allowed */
    }
    /* The implied zero of the last block is not part of the frame: it is dropped here. */
    status = rx->remaining != 0u ? WMR_LINK_ERR_COBS : rx_finish(rx, out);
    rx_restart(rx);
    rx_count(rx, status);
    return status;
  }
  rx->flags |= RX_STARTED;
  if (rx->remaining == 0u) {
    /* A code byte: emit the previous block's implied zero, open a block of byte - 1 bytes. */
    if (rx->flags & RX_PENDING_ZERO) {
      status = rx_append(rx, 0u);
      if (status != WMR_LINK_NEED_MORE) {
        return status;
      }
    }
    rx->remaining = (uint8_t)(byte - 1u);
    if (byte == 0xFFu) {
      rx->flags &= (uint8_t)~RX_PENDING_ZERO;
    } else {
      rx->flags |= RX_PENDING_ZERO;
    }
    return WMR_LINK_NEED_MORE;
  }
  status = rx_append(rx, byte);
  if (status != WMR_LINK_NEED_MORE) {
    return status;
  }
  --rx->remaining;
  return WMR_LINK_NEED_MORE;
}
