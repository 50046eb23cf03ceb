#include "hmm/model_io.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <string>

#include "common/atomic_file.h"
#include "common/check.h"
#include "common/yaml_reader.h"

namespace pointing::hmm {
namespace {

// ---------------------------------------------------------------- writing

void EmitVector(YAML::Emitter& e, const Eigen::VectorXd& v) {
  e << YAML::Flow << YAML::BeginSeq;
  for (Eigen::Index i = 0; i < v.size(); ++i) e << v(i);
  e << YAML::EndSeq;
}

void EmitMatrix(YAML::Emitter& e, const Eigen::MatrixXd& m) {
  e << YAML::BeginSeq;
  for (Eigen::Index r = 0; r < m.rows(); ++r) EmitVector(e, m.row(r).transpose());
  e << YAML::EndSeq;
}

void EmitMixture(YAML::Emitter& e, const GaussianMixture& g) {
  e << YAML::BeginMap;
  e << YAML::Key << "weights" << YAML::Value;
  EmitVector(e, g.weights());
  e << YAML::Key << "means" << YAML::Value << YAML::BeginSeq;
  for (const auto& m : g.means()) EmitVector(e, m);
  e << YAML::EndSeq;
  e << YAML::Key << "covariances" << YAML::Value << YAML::BeginSeq;
  for (const auto& c : g.covariances()) {
    if (g.covariance_type() == CovarianceType::kDiagonal) {
      EmitVector(e, c.diagonal());
    } else {
      EmitMatrix(e, c);
    }
  }
  e << YAML::EndSeq << YAML::EndMap;
}

const char* TypeName(CovarianceType t) {
  return t == CovarianceType::kDiagonal ? "diagonal" : "full";
}

void EmitHmmBody(YAML::Emitter& e, const Hmm& m) {
  const CovarianceType type = m.emissions()[0].covariance_type();
  e << YAML::Key << "states" << YAML::Value << m.states();
  e << YAML::Key << "dim" << YAML::Value << m.dim();
  e << YAML::Key << "components" << YAML::Value << m.emissions()[0].components();
  e << YAML::Key << "covariance_type" << YAML::Value << TypeName(type);
  e << YAML::Key << "initial" << YAML::Value;
  EmitVector(e, m.initial());
  e << YAML::Key << "transition" << YAML::Value;
  EmitMatrix(e, m.transition());
  e << YAML::Key << "emissions" << YAML::Value << YAML::BeginSeq;
  for (const auto& g : m.emissions()) EmitMixture(e, g);
  e << YAML::EndSeq;
}

void WriteEmitter(const std::filesystem::path& path, const YAML::Emitter& e) {
  if (!e.good()) throw FileError(path.string(), "", "YAML emitter failed: " + e.GetLastError());
  WriteFileAtomically(path, std::string(e.c_str()) + "\n");
}

YAML::Emitter& Begin(YAML::Emitter& e, const char* kind) {
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  e << YAML::Key << "format_version" << YAML::Value << kModelFormatVersion;
  e << YAML::Key << "kind" << YAML::Value << kind;
  return e;
}

// ---------------------------------------------------------------- reading

// The model files' schema on top of the shared YAML reader (common/yaml_reader.h): keys are
// dotted paths ("stage1.emissions[3].weights"), every error a FileError naming the file.
class Reader {
 public:
  explicit Reader(const std::filesystem::path& file) : yaml_(file.string()) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    yaml_.Fail(key, what);
  }

  YAML::Node Root() const {
    YAML::Node n = LoadYamlFile(yaml_.file()).root;
    if (!n.IsMap()) Fail("", "expected a YAML map at the top level");
    return n;
  }

  YAML::Node Get(const YAML::Node& map, const std::string& key, const std::string& path) const {
    if (!map.IsMap()) Fail(path, "expected a map");
    YAML::Node n = map[key];
    if (!n) Fail(Join(path, key), "missing key");
    return n;
  }

  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  static std::string Index(const std::string& path, size_t i) {
    return path + "[" + std::to_string(i) + "]";
  }

