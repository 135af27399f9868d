#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "slam/dynamic/detector.hpp"

namespace rgbdlab::slam {
namespace {

// the frame's RGB as an OpenCV image (no copy)
cv::Mat RgbMat(const RgbImage& rgb) {
  if (rgb.empty()) throw std::invalid_argument("person detector: the frame has no RGB image");
  return cv::Mat(rgb.height, rgb.width, CV_8UC3, const_cast<std::uint8_t*>(rgb.rgb.data()));
}

// a box clipped to the image; false when nothing is left
bool Clip(int width, int height, DetectionBox* box) {
  const int x0 = std::max(box->x, 0), y0 = std::max(box->y, 0);
  const int x1 = std::min(box->x + box->width, width), y1 = std::min(box->y + box->height, height);
  if (x1 <= x0 || y1 <= y0) return false;
  *box = {x0, y0, x1 - x0, y1 - y0, box->score};
  return true;
}

// what part of a person a cascade finds
enum class Part { kFace, kUpperBody, kBody };

Part PartOf(const std::string& cascade) {
  if (cascade.find("face") != std::string::npos) return Part::kFace;
  if (cascade.find("upperbody") != std::string::npos) return Part::kUpperBody;
  return Part::kBody;
}

// the whole person below a face or upper-body hit: a head is 1/7.5 of an adult's height and the
// shoulders are about 3 face widths (an upper-body hit spans head and shoulders, 2.5 heads tall)
DetectionBox ExtendToBody(const cv::Rect& r, Part part, double score) {
  if (part == Part::kBody) return {r.x, r.y, r.width, r.height, score};
  const double cx = r.x + 0.5 * r.width;
  const double width = part == Part::kFace ? 3.0 * r.width : r.width;
  const double height = part == Part::kFace ? 7.5 * r.height : 3.0 * r.height;
  const double top = part == Part::kFace ? r.y - 0.1 * r.height : r.y;
  return {static_cast<int>(std::lround(cx - 0.5 * width)),
          static_cast<int>(std::lround(top)),
          static_cast<int>(std::lround(width)),
          static_cast<int>(std::lround(height)),
          score};
}

class HaarDetector final : public Detector {
 public:
  explicit HaarDetector(const HaarConfig& config) : config_(config) {
    if (const auto error = config_.Validate()) throw std::invalid_argument(*error);
    for (const std::string& name : config_.cascades) {
      const std::string path = config_.cascade_dir + "/" + name;
      cascades_.emplace_back();
      if (!cascades_.back().load(path)) {
        throw std::runtime_error(path + ": cannot load the Haar cascade (Debian: opencv-data)");
      }
    }
  }

  Detections Detect(const DetectorInput& input) override {
    const RgbImage& rgb = input.frame->rgb;
    cv::Mat grey;
    cv::cvtColor(RgbMat(rgb), grey, cv::COLOR_RGB2GRAY);
    cv::equalizeHist(grey, grey);
    Detections out;
    for (size_t c = 0; c < cascades_.size(); ++c) {
      std::vector<cv::Rect> hits;
      std::vector<int> levels;
      std::vector<double> weights;
      cascades_[c].detectMultiScale(grey,
                                    hits,
                                    levels,
                                    weights,
                                    config_.scale_factor,
                                    config_.min_neighbors,
                                    0,
                                    cv::Size(config_.min_size_px, config_.min_size_px),
                                    cv::Size(),
                                    true);
      const Part part = config_.extend_to_body ? PartOf(config_.cascades[c]) : Part::kBody;
      for (size_t i = 0; i < hits.size(); ++i) {
        const double score = i < weights.size() ? weights[i] : 0.0;
        if (score < config_.min_score) continue;
        DetectionBox box = ExtendToBody(hits[i], part, score);
        if (Clip(rgb.width, rgb.height, &box)) out.boxes.push_back(box);
      }
    }
    return out;
  }

