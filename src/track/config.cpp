#include "track/config.h"

#include <yaml-cpp/yaml.h>

#include <span>

#include "common/yaml_fields.h"
#include "common/yaml_reader.h"

namespace pointing::track {

namespace {

// The configurable members of each options struct (common/yaml_fields.h): the reader and the
// writer walk the same table.
template <class S>
using Field = YamlField<S>;

#define POINTING_FIELD(S, m) POINTING_YAML_FIELD(S, m)

std::span<const Field<BodyTrackerOptions>> FieldsOf(const BodyTrackerOptions&) {
  using S = BodyTrackerOptions;
  static const Field<S> fields[] = {
      POINTING_FIELD(S, reference_fps), POINTING_FIELD(S, max_diffusion_scale),
      POINTING_FIELD(S, hand_redetect_interval), POINTING_FIELD(S, seed)};
  return fields;
}

std::span<const Field<detect::DepthOptions>> FieldsOf(const detect::DepthOptions&) {
  using S = detect::DepthOptions;
  static const Field<S> fields[] = {
      POINTING_FIELD(S, block_size),       POINTING_FIELD(S, texture_threshold),
      POINTING_FIELD(S, uniqueness_ratio), POINTING_FIELD(S, prefilter_cap),
      POINTING_FIELD(S, min_depth_m),      POINTING_FIELD(S, max_depth_m),
      POINTING_FIELD(S, coarse_factor),    POINTING_FIELD(S, coarse_block_size),
      POINTING_FIELD(S, match_left_border)};
  return fields;
}

std::span<const Field<detect::PersonSegmenterOptions>> FieldsOf(
    const detect::PersonSegmenterOptions&) {
  using S = detect::PersonSegmenterOptions;
  static const Field<S> fields[] = {
      POINTING_FIELD(S, join_base_m),           POINTING_FIELD(S, join_per_m2),
      POINTING_FIELD(S, min_depth_m),           POINTING_FIELD(S, max_depth_m),
      POINTING_FIELD(S, remove_floor),          POINTING_FIELD(S, floor_point),
      POINTING_FIELD(S, floor_normal),          POINTING_FIELD(S, floor_margin_m),
      POINTING_FIELD(S, min_height_m),          POINTING_FIELD(S, max_height_m),
      POINTING_FIELD(S, min_width_m),           POINTING_FIELD(S, max_width_m),
      POINTING_FIELD(S, min_height_over_width), POINTING_FIELD(S, min_fill),
      POINTING_FIELD(S, max_top_fraction),      POINTING_FIELD(S, min_pixels),
      POINTING_FIELD(S, keep_cut_by_band),      POINTING_FIELD(S, min_cut_top_height_m)};
  return fields;
}

std::span<const Field<detect::FaceDetectorOptions>> FieldsOf(const detect::FaceDetectorOptions&) {
  using S = detect::FaceDetectorOptions;
  static const Field<S> fields[] = {POINTING_FIELD(S, cascade_path),
                                    POINTING_FIELD(S, cascade_name),
                                    POINTING_FIELD(S, search_dirs),
                                    POINTING_FIELD(S, scale_factor),
                                    POINTING_FIELD(S, min_neighbors),
                                    POINTING_FIELD(S, face_width_m),
                                    POINTING_FIELD(S, min_size_factor),
                                    POINTING_FIELD(S, max_size_factor),
                                    POINTING_FIELD(S, upper_fraction),
                                    POINTING_FIELD(S, min_face_px),
                                    POINTING_FIELD(S, fallback_face_height_m),
                                    POINTING_FIELD(S, fallback_top_to_centre_m),
                                    POINTING_FIELD(S, fallback_column_half_width_m)};
  return fields;
}

std::span<const Field<detect::SkinModelOptions>> FieldsOf(const detect::SkinModelOptions&) {
  using S = detect::SkinModelOptions;
  static const Field<S> fields[] = {POINTING_FIELD(S, inner_fraction),
                                    POINTING_FIELD(S, histogram_bins),
                                    POINTING_FIELD(S, mode_fraction),
                                    POINTING_FIELD(S, trim_iterations),
                                    POINTING_FIELD(S, trim_distance),
                                    POINTING_FIELD(S, max_distance),
                                    POINTING_FIELD(S, variance_floor),
                                    POINTING_FIELD(S, covariance_inflation),
                                    POINTING_FIELD(S, min_luma),
                                    POINTING_FIELD(S, max_luma),
                                    POINTING_FIELD(S, face_luma_share),
                                    POINTING_FIELD(S, dark_face_fraction),
                                    POINTING_FIELD(S, dark_face_min_luma),
                                    POINTING_FIELD(S, min_pixels),
                                    POINTING_FIELD(S, luma_slope_min_spread),
                                    POINTING_FIELD(S, luma_line_sigmas)};
  return fields;
}

// remove_floor, floor_point and floor_normal are left out: the tracker gives the hand detector
// the person segmenter's (person.*).
std::span<const Field<detect::HandDetectorOptions>> FieldsOf(const detect::HandDetectorOptions&) {
  using S = detect::HandDetectorOptions;
  static const Field<S> fields[] = {POINTING_FIELD(S, margin_m),
                                    POINTING_FIELD(S, mask_dilation_m),
                                    POINTING_FIELD(S, front_of_person_m),
                                    POINTING_FIELD(S, max_front_blob_area_m2),
                                    POINTING_FIELD(S, split_background_by_depth),
                                    POINTING_FIELD(S, hand_radius_m),
                                    POINTING_FIELD(S, split_min_measured_share),
                                    POINTING_FIELD(S, split_max_reach_m),
                                    POINTING_FIELD(S, split_max_depth_mad_m),
                                    POINTING_FIELD(S, opening_px),
                                    POINTING_FIELD(S, min_blob_area_m2),
                                    POINTING_FIELD(S, face_exclusion_scale),
                                    POINTING_FIELD(S, owned_blob_scale),
                                    POINTING_FIELD(S, median_px),
                                    POINTING_FIELD(S, floor_margin_m),
                                    POINTING_FIELD(S, floor_probe_m),
                                    POINTING_FIELD(S, max_depth_offset_m),
                                    POINTING_FIELD(S, background_search_m),
                                    POINTING_FIELD(S, person_faces_camera)};
  return fields;
}

// seed is left out: BodyTracker derives each filter's seed from BodyTrackerOptions::seed.
std::span<const Field<ParticleFilterOptions>> FieldsOf(const ParticleFilterOptions&) {
  using S = ParticleFilterOptions;
  static const Field<S> fields[] = {
      POINTING_FIELD(S, num_particles), POINTING_FIELD(S, diffusion_sigma_m),
      POINTING_FIELD(S, velocity_gain), POINTING_FIELD(S, constant_velocity_share)};
  return fields;
}

std::span<const Field<LikelihoodOptions>> FieldsOf(const LikelihoodOptions&) {
  using S = LikelihoodOptions;
  static const Field<S> fields[] = {POINTING_FIELD(S, grid),
                                    POINTING_FIELD(S, face_radius_m),
                                    POINTING_FIELD(S, hand_radius_m),
                                    POINTING_FIELD(S, depth_sigma_m),
                                    POINTING_FIELD(S, disparity_sigma_px),
                                    POINTING_FIELD(S, missing_depth_factor),
                                    POINTING_FIELD(S, depth_search_near_m),
                                    POINTING_FIELD(S, depth_search_far_m),
                                    POINTING_FIELD(S, floor)};
  return fields;
}

std::span<const Field<RepulsionOptions>> FieldsOf(const RepulsionOptions&) {
  using S = RepulsionOptions;
  static const Field<S> fields[] = {POINTING_FIELD(S, enabled), POINTING_FIELD(S, face_radius_m),
                                    POINTING_FIELD(S, hand_radius_m)};
  return fields;
}

std::span<const Field<SimilarityOptions>> FieldsOf(const SimilarityOptions&) {
  using S = SimilarityOptions;
  static const Field<S> fields[] = {
      POINTING_FIELD(S, min_similarity), POINTING_FIELD(S, min_confidence),
      POINTING_FIELD(S, raised_confidence_factor), POINTING_FIELD(S, failure_frames)};
  return fields;
}

std::span<const Field<ShoulderOptions>> FieldsOf(const ShoulderOptions&) {
  using S = ShoulderOptions;
  static const Field<S> fields[] = {
      POINTING_FIELD(S, drop_m),           POINTING_FIELD(S, joint_drop_m),
      POINTING_FIELD(S, half_width_m),     POINTING_FIELD(S, min_half_width_m),
      POINTING_FIELD(S, max_half_width_m), POINTING_FIELD(S, depth_offset_m)};
  return fields;
}

std::span<const Field<ElbowOptions>> FieldsOf(const ElbowOptions&) {
  using S = ElbowOptions;
  static const Field<S> fields[] = {POINTING_FIELD(S, enabled),
                                    POINTING_FIELD(S, upper_arm_ratio),
                                    POINTING_FIELD(S, forearm_ratio),
                                    POINTING_FIELD(S, head_height_ratio),
                                    POINTING_FIELD(S, min_elevation_deg),
                                    POINTING_FIELD(S, candidates),
                                    POINTING_FIELD(S, forearm_samples),
                                    POINTING_FIELD(S, forearm_extent),
                                    POINTING_FIELD(S, upper_arm_samples),
                                    POINTING_FIELD(S, upper_arm_start),
                                    POINTING_FIELD(S, arm_radius_m),
                                    POINTING_FIELD(S, depth_sigma_m),
                                    POINTING_FIELD(S, disparity_sigma_px),
                                    POINTING_FIELD(S, neutral_score),
                                    POINTING_FIELD(S, hanging_prior),
                                    POINTING_FIELD(S, depth_search_near_m),
                                    POINTING_FIELD(S, depth_search_far_m)};
  return fields;
}

std::span<const Field<TorsoOptions>> FieldsOf(const TorsoOptions&) {
  using S = TorsoOptions;
  static const Field<S> fields[] = {POINTING_FIELD(S, enabled),
                                    POINTING_FIELD(S, band_height_m),
                                    POINTING_FIELD(S, band_half_width_ratio),
                                    POINTING_FIELD(S, depth_near_m),
                                    POINTING_FIELD(S, depth_far_m),
                                    POINTING_FIELD(S, max_samples),
                                    POINTING_FIELD(S, rounds),
                                    POINTING_FIELD(S, outlier_sigmas),
                                    POINTING_FIELD(S, min_sigma_m),
                                    POINTING_FIELD(S, min_samples),
                                    POINTING_FIELD(S, min_span_m),
                                    POINTING_FIELD(S, max_yaw_deg),
                                    POINTING_FIELD(S, time_constant_s),
                                    POINTING_FIELD(S, max_hold_s)};
  return fields;
}

std::span<const Field<HandRedetectionOptions>> FieldsOf(const HandRedetectionOptions&) {
  using S = HandRedetectionOptions;
  static const Field<S> fields[] = {
      POINTING_FIELD(S, face_half_width_m),
      POINTING_FIELD(S, face_half_height_m),
      POINTING_FIELD(S, face_drop_m),
      POINTING_FIELD(S, max_reach_m),
      POINTING_FIELD(S, max_tracked_reach_m),
      POINTING_FIELD(S, max_behind_face_m),
      POINTING_FIELD(S, continuity_sigma_m),
      POINTING_FIELD(S, continuity_growth_m),
      POINTING_FIELD(S, memory_gate_sigmas),
      POINTING_FIELD(S, memory_frames),
      POINTING_FIELD(S, max_hand_speed_mps),
      POINTING_FIELD(S, confirm_frames),
      POINTING_FIELD(S, own_side_prior),
      POINTING_FIELD(S, other_side_prior),
      POINTING_FIELD(S, min_side_m),
      POINTING_FIELD(S, ambiguity_distance_m),
      POINTING_FIELD(S, steady_hand_m),
      POINTING_FIELD(S, front_of_face_m),
      POINTING_FIELD(S, raised_side_m),
      POINTING_FIELD(S, wrong_side_frames),
      POINTING_FIELD(S, raised_hand_any_side),
      POINTING_FIELD(S, use_person_mask),
      POINTING_FIELD(S, mask_refresh_frames),
      POINTING_FIELD(S, person_memory_frames),
      POINTING_FIELD(S, person_gate_m),
      POINTING_FIELD(S, person_gate_growth_m),
      POINTING_FIELD(S, fallback_min_skin_share),
      POINTING_FIELD(S, fallback_face_front_m),
      POINTING_FIELD(S, fallback_keeps_cascade_skin),
      POINTING_FIELD(S, walking_speed_mps),
      POINTING_FIELD(S, heading_smoothing_s),
  };
  return fields;
}

#undef POINTING_FIELD

// Calls visit(name, section) for every nested struct of `o` (BodyTrackerOptions, const or not),
// in the order of its members.
template <class Options, class Visit>
void ForEachSection(Options& o, Visit&& visit) {
  visit("depth", o.depth);
  visit("person", o.person);
  visit("face", o.face);
  visit("skin", o.skin);
  visit("hands", o.hands);
  visit("face_filter", o.face_filter);
  visit("hand_filter", o.hand_filter);
  visit("likelihood", o.likelihood);
  visit("repulsion", o.repulsion);
  visit("similarity", o.similarity);
  visit("shoulders", o.shoulders);
  visit("elbows", o.elbows);
  visit("torso", o.torso);
  visit("redetection", o.redetection);
}

}  // namespace

BodyTrackerOptions LoadBodyTrackerOptions(const std::filesystem::path& path,
                                          const BodyTrackerOptions& base) {
  return LoadBodyTrackerOptions(LoadYamlFile(path), base);
}

BodyTrackerOptions LoadBodyTrackerOptions(const YamlFile& config, const BodyTrackerOptions& base) {
  BodyTrackerOptions o = base;
  const YamlReader r(config.file);
  const YAML::Node& root = config.root;
  if (root.IsNull()) return o;  // an empty file keeps the defaults
  if (!root.IsMap()) r.Fail("(root)", "expected a mapping, got " + YamlReader::Describe(root));
  YAML::Node tracker;
  for (const auto& kv : root) {
    // Other keys (complex ones included) are other modules' sections.
    if (kv.first.IsScalar() && kv.first.Scalar() == "tracker") tracker = kv.second;
  }
  if (!tracker || tracker.IsNull()) return o;

  YamlReader::Handlers handlers;
  AddFieldHandlers(r, o, FieldsOf(o), &handlers);
  ForEachSection(o, [&](const char* name, auto& section) {
    AddSectionHandler(r, name, section, FieldsOf(section), &handlers);
  });
  r.Map(tracker, "tracker", handlers);

  // The sections that can check themselves do so here, so that a bad value names the file.
  ForEachSection(o, [&](const char* name, const auto& section) {
    if constexpr (requires(std::string * why) { section.IsValid(why); }) {
      std::string why;
      if (!section.IsValid(&why)) r.Fail(std::string("tracker.") + name, why);
    }
  });
  return o;
}

std::string ToYaml(const BodyTrackerOptions& o) {
  YAML::Emitter out;
  out.SetDoublePrecision(15);  // 0.17, not 0.17000000000000001
  out << YAML::BeginMap << YAML::Key << "tracker" << YAML::Value << YAML::BeginMap;
  WriteFields(out, o, FieldsOf(o));
  ForEachSection(o, [&](const char* name, const auto& section) {
    WriteSection(out, name, section, FieldsOf(section));
  });
  out << YAML::EndMap << YAML::EndMap;
  return std::string(out.c_str()) + "\n";
}

}  // namespace pointing::track
