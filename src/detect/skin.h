// Skin colour model built from the face region (paper section 3.1): a chroma histogram of the
// face pixels in the manner of Jones and Rehg [20], whose dominant mode gives a Gaussian in
// (Cr, Cb); a pixel's similarity is its Mahalanobis distance to it. Classification is a lookup
// table over (Cr, Cb), so a frame costs one pass over the pixels asked for.
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace pointing::detect {

struct SkinModelOptions {
  /// Central share of the face box used (the box corners hold hair and background).
  double inner_fraction = 0.6;
  /// Histogram bins per chroma axis (Jones and Rehg used 32 per RGB channel).
  int histogram_bins = 32;
  /// Bins below this share of the histogram peak are dropped before the fit (eyes, brows,
  /// hair, background in the box).
  double mode_fraction = 0.05;
  /// Re-fit with the pixels within this Mahalanobis distance, iterations and distance.
  int trim_iterations = 2;
  double trim_distance = 2.5;
  /// A pixel is skin when its Mahalanobis distance is at most this (sigma units).
  double max_distance = 3.0;
  /// Chroma variance floor, (8-bit chroma units)^2: a flat-lit face gives a too-tight model.
  double variance_floor = 4.0;
  /// The fitted covariance is multiplied by this: hands are lit and shaded unlike the face.
  double covariance_inflation = 2.0;
  /// Pixels darker or brighter than this luma carry no reliable chroma and are non-skin.
  int min_luma = 35;
  int max_luma = 250;
  /// A dark face, more than `dark_face_fraction` of its inner box below min_luma (a dark-skinned
  /// face in dim light), lowers the floor to `face_luma_share` x the box's median luma, but not
  /// below `dark_face_min_luma` (there the chroma is quantisation noise). 0: min_luma always.
  /// Half the box: a lighter face with a shaded part keeps min_luma (docs/tracking.md).
  double face_luma_share = 0.5;
  double dark_face_fraction = 0.5;
  int dark_face_min_luma = 15;
  /// Fewer usable face pixels than this -> no model.
  int min_pixels = 40;
  /// Skin's chroma moves with its brightness (shading darkens it towards lower Cr and higher Cb;
  /// Hsu, Abdel-Mottaleb and Jain, IEEE PAMI 24(5), 2002, Sec. 2.2: the skin cluster in YCbCr
  /// depends on Y): the model's mean is fitted as a line in luma, Cr and Cb each a + b (Y - Y0)
  /// with Y0 the face's mean luma, and a pixel's distance is taken from the mean at its own luma.
  /// The slope is fitted only when the face's luma has at least this standard deviation (8-bit
  /// units), else it is 0 (the constant mean); <= 0 = never (the constant mean of Jones-Rehg).
  double luma_slope_min_spread = 4.0;
  /// The line is followed within this many standard deviations of the face's luma around Y0;
  /// beyond, the mean stays at the line's end (the line is fitted to the face's pixels only).
  /// <= 0 = no limit.
  double luma_line_sigmas = 2.0;

  /// The dark-face floor's options are in range (face_luma_share and dark_face_fraction in
  /// [0, 1], dark_face_min_luma >= 0); `why` names the first that is not.
  bool IsValid(std::string* why = nullptr) const;
};

/// Colour distribution of a window: 7 x 7 chroma bins of one model standard deviation around the
/// skin mean (index i * 7 + j) and bin 49 for every other colour; normalised to sum 1.
using ChromaHistogram = std::array<float, 64>;
/// Bhattacharyya coefficient of two normalised histograms, in [0, 1].
double Bhattacharyya(const ChromaHistogram& a, const ChromaHistogram& b);

/// Share of the pixels of `roi` (clipped to the BGR image) inside the generic skin-colour box
/// of Chai and Ngan (IEEE TCSVT 9(4), 1999): Cr in [133, 173] and Cb in [77, 127]. Used only to
/// check a face guessed without the cascade; the tracker's skin model comes from the face.
double GenericSkinShare(const cv::Mat& bgr, const cv::Rect& roi);

class SkinModel {
 public:
  /// Fits the model to the face box of a BGR image. std::nullopt when the box holds too few
  /// usable pixels (too dark, too small, off the image).
  static std::optional<SkinModel> FromFace(const cv::Mat& bgr, const cv::Rect& face,
                                           const SkinModelOptions& options = {});
  /// A model with a given chroma mean and covariance (8-bit Cr, Cb units).
  SkinModel(const Eigen::Vector2d& mean_crcb, const Eigen::Matrix2d& covariance,
            const SkinModelOptions& options = {});

  /// FromFace into this model, reusing its storage (no allocation once it has fitted a face as
  /// large). false, and the model unchanged, when FromFace would give std::nullopt.
  bool Refit(const cv::Mat& bgr, const cv::Rect& face);

  /// Squared Mahalanobis distance of a BGR colour.
  double Distance2(int b, int g, int r) const;
  /// Skin score 0..255 of a BGR colour (255 exp(-d^2/2), 0 beyond max_distance or bad luma).
  std::uint8_t Score(int b, int g, int r) const {
    const int y = Luma(b, g, r);
    if (y < min_luma_ || y > options_.max_luma) return 0;
    return lut_[Index(b, r, y)];
  }
  bool IsSkin(int b, int g, int r) const { return Score(b, g, r) >= threshold_; }
  /// The score that max_distance gives: scores >= threshold are skin.
  std::uint8_t threshold() const { return threshold_; }

  /// Scores of the pixels of `roi` (clipped to the image) of a CV_8UC3 BGR image into a
  /// CV_8UC1 image of the clipped size (buffer reused when the size matches).
  cv::Rect Classify(const cv::Mat& bgr, const cv::Rect& roi, cv::Mat* scores) const;

  /// Colour distribution of all pixels of `roi` (see ChromaHistogram).
  ChromaHistogram Histogram(const cv::Mat& bgr, const cv::Rect& roi) const;

  /// The mean chroma at the face's mean luma (luma_centre()), and its change per luma unit.
  const Eigen::Vector2d& mean() const { return mean_; }
  const Eigen::Vector2d& luma_slope() const { return luma_slope_; }
  double luma_centre() const { return luma_centre_; }
  /// The luma offset from luma_centre() the line is followed at for a pixel of luma y.
  double LumaOffset(int y) const { return std::clamp(y - luma_centre_, -luma_reach_, luma_reach_); }
  /// The model's mean chroma for a pixel of luma y.
  Eigen::Vector2d MeanAt(int y) const { return mean_ + luma_slope_ * LumaOffset(y); }
  const Eigen::Matrix2d& covariance() const { return covariance_; }
  /// The dark luma floor in use: options.min_luma, or lower for a dark face (face_luma_share).
  int min_luma() const { return min_luma_; }
  /// The face histogram the model was fitted to (empty for a model built from mean/covariance).
  const std::vector<float>& face_histogram() const { return face_histogram_; }

 private:
  static int Luma(int b, int g, int r) { return (77 * r + 150 * g + 29 * b) >> 8; }  // BT.601
  static int Chroma(int b, int r, int y, int* cb) {
    const int cr = std::clamp(((r - y) * 183 >> 8) + 128, 0, 255);  // 0.713 (R - Y) + 128
    *cb = std::clamp(((b - y) * 144 >> 8) + 128, 0, 255);           // 0.564 (B - Y) + 128
    return cr;
  }
  /// The table's index of a colour: its chroma moved to the face's mean luma (chroma_shift_).
  int Index(int b, int r, int y) const {
    int cb = 0;
    const int cr = Chroma(b, r, y, &cb);
    const auto& shift = chroma_shift_[static_cast<std::size_t>(y)];
    return (std::clamp(cr - shift[0], 0, 255) << 8) | std::clamp(cb - shift[1], 0, 255);
  }
  explicit SkinModel(const SkinModelOptions& options);  ///< no table yet: Refit next
  void SetGaussian(const Eigen::Vector2d& mean_crcb, const Eigen::Matrix2d& covariance);
  void BuildTable();

  SkinModelOptions options_;
  Eigen::Vector2d mean_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d luma_slope_ = Eigen::Vector2d::Zero();  ///< d(Cr, Cb) / dY
  double luma_centre_ = 0.0;
  double luma_reach_ = std::numeric_limits<double>::infinity();  ///< luma_line_sigmas x sd
  /// Per luma, the (Cr, Cb) the mean moves by from luma_centre_, rounded (Index subtracts it).
  std::array<std::array<int, 2>, 256> chroma_shift_{};
  Eigen::Matrix2d covariance_ = Eigen::Matrix2d::Identity();
  Eigen::Matrix2d information_ = Eigen::Matrix2d::Identity();  ///< inverse inflated covariance
  std::vector<std::uint8_t> lut_;                              ///< 256 x 256 over (Cr, Cb)
  std::uint8_t threshold_ = 1;
  int min_luma_ = 0;  ///< options_.min_luma, or the dark face's floor (Refit)
  std::vector<float> face_histogram_;
  std::vector<float> scratch_histogram_;  ///< Refit's, swapped in on success
};

}  // namespace pointing::detect
