#pragma once

/// Evaluates a result, a folder or its contents in memory, against a dataset folder (INTERFACE.md)
/// and writes metrics.json: ATE and RPE of RESULT/trajectory.txt against DATASET/groundtruth.txt,
/// map scores of RESULT/map.ply against DATASET/scene.ply over the surface the true camera
/// observed, and the decision and timing statistics of RESULT/frames.csv.
///
/// Map scoring, step by step:
///   1. scene.ply (static triangles only, world frame) is sampled at `sample_spacing_m`;
///   2. every k-th truth frame (truth/depth/<stamp>.png at its groundtruth.txt pose, the
///      calibration's depth intrinsics) marks the samples it saw; k is chosen so that at most
///      `max_truth_frames` frames are used (all frames of a short run);
///   3. the map is moved into the world frame: as it is when it is in the world already, else
///      (SLAM map frame, see EvaluateConfig::map_frame) by the alignment of the ATE's pose pairs,
///      fitted on positions and orientations (FitMapAlignment);
///   4. precision, recall, F-score and accuracy at `tau_m` (ScoreMap); integrity = recall;
///   5. ghost points: scene.ply has no dynamic triangles, so the dynamic surface is taken from the
///      truth labels: truth-depth pixels whose label is a dynamic object of objects.yaml,
///      back-projected at the true pose in the same k-th frames. A map point farther than tau from
///      the static surface and within tau of such a point is a ghost.
/// A dataset without scene.ply (a real TUM sequence) is scored on its trajectory only; the map
/// fields are null.
///
/// Overlap of consecutive clouds (paper 001 Tables 5.2, 5.3, measured here): for each processed
/// frame of frames.csv (accepted, rejected or forced) after the first, the share of its truth-depth
/// pixels that the previous processed frame also saw (SequenceOverlap, at the true poses of
/// groundtruth.txt); null when the dataset has no truth/ folder.
///
/// Map error: the map points in the world frame (after step 3) with their distance to the true
/// surface (step 4), for RESULT/map_error.ply (WriteMapErrorPly).

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/nvp.hpp"
#include "core/types.hpp"
#include "evaluation/evaluate/covariance_csv.hpp"
#include "evaluation/evaluate/dynamic_csv.hpp"
#include "evaluation/evaluate/frames_csv.hpp"
#include "evaluation/evaluate/loops_csv.hpp"
#include "evaluation/metrics/ate.hpp"
#include "evaluation/metrics/map_score.hpp"
#include "evaluation/metrics/overlap.hpp"
#include "evaluation/metrics/rpe.hpp"

namespace rgbdlab::eval {

/// Parameters of Evaluate() and EvaluateFolders().
struct EvaluateConfig {
  AteConfig ate;        ///< Association and alignment of the ATE (and of the map, see map_frame).
  RpeConfig rpe;        ///< RPE at delta 1 s by default.
  double tau_m = 0.05;  ///< Map score threshold [m]. @pre > 0.
  double sample_spacing_m = 0.01;  ///< Spacing of the surface samples [m]. @pre > 0.
  /// Most truth frames used to mark the observed surface (and the dynamic surface); every k-th
  /// frame with k = ceil(frames / max_truth_frames). @pre >= 1.
  int max_truth_frames = 120;
  ObservationConfig observation;  ///< When a truth frame saw a sample.
  /// Frame of RESULT/map.ply: "world" (used as is), "map" (moved by the ATE alignment) or "auto":
  /// RESULT/result.json's "map_frame" when that file exists; else "map" when the estimate's first
  /// pose is the identity and the truth's is not; else "world" when the estimate's first pose is
  /// within 0.5 m and 30 deg of the truth's nearest in time (a pipeline that maps in the world,
  /// e.g. 3dlm on the localizer), otherwise "map". @pre one of these.
  std::string map_frame = "auto";
  OverlapConfig overlap;  ///< Overlap of consecutive processed truth frames.
  /// When an accepted loop closure of RESULT/loops.csv is false; its keyframes' truth poses are
  /// associated with `ate`'s max_difference_s and offset_s.
  LoopClosureCheckConfig loop_closures;

  /// Returns a message naming the first violated precondition, or std::nullopt if valid.
  std::optional<std::string> Validate() const;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit(RGBDLAB_NVP(ate));
    a->Visit(RGBDLAB_NVP(rpe));
    a->Visit(RGBDLAB_NVP(tau_m));
    a->Visit(RGBDLAB_NVP(sample_spacing_m));
    a->Visit(RGBDLAB_NVP(max_truth_frames));
    a->Visit(RGBDLAB_NVP(observation));
    a->Visit(RGBDLAB_NVP(map_frame));
    a->Visit(RGBDLAB_NVP(overlap));
    a->Visit(RGBDLAB_NVP(loop_closures));
  }
};

