// The filter's sizes, in one of two shapes (docs/architecture.md, "Shapes").
//
// - ExactShape<Dims>: every size a compile-time constant from the generated dimensions (the flash
//   image: exact storage, constant work per tick).
// - CapacityShape<...>: compile-time capacities for the storage, the model's sizes read from the
//   blob at init() (the host's replay of a model of any dimensions, with no build at run time).
//
// Every part of the filter sizes its arrays by the capacities (kMax*) and runs its loops to the
// sizes (classes(), observed(), ...), in the same order in both shapes, so both give the same
// result bit for bit (tests/firmware/shape_test.cpp; the golden replays). A member's state layout
// is blob::state (model_blob/include/bbip/blob/format.hpp), read from there.
#pragma once

#include <cstddef>
#include <cstdint>

#include "bbip/blob/format.hpp"
#include "bbip/blob/verify.hpp"

namespace bbip::fw {

template <typename Dims>
struct ExactShape {
  static constexpr int total_members() {
    int n = 0;
    for (const int m : Dims::kMembersPerClass)
      n += m;
    return n;
  }
  static constexpr int largest_class() {
    int n = 0;
    for (const int m : Dims::kMembersPerClass)
      n = m > n ? m : n;
    return n;
  }

  static constexpr int kMaxClasses = Dims::kClasses;
  static constexpr int kMaxObserved = Dims::kObserved;
  static constexpr int kMaxControlled = Dims::kControlled;
  static constexpr int kMaxBasis = Dims::kBasis;
  static constexpr int kMaxLdaRank = Dims::kLdaRank;
  static constexpr int kMaxMembers = total_members();
  static constexpr int kMaxClassMembers = largest_class();
  static constexpr int kMaxState = blob::state::size(kMaxObserved + kMaxControlled, kMaxBasis);
  static_assert(kMaxClasses >= 1 && kMaxClasses <= static_cast<int>(blob::kMaxClasses),
                "1..16 classes");
  static_assert(kMaxObserved >= 1 && kMaxControlled >= 0 && kMaxBasis >= 1 && kMaxLdaRank >= 0 &&
                    kMaxLdaRank < kMaxClasses && kMaxLdaRank <= kMaxObserved,
                "dimensions");
  static_assert(kMaxClassMembers >= 2, "every class needs at least two members for a covariance");

  static constexpr int classes() { return kMaxClasses; }
  static constexpr int observed() { return kMaxObserved; }
  static constexpr int controlled() { return kMaxControlled; }
  static constexpr int basis() { return kMaxBasis; }
  static constexpr int lda_rank() { return kMaxLdaRank; }
  static constexpr int members() { return kMaxMembers; }
  static constexpr int state() { return kMaxState; }
  static constexpr int members(int c) {
    return Dims::kMembersPerClass[static_cast<std::size_t>(c)];
  }
  static constexpr int offset(int c) {
    int o = 0;
    for (int k = 0; k < c; ++k)
      o += members(k);
    return o;
  }

  // Verifies the blob against these dimensions; `workspace` holds kMaxObserved^2 floats.
  blob::Status verify(const std::uint8_t* data, std::size_t size, float* workspace,
                      std::size_t workspace_floats, blob::ModelView* view,
                      blob::Diagnostic* diag) const {
    blob::Expected ex;
    ex.dims.classes = static_cast<std::uint32_t>(kMaxClasses);
    ex.dims.observed = static_cast<std::uint32_t>(kMaxObserved);
    ex.dims.controlled = static_cast<std::uint32_t>(kMaxControlled);
    ex.dims.basis = static_cast<std::uint32_t>(kMaxBasis);
    ex.dims.members = static_cast<std::uint32_t>(kMaxMembers);
    ex.dims.lda_rank = static_cast<std::uint32_t>(kMaxLdaRank);
    std::uint32_t per_class[kMaxClasses];
    for (int c = 0; c < kMaxClasses; ++c)
      per_class[c] = static_cast<std::uint32_t>(members(c));
    ex.members_per_class = per_class;
    return blob::verify(data, size, &ex, workspace, workspace_floats, view, diag);
  }
};

// Capacities (the array sizes); the model's sizes are set by verify() from the blob.
template <int Classes, int Observed, int Controlled, int Basis, int Members, int State>
class CapacityShape {
 public:
  static constexpr int kMaxClasses = Classes;
  static constexpr int kMaxObserved = Observed;
  static constexpr int kMaxControlled = Controlled;
  static constexpr int kMaxBasis = Basis;
  static constexpr int kMaxLdaRank = Classes - 1 < Observed ? Classes - 1 : Observed;
  static constexpr int kMaxMembers = Members;
  static constexpr int kMaxClassMembers = Members;
  static constexpr int kMaxState = State;
  static_assert(Classes >= 1 && Classes <= static_cast<int>(blob::kMaxClasses), "1..16 classes");
  static_assert(Observed >= 1 && Controlled >= 0 && Basis >= 1 && Members >= 2 &&
                    State <= blob::state::size(Observed + Controlled, Basis),
                "capacities");

