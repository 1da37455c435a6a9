/* Plug-ins for the loader's tests, one per PLUGIN_VARIANT: each bad one breaks the contract of
 * include/seatbench_plugin.h in one way; "checks" is a good plug-in whose law rejects some
 * parameters in create(), fails its step on request (fail_at_s), answers a NaN force with a
 * success status on request (nan_at_s), and crashes its process on request: SIGSEGV
 * (crash_at_s) or abort() (abort_at_s). */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>

#include "seatbench_plugin.h"

#define VARIANT_NO_SYMBOL 1
#define VARIANT_ABI 2
#define VARIANT_BUILTIN_NAME 3
#define VARIANT_DUPLICATE 4
#define VARIANT_BAD_JSON 5
#define VARIANT_CHECKS 6

typedef struct {
  double gain;
  double fail_at_s;
  double nan_at_s;
  double crash_at_s;
  double abort_at_s;
} law_state;

static void* create(const char* params_json, const char* model_json, char* error, size_t error_size) {
  law_state s = {0.0, INFINITY, INFINITY, INFINITY, INFINITY};
  double m_s = 0.0;
  if (!seatbench_param_number(model_json, "m_s_kg", &m_s) || !(m_s > 0.0)) {
    snprintf(error, error_size, "no seat mass in the model %s", model_json);
    return NULL;
  }
  if (!seatbench_param_number(params_json, "gain_n_s_per_m", &s.gain)) {
    snprintf(error, error_size, "no gain_n_s_per_m in %s", params_json);
    return NULL;
  }
  if (s.gain > 5000.0) {
    snprintf(error, error_size, "gain_n_s_per_m = %g is above this law's 5000", s.gain);
    return NULL;
  }
  seatbench_param_number(params_json, "fail_at_s", &s.fail_at_s);
  seatbench_param_number(params_json, "nan_at_s", &s.nan_at_s);
  seatbench_param_number(params_json, "crash_at_s", &s.crash_at_s);
  seatbench_param_number(params_json, "abort_at_s", &s.abort_at_s);
  law_state* p = malloc(sizeof *p);
  if (p != NULL) *p = s;
  return p;
}

static int step(void* law, const seatbench_observation* obs, seatbench_command* cmd, char* error,
                size_t error_size) {
  const law_state* s = law;
  if (obs->time_s >= s->crash_at_s) raise(SIGSEGV);
  if (obs->time_s >= s->abort_at_s) abort();
  if (obs->time_s >= s->fail_at_s) {
    snprintf(error, error_size, "asked to fail at %g s", s->fail_at_s);
    return 7;
  }
  cmd->force_n = obs->time_s >= s->nan_at_s ? NAN : s->gain * obs->plant[SEATBENCH_SEAT_VEL];
  return 0;
}

static void reset(void* law) { (void)law; }

static void* clone(const void* law) {
  law_state* copy = malloc(sizeof *copy);
  if (copy != NULL) *copy = *(const law_state*)law;
  return copy;
}

static void destroy(void* law) { free(law); }

#if PLUGIN_VARIANT == VARIANT_BUILTIN_NAME
#define LAW_NAME "linear_damper"
#elif PLUGIN_VARIANT == VARIANT_DUPLICATE
#define LAW_NAME "plugin_linear_damper"
#else
#define LAW_NAME "checked_gain"
#endif

#if PLUGIN_VARIANT == VARIANT_BAD_JSON
#define PARAMS "{\"gain_n_s_per_m\": 1000,}"
#else
#define PARAMS "{\"gain_n_s_per_m\": {\"value\": 1000, \"min\": 0, \"max\": 1e6}, \"fail_at_s\": 1e9, \"nan_at_s\": 1e9, " \
  "\"crash_at_s\": 1e9, \"abort_at_s\": 1e9}"
#endif

static const seatbench_law kLaws[] = {
    {LAW_NAME, "test law", PARAMS, NULL, create, step, reset, clone, destroy},
};

int seatbench_plugin_abi_version(void) {
#if PLUGIN_VARIANT == VARIANT_ABI
  return SEATBENCH_PLUGIN_ABI_VERSION + 98;
#else
  return SEATBENCH_PLUGIN_ABI_VERSION;
#endif
}

#if PLUGIN_VARIANT != VARIANT_NO_SYMBOL
const seatbench_law* seatbench_plugin_laws(size_t* count) {
  *count = sizeof kLaws / sizeof kLaws[0];
  return kLaws;
}
#endif