/// Everything Evaluate() found.
struct Evaluation {
  AteResult ate;
  RpeResult rpe;
  RpeConfig rpe_config;         ///< The RPE parameters used (delta, unit).
  std::optional<MapScore> map;  ///< Empty when the dataset has no map truth (no scene.ply).
  std::string map_message;      ///< Why `map` is empty, or "" when it is set.
  std::string map_frame;        ///< "world" or "map": the frame map.ply was taken to be in.
  int truth_frames_used = 0;    ///< Truth frames that marked the observed surface.
  int surface_samples = 0;      ///< Samples of scene.ply (observed or not).
  DecisionStats decisions;
  TimingStats timing;
  /// The clock frames.csv's time_ms was measured on (ResultContents::clock): "wall" or
  /// "modelled", and the clock model's name ("" on the wall clock).
  std::string clock = "wall";
  std::string clock_model;
  /// Overlap of each processed frame with the processed frame before it (0 pairs when the
  /// dataset has no truth depth).
  OverlapStats overlap;
  std::string overlap_message;  ///< Why there are no overlap pairs, or "".
  /// The loop closures of RESULT/loops.csv; empty when the result has no loops.csv (a pipeline
  /// without a back end).
  std::optional<LoopClosureStats> loop_closures;
  /// The EKF's consistency from RESULT/covariance.csv against DATASET/groundtruth_base.txt;
  /// empty when the result has no covariance.csv (a pipeline without the EKF).
  std::optional<FusionStats> fusion;
  /// The dynamic-object elimination of RESULT/dynamic.csv against truth/labels; empty without
  /// dynamic.csv (a pipeline without it).
  std::optional<DynamicStats> dynamic;
  /// The scored map in the world frame, one point per map->distances_m; empty without `map`.
  PointCloud map_points_world;
};

/// How a map-frame estimate is moved onto the truth: p_world = s R p_map + t.
struct MapAlignment {
  Pose T_world_map = Pose::Identity();  ///< R and t.
  double scale = 1.0;                   ///< s: the ATE's scale for "sim3", otherwise 1.
  std::string message;                  ///< Empty on success, otherwise why there is none.

  bool ok() const { return message.empty(); }
};

/// Fits the map alignment on the pose pairs that the ATE associates (AssociateTum with
/// `ate_config`): Horn / Umeyama on each pair's camera origin and the tips of its three axes
/// 1 m out. The ATE's own alignment fits positions only, which leaves the rotation undetermined
/// when the camera barely moves (a turntable turns the Kinect about a point), while a map needs
/// it; one pair is enough here. "none" gives the identity; "sim3" scales the estimate by
/// `ate.scale` first (and fails when the ATE failed).
MapAlignment FitMapAlignment(const Trajectory& truth,
                             const Trajectory& estimate,
                             const AteConfig& ate_config,
                             const AteResult& ate);

/// Returns "map" or "world" for `map_frame` "auto" from the two trajectories, without
/// result.json (see EvaluateConfig::map_frame); other values are returned as they are.
std::string ResolveMapFrame(const std::string& map_frame,
                            const Trajectory& truth,
                            const Trajectory& estimate);

/// Counts ghost points: map points with `static_distances_m[i] > tau_m` that lie within tau_m of
/// a point of `dynamic_points_world`. @pre static_distances_m.size() == map_points_world.size().
int CountGhostPoints(const PointCloud& map_points_world,
                     const std::vector<float>& static_distances_m,
                     const PointCloud& dynamic_points_world,
                     double tau_m);

/// What evaluation reads of a result, in memory: the contents of RESULT/'s files as they parse
/// back. EvaluateFolders() reads it from a folder; eval::ResultAsWritten() (evaluation/run) makes
/// it from a pipeline's output the way WriteResultFiles() would write it.
struct ResultContents {
  Trajectory trajectory;  ///< RESULT/trajectory.txt: one pose per processed frame.
  /// RESULT/map.ply's vertices, as the file stores them (float); empty when there is no map.ply.
  std::optional<std::vector<Eigen::Vector3f>> map_points;
  std::vector<FrameRow> frames;  ///< RESULT/frames.csv: one row per input frame.
  /// RESULT/loops.csv; empty without one (a pipeline without a back end).
  std::optional<std::vector<LoopRow>> loops;
  /// RESULT/covariance.csv; empty without one (a pipeline without the EKF).
  std::optional<std::vector<CovarianceRow>> covariance;
  /// RESULT/dynamic.csv with its masks; empty without one (a pipeline without elimination).
  std::optional<std::vector<DynamicRow>> dynamic;
  /// RESULT/result.json's "map_frame" ("world" or "map"), or "" when the result does not say.
  std::string map_frame;
  /// "modelled" when RESULT/clock_model.yaml exists (`rgbdlab run --clock modelled` wrote it),
  /// else "wall"; and that model's name.
  std::string clock = "wall";
  std::string clock_model;
  /// Names the result in error messages: the folder, or "" for a result that is only in memory.
  std::string where;
};

