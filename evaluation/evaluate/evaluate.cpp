#include "evaluation/evaluate/evaluate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <optional>
#include <stdexcept>

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "core/config_io.hpp"
#include "core/geometry/kd_tree.hpp"
#include "core/io/dataset.hpp"
#include "core/io/file_io.hpp"
#include "core/io/image_io.hpp"
#include "core/io/ply_io.hpp"
#include "core/io/trajectory_io.hpp"

namespace rgbdlab::eval {
namespace {

namespace fs = std::filesystem;

// an estimate whose first pose is this close to the truth's is taken to be in the world frame
constexpr double kWorldFrameMaxOffsetM = 0.5;
constexpr double kWorldFrameMaxAngleDeg = 30.0;
// length of the pose axes whose tips the map alignment fits, with the origins [m]
constexpr double kAxisLeverM = 1.0;

std::string PathIn(const std::string& folder, const std::string& name) {
  return (fs::path(folder) / name).string();
}

const std::string& RequireFile(const std::string& path) {
  if (!fs::is_regular_file(path)) throw std::runtime_error(path + ": no such file");
  return path;
}

bool IsIdentity(const Pose& T) {
  return (T.matrix() - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff() < 1e-9;
}

// objects.yaml: `objects: [{id, name, dynamic}, ...]`; returns the ids of the dynamic ones
std::vector<int> ReadDynamicIds(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(RequireFile(path));
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
  const YAML::Node objects = root["objects"];
  if (!objects || !objects.IsSequence()) {
    throw std::runtime_error(path + ": expected a sequence `objects: [{id, name, dynamic}]`");
  }
  std::vector<int> ids;
  for (size_t i = 0; i < objects.size(); ++i) {
    const YAML::Node o = objects[i];
    try {
      if (o["dynamic"] && o["dynamic"].as<bool>()) ids.push_back(o["id"].as<int>());
    } catch (const YAML::Exception& e) {
      throw std::runtime_error(path + ": objects[" + std::to_string(i) +
                               "]: expected {id: int, dynamic: bool}: " + e.what());
    }
  }
  return ids;
}

// scene.ply without the triangles of dynamic objects (it holds none when rgbdlab wrote it)
SurfaceMesh ReadStaticMesh(const std::string& path, const std::vector<int>& dynamic_ids) {
  const io::PlyMesh ply = io::ReadPly(RequireFile(path));
  SurfaceMesh mesh;
  mesh.vertices = ply.vertices;
  mesh.dynamic_object_ids = dynamic_ids;
  for (size_t t = 0; t < ply.triangles.size(); ++t) {
    const int id = ply.face_ids.empty() ? 0 : ply.face_ids[t];
    if (std::find(dynamic_ids.begin(), dynamic_ids.end(), id) != dynamic_ids.end()) continue;
    mesh.triangles.push_back(ply.triangles[t]);
    mesh.object_ids.push_back(id);
  }
  if (mesh.triangles.empty()) throw std::runtime_error(path + ": no static triangles");
  return mesh;
}

// one truth frame used for map scoring
struct TruthView {
  std::string depth_path;
  std::string labels_path;
  Pose T_world_camera;
};

// the pose of the truth trajectory at `stamp_ns`: the exact stamp, else the nearest within 20 ms
const Pose& TruthPoseAt(const Trajectory& truth,
                        TimestampNs stamp_ns,
                        const std::string& where,
                        const std::string& truth_path) {
  const auto& stamps = truth.stamps_ns;
  const auto it = std::lower_bound(stamps.begin(), stamps.end(), stamp_ns);
  size_t best = stamps.size();
  TimestampNs best_diff = 20'000'000;
  for (auto c : {it, it == stamps.begin() ? it : it - 1}) {
    if (c == stamps.end()) continue;
    const TimestampNs diff = std::llabs(*c - stamp_ns);
    if (diff <= best_diff) {
      best_diff = diff;
      best = static_cast<size_t>(c - stamps.begin());
    }
  }
  if (best == stamps.size()) {
    throw std::runtime_error(truth_path + ": no pose within 0.02 s of " + where + " at " +
                             io::FormatNsAsSeconds(stamp_ns));
  }
  return truth.T_parent_body[best];
}

// every k-th entry of depth.txt, with its truth images and true pose
std::vector<TruthView> SelectTruthViews(const std::string& dataset_dir,
                                        const Trajectory& truth,
                                        int max_frames) {
  const std::string list = PathIn(dataset_dir, "depth.txt");
  const std::vector<io::ImageEntry> entries = io::ReadImageList(RequireFile(list));
  if (entries.empty()) throw std::runtime_error(list + ": no images");
  const size_t n = entries.size();
  const size_t k = (n + static_cast<size_t>(max_frames) - 1) / static_cast<size_t>(max_frames);
  std::vector<TruthView> views;
  for (size_t i = 0; i < n; i += k) {
    const fs::path file(entries[i].file);
    TruthView view;
    view.depth_path = PathIn(dataset_dir, (fs::path("truth") / file).string());
    view.labels_path = PathIn(dataset_dir, (fs::path("truth/labels") / file.filename()).string());
    view.T_world_camera = TruthPoseAt(truth,
                                      entries[i].stamp_ns,
                                      list + " entry " + entries[i].file,
                                      PathIn(dataset_dir, "groundtruth.txt"));
    views.push_back(std::move(view));
  }
  return views;
}

// truth-depth pixels of dynamic objects, back-projected into the world (every 2nd pixel)
void AddDynamicPoints(const DepthImage& depth,
                      const LabelImage& labels,
                      const CameraIntrinsics& K,
                      const Pose& T_world_camera,
                      const std::vector<int>& dynamic_ids,
                      const std::string& labels_path,
                      PointCloud* points_world) {
  if (labels.width != depth.width || labels.height != depth.height) {
    throw std::runtime_error(labels_path + ": size differs from the truth depth image");
  }
  constexpr int kStride = 2;
  for (int v = 0; v < depth.height; v += kStride) {
    for (int u = 0; u < depth.width; u += kStride) {
      const size_t i = static_cast<size_t>(v) * depth.width + u;
      const double z = depth.depth_m[i];
      if (!(z > 0.0)) continue;
      const int id = labels.ids[i];
      if (std::find(dynamic_ids.begin(), dynamic_ids.end(), id) == dynamic_ids.end()) continue;
      points_world->push_back(T_world_camera *
                              Eigen::Vector3d((u - K.cx) * z / K.fx, (v - K.cy) * z / K.fy, z));
    }
  }
}

// overlap of consecutive processed frames (accepted, rejected, forced) from their truth depth
void MeasureOverlap(const std::string& dataset_dir,
                    const Trajectory& truth,
                    const std::vector<FrameRow>& rows,
                    const OverlapConfig& config,
                    Evaluation* evaluation) {
  if (!fs::is_directory(PathIn(dataset_dir, "truth/depth"))) {
    evaluation->overlap_message = dataset_dir + " has no truth/depth: no overlap";
    return;
  }
  const std::string list = PathIn(dataset_dir, "depth.txt");
  const std::vector<io::ImageEntry> entries = io::ReadImageList(RequireFile(list));
  std::vector<TimestampNs> stamps;
  for (const io::ImageEntry& e : entries) stamps.push_back(e.stamp_ns);
  if (!std::is_sorted(stamps.begin(), stamps.end())) {
    throw std::runtime_error(list + ": timestamps are not in increasing order");
  }

  // the processed rows' truth images and true poses
  std::vector<std::string> paths;
  std::vector<Pose> poses;
  for (const FrameRow& row : rows) {
    if (row.decision == "skipped" || row.decision == "dropped") continue;
    const auto it = std::lower_bound(stamps.begin(), stamps.end(), row.stamp_ns);
    size_t best = stamps.size();
    TimestampNs best_diff = 20'000'000;
    for (auto c : {it, it == stamps.begin() ? it : it - 1}) {
      if (c == stamps.end() || std::llabs(*c - row.stamp_ns) > best_diff) continue;
      best_diff = std::llabs(*c - row.stamp_ns);
      best = static_cast<size_t>(c - stamps.begin());
    }
    if (best == stamps.size()) {
      throw std::runtime_error(list + ": no image within 0.02 s of frames.csv row " +
                               io::FormatNsAsSeconds(row.stamp_ns));
    }
    paths.push_back(PathIn(dataset_dir, (fs::path("truth") / entries[best].file).string()));
    poses.push_back(TruthPoseAt(truth,
                                entries[best].stamp_ns,
                                list + " entry " + entries[best].file,
                                PathIn(dataset_dir, "groundtruth.txt")));
  }
  if (poses.size() < 2) {
    evaluation->overlap_message = "fewer than two processed frames: no overlap";
    return;
  }
  const io::DatasetCalibration calibration = io::DatasetReader(dataset_dir).calibration();
  const auto load = [&](size_t i) {
    return io::ReadDepthPng(RequireFile(paths[i]), calibration.depth_scale);
  };
  evaluation->overlap = SequenceOverlap(poses, load, calibration.depth_intrinsics(), config);
  if (evaluation->overlap.pairs == 0) {
    evaluation->overlap_message = "no processed frame has truth depth: no overlap";
  }
}

}  // namespace

std::optional<std::string> EvaluateConfig::Validate() const {
  if (auto e = ate.Validate()) return "EvaluateConfig::ate: " + *e;
  if (auto e = rpe.Validate()) return "EvaluateConfig::rpe: " + *e;
  if (!(tau_m > 0.0)) return "EvaluateConfig::tau_m must be > 0";
  if (!(sample_spacing_m > 0.0)) return "EvaluateConfig::sample_spacing_m must be > 0";
  if (max_truth_frames < 1) return "EvaluateConfig::max_truth_frames must be >= 1";
  if (auto e = observation.Validate()) return "EvaluateConfig::observation: " + *e;
  if (auto e = overlap.Validate()) return "EvaluateConfig::overlap: " + *e;
  if (auto e = loop_closures.Validate()) return "EvaluateConfig::loop_closures: " + *e;
  if (map_frame != "auto" && map_frame != "world" && map_frame != "map") {
    return "EvaluateConfig::map_frame must be \"auto\", \"world\" or \"map\", got \"" + map_frame +
           "\"";
  }
  return std::nullopt;
}

MapAlignment FitMapAlignment(const Trajectory& truth,
                             const Trajectory& estimate,
                             const AteConfig& ate_config,
                             const AteResult& ate) {
  MapAlignment out;
  const std::vector<PosePair> pairs = AssociateTum(truth, estimate, ate_config);
  if (pairs.empty()) {
    out.message = "no estimate pose lies within max_difference_s of a truth pose";
    return out;
  }
  if (ate_config.alignment == "none") return out;
  if (ate_config.alignment == "sim3") {
    if (!ate.ok()) {
      out.message = "sim3 needs the ATE's scale: " + ate.message;
      return out;
    }
    out.scale = ate.scale;
  }

  // each pose gives its origin and the tips of its axes, so orientation counts as position does
  const Eigen::Index n = static_cast<Eigen::Index>(pairs.size());
  Eigen::Matrix3Xd p_map(3, 4 * n);
  Eigen::Matrix3Xd p_world(3, 4 * n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const Pose& T_map_camera = estimate.T_parent_body[pairs[static_cast<size_t>(k)].est];
    const Pose& T_world_camera = truth.T_parent_body[pairs[static_cast<size_t>(k)].gt];
    const Eigen::Vector3d origin_map = out.scale * T_map_camera.translation();
    p_map.col(4 * k) = origin_map;
    p_world.col(4 * k) = T_world_camera.translation();
    for (int a = 0; a < 3; ++a) {
      p_map.col(4 * k + 1 + a) = origin_map + kAxisLeverM * T_map_camera.linear().col(a);
      p_world.col(4 * k + 1 + a) =
          T_world_camera.translation() + kAxisLeverM * T_world_camera.linear().col(a);
    }
  }
  out.T_world_map.matrix() = Eigen::umeyama(p_map, p_world, false);
  return out;
}

std::string ResolveMapFrame(const std::string& map_frame,
                            const Trajectory& truth,
                            const Trajectory& estimate) {
  if (map_frame != "auto") return map_frame;
  if (estimate.empty() || truth.empty()) return "world";

  // an estimate that starts at the identity where the truth does not is in its own frame
  const Pose& T_est_0 = estimate.T_parent_body.front();
  if (IsIdentity(T_est_0) && !IsIdentity(truth.T_parent_body.front())) return "map";

  // otherwise: in the world when its first pose is near the truth's at the same time
  const auto& stamps = truth.stamps_ns;
  const TimestampNs t0 = estimate.stamps_ns.front();
  size_t nearest =
      static_cast<size_t>(std::lower_bound(stamps.begin(), stamps.end(), t0) - stamps.begin());
  if (nearest == stamps.size() ||
      (nearest > 0 && t0 - stamps[nearest - 1] < stamps[nearest] - t0)) {
    nearest = nearest == 0 ? 0 : nearest - 1;
  }
  const Pose T_truth_est = truth.T_parent_body[nearest].inverse() * T_est_0;
  const double angle_rad = Eigen::AngleAxisd(T_truth_est.linear()).angle();
  return T_truth_est.translation().norm() < kWorldFrameMaxOffsetM &&
                 angle_rad < kWorldFrameMaxAngleDeg * std::numbers::pi / 180.0
             ? "world"
             : "map";
}

int CountGhostPoints(const PointCloud& map_points_world,
                     const std::vector<float>& static_distances_m,
                     const PointCloud& dynamic_points_world,
                     double tau_m) {
  if (static_distances_m.size() != map_points_world.size()) {
    throw std::invalid_argument("CountGhostPoints: one static distance per map point expected");
  }
  if (dynamic_points_world.empty()) return 0;

  // a point off the static surface with a dynamic point within tau
  const geometry::KdTree dynamic(dynamic_points_world);
  const double tau2 = tau_m * tau_m;
  int ghosts = 0;
  for (size_t i = 0; i < map_points_world.size(); ++i) {
    if (!(static_distances_m[i] > tau_m)) continue;
    if (dynamic.Nearest(map_points_world[i], tau2, nullptr) >= 0) ++ghosts;
  }
  return ghosts;
}

namespace {

// the name of the clock model a modelled-clock run wrote beside its result
std::string LoadClockModelName(const std::string& path) {
  const YAML::Node root = LoadYamlFile(path);
  if (!root.IsMap() || !root["name"] || !root["name"].IsScalar()) {
    throw std::runtime_error(path + ": name: expected the clock model's name");
  }
  return root["name"].Scalar();
}

// refuses a spacing whose lattice on the mesh would not fit in memory, before sampling it: the
// lattice holds about area / spacing^2 points, plus at most one centroid per triangle
void CheckSurfaceSampleCount(const SurfaceMesh& mesh,
                             double spacing_m,
                             const std::string& scene_path) {
  double area_m2 = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const int n = static_cast<int>(mesh.vertices.size());
    if (t.minCoeff() < 0 || t.maxCoeff() >= n) continue;  // SampleSurface names the bad index
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>();
    area_m2 += 0.5 * (b - a).cross(c - a).norm();
  }
  const double samples =
      area_m2 / (spacing_m * spacing_m) + static_cast<double>(mesh.triangles.size());
  if (!(samples <= kMaxSurfaceSamples)) {
    char text[160];
    std::snprintf(text,
                  sizeof(text),
                  "EvaluateConfig::sample_spacing_m (--spacing) %g m would sample %.2g points of ",
                  spacing_m,
                  samples);
    char limit[96];
    std::snprintf(limit,
                  sizeof(limit),
                  " (%.3g m^2; limit %.2g points): use a larger spacing",
                  area_m2,
                  kMaxSurfaceSamples);
    throw std::invalid_argument(text + scene_path + limit);
  }
}

// Evaluate() once the truth trajectory is read
Evaluation EvaluateWithTruth(const std::string& dataset_dir,
                             const Trajectory& truth,
                             const ResultContents& result,
                             const EvaluateConfig& config) {
  const Trajectory& estimate = result.trajectory;
  const std::vector<FrameRow>& rows = result.frames;
  const std::optional<std::vector<LoopRow>>& loops = result.loops;
  const std::optional<std::vector<CovarianceRow>>& covariance = result.covariance;

  // trajectory metrics, decisions and timing
  Evaluation evaluation;
  evaluation.ate = ComputeAte(truth, estimate, config.ate);
  evaluation.rpe_config = config.rpe;
  evaluation.rpe = ComputeRpe(truth, estimate, config.rpe);
  evaluation.decisions = ComputeDecisionStats(rows);
  evaluation.timing = ComputeTimingStats(rows);
  evaluation.clock = result.clock;
  evaluation.clock_model = result.clock_model;
  MeasureOverlap(dataset_dir, truth, rows, config.overlap, &evaluation);
  if (loops) {
    evaluation.loop_closures =
        ComputeLoopClosureStats(*loops, truth, config.ate, config.loop_closures);
  }
  if (covariance) {
    const std::string base_path = PathIn(dataset_dir, "groundtruth_base.txt");
    const Trajectory truth_body =
        fs::exists(base_path) ? io::ReadTumTrajectory(base_path) : Trajectory{};
    evaluation.fusion = ComputeFusionStats(*covariance, truth_body, config.ate);
  }

  // the elimination's detections and masks against the truth labels
  if (result.dynamic) {
    const std::string objects = PathIn(dataset_dir, "objects.yaml");
    evaluation.dynamic =
        ScoreDynamic(dataset_dir,
                     *result.dynamic,
                     fs::exists(objects) ? ReadDynamicIds(objects) : std::vector<int>{});
  }

  // the map frame: a result may say it (RESULT/result.json)
  const std::string map_frame =
      config.map_frame == "auto" && !result.map_frame.empty() ? result.map_frame : config.map_frame;
  evaluation.map_frame = ResolveMapFrame(map_frame, truth, estimate);

  // map truth: only simulated datasets have it
  const std::string scene_path = PathIn(dataset_dir, "scene.ply");
  if (!fs::exists(scene_path)) {
    evaluation.map_message = dataset_dir + " has no scene.ply: the map is not scored";
    return evaluation;
  }
  const std::vector<int> dynamic_ids = ReadDynamicIds(PathIn(dataset_dir, "objects.yaml"));
  const SurfaceMesh mesh = ReadStaticMesh(scene_path, dynamic_ids);
  if (!result.map_points) {
    throw std::runtime_error(result.where.empty()
                                 ? std::string("the result has no map")
                                 : PathIn(result.where, "map.ply") + ": no such file");
  }
  const CameraIntrinsics K = io::DatasetReader(dataset_dir).calibration().depth_intrinsics();
  const std::vector<TruthView> views =
      SelectTruthViews(dataset_dir, truth, config.max_truth_frames);

  // the map in the world frame
  Pose T_world_map = Pose::Identity();
  double scale = 1.0;
  if (evaluation.map_frame == "map") {
    const MapAlignment alignment = FitMapAlignment(truth, estimate, config.ate, evaluation.ate);
    if (!alignment.ok()) {
      evaluation.map_message =
          "the map is in the map frame and cannot be aligned: " + alignment.message;
      return evaluation;
    }
    T_world_map = alignment.T_world_map;
    scale = alignment.scale;
  }
  PointCloud map_world;
  map_world.reserve(result.map_points->size());
  for (const Eigen::Vector3f& p : *result.map_points) {
    map_world.push_back(T_world_map.linear() * (scale * p.cast<double>()) +
                        T_world_map.translation());
  }

  // the observed surface: samples seen by the k-th truth frames, their number bounded first
  CheckSurfaceSampleCount(mesh, config.sample_spacing_m, scene_path);
  SurfaceSamplingConfig sampling;
  sampling.spacing_m = config.sample_spacing_m;
  const SurfaceSamples samples = SampleSurface(mesh, sampling);
  const SampleChunks chunks = ChunkSamples(samples.points_world);
  std::vector<std::uint8_t> observed(samples.points_world.size(), 0);
  PointCloud dynamic_world;
  for (const TruthView& view : views) {
    const DepthImage depth = io::ReadDepthPng(RequireFile(view.depth_path));
    MarkObservedInView(
        samples.points_world, chunks, depth, K, view.T_world_camera, config.observation, &observed);
    if (dynamic_ids.empty()) continue;
    const LabelImage labels = io::ReadLabelPng(RequireFile(view.labels_path));
    AddDynamicPoints(
        depth, labels, K, view.T_world_camera, dynamic_ids, view.labels_path, &dynamic_world);
  }
  evaluation.truth_frames_used = static_cast<int>(views.size());
  evaluation.surface_samples = static_cast<int>(samples.points_world.size());

  // scores at tau, and the ghosts of dynamic objects
  MapScoreConfig score_config;
  score_config.tau_m = config.tau_m;
  MapScore score =
      ScoreMap(mesh, SelectObserved(samples.points_world, observed), map_world, score_config);
  score.ghost_points = CountGhostPoints(map_world, score.distances_m, dynamic_world, config.tau_m);
  evaluation.map = std::move(score);
  evaluation.map_points_world = std::move(map_world);
  return evaluation;
}

}  // namespace

Evaluation Evaluate(const std::string& dataset_dir,
                    const ResultContents& result,
                    const EvaluateConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  if (!fs::is_directory(dataset_dir)) throw std::runtime_error(dataset_dir + ": no such folder");
  const Trajectory truth =
      io::ReadTumTrajectory(RequireFile(PathIn(dataset_dir, "groundtruth.txt")));
  return EvaluateWithTruth(dataset_dir, truth, result, config);
}

Evaluation EvaluateFolders(const std::string& dataset_dir,
                           const std::string& result_dir,
                           const EvaluateConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  if (!fs::is_directory(dataset_dir)) throw std::runtime_error(dataset_dir + ": no such folder");
  if (!fs::is_directory(result_dir)) throw std::runtime_error(result_dir + ": no such folder");

  // read the truth, then what the result folder holds, before computing anything
  const Trajectory truth =
      io::ReadTumTrajectory(RequireFile(PathIn(dataset_dir, "groundtruth.txt")));
  ResultContents result;
  result.where = result_dir;
  result.trajectory = io::ReadTumTrajectory(RequireFile(PathIn(result_dir, "trajectory.txt")));
  result.frames = ReadFramesCsv(PathIn(result_dir, "frames.csv"));
  const std::string loops_path = PathIn(result_dir, "loops.csv");
  if (fs::exists(loops_path)) result.loops = ReadLoopsCsv(loops_path);
  const std::string covariance_path = PathIn(result_dir, "covariance.csv");
  if (fs::exists(covariance_path)) result.covariance = ReadCovarianceCsv(covariance_path);
  if (fs::exists(PathIn(result_dir, "dynamic.csv"))) result.dynamic = ReadDynamicResult(result_dir);
  const std::string result_json = PathIn(result_dir, "result.json");
  if (config.map_frame == "auto" && fs::exists(result_json)) {
    const auto j = nlohmann::json::parse(io::ReadTextFile(result_json), nullptr, false);
    if (j.is_discarded() || !j.is_object() || !j.contains("map_frame") ||
        !j["map_frame"].is_string() || (j["map_frame"] != "world" && j["map_frame"] != "map")) {
      throw std::runtime_error(result_json + ": expected {\"map_frame\": \"world\" | \"map\"}");
    }
    result.map_frame = j["map_frame"].get<std::string>();
  }
  const std::string clock_path = PathIn(result_dir, "clock_model.yaml");
  if (fs::exists(clock_path)) {
    result.clock = "modelled";
    result.clock_model = LoadClockModelName(clock_path);
  }
  // the map is only scored against a dataset with map truth
  const std::string map_path = PathIn(result_dir, "map.ply");
  if (fs::exists(PathIn(dataset_dir, "scene.ply")) && fs::exists(map_path)) {
    result.map_points = io::ReadPly(map_path).vertices;
    geometry::CheckKdTreeSize(result.map_points->size(), map_path);  // the map score's tree
  }
  return EvaluateWithTruth(dataset_dir, truth, result, config);
}

}  // namespace rgbdlab::eval
