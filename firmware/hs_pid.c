#include "hs_pid.h"

/* x / 2^n rounded toward minus infinity, for any sign of x: what an arithmetic shift does,
 * written so that it does not depend on the compiler's choice for negative values. */
static int32_t hs_asr(int32_t x, uint8_t n) {
  return x >= 0 ? (x >> n) : -(int32_t)((uint32_t)(-(x + 1)) >> n) - 1;
}

static int32_t hs_clamp(int32_t x, int32_t lo, int32_t hi) {
  return x < lo ? lo : (x > hi ? hi : x);
}

void hs_pid_reset(hs_pid_state* s) {
  s->started = 0;
  s->y_prev = 0;
  s->v_q8 = 0;
  s->i_q18 = 0;
}

void hs_pid_init(hs_pid_state* s) { hs_pid_reset(s); }

int16_t hs_pid_step(const hs_pid_config* c, hs_pid_state* s, int16_t reference, int16_t measured) {
  const int32_t r = hs_clamp(reference, 0, HS_INPUT_MAX);
  const int32_t y = hs_clamp(measured, 0, HS_INPUT_MAX);
  const int32_t e = r - y;
  const int32_t out_max_q8 = (int32_t)c->out_max * 256;
  int32_t u_q8;
  if (s->started) {
    const int32_t dy = y - s->y_prev;
    const int32_t filtered = (int32_t)c->a_q12 * s->v_q8 + (int32_t)(4096 - c->a_q12) * (dy * 256);
    s->v_q8 = hs_clamp(hs_asr(filtered + 2048, 12), -HS_V_MAX_Q8, HS_V_MAX_Q8); /* rounded */
  }
  s->started = 1;
  s->y_prev = (int16_t)y;
  /* P and D in Q8 output counts; the derivative acts on the measurement, not on the error. */
  u_q8 = (int32_t)c->kp_q8 * e - hs_asr((int32_t)c->kd_q4 * s->v_q8, 4);
  u_q8 = hs_clamp(u_q8, -out_max_q8 * 4, out_max_q8 * 4);
  if (c->ki_q18 != 0) {
    /* Integrate unless the output is saturated and the error would push it further (clamping
     * anti-windup); the integral itself stays within the output range. */
    const int32_t u_now = u_q8 + hs_asr(s->i_q18, 10);
    const int32_t step = (int32_t)c->ki_q18 * e;
    const int pushes_out = (u_now >= out_max_q8 && step > 0) || (u_now <= -out_max_q8 && step < 0);
    if (!pushes_out) {
      /* i + step saturated at +-out_max (Q18) without forming a sum beyond it. */
      const int32_t limit = (int32_t)c->out_max * 262144L;
      if (step > 0) {
        s->i_q18 = s->i_q18 > limit - step ? limit : s->i_q18 + step;
      } else {
        s->i_q18 = s->i_q18 < -limit - step ? -limit : s->i_q18 + step;
      }
    }
    u_q8 += hs_asr(s->i_q18, 10);
  }
  /* Round to the nearest count (halves up), then saturate. */
  return (int16_t)hs_clamp(hs_asr(u_q8 + 128, 8), -c->out_max, c->out_max);
}
