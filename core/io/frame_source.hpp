#pragma once

#include <cstddef>
#include <optional>

#include "core/types.hpp"

namespace rgbdlab::io {

/// A stream of sensor frames: a recorded dataset, a live device or the simulator. SLAM reads
/// frames through this and cannot tell where they come from.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  /// The next frame, or std::nullopt at the end of the stream.
  /// @throws std::exception naming the file when a recorded frame cannot be read.
  virtual std::optional<SensorFrame> Next() = 0;
  /// Number of frames when known in advance, else 0.
  virtual std::size_t size_hint() const { return 0; }
};

}  // namespace rgbdlab::io
