/* wmr_board: the main board's session logic and fixed-point control law. See wmr_board.h. */
#include "wmr_board.h"

#include <string.h>

/* ---- Fixed point ------------------------------------------------------------------------- */

static wmr_q24 sat32(int64_t v) {
  if (v > (int64_t)INT32_MAX) return INT32_MAX;
  if (v < (int64_t)INT32_MIN) return INT32_MIN;
  return (wmr_q24)v;
}

wmr_q24 wmr_q24_mul(wmr_q24 a, wmr_q24 b) {
  const int64_t p = (int64_t)a * (int64_t)b;
  /* Round to nearest: add half an LSB, then an arithmetic shift (floor). */
  return sat32((p + ((int64_t)1 << (WMR_Q24_SHIFT - 1))) >> WMR_Q24_SHIFT);
}

wmr_q24 wmr_q24_add(wmr_q24 a, wmr_q24 b) { return sat32((int64_t)a + (int64_t)b); }

static wmr_q24 q24_sub(wmr_q24 a, wmr_q24 b) { return sat32((int64_t)a - (int64_t)b); }

/* pi/2 in Q8.24 */
#define WMR_Q24_HALF_PI ((wmr_q24)26353589)

static wmr_q24 clamp_half_pi(wmr_q24 x) {
  if (x > WMR_Q24_HALF_PI) return WMR_Q24_HALF_PI;
  if (x < -WMR_Q24_HALF_PI) return -WMR_Q24_HALF_PI;
  return x;
}

/* 1/n in Q8.24, rounded. */
#define Q24_INV(n) ((wmr_q24)((WMR_Q24_ONE + (n) / 2) / (n)))

wmr_q24 wmr_q24_sin(wmr_q24 x) {
  /* sin x = x (1 - x^2/6 (1 - x^2/20 (1 - x^2/42))) */
  const wmr_q24 xc = clamp_half_pi(x);
  const wmr_q24 x2 = wmr_q24_mul(xc, xc);
  wmr_q24 t = q24_sub(WMR_Q24_ONE, wmr_q24_mul(x2, Q24_INV(42)));
  t = q24_sub(WMR_Q24_ONE, wmr_q24_mul(wmr_q24_mul(x2, Q24_INV(20)), t));
  t = q24_sub(WMR_Q24_ONE, wmr_q24_mul(wmr_q24_mul(x2, Q24_INV(6)), t));
  return wmr_q24_mul(xc, t);
}

wmr_q24 wmr_q24_one_minus_cos(wmr_q24 x) {
  /* 1 - cos x = x^2/2 (1 - x^2/12 (1 - x^2/30 (1 - x^2/56))) */
  const wmr_q24 xc = clamp_half_pi(x);
  const wmr_q24 x2 = wmr_q24_mul(xc, xc);
  wmr_q24 t = q24_sub(WMR_Q24_ONE, wmr_q24_mul(x2, Q24_INV(56)));
  t = q24_sub(WMR_Q24_ONE, wmr_q24_mul(wmr_q24_mul(x2, Q24_INV(30)), t));
  t = q24_sub(WMR_Q24_ONE, wmr_q24_mul(wmr_q24_mul(x2, Q24_INV(12)), t));
  return wmr_q24_mul(wmr_q24_mul(x2, Q24_INV(2)), t);
}

/* n / d rounded to nearest, ties away from zero; d > 0. */
static int64_t div_round(int64_t n, int64_t d) {
  return n >= 0 ? (n + d / 2) / d : -((-n + d / 2) / d);
}

wmr_q24 wmr_q24_from_scaled(int32_t value, int32_t per_unit) {
  return sat32(div_round((int64_t)value * WMR_Q24_ONE, per_unit));
}

int16_t wmr_q24_to_scaled16(wmr_q24 value, int32_t per_unit) {
  const int64_t v = div_round((int64_t)value * per_unit, WMR_Q24_ONE);
  if (v > INT16_MAX) return INT16_MAX;
  if (v < INT16_MIN) return INT16_MIN;
  return (int16_t)v;
}

