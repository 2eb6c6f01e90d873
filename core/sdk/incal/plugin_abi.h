/* incal plugin ABI, version 2.2.
 *
 * The only thing that crosses a plugin boundary. Plain C: no C++ types, no
 * exceptions, no RTTI. Every plugin shared library is named
 * incal_<kind>_<name>.so (kind "model" or "solver", name as in `name` below)
 * and exports one symbol,
 *
 *     const incal_plugin* incal_plugin_entry(void);
 *
 * The loader reads abi_version and struct_size first and refuses a library
 * whose version differs from INCAL_PLUGIN_ABI_VERSION, naming both versions.
 * It also refuses a library whose declared name differs from its file name,
 * and one whose tables hold NULL where an entry is required (below).
 *
 * Required and optional entries. Every function pointer is required except:
 *   - incal_plugin.option_names: NULL means the plugin takes no options;
 *   - incal_plugin.options_help: NULL means no help text;
 *   - incal_plugin.renamed_options: NULL means no option was renamed;
 *   - incal_model_api.linear_in_parameters: NULL means "not linear";
 *   - incal_model_api.normal_form (minor version 1): NULL means the model
 *     cannot state its correction in the normal form (it cannot be exported);
 *   - incal_solver_api.validate_options: NULL means every value of a declared
 *     key is accepted (the solver checks them itself in solve);
 *   - incal_problem.on_iteration (host side): may be NULL.
 *   name and description must be non-NULL, non-empty strings.
 *
 * Lifetimes of strings. Strings in incal_plugin live as long as the library
 * (the host never unloads one). Strings returned by an instance function
 * (parameter_name, constant_name) stay valid until that instance is
 * destroyed; the host copies them. Error messages are written into the
 * caller's buffer.
 *
 * Reentrancy (models): every function taking a `const void* instance` must be
 * safe to call concurrently from several threads on the same instance.
 * Functions taking `void* instance` (prepare, set_constants, destroy) are
 * called by one thread, with no other call on that instance in flight.
 * Instances are created and destroyed in pairs by the host; the host never
 * unloads a library while an instance from it lives.
 *
 * Reentrancy (solvers and problems): unless the plugin declares
 * INCAL_CONCURRENCY_SERIAL, solve may run on several threads at once with
 * different problems. Within one solve, the problem's residuals,
 * jacobian, normal_equations and station_block callbacks may be called
 * concurrently from several threads (ceres-lm with `threads` > 1 does); the
 * host makes them safe for that. on_iteration is called by one thread at a
 * time.
 *
 * Errors: functions returning int return 0 on success; on failure they write a
 * NUL-terminated message of at most err_len bytes into err.
 */
#ifndef INCAL_PLUGIN_ABI_H_
#define INCAL_PLUGIN_ABI_H_

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define INCAL_PLUGIN_ABI_VERSION 2u
/* Minor versions add entries at the ends of the tables; the host reads an
 * entry only from a plugin that declares the minor version that added it
 * (incal_plugin.abi_minor), so plugins built for 2.0 still load.
 *   2.1: incal_plugin.abi_minor, incal_model_api.normal_form.
 *   2.2: the rate triad (INCAL_TRIAD_RATE, INCAL_GROUP_RATE, and
 *        incal_model_eval's raw_w, out_w, jac_w at its end). The host
 *        evaluates the rate triad only of a plugin built for 2.2 or later. */
#define INCAL_PLUGIN_ABI_MINOR_VERSION 2u
#define INCAL_PLUGIN_ENTRY_SYMBOL "incal_plugin_entry"

#if defined(_WIN32)
#define INCAL_PLUGIN_EXPORT __declspec(dllexport)
#else
#define INCAL_PLUGIN_EXPORT __attribute__((visibility("default")))
#endif

typedef enum { INCAL_PLUGIN_MODEL = 1, INCAL_PLUGIN_SOLVER = 2 } incal_plugin_kind;

/* Triads. A model's outputs: corrected gravity G, corrected field F and
 * (minor version 2) corrected angular rate W, in rad/s in the accelerometer's
 * axes. */
