#include "core/io/output_folder.hpp"

#include <cerrno>
#include <filesystem>
#include <stdexcept>
#include <system_error>

#include <signal.h>

#include "core/io/file_io.hpp"

namespace rgbdlab::io {
namespace {

namespace fs = std::filesystem;

// the files that only a folder of this kind holds: recognise folders written before the marker
std::vector<const char*> OwnFiles(OutputKind kind) {
  switch (kind) {
    case OutputKind::kDataset:
      return {"depth.txt", "calibration.yaml", "meta.json"};
    case OutputKind::kResult:
      return {"trajectory.txt", "frames.csv", "pipeline.yaml"};
    case OutputKind::kReport:
      return {"report.md"};
    case OutputKind::kExport:
      return {};  // exports came with the marker: an unmarked folder is not one
  }
  return {};
}

// the path made absolute and normalised, with the links that exist resolved
fs::path Normalised(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
  if (ec) p = fs::absolute(path).lexically_normal();
  std::string text = p.string();
  while (text.size() > 1 && text.back() == '/') text.pop_back();
  return text;
}

// the marker's word, or "" without a readable marker
std::string MarkerKind(const fs::path& folder) {
  std::error_code ec;
  const fs::path marker = folder / kOutputMarker;
  if (!fs::is_regular_file(marker, ec)) return "";
  std::string text;
  try {
    text = ReadTextFile(marker.string());
  } catch (const std::exception&) {
    return "";
  }
  // "rgbdlab dataset\n"
  const size_t space = text.find(' ');
  const size_t end = text.find_first_of(" \n", space + 1);
  return space == std::string::npos ? "" : text.substr(space + 1, end - space - 1);
}

bool ProcessIsGone(long pid) {
  return pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
}

}  // namespace

const char* ToString(OutputKind kind) {
  switch (kind) {
    case OutputKind::kDataset:
      return "dataset";
    case OutputKind::kResult:
      return "result";
    case OutputKind::kReport:
      return "report";
    case OutputKind::kExport:
      return "export";
  }
  return "?";
}

bool IsSameOrInside(const std::string& inner, const std::string& outer) {
  const fs::path a = Normalised(inner);
  const fs::path b = Normalised(outer);
  auto ai = a.begin();
  for (auto bi = b.begin(); bi != b.end(); ++bi, ++ai) {
    if (ai == a.end() || *ai != *bi) return false;
  }
  return true;
}

void CheckOutputFolder(const std::string& output,
                       OutputKind kind,
                       const std::vector<std::string>& input_folders,
                       const std::vector<std::string>& input_files) {
  const std::string what = std::string(ToString(kind)) + " folder";
  for (const std::string& input : input_files) {
    if (IsSameOrInside(output, input)) {
      throw std::invalid_argument("-o " + output + ": is the input " + input + "; write the " +
                                  what + " elsewhere");
    }
  }
  for (const std::string& input : input_folders) {
    if (IsSameOrInside(output, input)) {
      throw std::invalid_argument("-o " + output + ": is or lies inside the input " + input +
                                  "; write the " + what + " elsewhere");
    }
    if (IsSameOrInside(input, output)) {
      throw std::invalid_argument("-o " + output + ": holds the input " + input +
                                  ", which replacing it would delete; write the " + what +
                                  " elsewhere");
    }
  }
  std::error_code ec;
  const fs::file_status status = fs::status(output, ec);
  if (!fs::exists(status)) return;  // a new path
  if (!fs::is_directory(status)) {
    throw std::invalid_argument("-o " + output +
                                ": exists and is not a folder; rgbdlab replaces only a " + what +
                                " it wrote (choose a new path or remove it)");
  }
  if (fs::is_empty(output, ec) && !ec) return;
  const std::string marker = MarkerKind(output);
  if (marker == ToString(kind)) return;
  if (!marker.empty()) {
    throw std::invalid_argument("-o " + output + ": holds a " + marker +
                                " folder of rgbdlab (its .rgbdlab marker says so), not a " + what +
                                "; choose another path");
  }
  const std::vector<const char*> own = OwnFiles(kind);
  if (own.empty()) {
    throw std::invalid_argument("-o " + output + ": is a folder that rgbdlab did not write (no " +
                                kOutputMarker + " marker); rgbdlab replaces only an " + what +
                                " it wrote (choose a new path or remove it)");
  }
  for (const char* file : own) {
    if (!fs::exists(fs::path(output) / file, ec)) {
      throw std::invalid_argument("-o " + output + ": is a folder that rgbdlab did not write (no " +
                                  kOutputMarker + " marker, no " + file +
                                  "); rgbdlab replaces only a " + what +
                                  " it wrote (choose a new path or remove it)");
    }
  }
}

void WriteOutputMarker(const std::string& folder, OutputKind kind) {
  WriteFileAtomic((fs::path(folder) / kOutputMarker).string(),
                  std::string("rgbdlab ") + ToString(kind) +
                      "\n# written by rgbdlab: a folder it may replace (INTERFACE.md, Outputs)\n");
}

void RemoveStaleStaging(const std::string& path) {
  std::string trimmed = path;
  while (trimmed.size() > 1 && trimmed.back() == '/') trimmed.pop_back();
  const fs::path target(trimmed);
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string name = target.filename().string();
  std::error_code ec;
  if (!fs::is_directory(parent, ec)) return;
  std::vector<std::pair<fs::path, bool>> stale;  // path, whether it is an old folder moved aside
  for (const auto& entry : fs::directory_iterator(parent, ec)) {
    const std::string sibling = entry.path().filename().string();
    for (const std::string suffix : {".partial", ".old"}) {
      const std::string prefix = name + suffix;
      if (sibling.size() <= prefix.size() || sibling.compare(0, prefix.size(), prefix) != 0)
        continue;
      const std::string digits = sibling.substr(prefix.size());
      if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9)
        continue;
      if (ProcessIsGone(std::stol(digits))) stale.emplace_back(entry.path(), suffix == ".old");
    }
  }
  for (const auto& [sibling, is_old] : stale) {
    if (is_old && !fs::exists(target, ec)) {
      fs::rename(sibling, target, ec);  // the killed run's predecessor, back in its place
      if (!ec) continue;
    }
    fs::remove_all(sibling, ec);
  }
}

}  // namespace rgbdlab::io
