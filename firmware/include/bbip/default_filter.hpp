// Entry points of the default firmware filter (firmware/src/default_filter.cpp): the default hug
// model's BlendedFilter in static storage. Sizes: 9 observed, 14 controlled, 3 classes
// (bbip/model/hug_default/model_dims.hpp).
#pragma once

#include "bbip/blended_filter.hpp"

namespace bbip::fw {

blob::Status default_filter_init(const FilterConfig& config);
// observation: 9 floats or null; controlled: 14 floats out; class_probability: 3 out.
TickStatus default_filter_tick(const float* observation, float* controlled,
                               float* class_probability, float* phase);

}  // namespace bbip::fw
