// The one rule by which TOML tables are laid over each other: a scene over the file it
// `extends` (sim/scene_io.cpp), a profile over the profile it extends, and a profile's
// overrides over a figure's scene (figures/pipeline/plan.cpp).
#pragma once
#include <toml++/toml.h>

namespace granseg {

// Recursively lays `over` on top of `base`: tables merge, everything else replaces.
inline void merge_into(toml::table& base, const toml::table& over) {
  for (const auto& [key, node] : over) {
    if (auto* sub = node.as_table(); sub && base.get_as<toml::table>(key)) {
      merge_into(*base.get_as<toml::table>(key), *sub);
    } else {
      base.insert_or_assign(key, node);
    }
  }
}

}  // namespace granseg
