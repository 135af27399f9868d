#include "evaluation/metrics/metrics_json.hpp"

#include <cmath>

#include <nlohmann/json.hpp>

namespace rgbdlab::eval {

namespace {

nlohmann::json NumberOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json AteToJson(const AteResult& ate) {
  const ErrorStats& e = ate.error_m;
  return {
      {"rmse_m", NumberOrNull(e.rmse)},
      {"mean_m", NumberOrNull(e.mean)},
      {"median_m", NumberOrNull(e.median)},
      {"std_m", NumberOrNull(e.std)},
      {"min_m", NumberOrNull(e.min)},
      {"max_m", NumberOrNull(e.max)},
      {"pairs", e.n},
      {"alignment", ate.alignment},
      {"scale", ate.ok() ? NumberOrNull(ate.scale) : nlohmann::json(nullptr)},
  };
}

nlohmann::json AteRotationToJson(const AteResult& ate) {
  const ErrorStats& e = ate.rot_error_deg;
  return {
      {"rmse_deg", NumberOrNull(e.rmse)},
      {"mean_deg", NumberOrNull(e.mean)},
      {"median_deg", NumberOrNull(e.median)},
      {"std_deg", NumberOrNull(e.std)},
      {"min_deg", NumberOrNull(e.min)},
      {"max_deg", NumberOrNull(e.max)},
      {"pairs", e.n},
      {"alignment", ate.alignment},
      {"pose_relation", "rot"},
  };
}

nlohmann::json RpeToJson(const RpeResult& rpe, const RpeConfig& config) {
  const ErrorStats& t = rpe.trans_m;
  const ErrorStats& r = rpe.rot_deg;
  return {
      {"delta", config.delta},
      {"unit", config.delta_unit},
      {"trans_rmse_m", NumberOrNull(t.rmse)},
      {"rot_rmse_deg", NumberOrNull(r.rmse)},
      {"pairs", t.n},
      {"trans_mean_m", NumberOrNull(t.mean)},
      {"trans_median_m", NumberOrNull(t.median)},
      {"trans_std_m", NumberOrNull(t.std)},
      {"trans_min_m", NumberOrNull(t.min)},
      {"trans_max_m", NumberOrNull(t.max)},
      {"rot_mean_deg", NumberOrNull(r.mean)},
      {"rot_median_deg", NumberOrNull(r.median)},
      {"rot_std_deg", NumberOrNull(r.std)},
      {"rot_min_deg", NumberOrNull(r.min)},
      {"rot_max_deg", NumberOrNull(r.max)},
  };
}

nlohmann::json MapScoreToJson(const MapScore& map) {
  return {
      {"tau_m", map.tau_m},
      {"accuracy_mean_m", NumberOrNull(map.accuracy_mean_m)},
      {"accuracy_median_m", NumberOrNull(map.accuracy_median_m)},
      {"precision", NumberOrNull(map.precision)},
      {"recall", NumberOrNull(map.recall)},
      {"fscore", NumberOrNull(map.fscore)},
      {"points", map.points},
      {"ghost_points", map.ghost_points},
      {"observed_samples", map.observed_samples},
  };
}

nlohmann::json OverlapToJson(const OverlapStats& overlap) {
  const bool any = overlap.pairs > 0;
  return {
      {"mean", any ? NumberOrNull(overlap.mean) : nlohmann::json(nullptr)},
      {"min", any ? NumberOrNull(overlap.min) : nlohmann::json(nullptr)},
      {"median", any ? NumberOrNull(overlap.median) : nlohmann::json(nullptr)},
      {"max", any ? NumberOrNull(overlap.max) : nlohmann::json(nullptr)},
      {"pairs", overlap.pairs},
  };
}

}  // namespace rgbdlab::eval
