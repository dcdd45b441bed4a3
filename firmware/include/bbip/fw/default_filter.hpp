// Entry points of the default firmware controller (firmware/src/default_filter.cpp): the default
// hug model's controller tick in static storage. Sizes: 9 observed, 14 controlled, 3 classes
// (bbip/model/hug_default/model_dims.hpp).
#pragma once

#include "bbip/fw/controller.hpp"
#include "bbip/fw/shape.hpp"
#include "bbip/model/hug_default/model_dims.hpp"

namespace bbip::fw {

using DefaultShape = ExactShape<model::hug_default::Dims>;
using DefaultController = Controller<DefaultShape, float>;
// The one controller of the default shape, in static storage (the board application runs it;
// init it with any blob of these dimensions, or through default_filter_init with the embedded
// one).
DefaultController& default_controller();

// The default controller's tick, compiled once with the firmware's flags in the firmware library
// (firmware/src/default_filter.cpp), out of line: what the golden hash, the instruction counts
// and the timing run on every target, rather than each caller's own inlined copy.
TickStatus default_controller_tick(const float* observation, DefaultController::Output* out);

blob::Status default_filter_init(const ControllerConfig& config);
// observation: 9 floats or null; controlled: 14 floats out, the safety gate's command;
// class_probability: 3 out.
TickStatus default_filter_tick(const float* observation, float* controlled,
                               float* class_probability, float* phase);

}  // namespace bbip::fw
