/* A seatbench controller plug-in: a linear viscous damper F_d = c (zs_dot - zv_dot), the same
 * law as the built-in linear_damper, under the name plugin_linear_damper.
 *
 *   cc -O2 -shared -fPIC -I<seatbench>/include linear_damper_plugin.c -o linear_damper_plugin.so
 *   seatbench run --plugin ./linear_damper_plugin.so --add-controllers plugin_linear_damper
 */
#include <stdio.h>
#include <stdlib.h>

#include "seatbench_plugin.h"

typedef struct {
  double c_n_s_per_m;
} law_state;

static void* create(const char* params_json, const char* model_json, char* error, size_t error_size) {
  (void)model_json; /* the law needs only the measured velocities */
  double c = 0.0;
  if (!seatbench_param_number(params_json, "c_n_s_per_m", &c)) {
    snprintf(error, error_size, "c_n_s_per_m missing from %s", params_json);
    return NULL;
  }
  law_state* s = malloc(sizeof *s);
  if (s == NULL) {
    snprintf(error, error_size, "out of memory");
    return NULL;
  }
  s->c_n_s_per_m = c;
  return s;
}

static int step(void* law, const seatbench_observation* obs, seatbench_command* cmd, char* error,
                size_t error_size) {
  (void)error;
  (void)error_size;
  const law_state* s = law;
  cmd->force_n = s->c_n_s_per_m * (obs->plant[SEATBENCH_SEAT_VEL] - obs->plant[SEATBENCH_BODY_VEL]);
  cmd->eq22_gate = 0; /* c xdot^2 >= 0: always dissipative */
  return 0;
}

static void reset(void* law) { (void)law; /* no state beyond the parameters */ }

static void* clone(const void* law) {
  law_state* copy = malloc(sizeof *copy);
  if (copy != NULL) *copy = *(const law_state*)law;
  return copy;
}

static void destroy(void* law) { free(law); }

static const seatbench_law kLaws[] = {{
    "plugin_linear_damper",
    "linear viscous damper force c xdot, tracked (plug-in example)",
    "{\"c_n_s_per_m\": {\"value\": 1500, \"unit\": \"N*s/m\", \"min\": 0, \"max\": 1e6,"
    " \"doc\": \"viscous damping coefficient\"}}",
    "[{\"key\": \"c_n_s_per_m\", \"min\": 100, \"max\": 20000, \"scale\": \"log\"}]",
    create,
    step,
    reset,
    clone,
    destroy,
}};

int seatbench_plugin_abi_version(void) { return SEATBENCH_PLUGIN_ABI_VERSION; }

const seatbench_law* seatbench_plugin_laws(size_t* count) {
  *count = sizeof kLaws / sizeof kLaws[0];
  return kLaws;
}