typedef enum { INCAL_TRIAD_GRAVITY = 0, INCAL_TRIAD_MAGNETIC = 1, INCAL_TRIAD_RATE = 2 } incal_triad;
#define INCAL_NUM_TRIADS 3
#define INCAL_TRIAD_BIT(t) (1u << (t))

/* Coefficient groups, used by `model.fixed: [group]`. */
typedef enum {
  INCAL_GROUP_GRAVITY = 0,   /* acts on the accelerometer triad only */
  INCAL_GROUP_MAGNETIC = 1,  /* acts on the magnetometer triad only */
  INCAL_GROUP_ALIGNMENT = 2, /* brings the magnetometer onto the accelerometer */
  INCAL_GROUP_RATE = 3       /* acts on the rate triad (its alignment onto the
                                accelerometer included); minor version 2 */
} incal_group;

/* What a coefficient is, so generic code (the simulator drawing realistic
 * truth, reports) can treat coefficients of any model alike. */
typedef enum {
  INCAL_KIND_SCALE = 0,     /* multiplies a raw reading: nominal = 1/(raw per unit) */
  INCAL_KIND_BIAS = 1,      /* additive, in the corrected unit */
  INCAL_KIND_ANGLE = 2,     /* radians, nominal 0 */
  INCAL_KIND_NONLINEAR = 3, /* higher-order response term, nominal 0 */
  INCAL_KIND_MATRIX = 4,    /* element of a full matrix */
  INCAL_KIND_OTHER = 5
} incal_coefficient_kind;

typedef struct {
  const char* key;
  const char* value; /* YAML scalar text, or a flow sequence such as "[1, 2]" */
} incal_option;

/* ---------------------------------------------------------------- models */

/* One batched evaluation. n stations; for station s:
 *   params + s * params_stride  -> the model's coefficient vector
 *                                  (stride 0: one vector for all stations)
 *   raw_g + 3 s, raw_b + 3 s    -> raw triad readings (NULL if the triad is
 *                                  not used by the model or not requested)
 *   out_g + 3 s, out_b + 3 s    -> corrected vectors (NULL: not requested)
 *   jac_g + 3 s * cols_g        -> d out_g / d params, row-major 3 x cols_g,
 *                                  columns in the order of the triad's column
 *                                  list (see triad_columns); NULL: values only
 *   jac_b likewise with cols_b.
 *   raw_w, out_w, jac_w: the rate triad likewise (minor version 2; a host
 *                        sets them only for a plugin built for 2.2).
 * A triad's output must depend only on that triad's raw readings. */
typedef struct {
  size_t n;
  const double* params;
  size_t params_stride;
  const double* raw_g;
  const double* raw_b;
  double* out_g;
  double* out_b;
  double* jac_g;
  double* jac_b;
  const double* raw_w;
  double* out_w;
  double* jac_w;
} incal_model_eval;

/* The normal form (docs/export.md): every exportable model's correction
 * stated in one shape, so that a program other than incal can apply it.
 * Per triad, with x the raw reading (in tool axes, after the axis mapping):
 *   u_i = sum_{k=0..power} poly[k][i] * x_i^k      per-axis polynomial
 *   v   = matrix * u + bias                          (matrix row-major)
 * then G = v_gravity and F = A * v_magnetic, with A the alignment of the
 * magnetometer onto the accelerometer from the angles q4, q5, q6 (radians),
 *   S = [[0, q4, -q5], [-q4, 0, q6], [q5, -q6, 0]],
 *   A = I (NONE), I + S (SMALL_ANGLE) or exp(S) (EXACT, Rodrigues).
 * Temperature terms are the host's: it states each term's dependence on
 * temperature from the normal forms of the coefficients' blocks. */
#define INCAL_NORMAL_FORM_MAX_POWER 8
typedef struct {
  uint32_t power; /* highest power of the polynomial, 1 .. INCAL_NORMAL_FORM_MAX_POWER */
  double poly[INCAL_NORMAL_FORM_MAX_POWER + 1][3];
  double matrix[9];
  double bias[3];
} incal_normal_form_triad;

