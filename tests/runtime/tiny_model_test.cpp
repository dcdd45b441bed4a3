// A tiny 2-class model with other DoF counts, trained, code-generated and compiled by the build
// (tests/CMakeLists.txt), running through the same firmware filter.
#include <gtest/gtest.h>

#include <memory>

#include "bbip/blended_filter.hpp"
#include "bbip/host/dataset.hpp"
#include "bbip/model/toy/model_dims.hpp"

namespace {

using Dims = bbip::model::toy::Dims;
using Filter = bbip::fw::BlendedFilter<Dims, float>;

TEST(TinyModel, GeneratedDimensions) {
  EXPECT_EQ(Dims::kClasses, 2);
  EXPECT_EQ(Dims::kObserved, 2);
  EXPECT_EQ(Dims::kControlled, 3);
  EXPECT_EQ(Dims::kBasis, 5);
  EXPECT_EQ(Dims::kLdaRank, 1);
  EXPECT_EQ(Dims::kState, 2 + 5 * 5);
  EXPECT_EQ(bbip::model::toy::ObservedIndex::o1, 1);
  EXPECT_EQ(bbip::model::toy::ControlledIndex::c2, 2);
  EXPECT_STREQ(Dims::kClassNames[1], "k1");
}

TEST(TinyModel, FiltersItsOwnDemosAndTellsTheClasses) {
  auto f = std::make_unique<Filter>();
  ASSERT_EQ(f->init(bbip::model::toy::kBlob, bbip::model::toy::kBlobSize, {}),
            bbip::blob::Status::kOk);
  for (int cls = 0; cls < 2; ++cls) {
    const auto table = bbip::host::read_csv(std::string(BBIP_TOY_DATASET) + "/k" +
                                            std::to_string(cls) + "/d000.csv");
    const auto demo = bbip::host::select_columns(table, {{"o0", "o1"}, {"c0", "c1", "c2"}}, "");
    f->reset();
    Filter::Output out;
    double se = 0, own = 0;
    for (Eigen::Index i = 0; i < demo.observed.rows(); ++i) {
      const float y[2] = {static_cast<float>(demo.observed(i, 0)),
                          static_cast<float>(demo.observed(i, 1))};
      ASSERT_EQ(f->tick(y, &out), bbip::fw::TickStatus::kUpdated);
      for (int k = 0; k < 3; ++k) {
        const double e = out.controlled[static_cast<std::size_t>(k)] - demo.controlled(i, k);
        se += e * e;
      }
      own += out.class_probability[static_cast<std::size_t>(cls)];
    }
    const auto n = static_cast<double>(demo.observed.rows());
    const double mse = se / (3.0 * n);
    const double var =
        (demo.controlled.rowwise() - demo.controlled.colwise().mean()).array().square().mean();
    std::printf(
        "toy class k%d: MSE %.5f (signal variance %.5f), mean p(own class) %.3f, final phase "
        "%.3f\n",
        cls, mse, var, own / n, out.phase);
    // The per-frame LDA is linear in the observation: late in k1's demo its trajectory crosses
    // into k0's side, so the check is on the mean probability, and on the explained variance.
    EXPECT_GT(own / n, 0.6);
    EXPECT_LT(mse, 0.25 * var);
    EXPECT_GT(out.phase, 0.7f);
  }
}

}  // namespace
