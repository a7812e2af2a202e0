#include "sim/gap8_node.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>

#include "nn/nn_cluster.h"
#include "nn/nn_engine.h"
#include "nn/nn_model.h"
#include "nn/nn_plan.h"
#include "sim/bus.hpp"

namespace sim {

namespace {

struct FreeDeleter {
  void operator()(void *p) const { std::free(p); }
};
using Aligned = std::unique_ptr<uint8_t, FreeDeleter>;

// 16-byte aligned bytes (the loader needs 4, the engine's arena 16).
Aligned aligned_bytes(size_t n) {
  void *p = std::aligned_alloc(16, (n + 16u) & ~static_cast<size_t>(15u));
  if (p == nullptr)
    throw Gap8Error("GAP8 node: out of memory (" + std::to_string(n) + " bytes)");
  return Aligned(static_cast<uint8_t *>(p));
}

}  // namespace

struct Gap8Node::Buffers {
  Aligned model;
  size_t model_size = 0;
  std::unique_ptr<nn_plan_t> plan = std::make_unique<nn_plan_t>();
  Aligned arena;
  size_t arena_size = 0;
};

static Gap8NodeConfig resolved(const Gap8NodeConfig &cfg) {
  Gap8NodeConfig c = cfg;
  if (c.model_id < 0 || c.model_id >= static_cast<int>(LINK_MODEL_COUNT))
    throw Gap8Error("GAP8 node: model id " + std::to_string(c.model_id) + " is not 0..2");
  if (c.threads < 1 || c.threads > static_cast<int>(NN_CLUSTER_MAX_CORES))
    throw Gap8Error("GAP8 node: threads must be 1..8");
  c.detector.model_id = static_cast<uint8_t>(c.model_id);
  if (c.timing_from_model_id)
    c.timing = gap8_timing_table2(c.model_id);
  return c;
}

Gap8Node::Gap8Node(lcm::LCM &lcm, const Gap8NodeConfig &cfg)
    : lcm_(lcm),
      cfg_(resolved(cfg)),
      timing_(cfg_.timing),
      buf_(std::make_unique<Buffers>()),
      out_(NN_DETECTOR_OUT_MAX) {
  const std::string &path = cfg_.model_path;
  std::ifstream f(path, std::ios::binary);
  if (!f)
    throw Gap8Error(path + ": cannot open the model file");
  const std::vector<char> bytes((std::istreambuf_iterator<char>(f)),
                                std::istreambuf_iterator<char>());
  buf_->model_size = bytes.size();
  buf_->model = aligned_bytes(bytes.size());
  std::copy(bytes.begin(), bytes.end(), buf_->model.get());
  char msg[256];
  scout_status_t st = nn_model_load(&model_, buf_->model.get(), buf_->model_size, msg, sizeof msg);
  if (st != SCOUT_OK)
    throw Gap8Error(path + ": invalid model (" + scout_status_name(st) + "): " + msg);
  st = nn_plan_make(buf_->plan.get(), &model_, 0, 0, msg, sizeof msg);
  if (st != SCOUT_OK)
    throw Gap8Error(path + ": no memory plan (" + scout_status_name(st) + "): " + msg);
  // The options scout-nn run uses for a .pgm frame (reference path, gray where supported).
  nn_engine_options_t opt = nn_engine_options_default();
  opt.kernels = cfg_.kernels;
  opt.fuse = cfg_.fuse ? 1 : 0;
  opt.gray_input = cfg_.gray && nn_engine_gray_supported(&model_) ? 1 : 0;
  buf_->arena_size = nn_engine_arena_size(&model_, buf_->plan.get());
  buf_->arena = aligned_bytes(buf_->arena_size);
  st = nn_engine_init(&engine_, &model_, buf_->plan.get(), &opt, buf_->arena.get(),
                      buf_->arena_size, msg, sizeof msg);
  if (st != SCOUT_OK)
    throw Gap8Error(path + ": " + msg);
  nn_engine_t *engines[LINK_MODEL_COUNT] = {nullptr, nullptr, nullptr};
  engines[cfg_.model_id] = &engine_;
  st = nn_detector_init(&det_, &cfg_.detector, engines, msg, sizeof msg);
  if (st != SCOUT_OK)
    throw Gap8Error(path + ": " + msg);
  sub_ = bus_subscribe<Gap8Node, &Gap8Node::on_frame>(lcm_, kChanFrame, this);
}

Gap8Node::~Gap8Node() {
  if (sub_ != nullptr)
    lcm_unsubscribe(lcm_.getUnderlyingLCM(), sub_);
}

uint64_t Gap8Node::model_macs() const {
  uint64_t macs = 0;
  for (uint32_t li = 0; li < model_.header->num_layers; ++li)
    macs += nn_model_layer_macs(&model_, &model_.layers[li]);
  return macs;
}

scout_lcm::link_bytes_t Gap8Node::process(const scout_lcm::camera_frame_t &frame) {
  ++frames_;
  // A message whose size fields disagree with its pixels is a camera error, not a crash.
  const bool consistent = frame.width > 0 && frame.height > 0 &&
                          frame.size == static_cast<int32_t>(frame.width) * frame.height &&
                          frame.data.size() == static_cast<size_t>(frame.size);
  const uint32_t t_ms = static_cast<uint32_t>(frame.time_ms < 0 ? 0 : frame.time_ms);
  const bool cluster = cfg_.threads > 1;
  if (cluster && nn_cluster_open(static_cast<uint32_t>(cfg_.threads)) != SCOUT_OK)
    throw Gap8Error("GAP8 node: cannot open the cluster with " + std::to_string(cfg_.threads) +
                    " threads");
  size_t n = 0;
  const scout_status_t st =
      nn_detector_process(&det_, consistent ? frame.data.data() : nullptr, frame.width,
                          frame.height, t_ms, out_.data(), out_.size(), &n);
  if (cluster)
    nn_cluster_close();
  error_ = st == SCOUT_OK ? std::string() : std::string(scout_status_name(st)) + ": " + det_.error;
  scout_lcm::link_bytes_t msg;
  const int bytes = static_cast<int>(n);
  msg.time_ms =
      frame.time_ms + static_cast<int32_t>(std::lround(timing_.latency_s(bytes) * 1000.0));
  msg.size = bytes;
  msg.data.assign(out_.begin(), out_.begin() + static_cast<std::ptrdiff_t>(n));
  return msg;
}

void Gap8Node::on_frame(const void *data, int size) {
  scout_lcm::camera_frame_t frame;
  if (frame.decode(data, 0, size) < 0) {
    error_ = "undecodable camera_frame_t";
    return;
  }
  const scout_lcm::link_bytes_t msg = process(frame);
  if (msg.size == 0)
    return;
  const int n = msg.getEncodedSize();
  if (enc_.size() < static_cast<size_t>(n))
    enc_.resize(static_cast<size_t>(n));
  msg.encode(enc_.data(), 0, n);
  lcm_.publish(cfg_.link_channel.c_str(), enc_.data(), static_cast<unsigned>(n));
  ++published_;
}

}  // namespace sim