/* ---- The control law ----------------------------------------------------------------------- */

/* A/D counts to the pot's value: (2 raw - max) / (2 max) * span = (2 raw - max) * half / max. */
static wmr_q24 dequantise(uint16_t raw, wmr_q24 half_span, uint16_t adc_max) {
  const int64_t centred = 2 * (int64_t)raw - (int64_t)adc_max;
  return sat32(div_round(centred * half_span, (int64_t)adc_max));
}

static wmr_q24 switching(const wmr_law_params* p, wmr_q24 s) {
  if (p->use_sign) return s > 0 ? WMR_Q24_ONE : (s < 0 ? -WMR_Q24_ONE : 0);
  {
    const wmr_q24 q = wmr_q24_mul(s, p->inv_theta);
    if (q > WMR_Q24_ONE) return WMR_Q24_ONE;
    if (q < -WMR_Q24_ONE) return -WMR_Q24_ONE;
    return q;
  }
}

void wmr_law_update(const wmr_law_params* p, const wmr_sim_sensor* in, wmr_law_output* out) {
  /* Inputs in SI, Q8.24. */
  const wmr_q24 zr = wmr_q24_from_scaled(in->wheel_right_mrad_s, 1000);
  const wmr_q24 zl = wmr_q24_from_scaled(in->wheel_left_mrad_s, 1000);
  const wmr_q24 l = wmr_q24_from_scaled((int32_t)in->torch_length_10um, 100000);
  const wmr_q24 omega_r = wmr_q24_from_scaled(in->omega_ref_100urad_s, 10000);

  /* Eq. (40): e1 = -r_s sin e3, e2 = (l_s - l) - r_s (1 - cos e3), e3 from the rotary pot. */
  const wmr_q24 linear = dequantise(in->adc_linear, p->linear_half_span, p->adc_max);
  const wmr_q24 e3 = dequantise(in->adc_rotary, p->angle_half_span, p->adc_max);
  const wmr_q24 sin_e3 = wmr_q24_sin(e3);
  const wmr_q24 cos_e3 = q24_sub(WMR_Q24_ONE, wmr_q24_one_minus_cos(e3));
  const wmr_q24 e1 = -wmr_q24_mul(p->roller_radius, sin_e3);
  const wmr_q24 e2 = q24_sub(linear, wmr_q24_mul(p->roller_radius, wmr_q24_one_minus_cos(e3)));

  /* (14): v = r/2 (z_r + z_l), omega = r/(2b) (z_r - z_l). */
  const wmr_q24 v = wmr_q24_mul(p->r_half, wmr_q24_add(zr, zl));
  const wmr_q24 w = wmr_q24_mul(p->r_half_b, q24_sub(zr, zl));

  /* (37): l-dot = nu_r sin e3 + k22 e2 - e1 omega. */
  const wmr_q24 nu_sin = wmr_q24_mul(p->nu_r, sin_e3);
  const wmr_q24 l_dot = q24_sub(wmr_q24_add(nu_sin, wmr_q24_mul(p->k22, e2)), wmr_q24_mul(e1, w));

  /* (19): e1-dot = -v + (e2 + l) omega + nu_r cos e3; e3-dot = omega_r - omega. */
  const wmr_q24 e2_plus_l = wmr_q24_add(e2, l);
  const wmr_q24 e1d =
      wmr_q24_add(q24_sub(wmr_q24_mul(e2_plus_l, w), v), wmr_q24_mul(p->nu_r, cos_e3));
  const wmr_q24 e3d = q24_sub(omega_r, w);

  /* (33): s1 = e1-dot + k1 e1, s2 = e3-dot + k3 e3. */
  const wmr_q24 s1 = wmr_q24_add(e1d, wmr_q24_mul(p->k1, e1));
  const wmr_q24 s2 = wmr_q24_add(e3d, wmr_q24_mul(p->k3, e3));

  /* (34) as corrected in MODEL.md: u2 = q2 s2 + p2 sw(s2) + k3 e3-dot; omega-dot ~ u2. */
  wmr_q24 u2 = wmr_q24_add(wmr_q24_mul(p->q2, s2), wmr_q24_mul(p->p2, switching(p, s2)));
  u2 = wmr_q24_add(u2, wmr_q24_mul(p->k3, e3d));

  /* u1 = q1 s1 + p1 sw(s1) + (nu_r sin e3 - e1 omega) omega + (e2 + l) omega-dot
   *      - nu_r e3-dot sin e3 + k1 e1-dot */
  wmr_q24 u1 = wmr_q24_add(wmr_q24_mul(p->q1, s1), wmr_q24_mul(p->p1, switching(p, s1)));
  u1 = wmr_q24_add(u1, wmr_q24_mul(q24_sub(nu_sin, wmr_q24_mul(e1, w)), w));
  u1 = wmr_q24_add(u1, wmr_q24_mul(e2_plus_l, u2));
  u1 = q24_sub(u1, wmr_q24_mul(wmr_q24_mul(p->nu_r, e3d), sin_e3));
  u1 = wmr_q24_add(u1, wmr_q24_mul(p->k1, e1d));

  /* Wheel speed set-points z_sp = z + T u period, T = [[1/r, b/r], [1/r, -b/r]]. */
  {
    const wmr_q24 lin = wmr_q24_mul(u1, p->dt_over_r);
    const wmr_q24 ang = wmr_q24_mul(u2, p->b_dt_over_r);
    out->wheel_right_sp = wmr_q24_add(zr, wmr_q24_add(lin, ang));
    out->wheel_left_sp = wmr_q24_add(zl, q24_sub(lin, ang));
  }
  out->torch_rate = l_dot;
  out->s1 = s1;
  out->s2 = s2;
  out->e1 = e1;
  out->e2 = e2;
  out->e3 = e3;
}