typedef enum {
  INCAL_ALIGNMENT_NONE = 0,
  INCAL_ALIGNMENT_SMALL_ANGLE = 1,
  INCAL_ALIGNMENT_EXACT = 2
} incal_alignment_form;

typedef struct {
  incal_normal_form_triad triad[2]; /* gravity, magnetic; unused triads: any. The
                                       rate triad has no normal form yet (2.2). */
  uint32_t alignment_form;          /* incal_alignment_form */
  double alignment[3];              /* q4, q5, q6 */
} incal_normal_form;

typedef struct {
  /* Instance lifecycle. create validates option values (the host has already
   * checked the keys against option_names) and returns NULL on error. */
  void* (*create)(const incal_option* options, size_t n_options, char* err, size_t err_len);
  void (*destroy)(void* instance);

  /* Bit set of INCAL_TRIAD_BIT(...) this model corrects. */
  uint32_t (*triads)(const void* instance);

  /* Coefficients, in the model's order. */
  size_t (*num_parameters)(const void* instance);
  const char* (*parameter_name)(const void* instance, size_t i);
  int (*parameter_group)(const void* instance, size_t i);
  int (*parameter_kind)(const void* instance, size_t i);
  /* The sensor axis a coefficient belongs to: 0, 1, 2 for x, y, z of its
   * group's triad, or -1 when it belongs to no single axis (angles, matrix
   * elements off the diagonal). Stepwise fitting groups coefficients by it. */
  int (*parameter_axis)(const void* instance, size_t i);

  /* Coefficients a triad's output depends on: a list of indices into the
   * parameter vector, ascending. Returns its length; *indices stays valid
   * for the instance's lifetime. */
  size_t (*triad_columns)(const void* instance, int triad, const size_t** indices);

  /* Data-derived constants (e.g. normalisation scales) fixed before a fit and
   * stored with the coefficients. prepare computes them from raw data (NULL
   * pointers for absent triads); set_constants restores them from a file. */
  size_t (*num_constants)(const void* instance);
  const char* (*constant_name)(const void* instance, size_t i);
  int (*prepare)(void* instance, const double* raw_g, const double* raw_b, size_t n, char* err,
                 size_t err_len);
  void (*get_constants)(const void* instance, double* values);
  int (*set_constants)(void* instance, const double* values, char* err, size_t err_len);

  /* Coefficients that make the model a uniform scale per triad:
   * G = scale_g * raw_g, F = scale_b * raw_b. scale 1 is the identity. */
  void (*nominal)(const void* instance, double scale_g, double scale_b, double* params);

  int (*evaluate)(const void* instance, const incal_model_eval* request, char* err,
                  size_t err_len);

  /* Nonzero when the corrected vectors are linear in the coefficients
   * (full-matrix): the host then starts from the linear least-squares
   * solution. */
  int (*linear_in_parameters)(const void* instance);

  /* Minor version 1. The normal form of the correction with coefficients
   * params (num_parameters values, the instance's constants set): exactly
   * the function evaluate computes, to rounding. NULL: no normal form. */
  int (*normal_form)(const void* instance, const double* params, incal_normal_form* out, char* err,
                     size_t err_len);
} incal_model_api;

/* --------------------------------------------------------------- solvers */

/* What a solver sees: x, r(x), J(x) and optional bounds. The objective is
 * cost(x) = 1/2 |r(x)|^2. Callbacks return 0 on success, nonzero when r
 * cannot be evaluated at x (the solver should then shorten its step). */
