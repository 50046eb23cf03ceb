// YAML configuration onto BodyTrackerOptions: the `tracker:` section of a config file shared with
// other modules (pointing-robot's --config; the recognizer's keys sit beside it, pipeline/
// config.h). Layout: the top-level scalars, then one mapping per nested struct, keys = the C++
// member names (what each means: the comments in track/body_tracker.h and the headers of the
// structs' modules):
//
//   tracker:
//     reference_fps: 30
//     max_diffusion_scale: 3
//     hand_redetect_interval: 1
//     seed: 1
//     depth: {block_size: 9, ...}              # detect/depth.h
//     person: {floor_point: [0, 1.3, 0], ...}  # detect/person.h
//     face: {search_dirs: [DIR, ...], ...}     # detect/face.h
//     skin: {...}                              # detect/skin.h
//     hands: {...}                             # detect/hands.h
//     face_filter: {...}                       # track/particle_filter.h
//     hand_filter: {...}
//     likelihood, repulsion, similarity, shoulders, redetection: {...}  # track/body_tracker.h
//     elbows: {...}                            # track/elbow.h
//     torso: {enabled: true, ...}              # track/torso.h
//
// `pointing-robot --print-config` prints every key. Not configurable: face_filter.seed and
// hand_filter.seed (BodyTracker derives each filter's seed from `seed`), hands.remove_floor,
// hands.floor_point and hands.floor_normal (the hand detector gets person.*'s).
#pragma once

#include <filesystem>
#include <string>

#include "track/body_tracker.h"

namespace pointing {
struct YamlFile;  // common/yaml_reader.h
}

namespace pointing::track {

/// The `tracker:` mapping of `path` over `base`; every other top-level key is ignored (another
/// module's section), and a file without `tracker:` (or an empty one) gives `base`. Every key
/// inside `tracker:` is optional.
/// @throws pointing::FileError naming the file and the dotted key (e.g.
/// `tracker.torso.band_height_m`) for an unreadable or malformed file ("line L, column C"), an
/// unknown key, a value of the wrong type, or a section that fails its IsValid (`tracker.torso`).
BodyTrackerOptions LoadBodyTrackerOptions(const std::filesystem::path& path,
                                          const BodyTrackerOptions& base = {});

/// The same from a file already parsed (LoadYamlFile), e.g. one shared with the recognizer's
/// loader (pipeline/config.h).
BodyTrackerOptions LoadBodyTrackerOptions(const YamlFile& config,
                                          const BodyTrackerOptions& base = {});

/// The options as a `tracker:` mapping in the layout above; LoadBodyTrackerOptions reads it back
/// unchanged (doubles are written with 15 significant digits).
std::string ToYaml(const BodyTrackerOptions& options);

}  // namespace pointing::track
