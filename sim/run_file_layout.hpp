// Where things are in a run file (H5MD 1.1 plus our /parameters; docs/output.md): the one list
// of dataset paths that the writer (h5md_writer.cpp, checkpoint_file.cpp), the reader
// (analysis/run_file.cpp) and the figure pipeline share.
#pragma once
#include <string>

namespace granseg::run_layout {

inline constexpr const char* kParticles = "/particles/all";           // the H5MD particles group
inline constexpr const char* kBoxEdges = "/particles/all/box/edges";  // m
inline constexpr const char* kSpecies = "/particles/all/species";     // 0 = c, 1 = p
inline constexpr const char* kRadius = "/particles/all/radius";       // m (our addition)
inline constexpr const char* kMass = "/particles/all/mass";           // kg (our addition)
inline constexpr const char* kPosition = "/particles/all/position";   // time-dependent: step, time, value
inline constexpr const char* kVelocity = "/particles/all/velocity";   // time-dependent: step, time, value
inline constexpr const char* kObservables = "/observables";           // scalar time series
inline constexpr const char* kParameters = "/parameters";             // scene, versions, seed, completeness
inline constexpr const char* kCheckpoint = "/checkpoint";             // in the checkpoint file only

// An H5MD time-dependent element's datasets.
inline std::string step_of(const std::string& element) { return element + "/step"; }
inline std::string time_of(const std::string& element) { return element + "/time"; }
inline std::string value_of(const std::string& element) { return element + "/value"; }
// The scalar series `name` of /observables, e.g. observable("W").
inline std::string observable(const std::string& name) { return std::string(kObservables) + "/" + name; }

}  // namespace granseg::run_layout
