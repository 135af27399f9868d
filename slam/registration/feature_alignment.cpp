#include "slam/registration/feature_alignment.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/random.hpp"
#include "slam/filters/random_sampling.hpp"
#include "slam/preprocess/depth_to_cloud.hpp"
#include "slam/registration/rigid_fit.hpp"

namespace rgbdlab::slam {

namespace {

// a FeatureSet's descriptors as the cv::Mat that OpenCV's matcher takes (no copy)
struct Keypoints {
  const std::vector<Eigen::Vector3d>& points;
  cv::Mat descriptors;
};

Keypoints Wrap(const FeatureSet& set) {
  if (set.descriptors.size() != set.points.size() * FeatureSet::kDescriptorBytes) {
    throw std::invalid_argument("AlignFeatures: a FeatureSet has " +
                                std::to_string(set.descriptors.size()) + " descriptor bytes for " +
                                std::to_string(set.points.size()) + " points");
  }
  const int rows = static_cast<int>(set.points.size());
  return {set.points,
          cv::Mat(rows,
                  FeatureSet::kDescriptorBytes,
                  CV_8U,
                  const_cast<std::uint8_t*>(set.descriptors.data()))};
}

// `which` is "", "source " or "target "
void CheckFrame(const SensorFrame& frame, const char* which) {
  const CameraIntrinsics& K = frame.intrinsics;
  if (frame.rgb.width != K.width || frame.rgb.height != K.height ||
      frame.rgb.rgb.size() != static_cast<size_t>(K.width) * K.height * 3) {
    throw std::invalid_argument(std::string("AlignFeatures: the ") + which +
                                "frame has no RGB image of the intrinsics' size");
  }
  if (frame.depth.width != K.width || frame.depth.height != K.height ||
      frame.depth.depth_m.size() != static_cast<size_t>(K.width) * K.height) {
    throw std::invalid_argument(std::string("AlignFeatures: the ") + which +
                                "frame's depth does not match its intrinsics");
  }
}

int CountInliers(const std::vector<Eigen::Vector3d>& p,
                 const std::vector<Eigen::Vector3d>& q,
                 const Pose& T,
                 const std::vector<double>& threshold_sq,
                 std::vector<int>* inliers) {
  if (inliers != nullptr) inliers->clear();
  int count = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    if ((T * p[i] - q[i]).squaredNorm() < threshold_sq[i]) {
      ++count;
      if (inliers != nullptr) inliers->push_back(static_cast<int>(i));
    }
  }
  return count;
}

}  // namespace

std::optional<std::string> FeatureAlignmentConfig::Validate() const {
  if (num_features < 10) return "FeatureAlignmentConfig::num_features must be >= 10";
  if (!(ratio > 0.0 && ratio <= 1.0)) return "FeatureAlignmentConfig::ratio must be in (0, 1]";
  if (!(min_depth_m >= 0.0)) return "FeatureAlignmentConfig::min_depth_m must be >= 0";
  if (!(max_depth_m > min_depth_m)) {
    return "FeatureAlignmentConfig::max_depth_m must be > min_depth_m";
  }
  if (ransac_iterations < 1) return "FeatureAlignmentConfig::ransac_iterations must be >= 1";
  if (!(inlier_threshold_m > 0.0)) return "FeatureAlignmentConfig::inlier_threshold_m must be > 0";
  if (!(inlier_reference_depth_m >= 0.0)) {
    return "FeatureAlignmentConfig::inlier_reference_depth_m must be >= 0";
  }
  if (min_inliers < 3) return "FeatureAlignmentConfig::min_inliers must be >= 3";
  return std::nullopt;
}

FeatureSet DetectFeatures(const SensorFrame& frame, const FeatureAlignmentConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  CheckFrame(frame, "");
  // ORB on the grey image
  const cv::Mat rgb(
      frame.rgb.height, frame.rgb.width, CV_8UC3, const_cast<std::uint8_t*>(frame.rgb.rgb.data()));
  cv::Mat grey;
  cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
  const cv::Ptr<cv::ORB> orb = cv::ORB::create(config.num_features);
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  orb->detectAndCompute(grey, cv::noArray(), keypoints, descriptors);

  // keypoints without valid depth are dropped
  FeatureSet out;
  for (size_t i = 0; i < keypoints.size(); ++i) {
    const int u = static_cast<int>(std::lround(keypoints[i].pt.x));
    const int v = static_cast<int>(std::lround(keypoints[i].pt.y));
    if (u < 0 || v < 0 || u >= frame.depth.width || v >= frame.depth.height) continue;
    const double z = frame.depth.at(u, v);
    if (!(z >= config.min_depth_m && z <= config.max_depth_m)) continue;
    out.points.push_back(BackProject(frame.intrinsics, keypoints[i].pt.x, keypoints[i].pt.y, z));
    const std::uint8_t* row = descriptors.ptr<std::uint8_t>(static_cast<int>(i));
    out.descriptors.insert(out.descriptors.end(), row, row + FeatureSet::kDescriptorBytes);
  }
  return out;
}