  int classes() const { return classes_; }
  int observed() const { return observed_; }
  int controlled() const { return controlled_; }
  int basis() const { return basis_; }
  int lda_rank() const { return lda_rank_; }
  int members() const { return members_; }
  int state() const { return state_; }
  int members(int c) const { return class_members_[c]; }
  int offset(int c) const { return offset_[c]; }

  // Whether a model of these dimensions fits the capacities (and has a class of two members).
  static bool fits(const blob::Dims& d, const std::uint32_t* members_per_class) {
    if (d.classes < 1 || d.classes > static_cast<std::uint32_t>(Classes) ||
        d.observed > static_cast<std::uint32_t>(Observed) ||
        d.controlled > static_cast<std::uint32_t>(Controlled) ||
        d.basis > static_cast<std::uint32_t>(Basis) ||
        d.members > static_cast<std::uint32_t>(Members) ||
        blob::state::size(d.observed + d.controlled, d.basis) > static_cast<std::uint32_t>(State)) {
      return false;
    }
    std::uint32_t largest = 0;
    for (std::uint32_t c = 0; c < d.classes; ++c)
      largest = members_per_class[c] > largest ? members_per_class[c] : largest;
    return largest >= 2;
  }

  // Verifies the blob (any dimensions), then takes its sizes if they fit; kDimensionMismatch
  // when they do not.
  blob::Status verify(const std::uint8_t* data, std::size_t size, float* workspace,
                      std::size_t workspace_floats, blob::ModelView* view, blob::Diagnostic* diag) {
    blob::Dims d;
    blob::Status st = blob::peek_dims(data, size, &d);
    if (st == blob::Status::kOk && d.observed > static_cast<std::uint32_t>(Observed)) {
      st = blob::Status::kDimensionMismatch;  // before the workspace is too small for its R
    }
    if (st == blob::Status::kOk)
      st = blob::verify(data, size, nullptr, workspace, workspace_floats, view, diag);
    if (st == blob::Status::kOk && !fits(view->dims, view->members_per_class)) {
      st = blob::Status::kDimensionMismatch;
    }
    if (st != blob::Status::kOk) return st;
    classes_ = static_cast<int>(view->dims.classes);
    observed_ = static_cast<int>(view->dims.observed);
    controlled_ = static_cast<int>(view->dims.controlled);
    basis_ = static_cast<int>(view->dims.basis);
    lda_rank_ = static_cast<int>(view->dims.lda_rank);
    members_ = static_cast<int>(view->dims.members);
    state_ = blob::state::size(observed_ + controlled_, basis_);
    int o = 0;
    for (int c = 0; c < classes_; ++c) {
      offset_[c] = o;
      class_members_[c] = static_cast<int>(view->members_per_class[c]);
      o += class_members_[c];
    }
    return st;
  }

 private:
  int classes_ = 0, observed_ = 0, controlled_ = 0, basis_ = 0, lda_rank_ = 0, members_ = 0;
  int state_ = 0;
  int class_members_[Classes] = {};
  int offset_[Classes] = {};
};

}  // namespace bbip::fw
