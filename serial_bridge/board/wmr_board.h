/*
 * wmr_board: what the main board's firmware does with the link (plain C99, the board half).
 *
 * The session state machine of PROTOCOL.md section 3 (HELLO, set-point timeouts, the safe state,
 * ESTOP latching, HEARTBEAT) and the controllable-torch law (33), (34), (37) with sat(s/theta)
 * and the error measurement (40) in fixed-point arithmetic (Q8.24 in int32). No heap, no floats,
 * no stdlib beyond <stdint.h> and <string.h>; every function is real-time safe (bounded time).
 *
 * Used by wmr-board-sim (the board emulator); written so that it could be the firmware's core.
 * One exception to the PIC's 8/16-bit budget: the Q8.24 product takes a 64-bit intermediate
 * (wmr_q24_mul); on the PIC that one function would be a 32x32 shift-and-add routine.
 */
#ifndef WMR_BOARD_H
#define WMR_BOARD_H

#include <stdint.h>

#include "wmr_link.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Fixed point ------------------------------------------------------------------------- */

/* Q8.24: value = raw / 2^24; range +-128, resolution 6.0e-8. */
typedef int32_t wmr_q24;
#define WMR_Q24_SHIFT 24
#define WMR_Q24_ONE ((wmr_q24)1 << WMR_Q24_SHIFT)

/* a * b, rounded to nearest, saturated to the int32 range. */
wmr_q24 wmr_q24_mul(wmr_q24 a, wmr_q24 b);
/* a + b saturated. */
wmr_q24 wmr_q24_add(wmr_q24 a, wmr_q24 b);
/* sin x and 1 - cos x by their Taylor polynomials (x clamped to +-pi/2; error < 2e-4 at the
 * ends, < 1e-7 for |x| < 0.5 rad). */
wmr_q24 wmr_q24_sin(wmr_q24 x);
wmr_q24 wmr_q24_one_minus_cos(wmr_q24 x);
/* An integer wire value with LSB 1/per_unit (e.g. per_unit = 1000 for 1e-3 rad/s) as Q8.24. */
wmr_q24 wmr_q24_from_scaled(int32_t value, int32_t per_unit);
/* Q8.24 to an integer with LSB 1/per_unit, rounded (ties away from zero), clamped to int16. */
int16_t wmr_q24_to_scaled16(wmr_q24 value, int32_t per_unit);

/* ---- The control law ----------------------------------------------------------------------- */

/* The law's constants, computed once (the firmware's constant table). All Q8.24. */
typedef struct {
  wmr_q24 k1, k3, k22, p1, p2, q1, q2; /* gains, Section 4.2 */
  wmr_q24 inv_theta;                   /* 1 / boundary layer theta of (38) */
  uint8_t use_sign;                    /* 1: sw(s) = sgn(s); 0: sat(s / theta) */
  wmr_q24 nu_r;                        /* welding speed [m/s] */
  wmr_q24 r_half;                      /* r / 2 [m]: v = r/2 (w_rw + w_lw) */
  wmr_q24 r_half_b;                    /* r / (2 b): omega = r/(2b) (w_rw - w_lw) */
  wmr_q24 dt_over_r;                   /* period / r [s/m]: wheel set-point horizon */
  wmr_q24 b_dt_over_r;                 /* b period / r [s] */
  wmr_q24 roller_radius;               /* r_s [m], Eq. (40) */
  wmr_q24 linear_half_span;            /* half the linear pot's span [m] */
  wmr_q24 angle_half_span;             /* half the rotary pot's span [rad] */
  uint16_t adc_max;                    /* 2^bits - 1, 1023 */
} wmr_law_params;

/* The law's input, as a SIM_SENSOR delivers it (the wire struct). Output in Q8.24, SI units. */
typedef struct {
  wmr_q24 wheel_right_sp, wheel_left_sp; /* wheel speed set-points [rad/s] */
  wmr_q24 torch_rate;                    /* l-dot [m/s], Eq. (37) */
  wmr_q24 s1, s2;                        /* sliding surfaces (33) [m/s], [rad/s] */
  wmr_q24 e1, e2, e3;                    /* errors from the potentiometers, Eq. (40) */
} wmr_law_output;

/* Eq. (40) and the controllable-torch law on one sample. */
void wmr_law_update(const wmr_law_params* p, const wmr_sim_sensor* in, wmr_law_output* out);
/* The output in wire units (rounded, clamped to int16), answers and status left 0. */
void wmr_law_to_wire(const wmr_law_output* out, wmr_board_setpoint* wire);

/* ---- The session ---------------------------------------------------------------------------- */

typedef struct {
  uint8_t roles;          /* WMR_CAP_ROLE_ROBOT and/or WMR_CAP_ROLE_CONTROLLER */
  uint8_t timeout_cycles; /* no valid input for this many cycles: safe state (5) */
  uint8_t recent_frames;  /* a SETPOINT's `answers` must name one of the last N frames (8) */
  uint8_t fw_version;
  uint8_t live_params; /* 1: announce WMR_CAP_PARAM_SET and answer PARAM_SET (controller role) */
  wmr_law_params law;  /* controller role */
} wmr_board_config;

/* What the sensors read this cycle (robot role), in wire units. */
typedef struct {
  uint16_t adc_linear, adc_rotary;
  int16_t wheel_right_mrad_s, wheel_left_mrad_s;
  uint16_t torch_length_10um;
  uint8_t faults; /* WMR_FAULT_* from the hardware */
} wmr_board_inputs;