 private:
  HaarConfig config_;
  std::vector<cv::CascadeClassifier> cascades_;
};

class HogDetector final : public Detector {
 public:
  explicit HogDetector(const HogConfig& config) : config_(config) {
    if (const auto error = config_.Validate()) throw std::invalid_argument(*error);
    hog_.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
  }

  Detections Detect(const DetectorInput& input) override {
    const RgbImage& rgb = input.frame->rgb;
    cv::Mat image = RgbMat(rgb);
    if (config_.upscale > 1.0) {
      cv::resize(image, image, cv::Size(), config_.upscale, config_.upscale, cv::INTER_LINEAR);
    }
    std::vector<cv::Rect> found;
    std::vector<double> weights;
    hog_.detectMultiScale(image,
                          found,
                          weights,
                          config_.hit_threshold,
                          cv::Size(config_.win_stride_px, config_.win_stride_px),
                          cv::Size(),
                          config_.scale,
                          config_.group_threshold,
                          false);
    Detections out;
    for (size_t i = 0; i < found.size(); ++i) {
      cv::Rect2d r(found[i].x / config_.upscale,
                   found[i].y / config_.upscale,
                   found[i].width / config_.upscale,
                   found[i].height / config_.upscale);
      if (config_.shrink_to_person) {
        r = cv::Rect2d(r.x + 0.1 * r.width, r.y + 0.07 * r.height, 0.8 * r.width, 0.8 * r.height);
      }
      DetectionBox box{static_cast<int>(std::lround(r.x)),
                       static_cast<int>(std::lround(r.y)),
                       static_cast<int>(std::lround(r.width)),
                       static_cast<int>(std::lround(r.height)),
                       i < weights.size() ? weights[i] : 0.0};
      if (Clip(rgb.width, rgb.height, &box)) out.boxes.push_back(box);
    }
    return out;
  }

 private:
  HogConfig config_;
  cv::HOGDescriptor hog_;
};

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

class DnnDetector final : public Detector {
 public:
  explicit DnnDetector(const DnnConfig& config) : config_(config) {
    if (const auto error = config_.Validate()) throw std::invalid_argument(*error);
    if (config_.model.empty()) throw std::invalid_argument("DnnConfig::model must name a file");
    onnx_ = EndsWith(config_.model, ".onnx");
    try {
      net_ = onnx_ ? cv::dnn::readNetFromONNX(config_.model)
                   : cv::dnn::readNetFromDarknet(config_.model, config_.weights);
    } catch (const cv::Exception& e) {
      throw std::runtime_error(config_.model + ": cannot load the network: " + e.err);
    }
    if (net_.empty()) throw std::runtime_error(config_.model + ": cannot load the network");
    outputs_ = net_.getUnconnectedOutLayersNames();
  }

  Detections Detect(const DetectorInput& input) override {
    const RgbImage& rgb = input.frame->rgb;
    // the RGB image scaled to [0, 1] at the network's input size
    const cv::Mat blob =
        cv::dnn::blobFromImage(RgbMat(rgb),
                               1.0 / 255.0,
                               cv::Size(config_.input_width_px, config_.input_height_px),
                               cv::Scalar(),
                               false,
                               false);
    net_.setInput(blob);
    std::vector<cv::Mat> outs;
    net_.forward(outs, outputs_);
    std::vector<cv::Rect> rects;
    std::vector<float> scores;
    for (const cv::Mat& out : outs) Collect(out, rgb.width, rgb.height, &rects, &scores);
    // non-maximum suppression
    std::vector<int> keep;
    cv::dnn::NMSBoxes(rects,
                      scores,
                      static_cast<float>(config_.score_threshold),
                      static_cast<float>(config_.nms_threshold),
                      keep);
    Detections detections;
    for (const int i : keep) {
      DetectionBox box{rects[i].x, rects[i].y, rects[i].width, rects[i].height, scores[i]};
      if (Clip(rgb.width, rgb.height, &box)) detections.boxes.push_back(box);
    }
    return detections;
  }

