#pragma once
// Every parameter of a growth run in one table (section.key -> field of SimConfig), read from
// TOML (unknown sections/keys rejected, naming the key and line), from `--set section.key=value`
// on the command line, and written back as TOML/JSON (the resolved config recorded in outputs).
//
// Sections and keys (defaults in brackets; units normalised):
//   [mechanics] mu_gray [1], mu_white [1.167], K [5], eps [0.1], rho [0.01], gamma [0.5],
//               a [0 = estimate: (mean + min surface edge)/2; the seed code's 0.01 is not mesh-aware],
//               dt_factor [0.05] (dt = c a sqrt(rho/K)), dt [0 = formula],
//               law ["neo-hookean" | "mooney-rivlin"], mr_beta [0] (Mooney-Rivlin C2/(C1+C2),
//               in [0, 1]; both recorded in the resolved config only for a non-neo-Hookean law)
//   [growth]    enabled [true], alpha0 [0], alpha1 [1.829], H0 [0.042], H1 [0.01],
//               sharpness [10], mode ["tangential" | "isotropic"],
//               regional maps (host/sim/growth_maps.hpp; recorded only when a map is given):
//               alpha_map [""], alpha_map_labels [{}], H_map [""], H_map_labels [{}],
//               map_smoothing_radius [0], map_vertex_order ["input" | "result"],
//               no_growth_mask [""], no_growth_mask_labels [[]], no_growth_mask_threshold [0.5];
//               map paths in a config file are relative to its folder and stored absolute
//   [core]      enabled [true], cx [0.1], sx [0.714], cz [-0.05], r_in [0.5], r_out [0.6]
//   [contact]   enabled [true], hs_factor [0.6], hc_factor [0.2], kc_factor [10],
//               gate_by_core [true], exclude_rest_pairs [true], midplane [false],
//               midplane_auto [true], y_mid [0]
//   [solver]    scatter ["block" | "element" | "atomic" | "thread-buffers" | "serial"],
//               block_size [2048], exact_depth [false], runaway_cells_per_step [0.5],
//               allow_avx512 [true]
// Tallinen 2016's schedule: growth.alpha1 = 1.85, growth.H0 = 0.084, growth.H1 = -0.042.
#include <toml++/toml.h>

#include <string>
#include <vector>

#include "host/sim/simulation.hpp"

namespace cf {

/// Applies a TOML file (throws UsageError naming file, line and key on unknown keys, wrong
/// types or parse errors; IoError when unreadable). Returns the file's text.
std::string apply_toml_config(const std::string& path, SimConfig& cfg);
/// Applies TOML text (source names it in messages).
void apply_toml_text(const std::string& text, const std::string& source, SimConfig& cfg);
/// Applies an already parsed table; top-level sections named in `skip_sections` are left to
/// the caller (the study config holds [study], [mesh], ... beside the model's sections).
void apply_toml_table(const toml::table& root, const std::string& source, SimConfig& cfg,
                      const std::vector<std::string>& skip_sections);
/// Applies one "section.key=value" assignment (throws UsageError naming the key).
void apply_config_assignment(const std::string& assignment, SimConfig& cfg);
/// The resolved configuration, every key, as TOML and as JSON text.
std::string sim_config_to_toml(const SimConfig& cfg);
std::string sim_config_to_json(const SimConfig& cfg);
/// All "section.key" names (for help texts and tests).
std::vector<std::string> sim_config_keys();

}  // namespace cf