typedef struct {
  uint32_t setpoints_accepted;
  uint32_t setpoints_refused; /* wrong role, not recent, or while latched */
  uint32_t sim_sensors;
  uint32_t safe_entries;
  uint32_t hellos;
  uint32_t estops;
  uint32_t faults;         /* FAULT frames produced (wmr_board_take_fault) */
  uint32_t param_sets;     /* PARAM_SET frames received */
  uint32_t params_applied; /* requests applied (each once) */
  uint32_t params_refused; /* requests refused (PARAM_ACK with a reason) */
} wmr_board_counters;

/* Live parameters (PARAM_SET, PROTOCOL.md 2): the request being received (its PARAM_SETs are
 * staged on a copy of the law's constants), the one waiting for its sample, the last applied
 * (a PARAM_SET of that request id again is acknowledged, not applied twice). */
typedef struct {
  uint8_t staging;    /* 1: PARAM_SETs of staged_id received, the last one not yet */
  uint8_t pending;    /* 1: the whole request is staged, waiting for apply_seq */
  uint16_t staged_id; /* request id being staged or pending */
  uint32_t apply_seq; /* of the pending request */
  wmr_law_params staged;
  uint16_t last_applied_id;  /* 0: none since power-up */
  uint32_t last_applied_seq; /* the board's sample number it was applied before */
  uint8_t last_applied_answers;
  uint8_t ack_pending; /* 1: a PARAM_ACK waits for wmr_board_take_param_ack */
  wmr_param_ack ack;
} wmr_board_params;

typedef struct {
  wmr_board_config cfg;
  uint8_t role;        /* accepted role, WMR_ROLE_NONE before HELLO */
  uint8_t tx_seq;      /* seq of the next frame sent */
  uint8_t safe;        /* 1: wheels stopped, torch held */
  uint8_t latched;     /* ESTOP / FAULT latched until the next HELLO */
  uint8_t idle_cycles; /* cycles since the last valid cyclic input, saturating at 255 */
  uint8_t since_safe;  /* frames sent since the safe state was entered, saturating */
  uint8_t hb_divider;  /* cycles until the next idle HEARTBEAT */
  uint8_t rx_errors;   /* receive errors since the last report (set by the shell) */
  uint16_t cycle;
  uint8_t fault_pending; /* 1: a FAULT is waiting for wmr_board_take_fault */
  wmr_fault pending;     /* its payload */
  uint8_t hw_faults;     /* the hardware fault bits already reported (robot role) */
  wmr_setpoint active;   /* the set-points applied (robot role); zero in the safe state */
  wmr_law_output last_law;
  uint32_t samples; /* controller role: SIM_SENSORs updated since the HELLO (the sample number) */
  wmr_board_params params;
  wmr_board_counters counters;
} wmr_board;

void wmr_board_init(wmr_board* b, const wmr_board_config* cfg);

/* Handles one valid received frame. Returns 1 and fills *reply if a frame is to be sent
 * (HELLO_ACK, HEARTBEAT answer, BOARD_SETPOINT), else 0. */
uint8_t wmr_board_on_frame(wmr_board* b, const wmr_msg* in, wmr_msg* reply);

/* The 10 ms tick: timeouts, then SENSOR_REPORT (robot role, handshaken) or an idle HEARTBEAT
 * every 10 cycles. `in` may be NULL outside the robot role. Returns 1 and fills *out if a frame
 * is to be sent. */
uint8_t wmr_board_cycle(wmr_board* b, const wmr_board_inputs* in, wmr_msg* out);

/* A FAULT the last cycle produced, sent by the shell after that cycle's frame (PROTOCOL.md
 * section 5 budgets one FAULT on top of a SENSOR_REPORT). Returns 1 and fills *out once per
 * fault, else 0. Produced, robot role:
 *  - reason 2 (link timeout) when the board's own watchdog puts it in the safe state; not
 *    latched: the timeout rule of PROTOCOL.md section 3 governs leaving it;
 *  - reason 4 (I2C), 5 (A/D) or 6 (servo; detail 1 right, 2 left, 3 torch) when a hardware fault
 *    bit of wmr_board_inputs.faults comes up; latched (safe state until the next HELLO). */
uint8_t wmr_board_take_fault(wmr_board* b, wmr_msg* out);

/* A PARAM_ACK to send (controller role, cfg.live_params): a refusal right after the PARAM_SET
 * that caused it, an application right after the BOARD_SETPOINT of the first sample computed
 * with the new constants. Returns 1 and fills *out once per answer, else 0. The shell calls it
 * after every frame it handled (and sends it after that frame's reply). */
uint8_t wmr_board_take_param_ack(wmr_board* b, wmr_msg* out);

/* Checks one live constant in the board's format (PROTOCOL.md 2, "Live parameters") and writes
 * it into *law: WMR_PARAM_OK, WMR_PARAM_UNKNOWN or WMR_PARAM_OUT_OF_RANGE (then *law is left as
 * it was). Gains must be >= 0; theta in [1/127, 127] (its inverse is kept in Q8.24); switching
 * 0 (sat) or 1 (sgn). */
uint8_t wmr_board_set_param(wmr_law_params* law, uint8_t param_id, int32_t value);

/* The status byte as reported now. */
uint8_t wmr_board_status(const wmr_board* b);

#ifdef __cplusplus
}
#endif

#endif /* WMR_BOARD_H */