void wmr_law_to_wire(const wmr_law_output* out, wmr_board_setpoint* wire) {
  memset(wire, 0, sizeof *wire);
  wire->wheel_right_mrad_s = wmr_q24_to_scaled16(out->wheel_right_sp, 1000);
  wire->wheel_left_mrad_s = wmr_q24_to_scaled16(out->wheel_left_sp, 1000);
  wire->torch_rate_2um_s = wmr_q24_to_scaled16(out->torch_rate, 500000);
  wire->s1_100um_s = wmr_q24_to_scaled16(out->s1, 10000);
  wire->s2_mrad_s = wmr_q24_to_scaled16(out->s2, 1000);
  wire->e1_10um = wmr_q24_to_scaled16(out->e1, 100000);
  wire->e2_10um = wmr_q24_to_scaled16(out->e2, 100000);
  wire->e3_100urad = wmr_q24_to_scaled16(out->e3, 10000);
}

/* ---- The session ---------------------------------------------------------------------------- */

#define HEARTBEAT_CYCLES 10u /* idle HEARTBEAT every 100 ms */

static void stamp(wmr_board* b, wmr_msg* m, uint8_t id) {
  memset(m, 0, sizeof *m);
  m->version = WMR_LINK_VERSION;
  m->id = id;
  m->seq = b->tx_seq;
  b->tx_seq = (uint8_t)(b->tx_seq + 1u);
  if (b->safe && b->since_safe < 255u) b->since_safe = (uint8_t)(b->since_safe + 1u);
}

static void enter_safe(wmr_board* b) {
  if (!b->safe) {
    b->safe = 1u;
    b->since_safe = 0u;
    b->counters.safe_entries++;
  }
  memset(&b->active, 0, sizeof b->active);
}

void wmr_board_init(wmr_board* b, const wmr_board_config* cfg) {
  memset(b, 0, sizeof *b);
  b->cfg = *cfg;
  b->safe = 1u; /* nothing moves before the host has enabled it */
  b->idle_cycles = 255u;
}