 private:
  // the person rows of one output: YOLO rows (cx, cy, w, h, objectness, classes...); darknet's
  // layers give input-relative coordinates and class scores that include the objectness, ONNX
  // exports (YOLOv5) input pixels and bare class probabilities
  void Collect(const cv::Mat& out,
               int width,
               int height,
               std::vector<cv::Rect>* rects,
               std::vector<float>* scores) const {
    const int cols = out.size[out.dims - 1];
    if (cols < 5 + config_.person_class + 1) return;
    const cv::Mat rows = out.reshape(1, static_cast<int>(out.total() / cols));
    const double sx = onnx_ ? 1.0 / config_.input_width_px : 1.0;
    const double sy = onnx_ ? 1.0 / config_.input_height_px : 1.0;
    for (int r = 0; r < rows.rows; ++r) {
      const float* row = rows.ptr<float>(r);
      const float cls = row[5 + config_.person_class];
      const float score = onnx_ ? row[4] * cls : cls;
      if (score < config_.score_threshold) continue;
      const double w = row[2] * sx * width, h = row[3] * sy * height;
      const double x = row[0] * sx * width - 0.5 * w, y = row[1] * sy * height - 0.5 * h;
      rects->emplace_back(static_cast<int>(std::lround(x)),
                          static_cast<int>(std::lround(y)),
                          static_cast<int>(std::lround(w)),
                          static_cast<int>(std::lround(h)));
      scores->push_back(score);
    }
  }

  DnnConfig config_;
  bool onnx_ = false;
  cv::dnn::Net net_;
  std::vector<std::string> outputs_;
};

}  // namespace

std::optional<std::string> HaarConfig::Validate() const {
  if (cascades.empty()) return "HaarConfig::cascades must name at least one cascade";
  if (!(scale_factor > 1.0)) return "HaarConfig::scale_factor must be > 1";
  if (min_neighbors < 0) return "HaarConfig::min_neighbors must be >= 0";
  if (min_size_px < 1) return "HaarConfig::min_size_px must be >= 1";
  return std::nullopt;
}

std::optional<std::string> HogConfig::Validate() const {
  if (win_stride_px < 1) return "HogConfig::win_stride_px must be >= 1";
  if (!(scale > 1.0)) return "HogConfig::scale must be > 1";
  if (!(group_threshold >= 0.0)) return "HogConfig::group_threshold must be >= 0";
  if (!(upscale >= 1.0)) return "HogConfig::upscale must be >= 1";
  return std::nullopt;
}

std::optional<std::string> DnnConfig::Validate() const {
  if (input_width_px < 1 || input_height_px < 1) {
    return "DnnConfig::input_width_px and input_height_px must be >= 1";
  }
  if (person_class < 0) return "DnnConfig::person_class must be >= 0";
  if (!(score_threshold >= 0.0 && score_threshold <= 1.0)) {
    return "DnnConfig::score_threshold must be in [0, 1]";
  }
  if (!(nms_threshold >= 0.0 && nms_threshold <= 1.0)) {
    return "DnnConfig::nms_threshold must be in [0, 1]";
  }
  return std::nullopt;
}

std::unique_ptr<Detector> MakeHaarDetector(const HaarConfig& config) {
  return std::make_unique<HaarDetector>(config);
}
std::unique_ptr<Detector> MakeHogDetector(const HogConfig& config) {
  return std::make_unique<HogDetector>(config);
}
std::unique_ptr<Detector> MakeDnnDetector(const DnnConfig& config) {
  return std::make_unique<DnnDetector>(config);
}

std::vector<std::uint8_t> GreyImage(const RgbImage& rgb) {
  std::vector<std::uint8_t> grey(static_cast<size_t>(rgb.width) * rgb.height);
  cv::Mat out(rgb.height, rgb.width, CV_8UC1, grey.data());
  cv::cvtColor(RgbMat(rgb), out, cv::COLOR_RGB2GRAY);
  return grey;
}

}  // namespace rgbdlab::slam