  double Double(const YAML::Node& n, const std::string& path) const {
    return yaml_.Finite(n, path);
  }
  int Int(const YAML::Node& n, const std::string& path) const {
    int v = 0;
    yaml_.Read(n, path, &v);
    return v;
  }
  std::string String(const YAML::Node& n, const std::string& path) const {
    return yaml_.Scalar<std::string>(n, path, "a string");
  }
  Eigen::VectorXd Vector(const YAML::Node& n, const std::string& path, int size) const {
    if (!n.IsSequence()) Fail(path, "expected a list of " + std::to_string(size) + " numbers");
    if (static_cast<int>(n.size()) != size)
      Fail(path,
           "expected " + std::to_string(size) + " numbers, found " + std::to_string(n.size()));
    Eigen::VectorXd v(size);
    for (int i = 0; i < size; ++i) v(i) = Double(n[i], Index(path, i));
    return v;
  }
  Eigen::MatrixXd Matrix(const YAML::Node& n, const std::string& path, int rows, int cols) const {
    if (!n.IsSequence() || static_cast<int>(n.size()) != rows)
      Fail(path,
           "expected " + std::to_string(rows) + " rows of " + std::to_string(cols) + " numbers");
    Eigen::MatrixXd m(rows, cols);
    for (int r = 0; r < rows; ++r) m.row(r) = Vector(n[r], Index(path, r), cols).transpose();
    return m;
  }

  void Version(const YAML::Node& root, const std::string& kind) const {
    const int v = Int(Get(root, "format_version", ""), "format_version");
    if (v != kModelFormatVersion)
      Fail("format_version", "unsupported version " + std::to_string(v) + ", expected " +
                                 std::to_string(kModelFormatVersion));
    const std::string k = String(Get(root, "kind", ""), "kind");
    if (k != kind) Fail("kind", "expected '" + kind + "', found '" + k + "'");
  }

  void Distribution(const Eigen::VectorXd& p, const std::string& path) const {
    if ((p.array() < 0).any()) Fail(path, "probabilities must be >= 0");
    if (std::abs(p.sum() - 1.0) > 1e-6)
      Fail(path, "probabilities must sum to 1 (sum is " + std::to_string(p.sum()) + ")");
  }

  GaussianMixture Mixture(const YAML::Node& n, const std::string& path, int components, int dim,
                          CovarianceType type) const {
    const Eigen::VectorXd w = Vector(Get(n, "weights", path), Join(path, "weights"), components);
    Distribution(w, Join(path, "weights"));
    const YAML::Node means = Get(n, "means", path);
    const YAML::Node covs = Get(n, "covariances", path);
    const std::string mp = Join(path, "means"), cp = Join(path, "covariances");
    if (!means.IsSequence() || static_cast<int>(means.size()) != components)
      Fail(mp, "expected " + std::to_string(components) + " means");
    if (!covs.IsSequence() || static_cast<int>(covs.size()) != components)
      Fail(cp, "expected " + std::to_string(components) + " covariances");
    std::vector<Eigen::VectorXd> mu;
    std::vector<Eigen::MatrixXd> sigma;
    for (int c = 0; c < components; ++c) {
      mu.push_back(Vector(means[c], Index(mp, c), dim));
      Eigen::MatrixXd s;
      if (type == CovarianceType::kDiagonal) {
        s = Vector(covs[c], Index(cp, c), dim).asDiagonal();
      } else {
        s = Matrix(covs[c], Index(cp, c), dim, dim);
        if ((s - s.transpose()).cwiseAbs().maxCoeff() > 1e-9 * (1.0 + s.cwiseAbs().maxCoeff()))
          Fail(Index(cp, c), "covariance is not symmetric");
      }
      Eigen::LLT<Eigen::MatrixXd> llt(s);
      if (llt.info() != Eigen::Success ||
          (llt.matrixL().toDenseMatrix().diagonal().array() <= 0).any())
        Fail(Index(cp, c), "covariance is not positive definite");
      sigma.push_back(s);
    }
    try {
      return GaussianMixture(w, mu, sigma, type);
    } catch (const std::invalid_argument& ex) {
      Fail(path, ex.what());
    }
  }