/// Evaluates `result` against the truth of `dataset_dir` (see the file comment); the same as
/// EvaluateFolders() on a folder that holds `result`.
/// Needs DATASET/groundtruth.txt; when the dataset has scene.ply, also DATASET/depth.txt,
/// objects.yaml, the truth/depth PNGs (truth/labels when an object is dynamic) and
/// `result.map_points`; with `result.covariance`, DATASET/groundtruth_base.txt when it exists.
/// @throws std::exception naming the file when one of these is missing or malformed, or for an
///         invalid config.
Evaluation Evaluate(const std::string& dataset_dir,
                    const ResultContents& result,
                    const EvaluateConfig& config = {});

/// Evaluates `result_dir` against `dataset_dir`: reads RESULT/trajectory.txt, RESULT/frames.csv,
/// RESULT/loops.csv when it exists (ComputeLoopClosureStats), RESULT/covariance.csv when it exists
/// (ComputeFusionStats, with DATASET/groundtruth_base.txt), RESULT/result.json when it exists
/// and `config.map_frame` is "auto", and RESULT/map.ply when the dataset has scene.ply, then
/// calls Evaluate().
/// @throws std::exception naming the file when one of these is missing or malformed, or for an
///         invalid config.
Evaluation EvaluateFolders(const std::string& dataset_dir,
                           const std::string& result_dir,
                           const EvaluateConfig& config = {});

/// The metrics.json document of INTERFACE.md: ate, rpe, map, integrity, decisions, timing, with
/// INTERFACE.md's fields first (then the documented extras of metrics_json.hpp), then overlap
/// (OverlapToJson), then loop_closures {"accepted", "rejected", "false"} (null without
/// loops.csv; "false" null without truth for the accepted closures); null for values that could
/// not be computed.
nlohmann::ordered_json EvaluationToJson(const Evaluation& evaluation);

/// Writes EvaluationToJson() to `path` atomically. @throws std::exception naming the path.
void WriteMetricsJson(const std::string& path, const Evaluation& evaluation);

/// Most points WriteMapErrorPly() writes by default: about 3 MB.
inline constexpr size_t kMapErrorMaxPoints = 200'000;

/// Writes RESULT/map_error.ply: binary little-endian PLY, `element vertex N` with `property float
/// x`, `y`, `z` (world frame, after the map alignment the map score used) and `property float
/// distance` (to the true surface scene.ply [m], the map score's closest-point distance). A map of
/// more than `max_points` points is subsampled deterministically to `max_points`: point
/// floor(k n / max_points) for k = 0 .. max_points - 1, in map.ply's order. When the map was not
/// scored nothing is written, and a file left at `path` is removed. Returns whether it wrote.
/// @pre max_points >= 1. @throws std::exception naming the path when it cannot be written.
bool WriteMapErrorPly(const std::string& path,
                      const Evaluation& evaluation,
                      size_t max_points = kMapErrorMaxPoints);

/// The bytes WriteMapErrorPly() writes, or std::nullopt when the map was not scored.
std::optional<std::vector<unsigned char>> MapErrorPly(const Evaluation& evaluation,
                                                      size_t max_points = kMapErrorMaxPoints);

/// Writes metrics.json and map_error.ply all or nothing (io::ReplaceFilesTogether): both appear,
/// or, when either cannot be written, neither file changes. A map that was not scored removes a
/// map_error.ply left at `map_error_path`. @throws std::exception naming the path at fault.
void WriteEvaluationFiles(const std::string& metrics_path,
                          const std::string& map_error_path,
                          const Evaluation& evaluation);

/// Most surface samples Evaluate() draws on scene.ply: about 1.2 GB of samples and their
/// bookkeeping. A smaller `sample_spacing_m` is refused before anything is allocated.
inline constexpr double kMaxSurfaceSamples = 5e7;

}  // namespace rgbdlab::eval
