// The paper-scale blob for tick_benchmark: the default model with its ensembles cut to
// 146/147/146 members (3 classes, 439 members, as in the paper).
#include <vector>

#include "bbip/host/model.hpp"
#include "bbip/model/hug_default/model_dims.hpp"

const std::vector<std::uint8_t>& paper_blob() {
  static const std::vector<std::uint8_t> bytes = [] {
    std::vector<float> ws(81);
    bbip::blob::ModelView v;
    bbip::blob::verify(bbip::model::hug_default::kBlob, bbip::model::hug_default::kBlobSize,
                       nullptr, ws.data(), ws.size(), &v);
    auto m = bbip::host::TrainedModel::from_view(v);
    const int keep[3] = {146, 147, 146};
    for (std::size_t c = 0; c < 3; ++c)
      m.ensembles[c] = m.ensembles[c].topRows(keep[c]).eval();
    return m.to_blob();
  }();
  return bytes;
}
