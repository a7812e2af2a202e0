/// @file flight_detector.hpp
/// The closed loop of a flight (FlightConfig::detector): a node that renders the AI-deck camera
/// frame whenever the GAP8 timing model says the GAP8 takes one, hands it to the detector (the
/// GAP8 node running the int8 engine on SCOUT_FRAME, or the oracle stand-in), lets the link
/// bytes travel to the STM32 node on SCOUT_LINK, and scores the detections that crossed the
/// link against the frame's ground truth (detection.hpp). Results in FlightResult::detection.
#pragma once

#include <memory>

#include "sim/flight_nodes.hpp"

namespace sim {

/// The detector node for ctx.cfg.detector, or null for kind "none". Throws
/// std::invalid_argument for an unknown kind or a cnn without a model, Gap8Error for a model
/// the GAP8 node refuses.
std::unique_ptr<FlightNode> make_detector_node(FlightContext &ctx);

}  // namespace sim