typedef struct incal_problem {
  void* context;
  size_t num_parameters;
  size_t num_residuals;
  const double* lower; /* num_parameters entries, -inf for none; NULL: no bounds */
  const double* upper;

  /* r: num_residuals. */
  int (*residuals)(void* context, const double* x, double* r);
  /* r and J (row-major num_residuals x num_parameters); r may be NULL. Large:
   * solvers that can work from the normal equations should prefer those. */
  int (*jacobian)(void* context, const double* x, double* r, double* jacobian);
  /* cost = 1/2 |r|^2, jtj = J^T J (full symmetric, row-major), jtr = J^T r,
   * accumulated without storing J. */
  int (*normal_equations)(void* context, const double* x, double* cost, double* jtj,
                          double* jtr);
  /* Called after each accepted iteration; nonzero return asks the solver to
   * stop (status INCAL_SOLVE_NOT_CONVERGED). May be NULL. */
  int (*on_iteration)(void* context, int iteration, double cost);

  /* The residuals split by station, for solvers that want many small
   * residual blocks: stations [first, first + count) give
   * count * residuals_per_station rows, in the order residuals() uses
   * restricted to those stations (group by group), and their Jacobian
   * (row-major, rows x num_parameters). r may be NULL; J may be NULL. */
  size_t num_stations;
  size_t residuals_per_station;
  int (*station_block)(void* context, const double* x, size_t first, size_t count, double* r,
                       double* jacobian);
} incal_problem;

typedef enum {
  INCAL_SOLVE_CONVERGED = 0,
  INCAL_SOLVE_NOT_CONVERGED = 1, /* iteration limit, stopped by callback, no progress */
  INCAL_SOLVE_FAILED = 2         /* singular system, evaluation failure, ... */
} incal_solve_status;

typedef struct {
  int status;
  int iterations;
  double initial_cost;
  double final_cost;
  char message[512]; /* why it stopped, in the solver's own words */
} incal_solve_summary;

typedef struct {
  int supports_bounds;
  /* Validates option values (keys already checked against option_names). */
  int (*validate_options)(const incal_option* options, size_t n_options, char* err,
                          size_t err_len);
  /* Minimises from x (in/out). Returns 0 when a summary was produced, whatever
   * its status; nonzero only for misuse (then err says why). */
  int (*solve)(const incal_problem* problem, const incal_option* options, size_t n_options,
               double* x, incal_solve_summary* summary, char* err, size_t err_len);
} incal_solver_api;

/* ------------------------------------------------------------ the entry */

typedef struct {
  uint32_t abi_version; /* INCAL_PLUGIN_ABI_VERSION the plugin was built with */
  uint32_t struct_size; /* sizeof(incal_plugin) as the plugin saw it */
  uint32_t kind;        /* incal_plugin_kind */
  const char* name;     /* what a config names it by, e.g. "linear21" */
  const char* description;
  const char* const* option_names; /* NULL-terminated list of accepted option keys */
  const char* options_help;        /* one line per option: "key: values (default)" */
  const incal_model_api* model;    /* set when kind == INCAL_PLUGIN_MODEL */
  const incal_solver_api* solver;  /* set when kind == INCAL_PLUGIN_SOLVER */
  uint32_t concurrency;            /* incal_plugin_concurrency */
  /* Options under an earlier name: NULL-terminated pairs "old", "new" (may be
   * NULL). The host accepts an old key with a deprecation warning naming the
   * new one and passes it on under the new name, so the plugin reads only
   * the new names. Added within version 2: the loader also accepts a
   * description without it (struct_size up to concurrency) and then reads
   * no renames. */
  const char* const* renamed_options;
  /* Added in 2.1: the minor version the plugin was built with. A description
   * that ends before it is minor version 0, and the host then reads no entry
   * a later minor version added. */
  uint32_t abi_minor;
} incal_plugin;

typedef const incal_plugin* (*incal_plugin_entry_fn)(void);

/* incal_plugin.concurrency. A plugin built on a library that is not
 * thread-safe (Ipopt's MUMPS) declares SERIAL: the host then never runs two
 * of its instance or solve calls at once, process-wide, and the plugin stays
 * usable from multithreaded hosts (batch, Python). */
typedef enum {
  INCAL_CONCURRENCY_REENTRANT = 0, /* the reentrancy rules above hold */
  INCAL_CONCURRENCY_SERIAL = 1     /* one call at a time, serialised by the host */
} incal_plugin_concurrency;

#ifdef __cplusplus
}
#endif

#endif /* INCAL_PLUGIN_ABI_H_ */
