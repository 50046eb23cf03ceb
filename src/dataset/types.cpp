#include "dataset/types.h"

#include <algorithm>
#include <array>
#include <set>

namespace pointing::dataset {

namespace {
constexpr std::array<std::string_view, 3> kPhaseNames = {"non_gesture", "move_to", "point_to"};
constexpr std::array<std::string_view, 4> kTaskNames = {"none", "target_selection",
                                                        "robot_guidance", "virtual_mouse"};
constexpr std::array<std::string_view, 3> kHandNames = {"none", "left", "right"};
constexpr std::array<std::string_view, 3> kScaleNames = {"none", "large", "small"};

template <typename Enum, std::size_t N>
std::optional<Enum> ParseName(const std::array<std::string_view, N>& names, std::string_view name) {
  for (std::size_t i = 0; i < N; ++i) {
    if (names[i] == name) return static_cast<Enum>(i);
  }
  return std::nullopt;
}
}  // namespace

std::string_view ToString(Phase phase) { return kPhaseNames.at(static_cast<std::size_t>(phase)); }
std::string_view ToString(Task task) { return kTaskNames.at(static_cast<std::size_t>(task)); }
std::string_view ToString(Hand hand) { return kHandNames.at(static_cast<std::size_t>(hand)); }
std::string_view ToString(Scale scale) { return kScaleNames.at(static_cast<std::size_t>(scale)); }

std::optional<Phase> ParsePhase(std::string_view name) {
  return ParseName<Phase>(kPhaseNames, name);
}
std::optional<Task> ParseTask(std::string_view name) { return ParseName<Task>(kTaskNames, name); }
std::optional<Hand> ParseHand(std::string_view name) { return ParseName<Hand>(kHandNames, name); }
std::optional<Scale> ParseScale(std::string_view name) {
  return ParseName<Scale>(kScaleNames, name);
}

const SceneObject* Scene::Find(std::string_view id) const {
  for (const auto& object : objects) {
    if (object.id == id) return &object;
  }
  return nullptr;
}

std::vector<std::string> Dataset::Subjects() const {
  std::set<std::string> names;
  for (const auto& take : takes) names.insert(take.subject);
  return {names.begin(), names.end()};
}

}  // namespace pointing::dataset
