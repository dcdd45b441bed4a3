// Closed-form geometry on the host: segment-segment distance (Ericson, Real-Time Collision
// Detection, section 5.1.9). The simulator uses it to keep the arms apart; later it is the test
// oracle for the firmware's libccd capsule checks.
#pragma once

#include "bbip/fw/kinematics.hpp"

namespace bbip::host {

// Distance between segments [p1, q1] and [p2, q2].
double segment_distance(const fw::Vec3<double>& p1, const fw::Vec3<double>& q1,
                        const fw::Vec3<double>& p2, const fw::Vec3<double>& q2);

// Signed clearance between two capsules given in the same frame: distance between the surfaces,
// negative when they interpenetrate.
inline double capsule_clearance(const fw::Vec3<double>& a1, const fw::Vec3<double>& b1, double r1,
                                const fw::Vec3<double>& a2, const fw::Vec3<double>& b2, double r2) {
  return segment_distance(a1, b1, a2, b2) - r1 - r2;
}

}  // namespace bbip::host
