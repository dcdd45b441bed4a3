// The default firmware controller: the controller tick for the default hug model, instantiated
// with the firmware flags (no exceptions, no RTTI) and exact sizes in static storage, behind a
// minimal C-style entry point for the board application. `nm` on this library must show no
// allocator (tests: firmware.no_allocator_symbols).
#include "bbip/fw/default_filter.hpp"

#include "bbip/fw/controller.hpp"
#include "bbip/fw/shape.hpp"
#include "bbip/model/hug_default/model_dims.hpp"

namespace bbip::fw {

template class Controller<DefaultShape, float>;

namespace {
DefaultController g_controller;  // static storage, sized at compile time
}  // namespace

DefaultController& default_controller() {
  return g_controller;
}

TickStatus default_controller_tick(const float* observation, DefaultController::Output* out) {
  return g_controller.tick(observation, out);
}

blob::Status default_filter_init(const ControllerConfig& config) {
  return g_controller.init(model::hug_default::kBlob, model::hug_default::kBlobSize, config);
}

TickStatus default_filter_tick(const float* observation, float* controlled,
                               float* class_probability, float* phase) {
  Controller<DefaultShape, float>::Output out;
  const TickStatus st = g_controller.tick(observation, &out);
  for (int i = 0; i < DefaultShape::kMaxControlled; ++i)
    controlled[i] = out.gate.command[static_cast<std::size_t>(i)];
  for (int c = 0; c < DefaultShape::kMaxClasses; ++c)
    class_probability[c] = out.prediction.class_probability[static_cast<std::size_t>(c)];
  *phase = out.prediction.phase;
  return st;
}

}  // namespace bbip::fw