uint8_t wmr_board_status(const wmr_board* b) {
  uint8_t s = 0u;
  if (b->role != WMR_ROLE_NONE) s |= WMR_STATUS_HANDSHAKEN;
  if (b->role == WMR_ROLE_CONTROLLER) s |= WMR_STATUS_ROLE_CTRL;
  if (b->safe) {
    s |= WMR_STATUS_SAFE_STATE;
  } else {
    s |= WMR_STATUS_ENABLED;
  }
  if (b->idle_cycles < b->cfg.timeout_cycles) s |= WMR_STATUS_LINK_OK;
  if (b->idle_cycles >= 1u && b->idle_cycles < 255u) s |= WMR_STATUS_STALE_INPUT;
  return s;
}

static uint8_t faults_now(const wmr_board* b, uint8_t hw) {
  uint8_t f = hw;
  if (b->latched) f |= WMR_FAULT_ESTOP;
  if (b->rx_errors) f |= WMR_FAULT_RX_ERRORS;
  return f;
}

/* How many frames ago the board sent frame `seq` (0: the last one). */
static uint8_t frames_ago(const wmr_board* b, uint8_t seq) {
  return (uint8_t)((uint8_t)(b->tx_seq - 1u) - seq);
}

static void on_setpoint(wmr_board* b, const wmr_setpoint* sp) {
  const uint8_t ago = frames_ago(b, sp->answers);
  if (b->role != WMR_ROLE_ROBOT || b->latched || ago >= b->cfg.recent_frames) {
    b->counters.setpoints_refused++;
    return;
  }
  b->idle_cycles = 0u;
  b->counters.setpoints_accepted++;
  if (!(sp->flags & WMR_SETPOINT_ENABLE)) {
    enter_safe(b);
    return;
  }
  if (b->safe) {
    /* Leave the safe state only for set-points computed from a report sent after entering it:
     * the host has seen the safe state before it drives again. */
    if (ago >= b->since_safe) return;
    b->safe = 0u;
  }
  b->active = *sp;
}

/* ---- Live parameters ------------------------------------------------------------------------ */

#define Q24_THETA_MIN ((wmr_q24)(WMR_Q24_ONE / 127)) /* 1/127 rounded down: 1/theta < 128 */
#define Q24_THETA_MAX ((wmr_q24)127 * WMR_Q24_ONE)

uint8_t wmr_board_set_param(wmr_law_params* law, uint8_t param_id, int32_t value) {
  wmr_q24* gain = NULL;
  switch (param_id) {
    case WMR_PARAM_K1:
      gain = &law->k1;
      break;
    case WMR_PARAM_K3:
      gain = &law->k3;
      break;
    case WMR_PARAM_K22:
      gain = &law->k22;
      break;
    case WMR_PARAM_P1:
      gain = &law->p1;
      break;
    case WMR_PARAM_P2:
      gain = &law->p2;
      break;
    case WMR_PARAM_Q1:
      gain = &law->q1;
      break;
    case WMR_PARAM_Q2:
      gain = &law->q2;
      break;
    case WMR_PARAM_THETA:
      if (value < Q24_THETA_MIN || value > Q24_THETA_MAX) return WMR_PARAM_OUT_OF_RANGE;
      /* 1/theta = 2^48 / theta_raw, rounded to nearest (theta_raw > 0). */
      law->inv_theta = (wmr_q24)((((int64_t)1 << (2 * WMR_Q24_SHIFT)) + value / 2) / value);
      return WMR_PARAM_OK;
    case WMR_PARAM_SWITCHING:
      if (value != 0 && value != 1) return WMR_PARAM_OUT_OF_RANGE;
      law->use_sign = (uint8_t)value;
      return WMR_PARAM_OK;
    default:
      return WMR_PARAM_UNKNOWN;
  }
  if (value < 0) return WMR_PARAM_OUT_OF_RANGE;
  *gain = value;
  return WMR_PARAM_OK;
}

