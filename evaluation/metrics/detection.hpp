#pragma once

/// Scores of a person detector against true boxes (paper 002, Table I): box precision and recall
/// at an IoU threshold, the average precision of PASCAL VOC (its mAP for one class), and the
/// frame-level accuracy "this frame shows a person".

#include <vector>

namespace rgbdlab::eval {

/// An axis-aligned box in image pixels: columns [x, x + width), rows [y, y + height).
struct ScoredBox {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
  double score = 0.0;  ///< The detector's confidence (unused for true boxes).
};

/// Intersection over union of two boxes; 0 when both are empty.
double BoxIou(const ScoredBox& a, const ScoredBox& b);

/// One frame: what the detector found and what was there.
struct DetectionFrame {
  std::vector<ScoredBox> detections;
  std::vector<ScoredBox> truth;
};

/// The scores of DetectionStatsOf().
struct DetectionStats {
  int frames = 0;
  int truth_boxes = 0;
  int detections = 0;
  int true_positives = 0;  ///< Detections matched to a true box at IoU >= the threshold.
  double precision = -1;   ///< true_positives / detections; -1 without detections.
  double recall = -1;      ///< true_positives / truth_boxes; -1 without true boxes.
  /// VOC average precision over all frames' detections ranked by score: the area under the
  /// precision-recall curve with precision made monotone (all points, VOC 2010 on); -1 without
  /// true boxes.
  double average_precision = -1;
  /// Share of frames where "a detection" agrees with "a true box" [1]; -1 without frames.
  double frame_accuracy = -1;
};

/// Matches each frame's detections to its true boxes greedily in order of falling score (a true
/// box matches once; the best IoU of the unmatched ones, if >= iou_threshold), as VOC does.
DetectionStats DetectionStatsOf(const std::vector<DetectionFrame>& frames,
                                double iou_threshold = 0.5);

}  // namespace rgbdlab::eval
