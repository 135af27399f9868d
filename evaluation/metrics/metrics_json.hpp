#pragma once

/// The metrics.json objects of INTERFACE.md for each metric's result. A value that could not be
/// computed (NaN) is written as null.

#include <nlohmann/json_fwd.hpp>

#include "evaluation/metrics/ate.hpp"
#include "evaluation/metrics/map_score.hpp"
#include "evaluation/metrics/overlap.hpp"
#include "evaluation/metrics/rpe.hpp"

namespace rgbdlab::eval {

/// The "ate" object: rmse_m, mean_m, median_m, std_m, min_m, max_m, pairs, alignment, scale.
nlohmann::json AteToJson(const AteResult& ate);

/// The rotational ATE (evo's APE angle_deg) as `rgbdlab ate --pose-relation rot --json` prints it:
/// rmse_deg, mean_deg, median_deg, std_deg, min_deg, max_deg, pairs, alignment, pose_relation.
nlohmann::json AteRotationToJson(const AteResult& ate);

/// The "rpe" object: delta, unit, trans_rmse_m, rot_rmse_deg, pairs, and the other statistics as
/// trans_{mean,median,std,min,max}_m and rot_{mean,median,std,min,max}_deg.
nlohmann::json RpeToJson(const RpeResult& rpe, const RpeConfig& config);

/// The "map" object: tau_m, accuracy_mean_m, accuracy_median_m, precision, recall, fscore, points,
/// and ghost_points, observed_samples. metrics.json's top-level "integrity" is its recall.
nlohmann::json MapScoreToJson(const MapScore& map);

/// The "overlap" object: mean, min, median, max (null without pairs) and pairs.
nlohmann::json OverlapToJson(const OverlapStats& overlap);

}  // namespace rgbdlab::eval
