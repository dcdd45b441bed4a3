// The default firmware filter: BlendedFilter for the default hug model, instantiated with the
// firmware flags (no exceptions, no RTTI) in static storage, behind a minimal C-style entry
// point for the board application. `nm` on this library must show no allocator
// (tests: firmware.no_allocator_symbols).
#include "bbip/default_filter.hpp"

#include "bbip/blended_filter.hpp"
#include "bbip/model/hug_default/model_dims.hpp"

namespace bbip::fw {

template class BlendedFilter<model::hug_default::Dims, float>;

namespace {
BlendedFilter<model::hug_default::Dims, float> g_filter;  // static storage, sized at compile time
}  // namespace

blob::Status default_filter_init(const FilterConfig& config) {
  return g_filter.init(model::hug_default::kBlob, model::hug_default::kBlobSize, config);
}

TickStatus default_filter_tick(const float* observation, float* controlled,
                               float* class_probability, float* phase) {
  FilterOutput<model::hug_default::Dims, float> out;
  const TickStatus st = g_filter.tick(observation, &out);
  for (int i = 0; i < model::hug_default::Dims::kControlled; ++i) {
    controlled[i] = out.controlled[static_cast<std::size_t>(i)];
  }
  for (int c = 0; c < model::hug_default::Dims::kClasses; ++c) {
    class_probability[c] = out.class_probability[static_cast<std::size_t>(c)];
  }
  *phase = out.phase;
  return st;
}

}  // namespace bbip::fw