static void param_ack(wmr_board* b, uint16_t id, uint8_t status, uint8_t flags, uint32_t seq,
                      uint8_t answers) {
  b->params.ack_pending = 1u;
  b->params.ack.request_id = id;
  b->params.ack.status = status;
  b->params.ack.flags = flags;
  b->params.ack.applied_seq = seq;
  b->params.ack.answers = answers;
}

static void param_refuse(wmr_board* b, uint16_t id, uint8_t status) {
  b->params.staging = 0u;
  if (b->params.staged_id == id) b->params.pending = 0u;
  b->counters.params_refused++;
  param_ack(b, id, status, 0u, 0xFFFFFFFFul, 0u);
}

static void on_param_set(wmr_board* b, const wmr_param_set* ps) {
  wmr_board_params* p = &b->params;
  b->counters.param_sets++;
  if (ps->request_id == 0u) {
    param_refuse(b, 0u, WMR_PARAM_MALFORMED);
    return;
  }
  if (p->last_applied_id != 0u && ps->request_id == p->last_applied_id) {
    /* Sent again (its ACK was lost, or the link with it): acknowledged, not applied twice. The
     * last PARAM_SET of the request answers; the others are dropped. */
    if (!(ps->flags & WMR_PARAM_MORE)) {
      param_ack(b, ps->request_id, WMR_PARAM_OK, WMR_PARAM_ACK_DUPLICATE, p->last_applied_seq,
                p->last_applied_answers);
    }
    return;
  }
  if (b->role != WMR_ROLE_CONTROLLER || b->latched) {
    param_refuse(b, ps->request_id, WMR_PARAM_INVALID);
    return;
  }
  if (p->pending && ps->request_id != p->staged_id) {
    /* One request at a time: the host waits for the ACK of the one before. */
    param_refuse(b, ps->request_id, WMR_PARAM_INVALID);
    return;
  }
  if (p->pending) return; /* a PARAM_SET of the pending request again: already complete */
  if (!p->staging || p->staged_id != ps->request_id) {
    /* A new request: staged on a copy of the constants in force (an unfinished one before it is
     * abandoned: its host has given up on it). */
    p->staging = 1u;
    p->staged_id = ps->request_id;
    p->staged = b->cfg.law;
  }
  {
    const uint8_t status = wmr_board_set_param(&p->staged, ps->param_id, ps->value);
    if (status != WMR_PARAM_OK) {
      param_refuse(b, ps->request_id, status);
      return;
    }
  }
  if (ps->flags & WMR_PARAM_MORE) return;
  p->staging = 0u;
  if (ps->apply_seq != WMR_PARAM_APPLY_NEXT && ps->apply_seq < b->samples) {
    param_refuse(b, ps->request_id, WMR_PARAM_TOO_LATE);
    return;
  }
  p->pending = 1u;
  p->apply_seq = ps->apply_seq;
}

/* Before the update of a SIM_SENSOR (frame `seq`): the pending request, if due, becomes the
 * law's constants, whole. */
static void apply_due_params(wmr_board* b, uint8_t seq) {
  wmr_board_params* p = &b->params;
  if (!p->pending) return;
  if (p->apply_seq != WMR_PARAM_APPLY_NEXT && b->samples < p->apply_seq) return;
  p->pending = 0u;
  b->cfg.law = p->staged;
  p->last_applied_id = p->staged_id;
  p->last_applied_seq = b->samples;
  p->last_applied_answers = seq;
  b->counters.params_applied++;
  param_ack(b, p->staged_id, WMR_PARAM_OK, 0u, b->samples, seq);
}

uint8_t wmr_board_take_param_ack(wmr_board* b, wmr_msg* out) {
  if (!b->params.ack_pending) return 0u;
  b->params.ack_pending = 0u;
  stamp(b, out, WMR_MSG_PARAM_ACK);
  out->u.param_ack = b->params.ack;
  return 1u;
}

