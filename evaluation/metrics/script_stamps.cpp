#include "evaluation/metrics/script_stamps.hpp"

#include <charconv>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace rgbdlab::eval {

double ScriptSeconds(TimestampNs stamp_ns) {
  // print the exact decimal and let from_chars round it once, as Python's float() does
  const bool negative = stamp_ns < 0;
  const std::uint64_t abs_ns = negative ? static_cast<std::uint64_t>(-(stamp_ns + 1)) + 1
                                        : static_cast<std::uint64_t>(stamp_ns);
  char buffer[40];
  const int length = std::snprintf(buffer,
                                   sizeof(buffer),
                                   "%s%llu.%09llu",
                                   negative ? "-" : "",
                                   static_cast<unsigned long long>(abs_ns / 1'000'000'000),
                                   static_cast<unsigned long long>(abs_ns % 1'000'000'000));
  double seconds = 0.0;
  std::from_chars(buffer, buffer + length, seconds);
  return seconds;
}

ScriptStamps MakeScriptStamps(const Trajectory& trajectory, const std::string& what) {
  if (trajectory.T_parent_body.size() != trajectory.stamps_ns.size()) {
    throw std::invalid_argument(what + ": " + std::to_string(trajectory.stamps_ns.size()) +
                                " stamps but " + std::to_string(trajectory.T_parent_body.size()) +
                                " poses");
  }
  ScriptStamps out;
  out.seconds.reserve(trajectory.size());
  out.index.reserve(trajectory.size());
  for (size_t i = 0; i < trajectory.size(); ++i) {
    if (i > 0 && trajectory.stamps_ns[i] < trajectory.stamps_ns[i - 1]) {
      throw std::invalid_argument(what + ": timestamps decrease at pose " + std::to_string(i));
    }
    const double t = ScriptSeconds(trajectory.stamps_ns[i]);
    // a repeated dict key keeps the last value
    if (!out.seconds.empty() && out.seconds.back() == t) {
      out.index.back() = i;
      continue;
    }
    out.seconds.push_back(t);
    out.index.push_back(i);
  }
  return out;
}

}  // namespace rgbdlab::eval
