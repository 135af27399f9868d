#include "evaluation/metrics/detection.hpp"

#include <algorithm>
#include <numeric>

namespace rgbdlab::eval {

double BoxIou(const ScoredBox& a, const ScoredBox& b) {
  const int x0 = std::max(a.x, b.x), y0 = std::max(a.y, b.y);
  const int x1 = std::min(a.x + a.width, b.x + b.width);
  const int y1 = std::min(a.y + a.height, b.y + b.height);
  const double inter = std::max(0, x1 - x0) * static_cast<double>(std::max(0, y1 - y0));
  const double uni =
      static_cast<double>(a.width) * a.height + static_cast<double>(b.width) * b.height - inter;
  return uni > 0.0 ? inter / uni : 0.0;
}

DetectionStats DetectionStatsOf(const std::vector<DetectionFrame>& frames, double iou_threshold) {
  DetectionStats stats;
  stats.frames = static_cast<int>(frames.size());
  // every detection with its score and whether it matched, over all frames
  std::vector<std::pair<double, bool>> ranked;
  int frames_right = 0;
  for (const DetectionFrame& frame : frames) {
    stats.truth_boxes += static_cast<int>(frame.truth.size());
    stats.detections += static_cast<int>(frame.detections.size());
    frames_right += frame.detections.empty() == frame.truth.empty() ? 1 : 0;
    std::vector<size_t> order(frame.detections.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      return frame.detections[a].score > frame.detections[b].score;
    });
    std::vector<bool> taken(frame.truth.size(), false);
    for (const size_t d : order) {
      double best = iou_threshold;
      int match = -1;
      for (size_t t = 0; t < frame.truth.size(); ++t) {
        const double iou = BoxIou(frame.detections[d], frame.truth[t]);
        if (!taken[t] && iou >= best) best = iou, match = static_cast<int>(t);
      }
      if (match >= 0) taken[static_cast<size_t>(match)] = true;
      ranked.emplace_back(frame.detections[d].score, match >= 0);
      stats.true_positives += match >= 0 ? 1 : 0;
    }
  }
  if (stats.detections > 0) stats.precision = double(stats.true_positives) / stats.detections;
  if (stats.frames > 0) stats.frame_accuracy = double(frames_right) / stats.frames;
  if (stats.truth_boxes == 0) return stats;
  stats.recall = double(stats.true_positives) / stats.truth_boxes;

  // the precision-recall curve down the ranking, precision made monotone, its area
  std::stable_sort(
      ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<double> precision, recall;
  int tp = 0;
  for (size_t i = 0; i < ranked.size(); ++i) {
    tp += ranked[i].second ? 1 : 0;
    precision.push_back(double(tp) / double(i + 1));
    recall.push_back(double(tp) / stats.truth_boxes);
  }
  for (size_t i = precision.size(); i-- > 1;) {
    precision[i - 1] = std::max(precision[i - 1], precision[i]);
  }
  double ap = 0.0, last_recall = 0.0;
  for (size_t i = 0; i < precision.size(); ++i) {
    ap += (recall[i] - last_recall) * precision[i];
    last_recall = recall[i];
  }
  stats.average_precision = ap;
  return stats;
}

}  // namespace rgbdlab::eval