FeatureAlignmentResult AlignFeatures(const SensorFrame& source,
                                     const SensorFrame& target,
                                     const FeatureAlignmentConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  CheckFrame(source, "source ");
  CheckFrame(target, "target ");
  return AlignFeatures(DetectFeatures(source, config), DetectFeatures(target, config), config);
}

FeatureAlignmentResult AlignFeatures(const FeatureSet& source_set,
                                     const FeatureSet& target_set,
                                     const FeatureAlignmentConfig& config) {
  if (const auto error = config.Validate()) throw std::invalid_argument(*error);
  FeatureAlignmentResult result;

  // keypoints with depth in both frames
  const Keypoints src = Wrap(source_set);
  const Keypoints tgt = Wrap(target_set);
  result.keypoints_source = static_cast<int>(src.points.size());
  result.keypoints_target = static_cast<int>(tgt.points.size());
  if (src.points.size() < 3 || tgt.points.size() < 3) {
    result.message = "too few keypoints with depth";
    return result;
  }

  // matching: Hamming distance, ratio test or mutual best
  std::vector<Eigen::Vector3d> p;
  std::vector<Eigen::Vector3d> q;
  if (config.cross_check) {
    cv::BFMatcher matcher(cv::NORM_HAMMING, true);
    std::vector<cv::DMatch> matches;
    matcher.match(src.descriptors, tgt.descriptors, matches);
    for (const cv::DMatch& m : matches) {
      p.push_back(src.points[static_cast<size_t>(m.queryIdx)]);
      q.push_back(tgt.points[static_cast<size_t>(m.trainIdx)]);
    }
  } else {
    cv::BFMatcher matcher(cv::NORM_HAMMING, false);
    std::vector<std::vector<cv::DMatch>> knn;
    matcher.knnMatch(src.descriptors, tgt.descriptors, knn, 2);
    for (const auto& m : knn) {
      if (m.size() < 2 || m[0].distance < config.ratio * m[1].distance) {
        if (m.empty()) continue;
        p.push_back(src.points[static_cast<size_t>(m[0].queryIdx)]);
        q.push_back(tgt.points[static_cast<size_t>(m[0].trainIdx)]);
      }
    }
  }
  result.matches = static_cast<int>(p.size());
  if (p.size() < 3) {
    result.message = "fewer than 3 matches";
    return result;
  }

  // ransac: rigid fit to 3 random matches, scored by inlier count
  // each match's inlier distance, grown with the square of its farther end's depth beyond
  // inlier_reference_depth_m as the Kinect's depth error grows
  std::vector<double> threshold_sq(p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    double threshold = config.inlier_threshold_m;
    if (config.inlier_reference_depth_m > 0.0) {
      const double ratio = std::max(p[i].z(), q[i].z()) / config.inlier_reference_depth_m;
      threshold *= std::max(1.0, ratio * ratio);
    }
    threshold_sq[i] = threshold * threshold;
  }
  Rng rng(config.seed);
  Pose best = Pose::Identity();
  int best_count = -1;
  for (int it = 0; it < config.ransac_iterations; ++it) {
    const std::vector<size_t> pick = SampleIndices(p.size(), 3, &rng);
    const PointCloud sp = {p[pick[0]], p[pick[1]], p[pick[2]]};
    const PointCloud sq = {q[pick[0]], q[pick[1]], q[pick[2]]};
    // skip degenerate (nearly collinear) samples
    if ((sp[1] - sp[0]).cross(sp[2] - sp[0]).norm() < 1e-6) continue;
    const Pose T = FitRigid(sp, sq);
    const int count = CountInliers(p, q, T, threshold_sq, nullptr);
    if (count > best_count) {
      best_count = count;
      best = T;
    }
  }

  // refinement: least squares on the inliers, twice
  std::vector<int> inliers;
  CountInliers(p, q, best, threshold_sq, &inliers);
  for (int round = 0; round < 2 && inliers.size() >= 3; ++round) {
    PointCloud ip;
    PointCloud iq;
    for (const int i : inliers) {
      ip.push_back(p[static_cast<size_t>(i)]);
      iq.push_back(q[static_cast<size_t>(i)]);
    }
    best = FitRigid(ip, iq);
    CountInliers(p, q, best, threshold_sq, &inliers);
  }
  double sum_sq = 0.0;
  for (const int i : inliers) {
    sum_sq += (best * p[static_cast<size_t>(i)] - q[static_cast<size_t>(i)]).squaredNorm();
    result.inlier_source.push_back(p[static_cast<size_t>(i)]);
    result.inlier_target.push_back(q[static_cast<size_t>(i)]);
  }
  result.T_target_source = best;
  result.inliers = static_cast<int>(inliers.size());
  result.inlier_rmse_m = inliers.empty() ? -1.0 : std::sqrt(sum_sq / inliers.size());
  result.success = result.inliers >= config.min_inliers;
  if (!result.success) result.message = "too few inliers";
  return result;
}

}  // namespace rgbdlab::slam