uint8_t wmr_board_on_frame(wmr_board* b, const wmr_msg* in, wmr_msg* reply) {
  switch (in->id) {
    case WMR_MSG_HELLO: {
      const wmr_hello* h = &in->u.hello;
      uint8_t result = WMR_HELLO_OK;
      const uint8_t cap = h->role == WMR_ROLE_ROBOT ? WMR_CAP_ROLE_ROBOT : WMR_CAP_ROLE_CONTROLLER;
      if ((b->cfg.roles & cap) == 0u) {
        result = WMR_HELLO_ROLE_UNSUPPORTED;
      } else if (h->period_ms != 10u) {
        result = WMR_HELLO_PERIOD_UNSUPPORTED;
      }
      b->counters.hellos++;
      b->tx_seq = 0u; /* the board's counter restarts with HELLO_ACK */
      b->latched = 0u;
      b->hw_faults = 0u; /* a hardware fault still present latches again at the next cycle */
      b->fault_pending = 0u;
      b->role = result == WMR_HELLO_OK ? h->role : (uint8_t)WMR_ROLE_NONE;
      /* A new session: a request staged or waiting in the old one is dropped (its host sends it
       * again); the constants applied so far stay, and so does the last applied id. */
      b->samples = 0u;
      b->params.staging = 0u;
      b->params.pending = 0u;
      b->params.ack_pending = 0u;
      enter_safe(b);
      b->since_safe = 0u;
      b->idle_cycles = 255u;
      stamp(b, reply, WMR_MSG_HELLO_ACK);
      reply->u.hello_ack.board_id = 0x01u;
      reply->u.hello_ack.fw_version = b->cfg.fw_version;
      reply->u.hello_ack.capabilities =
          (uint16_t)(b->cfg.roles | WMR_CAP_LAW_CONTROLLABLE_TORCH | WMR_CAP_SWITCH_SAT |
                     WMR_CAP_TORCH_SERVO | WMR_CAP_ERRORS_EQ40 |
                     (b->cfg.live_params ? WMR_CAP_PARAM_SET : 0u));
      reply->u.hello_ack.nonce = h->nonce;
      reply->u.hello_ack.role = b->role;
      reply->u.hello_ack.result = result;
      return 1u;
    }
    case WMR_MSG_HEARTBEAT:
      stamp(b, reply, WMR_MSG_HEARTBEAT);
      reply->u.heartbeat.cycle = b->cycle;
      reply->u.heartbeat.status = wmr_board_status(b);
      reply->u.heartbeat.faults = faults_now(b, 0u);
      return 1u;
    case WMR_MSG_SETPOINT:
      on_setpoint(b, &in->u.setpoint);
      return 0u;
    case WMR_MSG_SIM_SENSOR:
      if (b->role != WMR_ROLE_CONTROLLER || b->latched) return 0u;
      b->idle_cycles = 0u;
      b->safe = 0u;
      b->counters.sim_sensors++;
      apply_due_params(b, in->seq); /* the cycle boundary: never inside an update */
      wmr_law_update(&b->cfg.law, &in->u.sim_sensor, &b->last_law);
      if (b->samples < 0xFFFFFFFEul) b->samples++;
      stamp(b, reply, WMR_MSG_BOARD_SETPOINT);
      wmr_law_to_wire(&b->last_law, &reply->u.board_setpoint);
      reply->u.board_setpoint.answers = in->seq;
      reply->u.board_setpoint.status = wmr_board_status(b);
      return 1u;
    case WMR_MSG_ESTOP:
      b->counters.estops++;
      b->latched = 1u;
      enter_safe(b);
      return 0u;
    case WMR_MSG_PARAM_SET:
      if (b->cfg.live_params) on_param_set(b, &in->u.param_set);
      return 0u; /* a board without live parameters ignores it, as an unknown id */
    default:
      return 0u; /* HELLO_ACK, SENSOR_REPORT, BOARD_SETPOINT, FAULT are not for the board */
  }
}

