/* swicp weight-policy plugin ABI, version 1.
 *
 * This header depends only on the C/C++ standard library so that a plugin can be built without PCL,
 * Eigen or any swicp library. Everything that crosses the shared-library boundary is a plain C type;
 * no C++ object, exception or allocator crosses it. See docs/plugin-abi.md.
 *
 * A plugin exports exactly one symbol, SWICP_WEIGHT_PLUGIN_SYMBOL, a C function returning a pointer to
 * a static descriptor. The host checks abi_version and struct_size before calling anything else.
 */
#ifndef SWICP_WEIGHTING_PLUGIN_API_H
#define SWICP_WEIGHTING_PLUGIN_API_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* The major version is part of the exported symbol name: an incompatible change adds a new symbol,
 * so an old plugin is reported as "ABI mismatch" instead of being called with the wrong layout. */
#define SWICP_WEIGHT_ABI_VERSION 1u
#define SWICP_WEIGHT_PLUGIN_SYMBOL "swicp_weight_plugin_v1"
/* The same name as a C identifier, for plugins that define the entry point themselves. */
#define SWICP_WEIGHT_PLUGIN_ENTRY_NAME swicp_weight_plugin_v1

/* One ICP iteration's correspondences, structure of arrays, all arrays of length `count`
 * (xyz arrays of length 3*count, interleaved x,y,z). Frames and units:
 *  - source_xyz: scan point transformed by the current pose estimate, world frame, metres
 *  - target_xyz, target_normal: matched map point and its unit normal, world frame
 *  - residual: signed point-to-plane residual n^T (T p - q), metres
 *  - squared_distance: |T p - q|^2, square metres
 *  - *_label: raw semantic id (low 16 bits of the dataset's label word); *_probability in [0,1]
 *  - target_observations: frames in which the map point was observed (stability)
 *  - target_planarity: map point's planarity in [0,1] (MapPoint::planarity); MAY BE NULL
 * Every other array is non-NULL whenever count > 0. Arrays are owned by the host and valid only during
 * the compute call; a plugin must not keep pointers into them. Fields are only ever appended: a plugin
 * that reads a field added later checks `struct_size > offsetof(swicp_weight_batch, field)` first. */
typedef struct swicp_weight_batch {
  uint32_t struct_size; /* sizeof(swicp_weight_batch) as the host compiled it */
  uint32_t iteration;   /* 0-based ICP iteration within the frame */
  uint64_t frame;       /* frame index within the sequence */
  size_t count;
  const float* source_xyz;
  const float* target_xyz;
  const float* target_normal;
  const uint32_t* source_label;
  const float* source_probability;
  const uint32_t* target_label;
  const float* target_probability;
  const float* residual;
  const float* squared_distance;
  const uint32_t* target_observations;
  const float* target_planarity; /* optional (NULL when the host has none) */
} swicp_weight_batch;

/* One class of the dataset ontology the host runs with, so plugins resolve names to ids. */
typedef struct swicp_label_info {
  uint32_t id;
  const char* name;     /* e.g. "moving-car" */
  const char* category; /* structure, road, ground, vegetation, vehicle, dynamic, void */
  uint32_t moving;      /* 1 for SemanticKITTI moving-* ids */
} swicp_label_info;

typedef struct swicp_param {
  const char* key;
  const char* value;
} swicp_param;

typedef struct swicp_create_args {
  uint32_t struct_size;
  const char* stage_name; /* the config section's name, for messages */
  const char* ontology;   /* "semantickitti", "rellis3d", ... */
  const swicp_param* params;
  size_t param_count;
  const swicp_label_info* labels;
  size_t label_count;
} swicp_create_args;

/* Parameter documentation a plugin publishes (for --help, validation messages and docs). */
typedef struct swicp_param_doc {
  const char* key;
  const char* default_value;
  const char* range; /* human-readable, e.g. "[0, inf)" or "huber|cauchy|geman_mcclure|tukey" */
  const char* doc;
} swicp_param_doc;

typedef struct swicp_weight_policy swicp_weight_policy; /* opaque, owned by the plugin */

/* One named number describing a policy's state, e.g. an adapted class weight, for frames.csv. */
#define SWICP_REPORT_NAME_SIZE 32u
typedef struct swicp_report_value {
  char name[SWICP_REPORT_NAME_SIZE]; /* NUL-terminated, [a-z0-9_]; the same names in the same order every call */
  double value;
} swicp_report_value;

/* Hosts pass error buffers of at least this many bytes; longer messages are truncated. */
#define SWICP_WEIGHT_ERROR_SIZE 512u

/* Marks the one exported symbol when the plugin is built with hidden visibility. */
#if defined(_WIN32)
#define SWICP_WEIGHT_PLUGIN_EXPORT __declspec(dllexport)
#else
#define SWICP_WEIGHT_PLUGIN_EXPORT __attribute__((visibility("default")))
#endif

/* Return codes */
#define SWICP_OK 0
#define SWICP_ERROR 1

typedef struct swicp_weight_plugin_descriptor {
  uint32_t abi_version;          /* SWICP_WEIGHT_ABI_VERSION */
  uint32_t struct_size;          /* sizeof(swicp_weight_plugin_descriptor) */
  const char* name;              /* plugin name used in configs, e.g. "class_weight" */
  const char* version;           /* the plugin's own version, e.g. "1.0.0" */
  const char* compiler_abi;      /* informational: compiler and standard library that built it */
  const swicp_param_doc* params; /* array of documented parameters */
  size_t param_count;
  /* Returns a new policy or NULL and writes a message (NUL-terminated, at most error_size bytes). */
  swicp_weight_policy* (*create)(const swicp_create_args* args, char* error, size_t error_size);
  void (*destroy)(swicp_weight_policy* policy);
  /* Writes batch->count weights. Must not throw; returns SWICP_OK or SWICP_ERROR with a message.
   * The host never calls compute on one policy object from two threads at once. */
  int (*compute)(swicp_weight_policy* policy, const swicp_weight_batch* batch, float* weights, char* error,
                 size_t error_size);
  /* Appended: read only when struct_size > offsetof(swicp_weight_plugin_descriptor, report). MAY BE NULL.
   * Writes at most `capacity` values describing the policy's state after the frame just registered
   * (an adaptive policy: the weights it applied in that frame) and returns how many it has, even if more
   * than `capacity` (values may be NULL when capacity is 0). Must not throw; never called concurrently
   * with compute on the same policy. */
  size_t (*report)(const swicp_weight_policy* policy, swicp_report_value* values, size_t capacity);
} swicp_weight_plugin_descriptor;

typedef const swicp_weight_plugin_descriptor* (*swicp_weight_plugin_entry)(void);

#ifdef __cplusplus
}
#endif

#endif /* SWICP_WEIGHTING_PLUGIN_API_H */
