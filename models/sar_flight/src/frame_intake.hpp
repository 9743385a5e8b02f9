#pragma once
// Private to abt::sar's sources: what the mission simulator and the onboard
// loop do with each camera frame.

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "abt/sar/camera.hpp"
#include "abt/sar/flight/detection.hpp"
#include "abt/sar/footprint_map.hpp"
#include "abt/sar/flight/flight.hpp"
#include "abt/sar/victim_search.hpp"

namespace abt::detail {

/// Adds `frame`, seen from the reported position `at`, to the observation
/// server, and marks the ground under the camera on `seen`; a frame that saw
/// new ground appends a GroundSeen change to `unplanned` (the planner's model
/// hears of it at its next update). Returns the index of the frame's first
/// detection in server.detections().
inline std::size_t take_in_frame(const sar::Frame& frame, const Eigen::Vector3d& at,
                                 const sar::Camera& camera, double yaw,
                                 sar::ObservationServer& server, sar::FootprintMap& seen,
                                 std::vector<sar::SearchChange>& unplanned) {
  const std::size_t first = server.detections().size();
  server.add(frame, at);
  if (at.z() > 0.0) {
    const sar::Footprint footprint = project_footprint(camera, at, yaw);
    const std::size_t seen_before = seen.seen_cells();
    seen.mark_seen(footprint);
    if (seen.seen_cells() > seen_before) unplanned.push_back(sar::GroundSeen{footprint});
  }
  return first;
}

}  // namespace abt::detail
