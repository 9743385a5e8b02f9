#pragma once
/// The simulated person detector on the UAV's camera. Per frame, a victim
/// under the camera is detected with a probability that falls with the height
/// (the detector needs pixels), with occlusion (the share of the body the
/// camera can see) and with camera shake (motion blur); a look-alike under the
/// camera (the car) is reported as a person with its own height-dependent
/// probability, and any frame may hold a spurious detection anywhere in the
/// image. Each detection has a pixel position (the bounding box centre, with
/// pixel noise) and a score. The numbers are the profile's
/// (abt/sar/flight/detection.hpp).

#include "abt/sar/camera.hpp"
#include "abt/sar/flight/detection.hpp"
#include "abt/sar/image.hpp"

namespace abt::sar {

class SimulatedWorld;

class Detector {
 public:
  /// Validates both. Throws abt::InvalidArgument.
  Detector(DetectorProfile profile, Camera camera);

  /// One frame seen from the true camera pose at the world's current time,
  /// with the world's victim, look-alikes, occlusion and shake; random draws
  /// come from the world's generator.
  [[nodiscard]] Frame frame(const CameraPose& truth, SimulatedWorld& world) const;

  /// The per-frame probability of detecting the victim from `truth`
  /// (0 when it is not in the image), for tests and documentation.
  [[nodiscard]] double detection_probability(const CameraPose& truth,
                                             const SimulatedWorld& world) const;

  [[nodiscard]] const DetectorProfile& profile() const { return profile_; }
  [[nodiscard]] const Camera& camera() const { return camera_; }

 private:
  DetectorProfile profile_;
  Camera camera_;
};

}  // namespace abt::sar
