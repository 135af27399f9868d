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

}  // namespace rgbdlab::slam