  CovarianceType Type(const YAML::Node& n, const std::string& path) const {
    const std::string t = String(n, path);
    if (t == "full") return CovarianceType::kFull;
    if (t == "diagonal") return CovarianceType::kDiagonal;
    Fail(path, "expected 'full' or 'diagonal', found '" + t + "'");
  }

  Hmm HmmBody(const YAML::Node& n, const std::string& path, int expected_dim = -1) const {
    const int states = Int(Get(n, "states", path), Join(path, "states"));
    const int dim = Int(Get(n, "dim", path), Join(path, "dim"));
    const int comps = Int(Get(n, "components", path), Join(path, "components"));
    if (states < 1) Fail(Join(path, "states"), "expected >= 1");
    if (dim < 1 || dim > kMaxDim) Fail(Join(path, "dim"), "expected 1.." + std::to_string(kMaxDim));
    if (expected_dim > 0 && dim != expected_dim)
      Fail(Join(path, "dim"), "expected " + std::to_string(expected_dim));
    if (comps < 1) Fail(Join(path, "components"), "expected >= 1");
    const CovarianceType type =
        Type(Get(n, "covariance_type", path), Join(path, "covariance_type"));
    const Eigen::VectorXd pi = Vector(Get(n, "initial", path), Join(path, "initial"), states);
    Distribution(pi, Join(path, "initial"));
    const Eigen::MatrixXd a =
        Matrix(Get(n, "transition", path), Join(path, "transition"), states, states);
    for (int i = 0; i < states; ++i)
      Distribution(a.row(i).transpose(), Index(Join(path, "transition"), i));
    const YAML::Node em = Get(n, "emissions", path);
    const std::string ep = Join(path, "emissions");
    if (!em.IsSequence() || static_cast<int>(em.size()) != states)
      Fail(ep, "expected " + std::to_string(states) + " emission mixtures");
    std::vector<GaussianMixture> mixtures;
    for (int j = 0; j < states; ++j)
      mixtures.push_back(Mixture(em[j], Index(ep, j), comps, dim, type));
    return Hmm(pi, a, mixtures);
  }

 private:
  YamlReader yaml_;
};

}  // namespace

const char* SpottingInputName(SpottingInput input) {
  return input == SpottingInput::kPosterior ? "posterior" : "state_mean";
}

const char* SpottingDecisionName(SpottingDecision decision) {
  return decision == SpottingDecision::kNetwork ? "network" : "window";
}

std::optional<SpottingInput> ParseSpottingInput(std::string_view name) {
  for (SpottingInput i : {SpottingInput::kStateMean, SpottingInput::kPosterior})
    if (name == SpottingInputName(i)) return i;
  return std::nullopt;
}

std::optional<SpottingDecision> ParseSpottingDecision(std::string_view name) {
  for (SpottingDecision d : {SpottingDecision::kWindow, SpottingDecision::kNetwork})
    if (name == SpottingDecisionName(d)) return d;
  return std::nullopt;
}

void SaveHmm(const std::filesystem::path& path, const Hmm& model) {
  POINTING_CHECK(model.states() > 0, "cannot save an empty HMM");
  YAML::Emitter e;
  Begin(e, "hmm");
  EmitHmmBody(e, model);
  e << YAML::EndMap;
  WriteEmitter(path, e);
}

Hmm LoadHmm(const std::filesystem::path& path) {
  Reader r(path);
  const YAML::Node root = r.Root();
  r.Version(root, "hmm");
  return r.HmmBody(root, "");
}

