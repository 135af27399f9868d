#pragma once

/// The modelled clock of `rgbdlab run --realtime --clock modelled`: a frame's time is the work it
/// did (slam::WorkCounts, counted, not timed) times a unit cost per count, so a real-time run drops
/// the same frames on any machine under any load. The unit costs come from a YAML file: fitted on
/// the machine at hand by `rgbdlab calibrate` (FitClockModel on measured frame times), or a
/// shipped preset that models a paper's computer (evaluation/clock_models/).

#include <optional>
#include <string>
#include <vector>

#include "core/nvp.hpp"
#include "slam/mapping/frame_stats.hpp"

namespace rgbdlab::eval {

/// How well a model's unit costs fit the frame times they were fitted on (FitClockModel); all 0
/// for a model that was not fitted on frames.
struct ClockFit {
  int frames = 0;                ///< Frames fitted on [1]. @pre >= 0.
  double mean_ms = 0.0;          ///< Mean measured frame time [ms].
  double rms_residual_ms = 0.0;  ///< RMS of measured minus modelled frame time [ms].
  double max_residual_ms = 0.0;  ///< Largest |measured - modelled| [ms].
  double r2 = 0.0;               ///< Share of the frame times' variance the model explains [1].

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(frames));
    a->Visit(RGBDLAB_NVP(mean_ms));
    a->Visit(RGBDLAB_NVP(rms_residual_ms));
    a->Visit(RGBDLAB_NVP(max_residual_ms));
    a->Visit(RGBDLAB_NVP(r2));
  }
};

/// Unit costs of the work counts [ns per count], one per field of slam::WorkCounts, and a fixed
/// cost per processed frame. @pre every cost >= 0 and finite.
struct ClockModel {
  std::string name = "unnamed";  ///< What computer it models, for metrics.json. @pre non-empty.
  std::string fitted_to;         ///< What the costs were fitted to, and how (free text).
  double frame_ns = 0.0;         ///< Each processed frame.
  double pixel_ns = 0.0;
  double filter_point_ns = 0.0;
  double neighbour_search_ns = 0.0;
  double projective_pair_ns = 0.0;
  double searched_pair_ns = 0.0;
  double keypoint_ns = 0.0;
  double descriptor_comparison_ns = 0.0;
  double ransac_test_ns = 0.0;
  double map_point_ns = 0.0;
  double loop_candidate_ns = 0.0;
  ClockFit fit;  ///< The fit's quality (calibrate); zeros for a preset scaled by hand.

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(name));
    a->Visit(RGBDLAB_NVP(fitted_to));
    a->Visit(RGBDLAB_NVP(frame_ns));
    a->Visit(RGBDLAB_NVP(pixel_ns));
    a->Visit(RGBDLAB_NVP(filter_point_ns));
    a->Visit(RGBDLAB_NVP(neighbour_search_ns));
    a->Visit(RGBDLAB_NVP(projective_pair_ns));
    a->Visit(RGBDLAB_NVP(searched_pair_ns));
    a->Visit(RGBDLAB_NVP(keypoint_ns));
    a->Visit(RGBDLAB_NVP(descriptor_comparison_ns));
    a->Visit(RGBDLAB_NVP(ransac_test_ns));
    a->Visit(RGBDLAB_NVP(map_point_ns));
    a->Visit(RGBDLAB_NVP(loop_candidate_ns));
    a->Visit(RGBDLAB_NVP(fit));
  }
};

/// Number of unit costs of a ClockModel (frame_ns first, then WorkCounts' fields in order).
constexpr int kClockTerms = 11;

/// The counts a frame is charged for, in the order of ClockModel's costs (1 for frame_ns).
std::vector<double> ClockTerms(const slam::WorkCounts& work);

/// The modelled time of a processed frame that did `work` [ms]: frame_ns plus each count times
/// its cost.
double ModelledFrameMs(const ClockModel& model, const slam::WorkCounts& work);

/// Reads a clock model file (unknown keys and invalid costs are errors naming the file and key).
/// @throws std::exception naming the file.
ClockModel LoadClockModel(const std::string& path);

/// One processed frame of a calibration run: its work and its measured wall time.
struct ClockSample {
  slam::WorkCounts work;
  double time_ms = 0.0;  ///< [ms]. @pre >= 0.
};

/// The unit costs that fit `samples` best: non-negative least squares (Lawson and Hanson's
/// active-set algorithm) of the measured times on ClockTerms(), each term scaled to unit RMS
/// first; a term that no sample has gets cost 0. Fills `fit`; `name` and `fitted_to` are left
/// to the caller. @throws std::invalid_argument for fewer samples than terms that occur.
ClockModel FitClockModel(const std::vector<ClockSample>& samples);

}  // namespace rgbdlab::eval
