#include "slam/mapping/frame_stats.hpp"

namespace rgbdlab::slam {

const char* ToString(FrameDecision decision) {
  switch (decision) {
    case FrameDecision::kAccepted:
      return "accepted";
    case FrameDecision::kRejected:
      return "rejected";
    case FrameDecision::kForced:
      return "forced";
    case FrameDecision::kSkipped:
      return "skipped";
    case FrameDecision::kDropped:
      return "dropped";
  }
  return "unknown";
}

WorkCounts& WorkCounts::operator+=(const WorkCounts& other) {
  pixels += other.pixels;
  filter_points += other.filter_points;
  neighbour_searches += other.neighbour_searches;
  projective_pairs += other.projective_pairs;
  searched_pairs += other.searched_pairs;
  keypoints += other.keypoints;
  descriptor_comparisons += other.descriptor_comparisons;
  ransac_tests += other.ransac_tests;
  map_points += other.map_points;
  loop_candidates += other.loop_candidates;
  return *this;
}

}  // namespace rgbdlab::slam