static void raise_fault(wmr_board* b, uint8_t reason, uint8_t detail) {
  b->fault_pending = 1u;
  b->pending.reason = reason;
  b->pending.detail = detail;
  b->pending.cycle = b->cycle;
}

/* Hardware faults newly up in `hw`: the first one (in bit order) latched and reported. */
static void check_hardware(wmr_board* b, uint8_t hw) {
  const uint8_t fresh = (uint8_t)(hw & (uint8_t)~b->hw_faults &
                                  (WMR_FAULT_I2C | WMR_FAULT_ADC | WMR_FAULT_SERVO_RIGHT |
                                   WMR_FAULT_SERVO_LEFT | WMR_FAULT_SERVO_TORCH));
  b->hw_faults = hw;
  if (fresh == 0u) return;
  b->latched = 1u;
  enter_safe(b);
  if (fresh & WMR_FAULT_I2C) {
    raise_fault(b, WMR_REASON_I2C, 0u);
  } else if (fresh & WMR_FAULT_ADC) {
    raise_fault(b, WMR_REASON_ADC, 0u);
  } else {
    raise_fault(b, WMR_REASON_SERVO,
                (fresh & WMR_FAULT_SERVO_RIGHT) ? 1u : ((fresh & WMR_FAULT_SERVO_LEFT) ? 2u : 3u));
  }
}

uint8_t wmr_board_take_fault(wmr_board* b, wmr_msg* out) {
  if (!b->fault_pending) return 0u;
  b->fault_pending = 0u;
  stamp(b, out, WMR_MSG_FAULT);
  out->u.fault = b->pending;
  b->counters.faults++;
  return 1u;
}

uint8_t wmr_board_cycle(wmr_board* b, const wmr_board_inputs* in, wmr_msg* out) {
  b->cycle = (uint16_t)(b->cycle + 1u);
  if (b->idle_cycles < 255u) b->idle_cycles = (uint8_t)(b->idle_cycles + 1u);
  if (b->idle_cycles >= b->cfg.timeout_cycles) {
    if (b->role == WMR_ROLE_ROBOT) {
      /* The watchdog trips: once per silence, from driving (not while already safe). */
      if (!b->safe) raise_fault(b, WMR_REASON_LINK_TIMEOUT, 0u);
      enter_safe(b);
    }
    if (b->role == WMR_ROLE_CONTROLLER) b->safe = 1u; /* the law stops */
  }
  if (b->role == WMR_ROLE_ROBOT && in != NULL) check_hardware(b, in->faults);
  if (b->role == WMR_ROLE_ROBOT && in != NULL) {
    stamp(b, out, WMR_MSG_SENSOR_REPORT);
    out->u.sensor_report.adc_linear = in->adc_linear;
    out->u.sensor_report.adc_rotary = in->adc_rotary;
    out->u.sensor_report.wheel_right_mrad_s = in->wheel_right_mrad_s;
    out->u.sensor_report.wheel_left_mrad_s = in->wheel_left_mrad_s;
    out->u.sensor_report.torch_length_10um = in->torch_length_10um;
    out->u.sensor_report.status = wmr_board_status(b);
    out->u.sensor_report.faults = faults_now(b, in->faults);
    out->u.sensor_report.cycle = b->cycle;
    b->rx_errors = 0u;
    return 1u;
  }
  /* Not reporting cyclically (before HELLO, or the controller role without input). */
  if (b->role == WMR_ROLE_CONTROLLER && b->idle_cycles < b->cfg.timeout_cycles) return 0u;
  if (b->hb_divider > 0u) {
    b->hb_divider = (uint8_t)(b->hb_divider - 1u);
    return 0u;
  }
  b->hb_divider = HEARTBEAT_CYCLES - 1u;
  stamp(b, out, WMR_MSG_HEARTBEAT);
  out->u.heartbeat.cycle = b->cycle;
  out->u.heartbeat.status = wmr_board_status(b);
  out->u.heartbeat.faults = faults_now(b, 0u);
  return 1u;
}