void SaveHemisphereModel(const std::filesystem::path& path, const HemisphereModel& model) {
  POINTING_CHECK(model.hmm().states() == model.grid().size(),
                 "cannot save an empty hemisphere model");
  const HemisphereOptions& o = model.options();
  YAML::Emitter e;
  Begin(e, "hemisphere_hmm");
  e << YAML::Key << "observation" << YAML::Value
    << "(hand - shoulder) / arm_length in the arm frame (outward, up, forward)";
  e << YAML::Key << "shoulder_columns" << YAML::Value << model.shoulder_columns();
  e << YAML::Key << "options" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "transition_sigma_deg" << YAML::Value << o.transition_sigma_deg;
  e << YAML::Key << "transition_cutoff_deg" << YAML::Value << o.transition_cutoff_deg;
  e << YAML::Key << "jump_probability" << YAML::Value << o.jump_probability;
  e << YAML::Key << "components" << YAML::Value << o.components;
  e << YAML::Key << "covariance_floor" << YAML::Value << o.covariance_floor;
  e << YAML::Key << "min_samples_per_state" << YAML::Value << o.min_samples_per_state;
  e << YAML::Key << "prior_sigma" << YAML::Value << o.prior_sigma;
  e << YAML::Key << "small_gesture_radius" << YAML::Value << o.small_gesture_radius;
  // Written only when it is not the paper's 1 (files from before it have none).
  if (o.direction_radius != 1.0)
    e << YAML::Key << "direction_radius" << YAML::Value << o.direction_radius;
  e << YAML::EndMap;
  e << YAML::Key << "states" << YAML::Value << YAML::BeginSeq;
  for (int j = 0; j < model.grid().size(); ++j) {
    const HemisphereState& s = model.grid().state(j);
    const GaussianMixture& g = model.hmm().emissions()[j];
    e << YAML::BeginMap;
    e << YAML::Key << "azimuth_deg" << YAML::Value << s.azimuth_deg;
    e << YAML::Key << "elevation_deg" << YAML::Value << s.elevation_deg;
    e << YAML::Key << "direction" << YAML::Value;
    EmitVector(e, s.direction_arm);
    e << YAML::Key << "emission" << YAML::Value;
    EmitMixture(e, g);
    e << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  WriteEmitter(path, e);
}

HemisphereModel LoadHemisphereModel(const std::filesystem::path& path) {
  Reader r(path);
  const YAML::Node root = r.Root();
  r.Version(root, "hemisphere_hmm");
  const YAML::Node on = r.Get(root, "options", "");
  HemisphereOptions o;
  o.transition_sigma_deg =
      r.Double(r.Get(on, "transition_sigma_deg", "options"), "options.transition_sigma_deg");
  o.transition_cutoff_deg =
      r.Double(r.Get(on, "transition_cutoff_deg", "options"), "options.transition_cutoff_deg");
  o.jump_probability =
      r.Double(r.Get(on, "jump_probability", "options"), "options.jump_probability");
  o.components = r.Int(r.Get(on, "components", "options"), "options.components");
  o.covariance_floor =
      r.Double(r.Get(on, "covariance_floor", "options"), "options.covariance_floor");
  o.min_samples_per_state =
      r.Int(r.Get(on, "min_samples_per_state", "options"), "options.min_samples_per_state");
  o.prior_sigma = r.Double(r.Get(on, "prior_sigma", "options"), "options.prior_sigma");
  o.small_gesture_radius =
      r.Double(r.Get(on, "small_gesture_radius", "options"), "options.small_gesture_radius");
  if (on["direction_radius"]) {
    o.direction_radius =
        r.Double(r.Get(on, "direction_radius", "options"), "options.direction_radius");
  }
  // Checked as the model checks them, so a bad value is a FileError naming its key here and not
  // the model's std::invalid_argument.
  if (std::string why, field; !o.IsValid(&why, &field)) r.Fail("options." + field, why);
  const HemisphereGrid grid;
  const YAML::Node states = r.Get(root, "states", "");
  if (!states.IsSequence() || static_cast<int>(states.size()) != grid.size())
    r.Fail("states", "expected " + std::to_string(grid.size()) + " states");
  std::vector<GaussianMixture> emissions;
  for (int j = 0; j < grid.size(); ++j) {
    const std::string p = Reader::Index("states", j);
    const Eigen::VectorXd d =
        r.Vector(r.Get(states[j], "direction", p), Reader::Join(p, "direction"), 3);
    if ((d - grid.state(j).direction_arm).norm() > 1e-6)
      r.Fail(Reader::Join(p, "direction"),
             "does not match the 101-state grid (state order changed?)");
    emissions.push_back(r.Mixture(r.Get(states[j], "emission", p), Reader::Join(p, "emission"),
                                  o.components, 3, CovarianceType::kFull));
  }
  HemisphereModel model(o, std::move(emissions));
  // Optional: files written before it have none, and were trained on rows without shoulders
  // (every model of this project until then).
  if (root["shoulder_columns"]) {
    try {
      model.set_shoulder_columns(root["shoulder_columns"].as<bool>());
    } catch (const YAML::Exception&) {
      r.Fail("shoulder_columns", "expected true or false");
    }
  }
  return model;
}

void SaveSpottingModel(const std::filesystem::path& path, const SpottingModel& model) {
  const SpottingOptions& o = model.options();
  YAML::Emitter e;
  Begin(e, "spotting_hmms");
  e << YAML::Key << "features" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const char* f :
       {"p_outward_m", "p_up_m", "p_forward_m", "v_outward_mps", "v_up_mps", "v_forward_mps"})
    e << f;
  if (o.observed_hand)
    for (const char* f : {"hand_outward_m", "hand_up_m", "hand_forward_m"}) e << f;
  if (o.observed_velocity)
    for (const char* f : {"hand_v_outward_mps", "hand_v_up_mps", "hand_v_forward_mps"}) e << f;
  if (o.observed_extension) e << "hand_extension_m";
  if (o.observed_speed) e << "hand_speed_mps";
  // hand_v_ahead_* is the next frame's velocity, hand_v_ahead<k>_* the k-th frame's.
  for (int k = 1; k <= o.ahead_frames(); ++k) {
    const std::string ahead = k == 1 ? "hand_v_ahead_" : "hand_v_ahead" + std::to_string(k) + "_";
    for (const char* axis : {"outward_mps", "up_mps", "forward_mps"}) e << ahead + axis;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "observed_hand" << YAML::Value << o.observed_hand;
  e << YAML::Key << "observed_velocity" << YAML::Value << o.observed_velocity;
  e << YAML::Key << "observed_extension" << YAML::Value << o.observed_extension;
  e << YAML::Key << "observed_speed" << YAML::Value << o.observed_speed;
  e << YAML::Key << "observed_lookahead" << YAML::Value << o.observed_lookahead;
  if (o.observed_lookahead && o.lookahead_frames != 1)
    e << YAML::Key << "lookahead_frames" << YAML::Value << o.lookahead_frames;
  e << YAML::Key << "class_components" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (int c = 0; c < kPhaseCount; ++c) e << o.components_of(static_cast<Phase>(c));
  e << YAML::EndSeq;
  e << YAML::Key << "log_prior" << YAML::Value << YAML::Flow << YAML::BeginSeq << o.log_prior[0]
    << o.log_prior[1] << o.log_prior[2] << YAML::EndSeq;
  e << YAML::Key << "input" << YAML::Value << SpottingInputName(o.input);
  e << YAML::Key << "model_fps" << YAML::Value << o.model_fps;
  e << YAML::Key << "window_s" << YAML::Value << o.window_s;
  e << YAML::Key << "window_frames" << YAML::Value << o.window_frames();
  e << YAML::Key << "covariance_floor" << YAML::Value << o.covariance_floor;
  e << YAML::Key << "decision" << YAML::Value << SpottingDecisionName(o.decision);
  e << YAML::Key << "network" << YAML::Value << YAML::BeginMap;
  e << YAML::Key << "mean_segment_s" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (double d : o.network.mean_segment_s) e << d;
  e << YAML::EndSeq;
  e << YAML::Key << "switch_probability" << YAML::Value << YAML::BeginSeq;
  for (const auto& row : o.network.switch_probability) {
    e << YAML::Flow << YAML::BeginSeq;
    for (double p : row) e << p;
    e << YAML::EndSeq;
  }
  e << YAML::EndSeq;
  e << YAML::Key << "emission_weight" << YAML::Value << o.network.emission_weight;
  e << YAML::Key << "switch_floor" << YAML::Value << o.network.switch_floor;
  e << YAML::EndMap;
  e << YAML::Key << "classes" << YAML::Value << YAML::BeginMap;
  for (int c = 0; c < kPhaseCount; ++c) {
    e << YAML::Key << std::string(PhaseName(static_cast<Phase>(c))) << YAML::Value
      << YAML::BeginMap;
    EmitHmmBody(e, model.models()[c]);
    e << YAML::EndMap;
  }
  e << YAML::EndMap << YAML::EndMap;
  WriteEmitter(path, e);
}

SpottingModel LoadSpottingModel(const std::filesystem::path& path) {
  Reader r(path);
  const YAML::Node root = r.Root();
  r.Version(root, "spotting_hmms");
  SpottingOptions o;
  const std::string input = r.String(r.Get(root, "input", ""), "input");
  if (const auto i = ParseSpottingInput(input)) {
    o.input = *i;
  } else {
    r.Fail("input", "expected 'state_mean' or 'posterior', found '" + input + "'");
  }
  try {
    o.observed_hand = r.Get(root, "observed_hand", "").as<bool>();
  } catch (const YAML::Exception&) {
    r.Fail("observed_hand", "expected true or false");
  }
  // Optional: files written before it have none and hold 9 (or 6) features.
  o.observed_velocity = false;
  if (root["observed_velocity"]) {
    try {
      o.observed_velocity = root["observed_velocity"].as<bool>();
    } catch (const YAML::Exception&) {
      r.Fail("observed_velocity", "expected true or false");
    }
    if (o.observed_velocity && !o.observed_hand)
      r.Fail("observed_velocity", "needs observed_hand: true");
  }
  // Optional too (files written before them have neither row).
  const auto flag = [&](const char* key) {
    if (!root[key]) return false;
    try {
      return root[key].as<bool>();
    } catch (const YAML::Exception&) {
      r.Fail(key, "expected true or false");
    }
  };
  o.observed_extension = flag("observed_extension");
  if (o.observed_extension && !o.observed_hand)
    r.Fail("observed_extension", "needs observed_hand: true");
  o.observed_speed = flag("observed_speed");
  if (o.observed_speed && !o.observed_velocity)
    r.Fail("observed_speed", "needs observed_velocity: true");
  o.observed_lookahead = flag("observed_lookahead");  // absent before the ninth session
  if (o.observed_lookahead && !o.observed_velocity)
    r.Fail("observed_lookahead", "needs observed_velocity: true");
  if (root["lookahead_frames"]) {  // absent = 1 (written only when it differs)
    if (!o.observed_lookahead) r.Fail("lookahead_frames", "needs observed_lookahead: true");
    o.lookahead_frames = r.Int(root["lookahead_frames"], "lookahead_frames");
    if (o.lookahead_frames < 1 || o.lookahead_frames > SpottingOptions::kMaxLookaheadFrames)
      r.Fail("lookahead_frames",
             "expected 1.." + std::to_string(SpottingOptions::kMaxLookaheadFrames));
  }
  const Eigen::VectorXd prior = r.Vector(r.Get(root, "log_prior", ""), "log_prior", kPhaseCount);
  for (int c = 0; c < kPhaseCount; ++c) o.log_prior[c] = prior(c);
  o.model_fps = r.Double(r.Get(root, "model_fps", ""), "model_fps");
  o.window_s = r.Double(r.Get(root, "window_s", ""), "window_s");
  o.covariance_floor = r.Double(r.Get(root, "covariance_floor", ""), "covariance_floor");
  if (!(o.model_fps > 0)) r.Fail("model_fps", "expected > 0");
  if (!(o.window_s > 0)) r.Fail("window_s", "expected > 0");
  if (!(o.covariance_floor > 0)) r.Fail("covariance_floor", "expected > 0");
  // decision and network are optional (files written before them decide by eq. 6).
  if (root["decision"]) {
    const std::string d = r.String(root["decision"], "decision");
    if (const auto decision = ParseSpottingDecision(d)) {
      o.decision = *decision;
    } else {
      r.Fail("decision", "expected 'window' or 'network', found '" + d + "'");
    }
  }
  if (root["network"]) {
    const YAML::Node net = root["network"];
    const Eigen::VectorXd mean =
        r.Vector(r.Get(net, "mean_segment_s", "network"), "network.mean_segment_s", kPhaseCount);
    const Eigen::MatrixXd sw = r.Matrix(r.Get(net, "switch_probability", "network"),
                                        "network.switch_probability", kPhaseCount, kPhaseCount);
    for (int c = 0; c < kPhaseCount; ++c) {
      if (!(mean(c) > 0)) r.Fail("network.mean_segment_s", "expected durations > 0");
      o.network.mean_segment_s[c] = mean(c);
      for (int d = 0; d < kPhaseCount; ++d) o.network.switch_probability[c][d] = sw(c, d);
      Eigen::VectorXd row = sw.row(c).transpose();
      row(c) = 0.0;
      r.Distribution(row, "network.switch_probability[" + std::to_string(c) + "]");
    }
    o.network.emission_weight =
        r.Double(r.Get(net, "emission_weight", "network"), "network.emission_weight");
    if (!(o.network.emission_weight > 0)) r.Fail("network.emission_weight", "expected > 0");
    o.network.switch_floor =
        r.Double(r.Get(net, "switch_floor", "network"), "network.switch_floor");
    if (!(o.network.switch_floor >= 0 && o.network.switch_floor < 1))
      r.Fail("network.switch_floor", "expected a value in [0, 1)");
  }
  const int frames = r.Int(r.Get(root, "window_frames", ""), "window_frames");
  if (frames != o.window_frames())
    r.Fail("window_frames",
           "expected round(window_s * model_fps) = " + std::to_string(o.window_frames()));
  const YAML::Node classes = r.Get(root, "classes", "");
  std::array<Hmm, kPhaseCount> models;
  for (int c = 0; c < kPhaseCount; ++c) {
    const std::string name(PhaseName(static_cast<Phase>(c)));
    models[c] = r.HmmBody(r.Get(classes, name, "classes"), "classes." + name, o.feature_dim());
  }
  o.states = models[0].states();
  for (int c = 1; c < kPhaseCount; ++c)
    if (models[c].states() != o.states)
      r.Fail("classes." + std::string(PhaseName(static_cast<Phase>(c))) + ".states",
             "expected " + std::to_string(o.states) + " (every class the same)");
  o.components = models[0].emissions()[0].components();
  // Each class's body holds its own components; class_components (optional: files written before
  // it have the same number in every class) must agree with them.
  std::optional<Eigen::VectorXd> listed;
  if (root["class_components"])
    listed = r.Vector(root["class_components"], "class_components", kPhaseCount);
  for (int c = 0; c < kPhaseCount; ++c) {
    const int k = models[c].emissions()[0].components();
    if (listed && (*listed)(c) != k)
      r.Fail("class_components", "entry " + std::to_string(c) + " does not match classes." +
                                     std::string(PhaseName(static_cast<Phase>(c))) +
                                     ".components = " + std::to_string(k));
    o.class_components[c] = k == o.components ? 0 : k;
  }
  o.covariance_type = models[0].emissions()[0].covariance_type();
  return SpottingModel(o, std::move(models));
}

}  // namespace pointing::hmm
