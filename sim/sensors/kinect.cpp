#include "sim/sensors/kinect.hpp"

#include <memory>
#include <mutex>
#include <stdexcept>
#include <utility>
#include <vector>

#include <tbb/parallel_invoke.h>
#include <tbb/task_arena.h>

#include "core/random.hpp"
#include "sim/sensors/kinect_depth_formation.hpp"
#include "sim/sensors/kinect_edge_effects.hpp"
#include "sim/sensors/kinect_ir_rays.hpp"
#include "sim/sensors/kinect_registration.hpp"
#include "sim/sensors/kinect_rgb_camera.hpp"
#include "sim/sensors/kinect_workspace.hpp"
#include "sim/world/world_model.hpp"

namespace rgbdlab::sim {
namespace {

// random streams of a frame, mixed with the seed
constexpr std::uint64_t kStreamEdges = 1;
constexpr std::uint64_t kStreamDepth = 2;
constexpr std::uint64_t kStreamRgb = 3;

// `*image` as (width x height) copy of `pixels`, in its own capacity
template <typename Image, typename Pixel>
void AssignImage(int width,
                 int height,
                 const std::vector<Pixel>& pixels,
                 Image* image,
                 std::vector<Pixel> Image::*data) {
  image->width = width;
  image->height = height;
  (image->*data).assign(pixels.begin(), pixels.end());
}

}  // namespace

struct KinectSensor::Workers {
  explicit Workers(int threads) : arena(threads == 0 ? tbb::task_arena::automatic : threads) {}

  // a workspace for one capture: a spare one if there is one, else a new one
  std::unique_ptr<kinect::Workspace> Take() {
    const std::lock_guard<std::mutex> lock(mutex);
    if (spare.empty()) return std::make_unique<kinect::Workspace>();
    std::unique_ptr<kinect::Workspace> w = std::move(spare.back());
    spare.pop_back();
    return w;
  }
  void Give(std::unique_ptr<kinect::Workspace> w) {
    const std::lock_guard<std::mutex> lock(mutex);
    spare.push_back(std::move(w));
  }

  tbb::task_arena arena;
  std::mutex mutex;
  std::vector<std::unique_ptr<kinect::Workspace>> spare;
};

KinectSensor::KinectSensor(const KinectConfig& config, const WorldModel& world, int threads)
    : config_(config), world_(world) {
  if (const auto error = config_.Validate()) throw std::invalid_argument(*error);
  if (threads < 0) throw std::invalid_argument("KinectSensor: threads must be >= 0");
  workers_ = std::make_unique<Workers>(threads);
  depth_of_raw_ = kinect::DepthOfRawTable(config_);
}

KinectSensor::~KinectSensor() = default;

KinectCapture KinectSensor::Capture(const Pose& T_world_ir,
                                    TimestampNs t_ns,
                                    std::uint64_t seed,
                                    std::uint64_t frame_index) const {
  KinectCapture capture;
  Capture(T_world_ir, t_ns, seed, frame_index, &capture);
  return capture;
}

void KinectSensor::Capture(const Pose& T_world_ir,
                           TimestampNs t_ns,
                           std::uint64_t seed,
                           std::uint64_t frame_index,
                           KinectCapture* out) const {
  const KinectConfig& c = config_;
  tbb::task_arena& arena = workers_->arena;
  std::unique_ptr<kinect::Workspace> ws = workers_->Take();
  const size_t n_ir = static_cast<size_t>(c.ir_intrinsics.width) * c.ir_intrinsics.height;
  const size_t n_rgb = static_cast<size_t>(c.rgb_intrinsics.width) * c.rgb_intrinsics.height;
  ws->Resize(n_ir, n_rgb);
  const WorldSnapshot world = world_.SceneAt(t_ns);

  // the rgb camera's truth is the output when registered; every pixel is written, so the reused
  // images need no clearing
  if (c.register_depth) {
    out->truth_depth.width = out->labels.width = c.rgb_intrinsics.width;
    out->truth_depth.height = out->labels.height = c.rgb_intrinsics.height;
    out->truth_depth.depth_m.resize(n_rgb);
    out->labels.ids.resize(n_rgb);
  }
  const auto ir_chain = [&] {
    // 1. ir rays and the projector's shadow: depth, incidence, ids, 1/Z of the returns
    kinect::CastIrRays(c, world, T_world_ir, arena, ws.get());
    // 2a. the pixels whose correlation window straddles a discontinuity
    if (c.edges.enabled || c.noise.lateral) kinect::FindEdges(c, arena, ws.get());
    // 2b. correlation-window holes and mixed pixels at those edges
    if (c.edges.enabled) {
      kinect::ApplyEdgeEffects(c, DeriveSeed(seed, kStreamEdges, frame_index), arena, ws.get());
    }
    // 2c. lateral and axial noise, raw-disparity grid, millimetres (and 4a, rows into rgb)
    kinect::FormDepth(
        c, depth_of_raw_, DeriveSeed(seed, kStreamDepth, frame_index), arena, ws.get());
  };
  const auto rgb_camera = [&] {
    // 3. rgb rays: colour with light and noise, and the rgb camera's truth
    kinect::CastRgbRays(c,
                        world,
                        T_world_ir * c.T_ir_rgb,
                        DeriveSeed(seed, kStreamRgb, frame_index),
                        arena,
                        &out->rgb,
                        c.register_depth ? out->truth_depth.depth_m.data() : ws->z_rgb.data(),
                        c.register_depth ? out->labels.ids.data() : ws->ids_rgb.data());
  };
  // the two are independent until registration: run at once, a thread that finishes its share
  // of one stage's rows takes rows of the other instead of waiting at the stage's end. Every
  // stage draws its noise by row, so the bytes do not depend on the schedule.
  arena.execute([&] { tbb::parallel_invoke(ir_chain, rgb_camera); });

  // 4b. registration: the measured depth's z-buffer in the rgb camera; else the ir images
  const int Wi = c.ir_intrinsics.width, Hi = c.ir_intrinsics.height;
  if (c.register_depth) {
    kinect::RegisterToRgb(c, arena, *ws, &out->depth);
  } else {
    AssignImage(Wi, Hi, ws->depth_ir, &out->depth, &DepthImage::depth_m);
    AssignImage(Wi, Hi, ws->z_ir, &out->truth_depth, &DepthImage::depth_m);
    AssignImage(Wi, Hi, ws->ids_ir, &out->labels, &LabelImage::ids);
  }
  out->intrinsics = depth_intrinsics();
  out->T_ir_camera = T_ir_camera();
  workers_->Give(std::move(ws));
}

}  // namespace rgbdlab::sim
