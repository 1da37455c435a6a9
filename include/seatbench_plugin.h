/* seatbench_plugin.h — the C interface of a seatbench controller plug-in.
 *
 * A plug-in is a shared library (cc -shared -fPIC -I<seatbench>/include my_law.c -o my_law.so)
 * that exports the two functions at the end of this file. `seatbench run --plugin my_law.so`
 * (and reproduce, tune, robust, list) loads it, and each law it lists is then a controller like
 * any built-in one: named in a matrix, listed, tuned over its declared gains, in the report.
 * The observation and the command mirror seatbench's own (controllers/controller.hpp); SI
 * units, the stroke x = z_s - z_v, the damper force F_d resists it.
 *
 * Versioning: SEATBENCH_PLUGIN_ABI_VERSION changes whenever a struct or a signature here does;
 * seatbench refuses a plug-in built against another version.
 */
#ifndef SEATBENCH_PLUGIN_H
#define SEATBENCH_PLUGIN_H

#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#define SEATBENCH_PLUGIN_ABI_VERSION 1

#ifdef __cplusplus
extern "C" {
#endif

/* indices of plant[] and reference[] */
enum {
  SEATBENCH_SEAT_DISP = 0, /* z_s (m) */
  SEATBENCH_SEAT_VEL = 1,  /* zs_dot (m/s) */
  SEATBENCH_BODY_DISP = 2, /* z_v (m) */
  SEATBENCH_BODY_VEL = 3,  /* zv_dot (m/s) */
  SEATBENCH_TYRE_DISP = 4, /* z_t (m) */
  SEATBENCH_TYRE_VEL = 5   /* zt_dot (m/s) */
};

/* what a law sees at one control sample */
typedef struct seatbench_observation {
  double time_s;
  double dt_s;                  /* control period */
  double plant[6];              /* the measured plant state */
  double reference[6];          /* the skyhook reference model's state (eq. 8, docs/model.md §4) */
  double c_sh_n_s_per_m;        /* the reference's skyhook coefficient now (eq. 9) */
  double e1_m_s;                /* integral of (z_s - z_rs) dt (eq. 11) */
  double stroke_accel_m_per_s2; /* stroke acceleration at the previous sample */
  double seat_accel_m_per_s2;   /* seat acceleration at the previous sample */
} seatbench_observation;

/* what a law commands; seatbench sets the defaults below before each step */
typedef struct seatbench_command {
  int force_based;        /* 1 (default): force_n is the demanded damper force, tracked through the
                             actuation layer (gate, inverse model, saturation); 0: voltage_v */
  double force_n;         /* default 0 */
  double voltage_v;       /* default 0 */
  int eq22_gate;          /* 1 (default): the paper's skyhook gate (eq. 22) applies to the force;
                             0 for a law that keeps its force dissipative itself */
  double sliding_surface; /* for the report; default NaN (the law has none) */
} seatbench_command;

/* one law of a plug-in */
typedef struct seatbench_law {
  const char* name;        /* snake_case, unique among every registered law */
  const char* description; /* one line, or NULL */
  /* the parameters as a JSON object: name -> default (a number, true/false or a string), or
     name -> {"value": default, "unit": "N*s/m", "doc": "...", "provenance": "Assumed",
     "min": 0, "max": 1e5}; NULL or "{}" for none. seatbench rejects unknown names, wrong types
     and numbers outside [min, max] before create() sees them. */
  const char* parameters_json;
  /* the gains `seatbench tune` searches, a JSON array of {"key": "c_n_s_per_m", "min": 100,
     "max": 20000, "scale": "log" or "linear"} over numeric parameters; NULL for none */
  const char* tunable_json;
  /* a new law from its parameters (a flat JSON object of every declared name, read values with
     seatbench_param_number) and the control model (the plant parameters, a flat JSON object:
     "m_s_kg", "k_s_n_per_m", ...). Returns NULL to reject them, with a message in `error`
     (at most error_size bytes, NUL-terminated). */
  void* (*create)(const char* params_json, const char* model_json, char* error, size_t error_size);
  /* one control sample: writes *cmd; returns 0, or non-zero with a message in `error` to stop
     the run (seatbench reports it and exits 2) */
  int (*step)(void* law, const seatbench_observation* obs, seatbench_command* cmd, char* error,
              size_t error_size);
  void (*reset)(void* law);         /* back to the state right after create() */
  void* (*clone)(const void* law);  /* an independent copy with the same state; NULL: out of memory */
  void (*destroy)(void* law);
} seatbench_law;

/* the two exported functions: SEATBENCH_PLUGIN_ABI_VERSION, and the plug-in's laws (an array
   of *count entries that lives as long as the library) */
int seatbench_plugin_abi_version(void);
const seatbench_law* seatbench_plugin_laws(size_t* count);

/* reads the number `key` of the flat JSON object seatbench passes to create(): 1 and *value
   set when found, else 0. seatbench writes every number so that strtod reads it back exactly. */
static inline int seatbench_param_number(const char* json, const char* key, double* value) {
  const size_t n = strlen(key);
  for (const char* p = json ? strchr(json, '"') : NULL; p != NULL; p = strchr(p + 1, '"')) {
    if (strncmp(p + 1, key, n) != 0 || p[n + 1] != '"') continue;
    const char* q = p + n + 2;
    while (*q == ' ') ++q;
    if (*q != ':') continue; /* a string value that reads like the key */
    ++q;
    while (*q == ' ') ++q;
    char* end = NULL;
    const double v = strtod(q, &end);
    if (end == q) return 0;
    *value = v;
    return 1;
  }
  return 0;
}

#ifdef __cplusplus
}
#endif

#endif /* SEATBENCH_PLUGIN_H */
